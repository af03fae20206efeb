#include "sitenav/simulation/simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "sitenav/tracking/lateral_controller.hpp"

namespace sitenav {

const char* toString(SimStatus s) {
  switch (s) {
    case SimStatus::Reached: return "reached";
    case SimStatus::StoppedShort: return "stopped_short";
    case SimStatus::Aborted: return "aborted";
    case SimStatus::Collision: return "collision";
    case SimStatus::Timeout: return "timeout";
    case SimStatus::NoPath: return "no_path";
  }
  return "unknown";
}

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Separating-axis test of two convex quadrilaterals (corners in order).
bool overlaps(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b) {
  for (const auto* poly : {&a, &b}) {
    for (int e = 0; e < 4; ++e) {
      const Vec2 edge = (*poly)[(e + 1) % 4] - (*poly)[e];
      const Vec2 axis(-edge.y(), edge.x());
      double amin = std::numeric_limits<double>::infinity(), amax = -amin;
      double bmin = amin, bmax = -amin;
      for (const Vec2& p : a) { const double d = axis.dot(p); amin = std::min(amin, d); amax = std::max(amax, d); }
      for (const Vec2& p : b) { const double d = axis.dot(p); bmin = std::min(bmin, d); bmax = std::max(bmax, d); }
      if (amax < bmin || bmax < amin) return false;
    }
  }
  return true;
}

double polygonDistance(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b) {
  if (overlaps(a, b)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int e = 0; e < 4; ++e) {
      d = std::min(d, pointSegmentDistance(a[i], b[e], b[(e + 1) % 4]));
      d = std::min(d, pointSegmentDistance(b[i], a[e], a[(e + 1) % 4]));
    }
  }
  return d;
}

}  // namespace

double footprintClearance(const GridMap& map, const VehicleParams& vehicle, const Pose2& pose,
                          double cap) {
  const std::array<Vec2, 4> rect = vehicle.footprint(pose);
  double lo_x = rect[0].x(), hi_x = lo_x, lo_y = rect[0].y(), hi_y = lo_y;
  for (const Vec2& c : rect) {
    lo_x = std::min(lo_x, c.x()); hi_x = std::max(hi_x, c.x());
    lo_y = std::min(lo_y, c.y()); hi_y = std::max(hi_y, c.y());
  }
  const Cell c0 = map.worldToCell(lo_x - cap, lo_y - cap);
  const Cell c1 = map.worldToCell(hi_x + cap, hi_y + cap);
  const double res = map.resolution();
  const double half_diag = res * std::sqrt(0.5);
  const Vec2 f = pose.heading();
  const Vec2 o = pose.position();
  const double hw = vehicle.width / 2.0;
  double best = cap;
  for (int j = c0.j; j <= c1.j; ++j) {
    for (int i = c0.i; i <= c1.i; ++i) {
      if (!map.occupied(i, j)) continue;
      // Cheap bound first: distance of the cell centre to the rectangle, minus half a diagonal.
      const Vec2 d = map.cellCenter(i, j) - o;
      const double u = d.dot(f);
      const double v = cross(f, d);
      const double du = std::max({-vehicle.length_rear - u, 0.0, u - vehicle.length_front});
      const double dv = std::max(std::abs(v) - hw, 0.0);
      if (std::hypot(du, dv) - half_diag >= best) continue;
      const Vec2 lo = map.origin() + Vec2(i * res, j * res);
      const std::array<Vec2, 4> cell{lo, lo + Vec2(res, 0.0), lo + Vec2(res, res), lo + Vec2(0.0, res)};
      best = std::min(best, polygonDistance(rect, cell));
      if (best <= 0.0) return 0.0;
    }
  }
  return best;
}

SimResult noPathResult(const std::string& message, double planning_time_ms) {
  SimResult r;
  r.status = SimStatus::NoPath;
  r.message = message;
  r.planning_time_ms = planning_time_ms;
  return r;
}

