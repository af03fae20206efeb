#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "run_tally.hpp"
#include "sitenav/tracking/lateral_controller.hpp"

namespace sitenav::detail {

namespace {

bool perceived(double range, const Vec2& rear_axle, const OrientedBox& b) {
  return !(range > 0.0) || distance(rear_axle, b) <= range;
}

}  // namespace

ClosedLoopWorld::ClosedLoopWorld(const VehicleParams& vehicle, const Pose2& start,
                                 std::shared_ptr<const FootprintChecker> checker,
                                 SiteDynamics dynamics)
    : vehicle_(vehicle),
      start_(start),
      original_(checker),
      checker_(std::move(checker)),
      dynamics_(std::move(dynamics)),
      told_(dynamics_.events.size(), false) {
  if (!checker_ && !dynamics_.events.empty())
    throw std::invalid_argument("ClosedLoopWorld: site events need the site's checker");
  for (const Mover& m : dynamics_.movers) paths_.emplace_back(m);
}

void ClosedLoopWorld::advance(double t) {
  const std::vector<SiteEvent>& events = dynamics_.events;
  while (next_event_ < events.size() && events[next_event_].t <= t) apply(events[next_event_++]);
}

// The checker (a capped distance field) is updated only where a box changes the map.
void ClosedLoopWorld::apply(const SiteEvent& e) {
  if (e.add) {
    boxes_.push_back(e);
  } else {
    boxes_.erase(std::remove_if(boxes_.begin(), boxes_.end(),
                                [&](const SiteEvent& b) { return b.box_id == e.box_id; }),
                 boxes_.end());
  }
  std::vector<SiteBox> present;
  for (const SiteEvent& b : boxes_) present.push_back(b.box);
  if (!map_) map_ = original_->map();
  const CellRect changed = applyBox(*map_, original_->map(), e.box, e.add, present);
  if (!changed.empty())
    checker_ = std::make_shared<const FootprintChecker>(checker_->withChanges(*map_, changed));
}

CollisionRecord ClosedLoopWorld::contact(double t, const Pose2& pose) const {
  const GridMap& now = map_ ? *map_ : original_->map();
  CollisionRecord c = obstacleContact(t, pose, vehicle_, now);
  if (c.index < 0) return c;
  const Cell cell{c.index % now.width(), c.index / now.width()};
  if (original_->map().occupied(cell)) return c;
  for (const SiteEvent& b : boxes_) {
    const auto cells = cellsInside(now, b.box);
    if (std::find(cells.begin(), cells.end(), cell) != cells.end()) {
      c.with = ContactWith::Box;
      c.index = b.box_id;
      break;
    }
  }
  return c;
}

bool ClosedLoopWorld::moverContact(double t, const Pose2& pose, SimResult& r) const {
  if (paths_.empty()) return false;
  const OrientedBox machine = footprintBox(pose, vehicle_);
  bool touching = false;
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    const OrientedBox b = paths_[i].at(t).box;
    const double reach = std::hypot(machine.half_length, machine.half_width) +
                         std::hypot(b.half_length, b.half_width);
    const double far = (machine.centre - b.centre).norm() - reach;
    if (far > r.closest_mover_approach.distance_m && r.closest_mover_approach.mover >= 0) continue;
    const double d = distance(machine, b);
    if (r.closest_mover_approach.mover < 0 || d < r.closest_mover_approach.distance_m)
      r.closest_mover_approach = MoverApproach{t, d, static_cast<int>(i)};
    if (d <= 0.0 && !touching) {
      touching = true;
      r.closest_mover_approach = MoverApproach{t, 0.0, static_cast<int>(i)};
    }
  }
  return touching;
}

