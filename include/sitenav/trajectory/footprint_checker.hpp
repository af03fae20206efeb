#pragma once
/// \file Verification of a trajectory (beyond the paper, docs/TRAJECTORY.md / issue 4): the
/// machine's footprint rectangle (docs/FORMATS.md, "Vehicle") against the ORIGINAL (ungrown) map,
/// and |curvature| against tan(max steering) / wheelbase.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"
#include "sitenav/grid/obstacle_field.hpp"
#include "sitenav/grid/padded_bits.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// A pose as the checker takes it in its inner loops: the rear axle and the unit heading
/// (cos yaw, sin yaw), for callers that have the heading already (no trigonometry per test).
struct AxlePose {
  Vec2 position = Vec2::Zero();
  Vec2 heading = Vec2::UnitX();
  static AxlePose of(const Pose2& p) { return {p.position(), p.heading()}; }
};

/// Settings of a whole-trajectory check.
struct TrajectoryCheckOptions {
  double spacing = 0.1;               ///< [m] pose spacing along the curve (at most)
  double required_clearance_m = 0.0;  ///< [m] a pose is a contact when its clearance is <= this
  /// [1/m] curvature limit; <= 0: the vehicle's tan(max_steering) / wheelbase.
  double max_curvature = 0.0;
  /// [m] min_clearance_m is exact when below required_clearance_m + this; above, it is a
  /// proven lower bound >= required + this (min_clearance_exact = false), often close to it:
  /// far clearances need no precision and measuring them exactly costs most of the check.
  double exact_below_m = 2.0;
  /// Return as soon as the first contact is found (for early rejection of candidates): then
  /// `contacts` holds that one pose (the first of its run, not the worst) and every other
  /// figure describes only the poses up to it.
  bool stop_at_first_contact = false;
};

/// One pose check() examines. Every span of every segment is sampled uniformly in its
/// parameter, n = ceil(max speed / spacing) steps, the max speed bounded by the span's Bézier
/// derivative polygon: consecutive poses are at most `spacing` apart in arc length.
struct CheckPose {
  int segment = 0;               ///< trajectory segment index
  double u = 0.0;                ///< curve parameter within the segment
  Vec2 position = Vec2::Zero();  ///< [m] rear axle
  Vec2 heading = Vec2::UnitX();  ///< unit machine heading (opposite the tangent when reversing)
  double curvature = 0.0;        ///< [1/m] signed curvature of the travelled curve
};

/// The poses check() examines at `spacing` [m] (<= 0: 0.1), in order (for tests and tools).
std::vector<CheckPose> trajectoryCheckPoses(const Trajectory& trajectory, double spacing);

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
  CheckViolation min_clearance_at;       ///< where the clearance is smallest
  double max_abs_curvature = 0.0;        ///< [1/m]
  CheckViolation max_curvature_at;       ///< where |curvature| is largest
  double curvature_limit = 0.0;          ///< [1/m] the limit used
  double required_clearance_m = 0.0;     ///< [m] the requirement used
  bool min_clearance_exact = true;       ///< false: min_clearance_m is a lower bound (it is large)
  std::vector<CheckViolation> contacts;  ///< runs with clearance <= required
  std::vector<CheckViolation> curvature_excess;  ///< runs with |curvature| > limit
  /// Poses covered (those of trajectoryCheckPoses, up to a stop): the curvature of each is
  /// evaluated or bounded analytically (its span's bound is within the limit and below the
  /// maximum), its clearance proven by a conservative bound or measured exactly. Most poses
  /// are covered without being evaluated at all (see FootprintChecker).
  std::size_t poses_checked = 0;
  std::size_t poses_bounded = 0;   ///< poses whose distance-field lower bound was evaluated
  std::size_t poses_measured = 0;  ///< poses whose clearance was measured exactly
  bool clearanceOk() const { return contacts.empty(); }
  bool curvatureOk() const { return curvature_excess.empty(); }
  bool ok() const { return clearanceOk() && curvatureOk(); }
};