SimResult simulate(const SimulationProblem& problem, const SimulationConfig& config) {
  if (!(config.dt > 0.0) || !std::isfinite(config.dt))
    throw std::invalid_argument("simulate: dt must be > 0");
  SimResult r;
  r.planning_time_ms = problem.planning_time_ms;
  r.final_pose = problem.start;
  r.final_estimate = problem.start;
  const Trajectory& traj = problem.trajectory;
  if (traj.empty()) {
    r.status = SimStatus::NoPath;
    r.message = "empty trajectory";
    r.final_position_error_m = (problem.start.position() - problem.goal.position()).norm();
    r.final_heading_error_deg = rad2deg(std::abs(normalizeAngle(problem.start.yaw - problem.goal.yaw)));
    return r;
  }

  const VehicleParams& veh = problem.vehicle;
  VehicleModel model(veh, config.dt);
  model.reset(problem.start, traj.segments().front().direction);
  PathFollower follower(traj, veh, problem.controller);
  std::unique_ptr<Localizer> localizer = makeLocalizer(config.localization, config.sensors, config.ekf);
  localizer->reset(0.0, problem.start);
  // Sensor feeds: the exact mode reads the truth (onTruth); the noisy modes get GPS, IMU yaw,
  // odometry and gyro from the seeded sensor simulator, each a call on the Localizer.
  std::unique_ptr<SensorSimulator> sensors;
  if (config.localization != LocalizationMode::Exact) {
    sensors = std::make_unique<SensorSimulator>(config.sensors, config.seed);
    sensors->reset(0.0);
    sensors->setRecording(config.record_gps);
  }

  const double rate = problem.controller.rate_hz > 0.0 ? problem.controller.rate_hz : 20.0;
  const long steps_per_tick = std::max(1L, std::lround(1.0 / (rate * config.dt)));
  const double tick_dt = static_cast<double>(steps_per_tick) * config.dt;
  const long max_steps = static_cast<long>(std::ceil(config.max_time / config.dt));
  if (config.record_trace) {
    const auto rows = static_cast<std::size_t>(max_steps / steps_per_tick + 2);
    r.trace.reserve(std::min<std::size_t>(rows, 1'000'000));
    r.estimates.reserve(std::min<std::size_t>(rows, 1'000'000));
  }

  double min_clear = config.clearance_cap;
  double sum_sq = 0.0;
  double max_lat = 0.0;
  long lat_samples = 0;
  int seg_index = -1;
  double u_true = 0.0;
  VehicleCommand vcmd;
  SimStatus status = SimStatus::Timeout;
  bool done = false;
  long k = 0;
  for (; k <= max_steps; ++k) {
    const double t = static_cast<double>(k) * config.dt;
    const VehicleState& s = model.state();
    if (sensors) {
      const double yaw_rate = s.speed * std::tan(s.steering) / veh.wheelbase;
      sensors->update(t, s.pose, s.speed, yaw_rate, *localizer);
    } else {
      localizer->onTruth(t, s.pose, s.speed);
    }
    if (k % steps_per_tick == 0) {
      const Estimate est = localizer->estimate(t);
      // The wheel-speed measurement the follower reads: the drive's own speed sensor.
      const Command c = follower.step(est, s.speed, k == 0 ? 0.0 : tick_dt);
      vcmd.speed = c.speed;
      vcmd.steering = c.steering;
      if (config.record_trace) {
        r.trace.push_back({t, s.pose.x, s.pose.y, s.pose.yaw, s.speed, s.steering});
        r.estimates.push_back(est.pose);
      }
      // Lateral error of the TRUE rear axle against the segment the follower drives.
      const auto& seg = traj.segments()[static_cast<std::size_t>(c.segment)];
      if (c.segment != seg_index) {
        seg_index = c.segment;
        u_true = seg.curve.closestPointNear(s.pose.position(), seg.curve.uMin(),
                                            problem.controller.closest_point_window).u;
        ++r.segments_driven;
      }
      const double travel_yaw = normalizeAngle(s.pose.yaw + (seg.direction == Gear::Backward ? kPi : 0.0));
      const TrackingErrors te = trackingErrors(seg.curve, s.pose.position(), travel_yaw, u_true,
                                               problem.controller.closest_point_window);
      u_true = te.u;
      if (std::abs(s.speed) > problem.controller.standstill_speed) {
        sum_sq += te.lateral * te.lateral;
        max_lat = std::max(max_lat, std::abs(te.lateral));
        ++lat_samples;
      }
      if (problem.map) {
        min_clear = std::min(min_clear, footprintClearance(*problem.map, veh, s.pose, config.clearance_cap));
        if (min_clear <= 0.0) {
          status = SimStatus::Collision;
          r.message = "the footprint touched an obstacle";
          done = true;
        }
      }
      if (!done && isFinal(c.status)) {
        status = c.status == FollowerStatus::Reached        ? SimStatus::Reached
                 : c.status == FollowerStatus::StoppedShort ? SimStatus::StoppedShort
                                                            : SimStatus::Aborted;
        r.abort_reason = c.abort_reason;
        if (status == SimStatus::Aborted) r.message = std::string("aborted: ") + toString(c.abort_reason);
        done = true;
      }
      if (done) {
        r.final_estimate = est.pose;
        break;
      }
    }
    if (k == max_steps) break;
    model.step(vcmd);
  }
  if (!done) {
    r.message = "time limit reached";
    r.final_estimate = localizer->estimate(static_cast<double>(k) * config.dt).pose;
  }

  const VehicleState& s = model.state();
  r.status = status;
  r.final_pose = s.pose;
  r.duration_s = static_cast<double>(k) * config.dt;
  r.distance_m = s.distance;
  r.final_position_error_m = (s.pose.position() - problem.goal.position()).norm();
  r.final_heading_error_deg = rad2deg(std::abs(normalizeAngle(s.pose.yaw - problem.goal.yaw)));
  r.rms_lateral_error_m = lat_samples > 0 ? std::sqrt(sum_sq / static_cast<double>(lat_samples)) : 0.0;
  r.max_lateral_error_m = max_lat;
  r.min_clearance_m = problem.map ? min_clear : config.clearance_cap;
  if (sensors && config.record_gps) r.gps_fixes = sensors->gpsFixes();
  if (r.message.empty()) r.message = toString(status);
  return r;
}

}  // namespace sitenav
