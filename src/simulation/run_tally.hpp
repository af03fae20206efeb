#pragma once
// What the closed loop (runClosedLoop: simulate, simulateNavigation) tallies while it runs and
// how it fills the result's final fields: one definition of each figure of result.json; and how
// it senses (internal header).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "sitenav/localization/estimate.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav::detail {

struct RunTally {
  double sum_sq = 0.0, max_lat = 0.0;
  long lat_samples = 0;
  double min_clear = 0.0;

  /// The true rear axle's lateral error while the machine moves.
  void lateral(double lat) {
    sum_sq += lat * lat;
    max_lat = std::max(max_lat, std::abs(lat));
    ++lat_samples;
  }
  /// Filter consistency: per position axis, is the true error within 2 sigma of the estimate's own?
  static void consistency(const Estimate& est, const Pose2& truth, SimResult& r) {
    const double e[2] = {truth.x - est.pose.x, truth.y - est.pose.y};
    for (int i = 0; i < 2; ++i) {
      const double var = est.covariance(i, i);
      ++r.consistency_samples;
      if (std::isfinite(var) && std::abs(e[i]) <= 2.0 * std::sqrt(std::max(0.0, var)))
        ++r.consistency_inside;
    }
  }
  /// The final fields of `r` from the machine's last state.
  void finish(SimResult& r, SimStatus status, const VehicleState& s, const Pose2& goal,
              double duration) const {
    r.status = status;
    r.final_pose = s.pose;
    r.duration_s = duration;
    r.distance_m = s.distance;
    r.final_position_error_m = (s.pose.position() - goal.position()).norm();
    r.final_heading_error_deg = rad2deg(std::abs(normalizeAngle(s.pose.yaw - goal.yaw)));
    r.rms_lateral_error_m =
        lat_samples > 0 ? std::sqrt(sum_sq / static_cast<double>(lat_samples)) : 0.0;
    r.max_lateral_error_m = max_lat;
    r.min_clearance_m = min_clear;
  }
};

/// Sensor feeds: the exact mode reads the truth (onTruth); the noisy modes get GPS, IMU yaw,
/// odometry and gyro from the seeded sensor simulator, each a call on the Localizer.
inline std::unique_ptr<SensorSimulator> makeSensors(const SimulationConfig& config) {
  if (config.localization == LocalizationMode::Exact) return nullptr;
  auto sensors = std::make_unique<SensorSimulator>(config.sensors, config.seed);
  sensors->reset(0.0);
  sensors->setRecording(config.record_gps);
  return sensors;
}

/// One simulation step's sensing: the truth (exact mode) or the simulated sensors' feeds.
inline void sense(double t, const VehicleState& s, double wheelbase, SensorSimulator* sensors,
                  Localizer& localizer) {
  if (sensors) {
    const double yaw_rate = s.speed * std::tan(s.steering) / wheelbase;
    sensors->update(t, s.pose, s.speed, yaw_rate, localizer);
  } else {
    localizer.onTruth(t, s.pose, s.speed);
  }
}

/// The contact of the footprint at `pose` with an obstacle of `map` (the touched cell's index).
inline CollisionRecord obstacleContact(double t, const Pose2& pose, const VehicleParams& v,
                                       const GridMap& map) {
  CollisionRecord c;
  c.t = t;
  c.pose = pose;
  c.with = ContactWith::Obstacle;
  if (const auto cell = touchedCell(map, footprintBox(pose, v)))
    c.index = cell->j * map.width() + cell->i;
  return c;
}

/// "120 s" (at most one decimal).
inline std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g s", s);
  return buf;
}

/// result.json `message` of a run that ended in this contact.
inline std::string collisionMessage(const CollisionRecord& c) {
  const std::string what = c.with == ContactWith::Mover ? "mover " + std::to_string(c.index)
                           : c.with == ContactWith::Box ? "box " + std::to_string(c.index)
                                                        : std::string("an obstacle");
  char buf[96];
  std::snprintf(buf, sizeof buf, " at t = %.2f s, (%.2f, %.2f)", c.t, c.pose.x, c.pose.y);
  return "the footprint touched " + what + buf;
}

/// The run's status when the follower ended with `f`.
inline SimStatus simStatusOf(FollowerStatus f) {
  return f == FollowerStatus::Reached            ? SimStatus::Reached
         : f == FollowerStatus::StoppedShort     ? SimStatus::StoppedShort
         : f == FollowerStatus::StoppedUncertain ? SimStatus::StoppedUncertain
                                                 : SimStatus::Aborted;
}

/// result.json `message` of a run that ended with `status`.
inline std::string messageOf(SimStatus status, AbortReason reason) {
  if (status == SimStatus::Aborted) return std::string("aborted: ") + toString(reason);
  if (status == SimStatus::StoppedUncertain)
    return "stopped: the localization uncertainty did not fit the clearance";
  if (status == SimStatus::Blocked) return "blocked: no path to the target";
  return toString(status);
}

}  // namespace sitenav::detail
