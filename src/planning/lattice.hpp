#pragma once
/// \file The state lattice of paper Fig. 3 as data (docs/PLANNING.md): the 8 compass headings,
/// their unit block steps d(h), the six motions and their cost. Shared by the search, the
/// post-processing and the tests; contains no search logic.
#include <array>
#include <cmath>
#include <cstdint>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/planning/lattice_planner.hpp"
#include "sitenav/planning/planner_config.hpp"

namespace sitenav::lattice {

inline constexpr int kHeadings = 8;  ///< E, NE, N, NW, W, SW, S, SE (45-degree steps, CCW)

/// Unit block step d(h) of compass direction h (h = 0 is east, counter-clockwise).
inline constexpr std::array<int, 8> kStepX = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr std::array<int, 8> kStepY = {0, 1, 1, 1, 0, -1, -1, -1};

inline constexpr bool isDiagonal(int h) { return (h & 1) != 0; }
/// h + turn wrapped to 0..7.
inline constexpr int turnHeading(int h, int turn) { return (h + turn + 8) & 7; }
/// Heading angle [rad] of lattice heading h, normalised to (-pi, pi].
inline double headingYaw(int h) { return normalizeAngle(h * kPi / 4.0); }
/// Nearest lattice heading of a yaw [rad] (ties round half away from zero).
inline int nearestHeading(double yaw) {
  const long r = std::lround(normalizeAngle(yaw) / (kPi / 4.0));
  return static_cast<int>(((r % 8) + 8) % 8);
}

/// One of the six motions of Fig. 3: drive one block in `gear` while the heading changes by
/// `turn` (-1, 0, +1 steps of 45 degrees). The block moves by gear * d(h + turn): the motion's
/// straight line runs along the NEW heading (forward) or against it (backward).
struct Motion {
  std::int8_t gear;  ///< +1 forward, -1 backward
  std::int8_t turn;  ///< -1 (clockwise), 0, +1 (counter-clockwise)
};

/// The motion table: forward straight/left/right, then backward straight/left/right.
inline constexpr std::array<Motion, 6> kMotions = {
    {{1, 0}, {1, 1}, {1, -1}, {-1, 0}, {-1, 1}, {-1, -1}}};

/// The state reached by `m` from `s` (occupancy not checked).
inline LatticeState apply(const LatticeState& s, const Motion& m) {
  const int h = turnHeading(s.heading, m.turn);
  return {s.bx + m.gear * kStepX[h], s.by + m.gear * kStepY[h], static_cast<std::int8_t>(h),
          m.gear};
}

/// Whether motion `m` from `s` is allowed on `blocks`: the target block is free and, for a
/// diagonal step, both orthogonal neighbour blocks are free (no corner cutting).
inline bool motionFree(const GridMap& blocks, const LatticeState& s, const Motion& m) {
  const int h = turnHeading(s.heading, m.turn);
  const int dx = m.gear * kStepX[h];
  const int dy = m.gear * kStepY[h];
  if (blocks.occupied(s.bx + dx, s.by + dy)) return false;
  if (isDiagonal(h) && (blocks.occupied(s.bx + dx, s.by) || blocks.occupied(s.bx, s.by + dy)))
    return false;
  return true;
}

/// The cost terms of docs/PLANNING.md, resolved for one block length.
struct Costs {
  double straight = 1.0;             ///< [m] orthogonal step k * res
  double diagonal = std::sqrt(2.0);  ///< [m] diagonal step k * res * sqrt 2
  double backward_factor = 2.0;
  double turn = 1.0;          ///< [m] per 45-degree heading change
  double gear_change = 20.0;  ///< [m] when the motion's gear differs from the state's gear

  Costs() = default;
  Costs(const SearchConfig& c, double block_length)
      : straight(block_length),
        diagonal(block_length * std::sqrt(2.0)),
        backward_factor(c.backward_factor),
        turn(c.turn_cost),
        gear_change(c.gear_change_cost) {}

  /// Cost of motion `m` from a state with heading `heading` and gear `gear` (0 = start state,
  /// which pays no gear change): step length x (1 | backward_factor) + turn + gear change.
  double motion(int gear, const Motion& m, int heading) const {
    const int h = turnHeading(heading, m.turn);
    double c = isDiagonal(h) ? diagonal : straight;
    if (m.gear < 0) c *= backward_factor;
    if (m.turn != 0) c += turn;
    if (gear != 0 && gear != m.gear) c += gear_change;
    return c;
  }
};

}  // namespace sitenav::lattice
