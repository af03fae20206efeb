#pragma once
/// \file Making one gear segment of a path drivable (the trajectory stage of the pipeline): the
/// paper's local B-spline interpolation (eqs. 1-9) on the waypoints, then smoothed variants of
/// the resampled polyline with local repairs, each verified against the map and the steering
/// limit (docs/TRAJECTORY.md).
#include <array>
#include <optional>
#include <vector>

#include "sitenav/core/path.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/trajectory.hpp"

namespace sitenav {

/// The spline settings of the trajectory stage (defaults in one place; the planner's
/// TrajectoryConfig extends them, config keys under `trajectory:`).
struct SplineConfig {
  /// [m] an `ok` trajectory keeps the footprint more than this from every original obstacle
  /// (0 = no contact only). The start and target poses themselves must satisfy it too.
  /// Default (nullopt): the machine's own margin, VehicleParams::safety_margin_m (the Planner
  /// sets it from its map's vehicle).
  std::optional<double> required_clearance_m;
  /// The clearance required of `vehicle`: required_clearance_m, or its own margin when unset.
  double requiredClearance(const VehicleParams& vehicle) const {
    return required_clearance_m.value_or(vehicle.safety_margin_m);
  }
  /// The planner aims for |curvature| <= curvature_margin * tan(max steering) / wheelbase, so
  /// checks at other sample spacings and the actuator lag leave some room. In (0, 1].
  double curvature_margin = 0.95;
  double check_spacing_m = 0.1;     ///< [m] pose spacing of the verification
  double resample_spacing_m = 0.5;  ///< [m] polyline resampling before smoothing
  double waypoint_spacing_m = 2.0;  ///< [m] spline waypoints taken from the smoothed polyline
  /// [m] smoothing lengths tried in order after the paper's own waypoints fail (larger = rounder,
  /// cuts corners more). Default (nullopt): kPaperSmoothingLengths, except in a Planner with
  /// curves (curve_shortcut), where it is kCurveModeSmoothingLengths (see below).
  std::optional<std::vector<double>> smoothing_lengths_m;
  bool try_paper_waypoints = true;  ///< first try eqs. 1-9 on the lattice waypoints as they are
  /// Local repairs per smoothing length: where the footprint touches, the smoothed curve is
  /// pulled back towards the lattice path (data weight x reweight_factor within one machine
  /// length); where it bends too hard, it is smoothed more (weight / reweight_factor).
  /// Default (nullopt): kPaperLocalRepairs, except in a Planner with curves, where it is
  /// kCurveModeLocalRepairs.
  std::optional<int> max_local_repairs;
  /// The paper's spline alone carries the plan: the full repair (Fig. 13 needs it).
  static constexpr std::array<double, 6> kPaperSmoothingLengths = {2.0, 3.0, 4.0, 6.0, 8.0, 12.0};
  static constexpr int kPaperLocalRepairs = 4;
  /// With curves the spline is the fallback of the curves' fallback: the curves, the repair
  /// re-plans and the hybrid search make the plans, and the full repair cost most of the time
  /// of a query whose lattice path the curves cannot follow. One length and one repair keep
  /// what the tests need (a finer block map's spline); chosen on the tuning manoeuvres (seeds
  /// 1-30) and TPCAP (docs/PLANNING.md).
  static constexpr std::array<double, 1> kCurveModeSmoothingLengths = {3.0};
  static constexpr int kCurveModeLocalRepairs = 1;
  /// Sets the unset repair knobs to their defaults: kCurveMode* when curves come first
  /// (`curves_first`, the Planner with curve_shortcut), else kPaper*.
  void resolveRepairDefaults(bool curves_first) {
    if (!max_local_repairs)
      max_local_repairs = curves_first ? kCurveModeLocalRepairs : kPaperLocalRepairs;
    if (!smoothing_lengths_m) {
      if (curves_first)
        smoothing_lengths_m.emplace(kCurveModeSmoothingLengths.begin(),
                                    kCurveModeSmoothingLengths.end());
      else
        smoothing_lengths_m.emplace(kPaperSmoothingLengths.begin(), kPaperSmoothingLengths.end());
    }
  }
  /// The lists in use (the defaults resolved as without a Planner).
  std::vector<double> smoothingLengths() const {
    return smoothing_lengths_m.value_or(
        std::vector<double>(kPaperSmoothingLengths.begin(), kPaperSmoothingLengths.end()));
  }
  int localRepairs() const { return max_local_repairs.value_or(kPaperLocalRepairs); }
  double reweight_factor = 10.0;
};

/// Makes one gear segment drivable: the paper's spline on the lattice waypoints, then smoothed
/// variants (curvature-penalised least squares of the resampled polyline, start and end poses
/// fixed), each verified; returns the first that passes, or the least bad attempt.
/// `check` receives the verification of the returned segment. Exposed for tests and benchmarks.
/// `local_repairs` is incremented by the reweightings used.
TrajectorySegment makeDrivableSegment(const PathSegment& segment, const FootprintChecker& checker,
                                      const SplineConfig& config, TrajectoryCheck& check,
                                      double& smoothing_length_m, int& local_repairs);

/// The lattice polyline of a segment resampled at about `spacing` [m] (first and last exact).
std::vector<Vec2> resamplePolyline(const PathSegment& segment, double spacing);

/// Smooths a resampled polyline `q`: minimises sum |second difference|^2 + sum w_i |p_i - q_i|^2
/// with w_i = weight[i] * (h / L)^4 (h the step), p_0, p_m fixed and p_1, p_{m-1} one step along
/// the end directions of travel `t0`, `tn`. `weight` empty = all 1.
std::vector<Vec2> smoothPolyline(const std::vector<Vec2>& q, const Vec2& t0, const Vec2& tn,
                                 double smoothing_length_m, const std::vector<double>& weight = {});

}  // namespace sitenav
