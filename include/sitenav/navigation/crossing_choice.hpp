#pragma once
/// \file Where to cross a mover's lane (issue 24, docs/NAVIGATION.md "Choosing the crossing"): a
/// truck shuttling on a lane leaves long gaps near the lane's ends (it is far away, at the other
/// end) and short ones in its middle (it passes twice per period). The lane of a mover whose plan
/// the site publishes is sampled over a window: at every point, the longest interval in which
/// every mover keeps away. The navigator picks the crossing with the longest gap (clear of the
/// lane's ends, where the machine could not cross square) and takes the rest of the lane into its
/// map, so that the planner routes the crossing there.
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "sitenav/navigation/site_changes.hpp"

namespace sitenav {

struct GapConfig {
  double clearance_m = 3.5;   ///< [m] a point of the lane is occupied this close to a mover
  double window_s = 240.0;    ///< [s] the movers' plans are sampled this far from now
  double spacing_m = 1.0;     ///< [m] of the points along the lane
  double time_step_s = 0.25;  ///< [s]
  /// Where the machine is and how fast it drives: a gap counts only from when the machine could
  /// be at the lane point (straight-line distance at this speed).
  Vec2 machine = Vec2::Zero();
  double machine_speed = 1e9;  ///< [m/s]
  Vec2 goal = Vec2::Zero();    ///< [m] where the machine goes after the crossing
  double need_s = 15.0;        ///< [s] how long the machine takes to cross (a gap it can use)
};

/// A lane's points and, at each, the gaps between the movers' passes.
struct LaneGaps {
  std::vector<double> s;        ///< [m] arc length along the lane's polyline
  std::vector<double> longest;  ///< [s] the longest gap (infinity: free for good from some time)
  /// [s] after the window's start: when the machine, driving straight there and on straight to
  /// the goal, is at the goal crossing here in the first gap of need_s after it can be here
  /// (infinity: no such gap in the window).
  std::vector<double> arrival;
  double length = 0.0;  ///< [m] of the polyline
  /// Per point: a crossing there has room beside the lane (markRoom; empty: every point has).
  std::vector<bool> roomy;
};

/// The gaps along `lane`'s polyline from time t over the window; `occupants` are the movers that
/// drive on it (the lane's own among them; empty: the lane's mover alone).
LaneGaps laneGaps(const MoverPath& lane, double t, const GapConfig& config = {},
                  const std::vector<MoverPath>& occupants = {});

/// The point of `mover`'s polyline at arc length s (beyond its ends: on straight) and the
/// polyline's direction there.
std::pair<Vec2, Vec2> lanePoint(const Mover& mover, double s);

/// Marks every point of `gaps` whose crossing has room: `clearance(pose)` >= room for the
/// machine's pose square to the lane on either side, heading away from it, its rear axle
/// `axle_off` off the lane's axis (where it approaches from and where it leaves to).
void markRoom(LaneGaps& gaps, const Mover& lane, double axle_off, double room,
              const std::function<double(const Pose2&)>& clearance);

/// The arc length of the best crossing among the points at least `end_margin` from the lane's
/// ends and farther than `spacing` from every `tried` one, with room (LaneGaps::roomy) where any
/// such point has it: the earliest arrival at the goal, else (no gap of need_s anywhere) the
/// longest gap; none when no point qualifies.
std::optional<double> bestCrossing(const LaneGaps& gaps, double end_margin,
                                   const std::vector<double>& tried, double spacing);

/// The stretch of the polyline of `mover` from arc length s0 to s1, as boxes `width` wide, one per
/// piece it touches; before 0 and beyond the polyline's length it goes on straight.
std::vector<SiteBox> laneStretch(const Mover& mover, double s0, double s1, double width);

/// The gate of a crossing at arc length s of `mover`'s polyline: two walls on each side of the
/// lane, square to it at s -+ half_width, from `band` off the lane's axis `length` outwards, 1 m
/// thick. A route through the gate crosses the lane square, on a straight.
std::vector<SiteBox> crossingGate(const Mover& mover, double s, double half_width, double band,
                                  double length);

}  // namespace sitenav
