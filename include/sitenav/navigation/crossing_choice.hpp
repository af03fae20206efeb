#pragma once
/// \file Where to cross a mover's lane (issue 24, docs/NAVIGATION.md "Choosing the crossing"): a
/// truck shuttling on a lane leaves long gaps near the lane's ends (it is far away, at the other
/// end) and short ones in its middle (it passes twice per period). A mover whose plan the site
/// publishes is sampled over a window; the stretches of its lane where no free interval is as long
/// as the machine's crossing are returned as boxes, which the navigator takes into its map so that
/// the planner routes the crossing where a gap comes.
#include <vector>

#include "sitenav/navigation/site_changes.hpp"

namespace sitenav {

struct GapStretchConfig {
  double need_s = 18.0;      ///< [s] how long the machine takes to cross (enter to leave)
  double clearance_m = 3.5;  ///< [m] a point of the lane is occupied this close to the mover
  double window_s = 240.0;   ///< [s] the mover's plan is sampled this far from now
  double spacing_m = 1.0;    ///< [m] of the points along the lane
  double extend_m = 4.0;     ///< [m] each stretch reaches this far beyond its last short point
  double time_step_s = 0.25;  ///< [s]
  /// Where the machine is and how fast it drives: a gap counts only from when the machine could
  /// be at the lane point (straight-line distance at this speed).
  Vec2 machine = Vec2::Zero();
  double machine_speed = 1e9;  ///< [m/s]
};

/// The stretches of `plan`'s polyline (each piece sampled every spacing_m) where, from time t on
/// over the window, the longest interval in which the mover keeps clearance_m away (after the
/// machine can be there) is shorter than need_s: boxes as wide as the mover, along its pieces
/// (none: a gap comes everywhere).
/// `occupants`: the movers that occupy the lane (two trucks on one lane, lanes that cross), `plan`'s own
/// among them; empty: `plan`'s mover alone.
std::vector<SiteBox> shortGapStretches(const MoverPath& plan, double t,
                                       const GapStretchConfig& config = {},
                                       const std::vector<MoverPath>& occupants = {});

/// The stretch of the polyline of `mover` from arc length s0 to s1 (clamped to it), as boxes
/// as wide as the mover, one per piece it touches.
std::vector<SiteBox> laneStretch(const Mover& mover, double s0, double s1);

}  // namespace sitenav
