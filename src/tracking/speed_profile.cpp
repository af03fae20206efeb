#include "sitenav/tracking/speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sitenav {

double stoppingDistance(double speed, const VehicleParams& vehicle) {
  const double v = std::abs(speed);
  const double tau = std::max(0.0, vehicle.speed_time_constant);
  const double a = vehicle.max_acceleration > 0.0 ? vehicle.max_acceleration : 1e9;
  if (tau == 0.0) return v * v / (2.0 * a);
  const double v_sat = a * tau;  // above it the braking is acceleration-limited
  if (v <= v_sat) return v * tau;
  return (v * v - v_sat * v_sat) / (2.0 * a) + v_sat * tau;
}

namespace {

/// Steering-rate limit per profile point: the steering the path asks for (`delta`, one per
/// `spacing` metres) changes by |d delta / ds| per metre; at speed v that is v |d delta / ds|
/// rad/s, of which only a share of the actuator's rate may go to the path (the rest is for
/// corrections). Spread over the actuator's delay (the window in which the steering turns) and
/// held from where the curvature feedforward starts steering for it (feedforward_preview_time at
/// cruise), not over the curvature limit's 3 m: that made a slowly steering machine crawl where
/// its steering did not change (the 12 m truck: 57 s in a lane to cross it, held-out pair
/// 99105). Without any preview the machine came to a step too fast to follow it (probe circuit
/// 156: Thor touched the fence).
std::vector<double> steeringRateLimits(const std::vector<double>& delta,
                                       const std::vector<double>& clear, double cruise,
                                       double spacing, const VehicleParams& vehicle,
                                       const ControllerConfig& config) {
  const int n = static_cast<int>(delta.size());
  std::vector<double> at(delta.size(), cruise);
  if (!(config.steering_rate_share > 0.0) || !(vehicle.max_steering_rate > 0.0) || n < 2) return at;
  const double delay = vehicle.steering_dead_time + vehicle.steering_time_constant;
  const int w =
      std::max(1, static_cast<int>(std::ceil(std::max(cruise * delay, spacing) / spacing)));
  const auto limit = [&](int a, int b, double* dd) {
    *dd = std::abs(delta[static_cast<std::size_t>(b)] - delta[static_cast<std::size_t>(a)]);
    return b > a && *dd > 1e-9
               ? config.steering_rate_share * vehicle.max_steering_rate * (b - a) * spacing / *dd
               : cruise;
  };
  const double r = vehicle.footprintRadius();
  std::vector<double> tight(delta.size(), cruise);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - w), b = std::min(n - 1, i + w);
    double dd = 0.0;
    const double v = std::min(cruise, limit(a, b, &dd));
    at[static_cast<std::size_t>(i)] = v;
    if (!(config.steering_overshoot_margin > 0.0) || dd <= 1e-9) continue;
    // While the steering turns late (its delay, then the ramp at the actuator's full rate) the
    // machine drives on the old curvature: the heading overshoots by about the step in
    // curvature times half that distance, the footprint's far corner by r times it. Where the
    // site leaves less room, the whole window is driven slowly enough for the overshoot to fit
    // (crossing yard fast 90108: a full-lock flip 0.32 m from the fence, 5 degrees over).
    const double dk = std::abs(std::tan(delta[static_cast<std::size_t>(b)]) -
                               std::tan(delta[static_cast<std::size_t>(a)])) /
                      std::max(1e-6, vehicle.wheelbase);
    const double turn_s = delay + dd / vehicle.max_steering_rate;
    const double room = *std::min_element(clear.begin() + a, clear.begin() + b + 1) -
                        config.steering_overshoot_margin;
    if (r * dk * 0.5 * v * turn_s <= room) continue;
    const double fits = std::max(0.0, 2.0 * room / (r * dk)) / turn_s;  // [m/s]
    for (int j = a; j <= b; ++j)
      tight[static_cast<std::size_t>(j)] = std::min(tight[static_cast<std::size_t>(j)], fits);
  }
  for (int i = 0; i < n; ++i)
    at[static_cast<std::size_t>(i)] =
        std::min(at[static_cast<std::size_t>(i)], tight[static_cast<std::size_t>(i)]);
  const int preview = static_cast<int>(
      std::ceil(std::max(0.0, config.feedforward_preview_time) * cruise / spacing));
  std::vector<double> held(delta.size(), cruise);
  for (int i = 0; i < n; ++i)
    for (int j = i; j < std::min(n, i + preview + 1); ++j)
      held[static_cast<std::size_t>(i)] =
          std::min(held[static_cast<std::size_t>(i)], at[static_cast<std::size_t>(j)]);
  return held;
}

}  // namespace