/// Prepared once per site from the original map: an exact Euclidean distance transform at the
/// cell corners to the obstacle squares (a frame of occupied cells around the map: outside
/// counts as occupied) gives a cheap lower bound of a footprint's clearance (discs along the
/// rectangle); poses whose bound is small are measured exactly against the obstacle squares
/// nearby (separating axes). Along a trajectory the clearance is 1-Lipschitz in the motion of
/// the footprint, so a pose whose bound (or measurement) exceeds what is needed by D proves the
/// next poses clear until their footprint points have moved D (each moves at most
/// arc length * (1 + farthest corner radius * |curvature|), the curvature bounded per spline
/// span by CubicBSpline::spanCurvatureBound): most poses need no look-up at all.
/// Immutable, thread-safe.
class FootprintChecker {
 public:
  FootprintChecker() = default;
  /// `field_cap_m`: the distance field holds distances up to this [m] (a lower bound either
  /// way); a finite cap lets withChanges() update it locally. Infinite by default (exact
  /// everywhere). \throws std::invalid_argument for a cap <= 0.
  FootprintChecker(const GridMap& original, const VehicleParams& vehicle,
                   double field_cap_m = std::numeric_limits<double>::infinity());
  /// As above on a shared map (not copied). \throws std::invalid_argument for a null map.
  FootprintChecker(std::shared_ptr<const GridMap> original, const VehicleParams& vehicle,
                   double field_cap_m = std::numeric_limits<double>::infinity());
  /// The checker that reads `obstacles` (of `original`, e.g. the configuration space's), shared.
  /// \throws std::invalid_argument for a null map or field, or a field of another size or frame.
  FootprintChecker(const GridMap& original, const VehicleParams& vehicle,
                   std::shared_ptr<const ObstacleField> obstacles);
  FootprintChecker(std::shared_ptr<const GridMap> original, const VehicleParams& vehicle,
                   std::shared_ptr<const ObstacleField> obstacles);

  /// The checker of `map` (this checker's size and frame), which differs from this checker's
  /// map only inside `changed` (cells): with a finite field cap only the cells and distances the
  /// change can reach are redone (docs/NAVIGATION.md, "Incremental re-preparation"); the result
  /// equals FootprintChecker(map, vehicle, cap). With an infinite cap it is built from scratch.
  /// \throws std::invalid_argument for a map of another size or frame.
  FootprintChecker withChanges(const GridMap& map, const CellRect& changed) const;
  /// As above on a shared map (not copied).
  FootprintChecker withChanges(std::shared_ptr<const GridMap> map, const CellRect& changed) const;
  double fieldCap() const { return obstacles_ ? obstacles_->cap() : kNoCap; }  ///< [m]

  /// Smallest distance [m] between the footprint rectangle at `pose` and an obstacle cell
  /// (a square of the map's resolution, or anything outside the map); negative = penetration
  /// depth of an overlap. Exact below `cap`; values >= cap are returned as a lower bound >= cap.
  double clearance(const Pose2& pose, double cap = 5.0) const;
  /// Cheap conservative lower bound of clearance(pose) (a few distance-field look-ups).
  double clearanceLowerBound(const Pose2& pose) const;
  /// The cheap lower bound when it is above `accept`, otherwise clearance(pose, cap): for walks
  /// that only need to know the clearance exceeds a threshold (one bound, not two).
  double clearanceAbove(const Pose2& pose, double accept, double cap) const {
    return clearanceAbove(AxlePose::of(pose), accept, cap);
  }
  double clearanceAbove(const AxlePose& pose, double accept, double cap) const;

  static constexpr std::size_t kMaxSweptPoses = 4;
  /// Exact distance [m] between the obstacle squares and the convex hull of the footprint
  /// rectangles at `poses` (1 to kMaxSweptPoses of them): a lower bound of clearance() at every
  /// pose in that hull, e.g. every pose of a straight motion between two of them (its swept area
  /// is that hull). Values >= cap are returned as a lower bound >= cap; negative = the hull
  /// overlaps an obstacle (not its depth). One scan of the squares near the hull; it ends as soon
  /// as a square nearer than `stop_below` is found (then some value below it is returned).
  /// `nearest`, when given: the centre of the obstacle square at the returned distance (NaN when
  /// none is below cap), e.g. to test it against one of the footprints with squareDistance().
  /// \throws std::invalid_argument for more than kMaxSweptPoses poses.
  double sweptClearance(std::span<const AxlePose> poses, double cap, double stop_below = 0.0,
                        Vec2* nearest = nullptr) const;
  /// Signed distance [m] between the footprint at `pose` and the obstacle square (of the map's
  /// resolution) centred at `square`: an upper bound of clearance(pose) when that is an
  /// obstacle cell. Distances >= cut may be returned as a lower bound >= cut.
  double squareDistance(const AxlePose& pose, const Vec2& square,
                        double cut = std::numeric_limits<double>::infinity()) const;

