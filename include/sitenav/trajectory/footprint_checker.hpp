#pragma once
/// \file Verification of a trajectory (beyond the paper, SPEC §2.9 / issue 4): the machine's
/// footprint rectangle (SPEC §4) against the ORIGINAL (ungrown) map, and |curvature| against
/// tan(max steering) / wheelbase.
#include <cstddef>
#include <limits>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// Settings of a whole-trajectory check.
struct TrajectoryCheckOptions {
  double spacing = 0.1;               ///< [m] pose spacing along the curve (at most)
  double required_clearance_m = 0.0;  ///< [m] a pose is a contact when its clearance is <= this
  /// [1/m] curvature limit; <= 0: the vehicle's tan(max_steering) / wheelbase.
  double max_curvature = 0.0;
  /// [m] min_clearance_m is exact when below required_clearance_m + this; above, it is the
  /// conservative distance-field bound (min_clearance_exact = false): far clearances need no
  /// precision and measuring them exactly costs most of the check.
  double exact_below_m = 2.0;
};

/// One pose of a trajectory where a check fails (the worst pose of a contiguous failing run).
struct CheckViolation {
  int segment = 0;     ///< trajectory segment index
  double s = 0.0;      ///< [m] arc length from the trajectory start
  double u = 0.0;      ///< curve parameter within the segment
  Pose2 pose;          ///< machine pose (yaw = heading)
  double value = 0.0;  ///< clearance [m] or |curvature| [1/m]
};

/// Outcome of checking a trajectory.
struct TrajectoryCheck {
  double min_clearance_m = std::numeric_limits<double>::infinity();  ///< [m] <= 0 = contact
  CheckViolation min_clearance_at;   ///< where the clearance is smallest
  double max_abs_curvature = 0.0;    ///< [1/m]
  CheckViolation max_curvature_at;   ///< where |curvature| is largest
  double curvature_limit = 0.0;      ///< [1/m] the limit used
  double required_clearance_m = 0.0; ///< [m] the requirement used
  bool min_clearance_exact = true;   ///< false: min_clearance_m is a lower bound (it is large)
  std::vector<CheckViolation> contacts;          ///< runs with clearance <= required
  std::vector<CheckViolation> curvature_excess;  ///< runs with |curvature| > limit
  std::size_t poses_checked = 0;
  bool clearanceOk() const { return contacts.empty(); }
  bool curvatureOk() const { return curvature_excess.empty(); }
  bool ok() const { return clearanceOk() && curvatureOk(); }
};

/// Prepared once per site from the original map: a Euclidean distance transform of the obstacle
/// cells (a frame of occupied cells around the map: outside counts as occupied) gives a cheap
/// lower bound of a footprint's clearance; poses whose bound is small are measured exactly
/// against the obstacle squares nearby (separating axes). Immutable, thread-safe.
class FootprintChecker {
 public:
  FootprintChecker() = default;
  FootprintChecker(const GridMap& original, const VehicleParams& vehicle);

  /// Smallest distance [m] between the footprint rectangle at `pose` and an obstacle cell
  /// (a square of the map's resolution, or anything outside the map); negative = penetration
  /// depth of an overlap. Exact below `cap`; values >= cap are returned as a lower bound >= cap.
  double clearance(const Pose2& pose, double cap = 5.0) const;
  /// Cheap conservative lower bound of clearance(pose) (a few distance-field look-ups).
  double clearanceLowerBound(const Pose2& pose) const;

  /// Checks a whole trajectory at `options.spacing`.
  TrajectoryCheck check(const Trajectory& trajectory, const TrajectoryCheckOptions& options = {}) const;

  const VehicleParams& vehicle() const { return vehicle_; }
  const GridMap& map() const { return map_; }

 private:
  double exactClearance(const Pose2& pose, double cap) const;
  double cellDistance(const Vec2& p) const;  // lower bound of distance p -> nearest obstacle square

  GridMap map_;
  VehicleParams vehicle_;
  int pw_ = 0, ph_ = 0;      // padded size (map + one cell frame)
  std::vector<float> dist_;  // centre-to-centre distance to the nearest obstacle cell [cells]
  std::vector<Vec2> disc_offsets_;  // disc centres in the vehicle frame (x forward, y left)
  double disc_radius_ = 0.0;
};

}  // namespace sitenav