void ClosedLoopWorld::perceive(double t, const Pose2& pose, NavigatorInput& in) {
  const double range = dynamics_.perception_range_m;
  for (std::size_t i = 0; i < next_event_; ++i) {
    const SiteEvent& e = dynamics_.events[i];
    if (told_[i] || !perceived(range, pose.position(), toOrientedBox(e.box))) continue;
    told_[i] = true;
    in.changes.push_back(MapChange{e.box_id, e.box, e.add});
  }
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    MoverState m = paths_[i].at(t);
    m.id = static_cast<int>(i);
    if (paths_[i].mover().plan_known) m.plan = paths_[i].mover();
    if (perceived(range, pose.position(), m.box)) in.movers.push_back(std::move(m));
  }
}

namespace {

/// The lateral error of the TRUE rear axle against the segment the driver drives (its
/// trajectory: the plan and any re-approach it appended), into the tally while the machine
/// moves; r.segments_driven counts the segments it restarts on.
struct TrueLateral {
  std::size_t plan = 0;  ///< the plan and segment u belongs to
  int index = -1;
  double u = 0.0;
  void update(const DrivenSegment& d, const VehicleState& s, const ControllerConfig& controller,
              RunTally& tally, SimResult& r) {
    if (!d.segment) return;
    const TrajectorySegment& seg = *d.segment;
    const double window = controller.closest_point_window;
    if (d.plan != plan || d.index != index) {
      plan = d.plan;
      index = d.index;
      u = seg.curve.closestPointNear(s.pose.position(), seg.curve.uMin(), window).u;
      ++r.segments_driven;
    }
    const double travel_yaw =
        normalizeAngle(s.pose.yaw + (seg.direction == Gear::Backward ? kPi : 0.0));
    const TrackingErrors te = trackingErrors(seg.curve, s.pose.position(), travel_yaw, u, window);
    u = te.u;
    if (std::abs(s.speed) > controller.standstill_speed) tally.lateral(te.lateral);
  }
};

/// One run of runClosedLoop: the machine, its sensors and localizer, stepped at the simulation
/// rate in the world, the driver at its control rate.
class ClosedLoop {
 public:
  ClosedLoop(ClosedLoopWorld& world, ClosedLoopDriver& driver, const SimulationConfig& config)
      : world_(world),
        driver_(driver),
        config_(config),
        model_(world.vehicle(), config.dt),
        localizer_(makeLocalizer(config.localization, config.sensors, config.ekf)),
        sensors_(makeSensors(config)) {
    r_.final_pose = r_.final_estimate = world.start();
    model_.reset(world.start(), driver.startGear());
    localizer_->reset(0.0, world.start());
    const double rate = driver.controller().rate_hz > 0.0 ? driver.controller().rate_hz : 20.0;
    steps_per_tick_ = std::max(1L, std::lround(1.0 / (rate * config.dt)));
    tick_dt_ = static_cast<double>(steps_per_tick_) * config.dt;
    max_steps_ = static_cast<long>(std::ceil(config.max_time / config.dt));
    if (config.record_trace) {
      const auto rows = static_cast<std::size_t>(max_steps_ / steps_per_tick_ + 2);
      r_.trace.reserve(std::min<std::size_t>(rows, 1'000'000));
      r_.estimates.reserve(std::min<std::size_t>(rows, 1'000'000));
    }
    tally_.min_clear = config.clearance_cap;
  }

  SimResult run() {
    long k = 0;
    for (; k <= max_steps_; ++k) {
      if (step(k) || k == max_steps_) break;
      model_.step(vcmd_);
    }
    return finish(k);
  }

 private:
  /// The simulation step k (the driver's tick on the control ticks); true when the run ends.
  bool step(long k) {
    const double t = static_cast<double>(k) * config_.dt;
    world_.advance(t);
    const VehicleState& s = model_.state();
    sense(t, s, world_.vehicle().wheelbase, sensors_.get(), *localizer_);
    // Any overlap with a mover, standing or driving, is a contact (checked every step).
    const bool touching = world_.moverContact(t, s.pose, r_);
    if (touching && !r_.collision) {
      r_.collision =
          CollisionRecord{t, s.pose, ContactWith::Mover, r_.closest_mover_approach.mover};
      tally_.min_clear = 0.0;
      if (k % steps_per_tick_ != 0) {  // between control ticks: the run ends here
        ++r_.mover_contacts;
        end(SimStatus::Collision, collisionMessage(*r_.collision), localizer_->estimate(t).pose);
        return true;
      }
    }
    if (k % steps_per_tick_ != 0) return false;
    return tick(t, k, touching);
  }