  /// Checks a whole trajectory at `options.spacing` (the poses of trajectoryCheckPoses):
  /// contacts, the minimum clearance below required + exact_below_m and every curvature are
  /// exact at those poses; no allocation beyond the result's vectors.
  TrajectoryCheck check(const Trajectory& trajectory,
                        const TrajectoryCheckOptions& options = {}) const;

  /// [cells] the exact distance of the padded cell corner (I, J), I in [0, width + 2], J in
  /// [0, height + 2] (the map's cell (i, j) has corners (i + 1, j + 1) .. (i + 2, j + 2)), to the
  /// nearest obstacle square, at most the field cap: the field the lower bounds read (and the
  /// configuration space's reachability proof).
  float cornerDistance(int I, int J) const { return obstacles_->cornerDistance(I, J); }
  /// False for a default-constructed checker (no map: every clearance is -inf).
  bool prepared() const { return vdist_ != nullptr; }
  const VehicleParams& vehicle() const { return vehicle_; }
  const GridMap& map() const;  ///< (an empty map when not prepared)
  /// The padded occupancy: bit (I, J) is the map's cell (I - 1, J - 1), the one-cell frame is
  /// occupied (e.g. for the planner's AxleCells). Updated by withChanges().
  const PaddedBits& occupancy() const { return obstacles_->occupancy(); }
  /// The obstacle bits and distance field this checker reads (null when not prepared).
  const std::shared_ptr<const ObstacleField>& obstacles() const { return obstacles_; }
  /// [m] distance from the rear axle to the farthest footprint point: turning by dpsi moves no
  /// footprint point further than reach() * dpsi.
  double reach() const { return r_far_; }

 private:
  struct CheckWalk;  // one run of check() (footprint_checker.cpp)
  // Padded cell index of coordinate v (origin org, n cells), clamped.
  int paddedCell(double v, double org, int n) const;
  // How far the box [lo, hi] reaches beyond the one-cell frame (>= 0: it does).
  double beyondFrame(const Vec2& lo, const Vec2& hi) const;
  bool freeAt(const Vec2& x) const;  // x (inside the padded map) lies in a free cell
  // The smallest dist(square centre, best so far) over the squares `cells` marks near the box
  // [lo, hi] grown by cap, from cap; returns once it is below stop_below.
  template <class Dist>
  double scanSquares(const PaddedBits& cells, const Vec2& lo, const Vec2& hi, double cap,
                     double stop_below, Dist&& dist, Vec2* nearest = nullptr) const;
  // Position p of the rear axle, unit heading f.
  double exactClearance(const Vec2& p, const Vec2& f, double cap) const;
  // Lower bound; stops early (returning a value <= stop_below) once one disc is that close.
  double lowerBound(const Vec2& p, const Vec2& f, double stop_below) const;
  double pointDistance(const Vec2& x) const;  // lower bound of distance x -> obstacle squares [m]
  // The cached views of obstacles_ (set with it).
  void attach(std::shared_ptr<const ObstacleField> obstacles);
  static constexpr double kNoCap = std::numeric_limits<double>::infinity();

  std::shared_ptr<const GridMap> map_;
  VehicleParams vehicle_;
  double res_ = 1.0;         // map_->resolution()
  Vec2 org_ = Vec2::Zero();  // map_->origin()
  std::shared_ptr<const ObstacleField> obstacles_;
  int pw_ = 0, ph_ = 0;                   // padded size (map + one cell frame)
  const PaddedBits* occ_ = nullptr;       // obstacles_->occupancy()
  const PaddedBits* boundary_ = nullptr;  // obstacles_->boundary()
  const float* vdist_ = nullptr;          // obstacles_->cornerRow(0): (pw_+1) x (ph_+1) corners
  std::vector<double> disc_x_;  // disc centres on the centre line, forward of the rear axle [m]
  double disc_radius_ = 0.0;    // [m]
  double r_far_ = 0.0;          // [m] farthest footprint point from the rear axle
};

}  // namespace sitenav
