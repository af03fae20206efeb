#pragma once
/// \file A re-approach to the target (beyond the paper, docs/TRACKING.md "On the mark"): the path
/// follower stands at the end of its last segment off the mark and asks the planning stage for
/// a short manoeuvre that takes the offset out, as parking systems do: in the other gear to a
/// pre-pose before the target (an S-curve), then straight onto the target in the arrival gear.
/// The planning stage builds the two segments and verifies them against the site map with the
/// clearance the request asks; the follower drives only what passed.
#include <array>
#include <optional>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// What the follower asks for.
struct ReapproachRequest {
  Pose2 from;                    ///< where the machine stands (the estimate)
  Pose2 target;                  ///< the target pose
  Gear arrival = Gear::Forward;  ///< the gear of the last segment (the arrival gear)
  double distance_m = 0.0;  ///< [m] pre-pose distance before the target (x1, 0.7, 0.5, 1.4 tried)
  double required_clearance_m = 0.0;  ///< [m] every pose's footprint keeps at least this
  double max_curvature = 0.0;  ///< [1/m] the machine's steering limit (90 % of it may be used)
};

/// The two segments of a verified re-approach: away from the target to the pre-pose, then onto
/// the target.
using Reapproach = std::array<TrajectorySegment, 2>;

/// The first re-approach (pre-pose distances distance_m x 1, 0.7, 0.5, 1.4) whose every pose,
/// 0.1 m apart, keeps the footprint's clearance on `site` at least required_clearance_m and
/// the curvature within 90 % of max_curvature; nullopt when none passes (or a pre-pose lies
/// within 0.5 m of `from`).
std::optional<Reapproach> planReapproach(const ReapproachRequest& request,
                                         const FootprintChecker& site);

/// The verification of planReapproach for one segment (the rule above).
bool reapproachSegmentFits(const TrajectorySegment& segment, const FootprintChecker& site,
                           const ReapproachRequest& request);

}  // namespace sitenav
