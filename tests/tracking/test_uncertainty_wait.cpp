// The follower's uncertainty wait (docs/TRACKING.md "Uncertainty rule") in front of a tight
// spot, with a synthetic estimate (the true pose, a chosen sigma and fix age): standing fixes
// that no longer shrink sigma end the wait, an outage does not (the fix comes back).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "sitenav/grid/grid_map.hpp"
#include "sitenav/simulation/vehicle_model.hpp"
#include "sitenav/tracking/path_follower.hpp"
#include "sitenav/trajectory/footprint_checker.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

struct Outcome {
  FollowerStatus status = FollowerStatus::Driving;
  AbortReason abort = AbortReason::None;
  double t = 0.0;               ///< [s] when it ended
  double final_x = 0.0;         ///< [m]
  double waited = 0.0;          ///< [s] the follower's own count
  double waiting_max_x = -1.0;  ///< [m] the farthest x at which it stood waiting for localization
};

/// A 30 m straight forward drive along y = 15 past a wall piece at x 20..26, y 17..18: the
/// footprint (half width 1.275 m) keeps 0.725 m from it. `law(t)` gives (sigma, fix age).
Outcome driveBy(
    const std::function<std::pair<double, double>(double, bool)>& law,
    const ControllerConfig& cfg = {},
    const std::function<double(double)>& lateral_offset = [](double) { return 0.0; },
    const std::function<void(PathFollower&)>& before_step = {}) {
  GridMap map(60, 30, 1.0);
  for (int i = 20; i < 26; ++i) map.set(i, 17, true);
  const VehicleParams vehicle;
  auto site = std::make_shared<const FootprintChecker>(map, vehicle);
  std::vector<PathSegment> segs{{Gear::Forward, {{5, 15, 0}, {20, 15, 0}, {35, 15, 0}}}};
  PathFollower f(interpolatePath(segs), vehicle, cfg, site);
  VehicleModel m(vehicle, 0.01);
  m.reset(Pose2{5, 15, 0});
  Outcome o;
  for (int k = 0; k < 600 * 20; ++k) {
    const double t = k * 0.05;
    const auto [sigma, age] = law(t, std::abs(m.state().speed) < 1e-3);
    Estimate e;
    e.time = t;
    e.pose = m.state().pose;
    e.pose.y += lateral_offset(t);
    e.speed = m.state().speed;
    e.covariance(0, 0) = e.covariance(1, 1) = sigma * sigma;
    e.covariance(2, 2) = 1e-10;
    e.fix_age_s = age;
    if (before_step) before_step(f);
    const Command c = f.step(e, e.speed, k == 0 ? 0.0 : 0.05);
    o.t = t;
    if (c.status == FollowerStatus::WaitingForLocalization)
      o.waiting_max_x = std::max(o.waiting_max_x, m.state().pose.x);
    if (isFinal(c.status)) {
      o.status = c.status;
      o.abort = c.abort_reason;
      break;
    }
    for (int i = 0; i < 5; ++i) m.step({c.speed, c.steering});
  }
  o.final_x = m.state().pose.x;
  o.waited = f.uncertainWaitTime();
  return o;
}

}  // namespace

TEST(UncertaintyWait, FixesThatNoLongerShrinkSigmaEndTheWait) {
  // sigma 0.3 m: 3 sigma + 0.05 m = 0.95 m does not fit the 0.725 m; fixes keep coming.
  const Outcome o = driveBy([](double, bool) { return std::make_pair(0.3, 0.0); });
  EXPECT_EQ(o.status, FollowerStatus::StoppedUncertain);
  EXPECT_EQ(o.abort, AbortReason::Localization);
  EXPECT_LT(o.final_x + 6.0, 20.0);  // stopped before the wall piece
  EXPECT_LT(o.t, 60.0);              // two checks without progress, not the 300 s bound
}

