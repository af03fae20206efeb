#include "sitenav/tracking/lateral_controller.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {

// --- MovingAverage ------------------------------------------------------------------------------
MovingAverage::MovingAverage(int samples)
    : buf_(static_cast<std::size_t>(std::max(1, samples)), 0.0) {}

void MovingAverage::reset() {
  std::fill(buf_.begin(), buf_.end(), 0.0);
  head_ = 0;
  count_ = 0;
  sum_ = 0.0;
}

double MovingAverage::push(double x) {
  if (count_ == buf_.size()) {
    sum_ -= buf_[head_];
  } else {
    ++count_;
  }
  buf_[head_] = x;
  sum_ += x;
  head_ = (head_ + 1) % buf_.size();
  // Re-sum once per wrap so rounding cannot drift over a long drive.
  if (head_ == 0) {
    sum_ = 0.0;
    for (std::size_t k = 0; k < count_; ++k) sum_ += buf_[k];
  }
  return sum_ / static_cast<double>(count_);
}

// --- WindowIntegral -----------------------------------------------------------------------------
WindowIntegral::WindowIntegral(double window, double nominal_period)
    : window_(std::max(0.0, window)) {
  const double period = nominal_period > 0.0 ? nominal_period : 0.05;
  const auto n = static_cast<std::size_t>(std::ceil(window_ / period - 1e-9)) + 1;
  area_.assign(n, 0.0);
  span_.assign(n, 0.0);
}

void WindowIntegral::reset() {
  std::fill(area_.begin(), area_.end(), 0.0);
  std::fill(span_.begin(), span_.end(), 0.0);
  head_ = 0;
  count_ = 0;
  sum_ = 0.0;
  time_ = 0.0;
}

double WindowIntegral::push(double value, double dt) {
  if (window_ <= 0.0 || !(dt > 0.0)) return sum_;
  const std::size_t n = area_.size();
  if (count_ == n) {  // buffer full: drop the oldest sample
    const std::size_t tail = head_;
    sum_ -= area_[tail];
    time_ -= span_[tail];
    --count_;
  }
  area_[head_] = value * dt;
  span_[head_] = dt;
  sum_ += value * dt;
  time_ += dt;
  head_ = (head_ + 1) % n;
  ++count_;
  // Drop samples that fell out of the window [t - T, t].
  while (count_ > 1 && time_ - span_[(head_ + n - count_) % n] >= window_ - 1e-12) {
    const std::size_t tail = (head_ + n - count_) % n;
    sum_ -= area_[tail];
    time_ -= span_[tail];
    --count_;
  }
  if (head_ == 0) {  // periodic exact re-sum against drift
    sum_ = 0.0;
    time_ = 0.0;
    for (std::size_t k = 0; k < count_; ++k) {
      const std::size_t idx = (head_ + n - count_ + k) % n;
      sum_ += area_[idx];
      time_ += span_[idx];
    }
  }
  return sum_;
}

// --- look-ahead and errors ----------------------------------------------------------------------
ControllerConfig forMachine(ControllerConfig config, const VehicleParams& vehicle) {
  const double r = vehicle.minTurningRadius();
  if (std::isfinite(r) && r > 0.0) config.look_ahead_base = std::min(config.look_ahead_base, r);
  return config;
}

Vec2 lookAheadPoint(const Pose2& pose, double speed, Gear gear, const ControllerConfig& config) {
  // Equation 10 in the RCS, turned along the direction of travel.
  const double l = config.look_ahead_base + config.look_ahead_speed * std::abs(speed);
  return pose.position() + l * travelDirection(pose, gear);
}

namespace {
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

TrackingErrors trackingErrors(const CubicBSpline& curve, const Vec2& query, double travel_yaw,
                              double u_prev, double window) {
  TrackingErrors e;
  const ClosestPoint cp = curve.closestPointNear(query, u_prev, window);
  const double u0 = curve.uMin();
  const double u1 = curve.uMax();
  const double eps = 1e-7 * std::max(1.0, u1 - u0);
  e.u = cp.u;
  Vec2 p = cp.point;
  Vec2 t = curve.tangent(cp.u);
  double k = curve.curvature(cp.u);
  // Past an end, continue the path along its end tangent (a straight line, zero curvature).
  if (cp.u >= u1 - eps || cp.u <= u0 + eps) {
    const bool at_end = cp.u >= u1 - eps;
    const double ue = at_end ? u1 : u0;
    const Vec2 pe = curve.point(ue);
    const Vec2 te = curve.tangent(ue);
    const double along = te.dot(query - pe);
    if ((at_end && along > 0.0) || (!at_end && along < 0.0)) {
      p = pe + along * te;
      t = te;
      k = 0.0;
      e.beyond = at_end ? along : 0.0;
    }
  }
  e.point = p;
  e.lateral = cross(t, query - p);
  e.heading = normalizeAngle(std::atan2(t.y(), t.x()) - travel_yaw);
  e.curvature = k;
  return e;
}

// --- LateralController --------------------------------------------------------------------------
LateralController::LateralController(const VehicleParams& vehicle, const ControllerConfig& config)
    : vehicle_(vehicle),
      config_(config),
      lateral_(config.error_filter_samples),
      heading_(config.error_filter_samples),
      steering_(config.steering_filter_samples),
      integral_(config.integral_window, config.rate_hz > 0.0 ? 1.0 / config.rate_hz : 0.05) {}

void LateralController::reset() {
  lateral_.reset();
  heading_.reset();
  steering_.reset();
  integral_.reset();
  prev_lateral_ = 0.0;
  has_prev_ = false;
}

double LateralController::update(const TrackingErrors& errors, double speed, Gear gear, double dt) {
  const double limit = vehicle_.max_steering;
  // Moving averages on the errors (paper: "averaged lateral and heading errors").
  const double d = lateral_.push(errors.lateral);
  const double th = heading_.push(errors.heading);
  const double integral = integral_.push(d, dt);
  const double d_dot = (has_prev_ && dt > 0.0) ? (d - prev_lateral_) / dt : 0.0;
  prev_lateral_ = d;
  has_prev_ = true;

  // sgn(v): the segment's gear decides while the machine stands or creeps.
  const double sgn = std::abs(speed) > config_.standstill_speed ? (speed > 0.0 ? 1.0 : -1.0)
                                                                : static_cast<double>(sign(gear));
  // Minimum-speed substitute: small |v| in atan(x / v) would make the law bang-bang.
  const double v = sgn * std::max(std::abs(speed), config_.min_speed);
  const double correction = config_.kp2 * d + config_.ki * integral + config_.kd * d_dot;
  double delta = config_.kp1 * (th * sgn + std::atan(-correction / v));  // equation 11
  delta += config_.curvature_feedforward * std::atan(vehicle_.wheelbase * errors.curvature * sgn);
  delta = std::clamp(delta, -limit, limit);
  // Moving average on the output, then saturation at the steering limit.
  delta = std::clamp(steering_.push(delta), -limit, limit);
  return std::isfinite(delta) ? delta : 0.0;
}

}  // namespace sitenav
