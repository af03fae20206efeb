#pragma once
/// \file The look-ahead lateral controller of paper section III (equations 10 and 11, after
/// Stanley): look-ahead point, closest point on the spline, lateral and heading error, steering.
#include <cstddef>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/tracking/controller_config.hpp"
#include "sitenav/trajectory/bspline.hpp"

namespace sitenav {

/// Moving-average filter over the last n samples; storage fixed at construction.
class MovingAverage {
 public:
  explicit MovingAverage(int samples = 1);
  void reset();
  /// Adds a sample and returns the mean of the last min(n, count) samples.
  double push(double x);
  double value() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  std::size_t size() const { return buf_.size(); }

 private:
  std::vector<double> buf_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  double sum_ = 0.0;
};

/// Integral of a signal over a sliding time window T (paper: "limit the integration of the lateral
/// error to a user-definable window"), for samples that arrive at a nominal period. Rectangle
/// rule; storage fixed at construction (ceil(T / period) samples).
class WindowIntegral {
 public:
  WindowIntegral(double window = 1.0, double nominal_period = 0.05);
  void reset();
  /// Adds value * dt and returns the integral over the samples of the last T seconds.
  double push(double value, double dt);
  double value() const { return sum_; }
  std::size_t capacity() const { return area_.size(); }

 private:
  double window_;
  std::vector<double> area_;  ///< value * dt per sample
  std::vector<double> span_;  ///< dt per sample
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  double sum_ = 0.0;
  double time_ = 0.0;
};

/// `config` for `vehicle`: the look-ahead base l_b at most the machine's minimum turning radius
/// (a look-ahead beyond it leaves the tightest turn the machine can drive, and the controller cut
/// it: the 0.5 m robot, 0.43 m radius, with Thor's 2.5 m looped off its plans and hit a
/// container, closed-loop bay 10009 and dead_end 10001). Thor's, the 4 m car's and the 12 m
/// truck's radii exceed 2.5 m: unchanged. PathFollower drives with it.
ControllerConfig forMachine(ControllerConfig config, const VehicleParams& vehicle);

/// The look-ahead point of equation 10 in the world: (l_b + l_v |v|) along the direction of
/// travel from the rear axle — ahead when driving forward, behind the rear axle when reversing.
Vec2 lookAheadPoint(const Pose2& pose, double speed, Gear gear, const ControllerConfig& config);

/// The errors the controller minimises, measured at a query point against one segment's curve.
struct TrackingErrors {
  double lateral = 0.0;    ///< d_e [m] signed distance p -> query, left of the path positive
  double heading = 0.0;    ///< theta_e [rad] from the direction of travel to the path tangent at p
  double curvature = 0.0;  ///< [1/m] curvature of the travelled path at p (left turn positive)
  double u = 0.0;          ///< curve parameter of p
  double beyond = 0.0;     ///< [m] how far the query lies past the curve's end along its end
                           ///< tangent (0 when its projection falls on the curve)
  Vec2 point = Vec2::Zero();  ///< p
};

/// Closest point (windowed around u_prev, see CubicBSpline::closestPointNear) and the errors.
/// `travel_yaw` is the direction of travel (heading + pi when reversing). Past either end of the
/// curve the path is continued by its end tangent, so the errors stay meaningful while the
/// look-ahead point runs beyond a segment end.
TrackingErrors trackingErrors(const CubicBSpline& curve, const Vec2& query, double travel_yaw,
                              double u_prev, double window);

/// Equation 11 with the paper's adaptations: sgn(v) for reversing, a minimum speed in the
/// atan's denominator, moving averages on the errors and on the output, the lateral-error
/// integral over a sliding window T, saturation at the steering limit.
///   delta = kp1 * ( theta_e sgn(v) + atan( -(kp2 d_e + ki int_{t-T}^t d_e + kd d_e') / v ) )
///           + c_ff * atan(L k sgn(v))
/// The minus sign: our d_e is positive LEFT of the path, so a positive error needs a right
/// (negative) steer when driving forward; the paper's figure 9 measures d_e the other way.
/// The optional feed-forward term (c_ff = 0 is the paper's law) steers the curvature of the path.
class LateralController {
 public:
  LateralController(const VehicleParams& vehicle = {}, const ControllerConfig& config = {});
  /// Clears filters, integral and derivative memory (at each segment start).
  void reset();
  /// One controller step. \param speed measured signed speed [m/s]; \param gear the segment's
  /// driving direction (decides sgn(v) when the machine stands); \param dt since the last step [s].
  /// \returns the steering set-point [rad], saturated.
  double update(const TrackingErrors& errors, double speed, Gear gear, double dt);

  double filteredLateral() const { return lateral_.value(); }  ///< [m]
  double filteredHeading() const { return heading_.value(); }  ///< [rad]
  double integral() const { return integral_.value(); }        ///< [m s]

 private:
  VehicleParams vehicle_;
  ControllerConfig config_;
  MovingAverage lateral_;
  MovingAverage heading_;
  MovingAverage steering_;
  WindowIntegral integral_;
  double prev_lateral_ = 0.0;
  bool has_prev_ = false;
};

}  // namespace sitenav
