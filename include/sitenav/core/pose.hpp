#pragma once
/// \file Basic geometric value types shared by every pipeline stage (the conventions of
/// docs/FORMATS.md).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace sitenav {

using Vec2 = Eigen::Vector2d;  ///< A point or vector in the world frame [m].

inline constexpr double kPi = std::numbers::pi;

/// Normalises an angle to (-pi, pi].
inline double normalizeAngle(double a) {
  a = std::fmod(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  return a;
}
inline constexpr double deg2rad(double d) { return d * kPi / 180.0; }
inline constexpr double rad2deg(double r) { return r * 180.0 / kPi; }

/// A planar pose of the machine's reference point (centre of the rear axle).
/// `yaw` is always the machine's heading, also while reversing.
struct Pose2 {
  double x = 0.0;    ///< [m] world east
  double y = 0.0;    ///< [m] world north
  double yaw = 0.0;  ///< [rad] heading, counter-clockwise from +x, in (-pi, pi]

  Vec2 position() const { return {x, y}; }
  Vec2 heading() const { return {std::cos(yaw), std::sin(yaw)}; }
};

/// Driving direction ("gear"): forward = +1, backward = -1.
enum class Gear : std::int8_t { Forward = 1, Backward = -1 };

inline constexpr int sign(Gear g) { return static_cast<int>(g); }
inline constexpr Gear opposite(Gear g) {
  return g == Gear::Forward ? Gear::Backward : Gear::Forward;
}
inline constexpr const char* toString(Gear g) {
  return g == Gear::Forward ? "forward" : "backward";
}

/// Direction of travel of a pose driven in gear `g` (yaw + pi while reversing).
inline Vec2 travelDirection(const Pose2& p, Gear g) { return p.heading() * sign(g); }

}  // namespace sitenav