TEST(UncertaintyWait, InAMoversLaneWithTheMoverComingOnlyTheEstimateMustFit) {
  // sigma 0.8 m: neither 3 nor 1 sigma (+ 0.05 m) fits the 0.725 m; the estimate itself does.
  const auto law = [](double, bool) { return std::make_pair(0.8, 0.0); };
  const auto none = [](double) { return 0.0; };
  const Outcome outside = driveBy(law);
  EXPECT_EQ(outside.status, FollowerStatus::StoppedUncertain);
  // In a lane proper (uncertainty_k_in_corridor, 1; no waits where the machine must not stand,
  // as the navigator says there): it still stops before the wall piece.
  const auto lane = [](bool must_leave) {
    return [must_leave](PathFollower& f) {
      f.allowWaits(false);
      f.setInMoverLane(true, must_leave);
    };
  };
  const Outcome in_lane = driveBy(law, {}, none, lane(false));
  EXPECT_EQ(in_lane.status, FollowerStatus::StoppedUncertain);
  EXPECT_LT(in_lane.final_x + 6.0, 20.0);
  // The guard says drive on (standing is the certain contact): it drives past.
  const Outcome leave = driveBy(law, {}, none, lane(true));
  EXPECT_EQ(leave.status, FollowerStatus::Reached);
  EXPECT_LT(leave.waiting_max_x, 0.0);
  // Outside a lane the guard's word does not lift the rule.
  const Outcome beside =
      driveBy(law, {}, none, [](PathFollower& f) { f.setInMoverLane(false, true); });
  EXPECT_EQ(beside.status, FollowerStatus::StoppedUncertain);
}

TEST(UncertaintyWait, AnOutageIsWaitedOutUntilTheFixReturns) {
  // The same sigma in an outage of 90 s (no fix: the age grows), then RTK again (2 cm).
  const Outcome o = driveBy(
      [](double t, bool) { return t < 90.0 ? std::make_pair(0.3, t) : std::make_pair(0.02, 0.0); });
  EXPECT_EQ(o.status, FollowerStatus::Reached);
  EXPECT_GT(o.waited, 30.0);  // it stood through the outage instead of giving up after ~10 s
  EXPECT_NEAR(o.final_x, 35.0, 0.3);
}

TEST(UncertaintyWait, TheFixesAverageAtTheSegmentStartNotNextToTheObstacle) {
  // White fixes: standing, 1 / sigma^2 grows by 1 per second from sigma 1 m. (k + 1) sigma +
  // 0.05 m fits the wall piece's 0.725 m from sigma 0.169 m on, after about 34 s of standing.
  double sigma = 1.0;
  auto averaging = [&sigma](double, bool standing) {
    if (standing) sigma = 1.0 / std::sqrt(1.0 / (sigma * sigma) + 0.05);
    return std::make_pair(sigma, 0.0);
  };
  const Outcome held = driveBy(averaging);
  EXPECT_EQ(held.status, FollowerStatus::Reached);
  EXPECT_LT(held.waiting_max_x, 5.1);  // it waited where it started, on its plan
  EXPECT_GT(held.waited, 25.0);
  // Without the hold it drives off with sigma 1 m and stands before the tight place instead.
  sigma = 1.0;
  ControllerConfig no_hold;
  no_hold.uncertainty_start_hold_s = 0.0;
  const Outcome late = driveBy(averaging, no_hold);
  EXPECT_GT(late.waiting_max_x, 8.0);
}

TEST(UncertaintyWait, AnEstimateThatWalksOffThePathWhileTheMachineStandsIsTheLocalization) {
  // sigma 0.5 m (shrinking slowly, so the wait goes on) does not fit the wall piece, so the
  // machine stands and waits; meanwhile its estimate wanders 4 m to the side (a correlated
  // error). It did not leave its path: the run ends stopped_uncertain (localization), not as a
  // lateral-error abort of the drive.
  const Outcome o =
      driveBy([](double t, bool) { return std::make_pair(0.5 * std::exp(-t / 300.0), 0.0); },
              ControllerConfig{},
              [](double t) { return t < 20.0 ? 0.0 : std::min(4.0, 0.2 * (t - 20.0)); });
  EXPECT_EQ(o.status, FollowerStatus::StoppedUncertain);
  EXPECT_EQ(o.abort, AbortReason::Localization);
  EXPECT_LT(o.final_x + 6.0, 20.0);
}