  /// The driver's tick at step k; true when the run ends here.
  bool tick(double t, long k, bool touching) {
    const VehicleState& s = model_.state();
    NavigatorInput in;
    in.t = t;
    in.dt = k == 0 ? 0.0 : tick_dt_;
    in.estimate = localizer_->estimate(t);
    // The speed the driver reads is the localizer's: the measured wheel odometry (with its
    // noise) in the noisy modes, the true speed only with exact localization.
    in.measured_speed = in.estimate.speed;
    world_.perceive(t, s.pose, in);
    vcmd_ = driver_.tick(in);
    if (config_.record_trace) {
      r_.trace.push_back({t, s.pose.x, s.pose.y, s.pose.yaw, s.speed, s.steering});
      r_.estimates.push_back(in.estimate.pose);
      r_.estimate_covariances.push_back(in.estimate.covariance);
      driver_.trace(t, r_);
    }
    lateral_.update(driver_.driving(), s, driver_.controller(), tally_, r_);
    // Contacts with the site as it is now (the movers are looked at every step, in step()).
    if (const FootprintChecker* checker = world_.checker()) {
      tally_.min_clear =
          std::min(tally_.min_clear, checker->clearance(s.pose, config_.clearance_cap));
      if (tally_.min_clear <= 0.0 && !r_.collision) r_.collision = world_.contact(t, s.pose);
    }
    if (touching) ++r_.mover_contacts;
    if (sensors_) RunTally::consistency(in.estimate, s.pose, r_);
    if (r_.collision) {
      end(SimStatus::Collision, collisionMessage(*r_.collision), in.estimate.pose);
    } else if (const std::optional<DriverEnding> ending = driver_.ending()) {
      r_.abort_reason = ending->abort_reason;
      end(ending->status, messageOf(ending->status, ending->abort_reason), in.estimate.pose);
    }
    return done_;
  }

  void end(SimStatus status, std::string message, const Pose2& estimate) {
    status_ = status;
    r_.message = std::move(message);
    r_.final_estimate = estimate;
    done_ = true;
  }

  /// The result after the last step k.
  SimResult finish(long k) {
    const double end = static_cast<double>(k) * config_.dt;
    if (!done_) {
      r_.message = "time limit reached";
      r_.final_estimate = localizer_->estimate(end).pose;
    }
    tally_.finish(r_, status_, model_.state(), driver_.goal(), end);
    driver_.finish(r_);
    if (sensors_ && config_.record_gps) r_.gps_fixes = sensors_->gpsFixes();
    if (r_.message.empty()) r_.message = toString(r_.status);
    return std::move(r_);
  }

  ClosedLoopWorld& world_;
  ClosedLoopDriver& driver_;
  const SimulationConfig& config_;
  SimResult r_;
  VehicleModel model_;
  std::unique_ptr<Localizer> localizer_;
  std::unique_ptr<SensorSimulator> sensors_;
  long steps_per_tick_ = 1;
  double tick_dt_ = 0.0;
  long max_steps_ = 0;
  RunTally tally_;
  TrueLateral lateral_;
  SimStatus status_ = SimStatus::Timeout;
  bool done_ = false;
  VehicleCommand vcmd_;
};

}  // namespace

SimResult runClosedLoop(ClosedLoopWorld& world, ClosedLoopDriver& driver,
                        const SimulationConfig& config) {
  return ClosedLoop(world, driver, config).run();
}

}  // namespace sitenav::detail
