#pragma once
/// \file The OMPL side of the peer benchmark: the problem a user would set up for a car-like
/// machine (Reeds-Shepp space with the machine's minimum turning radius, bounds = map extent, a
/// validity checker that tests the machine's footprint rectangle against the original map) and
/// the planners a user would pick (RRT*, BIT*, RRTConnect), each followed by OMPL's
/// PathSimplifier. The simplified path is sampled densely along its Reeds-Shepp pieces, cusps
/// included, so that the project's own checks can judge it exactly like sitenav's trajectories.
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "footprint_grid.hpp"
#include "path_metrics.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav::peers {

enum class OmplPlanner { RRTstar, BITstar, RRTConnect };

inline const char* toString(OmplPlanner p) {
  switch (p) {
    case OmplPlanner::RRTstar:
      return "ompl_rrtstar";
    case OmplPlanner::BITstar:
      return "ompl_bitstar";
    case OmplPlanner::RRTConnect:
      return "ompl_rrtconnect";
  }
  return "?";
}

/// Outcome of one OMPL run.
struct OmplRun {
  bool exact = false;               ///< OMPL reported an exact solution
  double time_ms = 0.0;             ///< [ms] wall time: solve + simplify
  double solve_ms = 0.0;            ///< [ms] wall time of solve() alone
  std::string status;               ///< OMPL's PlannerStatus as text
  std::vector<PathSample> samples;  ///< dense samples of the simplified path (empty if none)
};

class OmplHarness {
 public:
  /// \param check_step [m] spacing of OMPL's discrete motion checks. The footprint is
  ///   inflated by half the largest distance any footprint point can travel between two checks,
  ///   0.5 * step * (1 + r_corner / R), so a motion accepted at its checked states is
  ///   collision-free in between as well — without that, OMPL paths would graze obstacles
  ///   between checks and fail the common verdict for a reason that is ours, not OMPL's.
  OmplHarness(const GridMap& map, const VehicleParams& vehicle, double check_step,
              double sample_spacing)
      : vehicle_(vehicle),
        radius_(vehicle.minTurningRadius()),
        sample_spacing_(sample_spacing),
        grid_(map, vehicle, inflation(vehicle, check_step)) {
    space_ = std::make_shared<ompl::base::ReedsSheppStateSpace>(radius_);
    ompl::base::RealVectorBounds bounds(2);
    bounds.setLow(0, map.origin().x());
    bounds.setLow(1, map.origin().y());
    bounds.setHigh(0, map.origin().x() + map.width() * map.resolution());
    bounds.setHigh(1, map.origin().y() + map.height() * map.resolution());
    space_->as<ompl::base::SE2StateSpace>()->setBounds(bounds);
    check_fraction_ = check_step / space_->getMaximumExtent();
  }

  double inflationMargin() const { return grid_.margin(); }
  const FootprintGrid& grid() const { return grid_; }

  /// Plans once. RRT* and BIT* run until `budget_s` (OMPL's anytime behaviour); RRTConnect stops
  /// at its first solution. The simplifier gets at most `budget_s` more.
  OmplRun run(OmplPlanner which, const Pose2& start, const Pose2& goal, double budget_s) const {
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    og::SimpleSetup ss(space_);
    const FootprintGrid* grid = &grid_;
    ss.setStateValidityChecker([grid](const ob::State* s) {
      const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
      return !grid->collides(Pose2{se2->getX(), se2->getY(), se2->getYaw()});
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(check_fraction_);
    ob::ScopedState<> a(space_), b(space_);
    setState(a, start);
    setState(b, goal);
    ss.setStartAndGoalStates(a, b);
    const auto si = ss.getSpaceInformation();
    switch (which) {
      case OmplPlanner::RRTstar:
        ss.setPlanner(std::make_shared<og::RRTstar>(si));
        break;
      case OmplPlanner::BITstar:
        ss.setPlanner(std::make_shared<og::BITstar>(si));
        break;
      case OmplPlanner::RRTConnect:
        ss.setPlanner(std::make_shared<og::RRTConnect>(si));
        break;
    }
    ss.setup();
    OmplRun out;
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = ss.solve(budget_s);
    const auto t1 = std::chrono::steady_clock::now();
    out.exact = status == ob::PlannerStatus::EXACT_SOLUTION && ss.haveExactSolutionPath();
    out.status = status.asString();
    if (out.exact) ss.simplifySolution(budget_s);
    const auto t2 = std::chrono::steady_clock::now();
    out.solve_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    out.time_ms = std::chrono::duration<double, std::milli>(t2 - t0).count();
    if (out.exact) out.samples = sample(ss.getSolutionPath());
    return out;
  }

  /// Dense samples along the Reeds-Shepp pieces of a path: every piece (one arc or straight in
  /// one gear) starts and ends with a sample, spacing <= sample_spacing inside.
  std::vector<PathSample> sample(const ompl::geometric::PathGeometric& path) const {
    namespace ob = ompl::base;
    const auto* rs = space_->as<ob::ReedsSheppStateSpace>();
    std::vector<PathSample> out;
    ob::State* tmp = space_->allocState();
    int piece = 0;
    for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
      const ob::State* s0 = path.getState(k);
      const ob::State* s1 = path.getState(k + 1);
      const auto rsp = rs->reedsShepp(s0, s1);
      const double total = rsp.length();  // in units of the radius
      if (!(total > 0.0)) continue;
      double done = 0.0;
      bool first_time = true;
      ob::ReedsSheppStateSpace::ReedsSheppPath cached;
      for (int seg = 0; seg < 5; ++seg) {
        const double len = rsp.length_[seg];
        if (rsp.type_[seg] == ob::ReedsSheppStateSpace::RS_NOP || std::abs(len) < 1e-12) continue;
        const Gear gear = len > 0 ? Gear::Forward : Gear::Backward;
        const double metres = std::abs(len) * radius_;
        const int n = std::max(1, static_cast<int>(std::ceil(metres / sample_spacing_)));
        for (int q = 0; q <= n; ++q) {
          const double t = (done + std::abs(len) * q / n) / total;
          rs->interpolate(s0, s1, std::min(1.0, t), first_time, cached, tmp);
          const auto* se2 = tmp->as<ob::SE2StateSpace::StateType>();
          out.push_back(
              {Pose2{se2->getX(), se2->getY(), normalizeAngle(se2->getYaw())}, gear, piece});
        }
        done += std::abs(len);
        ++piece;
      }
    }
    space_->freeState(tmp);
    return out;
  }

  /// [m] the checker's inflation for motion checks every `step` metres (see the constructor).
  static double inflation(const VehicleParams& v, double step) {
    const double r_corner = std::hypot(std::max(v.length_front, v.length_rear), v.width / 2.0);
    return 0.5 * step * (1.0 + r_corner / v.minTurningRadius());
  }

 private:
  void setState(ompl::base::ScopedState<>& s, const Pose2& p) const {
    auto* se2 = s->as<ompl::base::SE2StateSpace::StateType>();
    se2->setX(p.x);
    se2->setY(p.y);
    // OMPL's SO(2) bounds are [-pi, pi); ours (-pi, pi]: pi itself must become -pi.
    const double yaw = normalizeAngle(p.yaw);
    se2->setYaw(yaw >= kPi ? yaw - 2.0 * kPi : yaw);
  }

  VehicleParams vehicle_;
  double radius_;
  double sample_spacing_;
  FootprintGrid grid_;
  ompl::base::StateSpacePtr space_;
  double check_fraction_ = 0.01;
};

}  // namespace sitenav::peers