SpeedProfile::SpeedProfile(const Trajectory& trajectory, const VehicleParams& vehicle,
                           const ControllerConfig& config, const FootprintChecker* site)
    : vehicle_(vehicle), config_(config), spacing_(std::max(0.01, config.profile_spacing)) {
  const double creep = std::max(1e-3, config.creep_speed);
  for (const TrajectorySegment& seg : trajectory.segments()) {
    const double len = seg.curve.empty() ? 0.0 : seg.curve.length();
    lengths_.push_back(len);
    const int n = std::max(2, static_cast<int>(std::ceil(len / spacing_ - 1e-6)) + 1);
    std::vector<double> v(static_cast<std::size_t>(n));
    const bool fwd = seg.direction == Gear::Forward;
    const double cruise = std::min(fwd ? config.cruise_speed_forward : config.cruise_speed_backward,
                                   fwd ? vehicle.max_speed_forward : vehicle.max_speed_backward);
    // Curvature limit v <= sqrt(a_lat / |k|), previewed over the next curvature_preview metres
    // so the machine is already slow when the bend (and the steering rate it needs) arrives.
    std::vector<double> kmax(static_cast<std::size_t>(n), 0.0),
        delta(static_cast<std::size_t>(n), 0.0);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> clear(static_cast<std::size_t>(n), kInf);
    constexpr double kRoomCap = 3.0;  // [m] more than any overshoot a lag window allows
    for (int i = 0; i < n; ++i) {
      const double s = std::min(len, i * spacing_);
      if (seg.curve.empty()) continue;
      const double k = seg.curve.curvature(seg.curve.paramAtArcLength(s));
      kmax[static_cast<std::size_t>(i)] = std::abs(k);
      delta[static_cast<std::size_t>(i)] = std::atan(vehicle.wheelbase * k);
      if (site && config.steering_overshoot_margin > 0.0)
        clear[static_cast<std::size_t>(i)] = site->clearance(seg.poseAt(s), kRoomCap);
    }
    const std::vector<double> rate_lim =
        steeringRateLimits(delta, clear, cruise, spacing_, vehicle, config);
    const int preview = static_cast<int>(std::ceil(config.curvature_preview / spacing_));
    for (int i = 0; i < n; ++i) {
      double k = 0.0;
      for (int j = i; j < std::min(n, i + preview + 1); ++j)
        k = std::max(k, kmax[static_cast<std::size_t>(j)]);
      double lim = std::min(cruise, rate_lim[static_cast<std::size_t>(i)]);
      if (k > 1e-9 && config.max_lateral_acceleration > 0.0)
        lim = std::min(lim, std::sqrt(config.max_lateral_acceleration / k));
      // The fine approach: creep over the last creep_distance metres.
      if (len - i * spacing_ <= config.creep_distance + 1e-6) lim = std::min(lim, creep);
      v[static_cast<std::size_t>(i)] = std::max(creep, lim);
    }
    // Backward pass: brake at `deceleration` toward every lower limit ahead (ends at creep).
    v.back() = creep;
    for (int i = n - 2; i >= 0; --i) {
      const double ds = std::min(len, (i + 1) * spacing_) - i * spacing_;
      v[static_cast<std::size_t>(i)] = std::min(
          v[static_cast<std::size_t>(i)],
          std::sqrt(v[static_cast<std::size_t>(i + 1)] * v[static_cast<std::size_t>(i + 1)] +
                    2.0 * config.deceleration * std::max(0.0, ds)));
    }
    // Forward pass: accelerate from a creep at the segment start.
    v.front() = std::min(v.front(), creep);
    for (int i = 1; i < n; ++i) {
      const double ds = std::min(len, i * spacing_) - (i - 1) * spacing_;
      v[static_cast<std::size_t>(i)] = std::min(
          v[static_cast<std::size_t>(i)],
          std::sqrt(v[static_cast<std::size_t>(i - 1)] * v[static_cast<std::size_t>(i - 1)] +
                    2.0 * config.acceleration * std::max(0.0, ds)));
    }
    limits_.push_back(std::move(v));
  }
}

double SpeedProfile::speedAt(int segment, double s) const {
  if (segment < 0 || segment >= segmentCount()) return 0.0;
  const auto& v = limits_[static_cast<std::size_t>(segment)];
  const double len = lengths_[static_cast<std::size_t>(segment)];
  const double sc = std::clamp(s, 0.0, len);
  const double x = sc / spacing_;
  const auto i = std::min(static_cast<std::size_t>(x), v.size() - 1);
  if (i + 1 >= v.size()) return v.back();
  const double s0 = static_cast<double>(i) * spacing_;
  const double s1 = std::min(len, s0 + spacing_);
  const double f = s1 > s0 ? std::clamp((sc - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
  return v[i] + f * (v[i + 1] - v[i]);
}

bool SpeedProfile::shouldStop(double remaining, double measured_speed, double controller_dt) const {
  const double v = std::abs(measured_speed);
  return remaining <= stoppingDistance(v, vehicle_) + 0.5 * v * std::max(0.0, controller_dt) +
                          config_.stop_margin;
}

}  // namespace sitenav
