// The follower's settle hold (noisy localization) and its sigma-scaled lateral abort, driven in
// closed loop with the machine model and a synthetic estimate whose covariance the test sets:
// the true pose plus a chosen offset, with a position sigma that shrinks only while standing.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sitenav/simulation/vehicle_model.hpp"
#include "sitenav/tracking/path_follower.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

struct Drive {
  FollowerStatus status = FollowerStatus::Driving;
  AbortReason abort = AbortReason::None;
  double settle_time = 0.0;    ///< [s] the follower's own count
  double settle_along = -1.0;  ///< [m] x of the machine when it first settled (-1: never)
  double final_x = 0.0;
  double final_sigma = 0.0;  ///< [m] sigma when the hold ended (or at the end)
  double duration = 0.0;
};

/// A straight 30 m forward segment along x from (0, 0). `sigma(t, standing, sigma_prev)`
/// returns the position sigma to report at each control period; `waits(x)` whether the follower
/// may make its own holds with the machine at x (PathFollower::allowWaits; default everywhere).
Drive drive(const ControllerConfig& cfg, double sigma0,
            const std::function<double(double, bool, double)>& sigma_law,
            double lateral_offset = 0.0, const std::function<bool(double)>& waits = {}) {
  std::vector<PathSegment> segs{{Gear::Forward, {{0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {30, 0, 0}}}};
  PathFollower f(interpolatePath(segs), VehicleParams{}, cfg);
  VehicleModel m(VehicleParams{}, 0.01);
  m.reset(Pose2{0, 0, 0});
  Drive d;
  double sigma = sigma0;
  bool was_settling = false;
  for (int k = 0; k < 400 * 20; ++k) {
    const double t = k * 0.05;
    const bool standing = std::abs(m.state().speed) < 1e-3;
    sigma = sigma_law(t, standing, sigma);
    Estimate e;
    e.time = t;
    e.pose = m.state().pose;
    e.pose.y += lateral_offset;
    e.speed = m.state().speed;
    e.covariance.setZero();
    e.covariance(0, 0) = e.covariance(1, 1) = sigma * sigma;
    e.covariance(2, 2) = 1e-8;
    if (waits) f.allowWaits(waits(m.state().pose.x));
    const Command c = f.step(e, e.speed, k == 0 ? 0.0 : 0.05);
    if (c.status == FollowerStatus::Settling && !was_settling && d.settle_along < 0.0)
      d.settle_along = m.state().pose.x;
    if (was_settling && c.status != FollowerStatus::Settling) d.final_sigma = sigma;
    was_settling = c.status == FollowerStatus::Settling;
    if (isFinal(c.status)) {
      d.status = c.status;
      d.abort = c.abort_reason;
      d.duration = t;
      break;
    }
    for (int i = 0; i < 5; ++i) m.step({c.speed, c.steering});
  }
  d.settle_time = f.settleTime();
  d.final_x = m.state().pose.x;
  if (d.final_sigma == 0.0) d.final_sigma = sigma;
  return d;
}

// Standing, the fixes average: 1 / sigma^2 grows by 10 per second (1 m fixes at 10 Hz).
double averaging(double, bool standing, double s) {
  if (!standing) return s;
  return 1.0 / std::sqrt(1.0 / (s * s) + 10.0 * 0.05);
}

}  // namespace

TEST(Settle, HoldsBeforeTheTargetUntilTheEstimateHasSettled) {
  const ControllerConfig cfg;
  const Drive d = drive(cfg, 0.06, averaging);
  EXPECT_EQ(d.status, FollowerStatus::Reached);
  // Stopped about settle_distance before the target (braking tolerance), then went on.
  ASSERT_GE(d.settle_along, 0.0);
  EXPECT_NEAR(d.settle_along, 30.0 - cfg.settle_distance, 0.3);
  // Held until sigma <= settle_sigma: from 0.06 m that takes (1/0.04^2 - 1/0.06^2) / 10 = 34.7 s.
  EXPECT_LE(d.final_sigma, cfg.settle_sigma + 1e-9);
  EXPECT_GT(d.settle_time, 34.0);
  EXPECT_LT(d.settle_time, 40.0);
  EXPECT_NEAR(d.final_x, 30.0, 0.05);
}

TEST(Settle, NoHoldWhereTheMachineMayNotStand) {
  // The navigator forbids the follower's own holds in a mover's lane (x 18-26 here, the settle
  // stop at 22): the machine passes the settle stop and does not settle after it either (the
  // mover guard relies on it: a settle stop in a lane is no reason to wait for a gap).
  const ControllerConfig cfg;
  const Drive d = drive(cfg, 0.06, averaging, 0.0, [](double x) { return x < 18.0 || x > 26.0; });
  EXPECT_EQ(d.status, FollowerStatus::Reached);
  EXPECT_LT(d.settle_along, 0.0);
  EXPECT_EQ(d.settle_time, 0.0);
  // Where waits are allowed, the same drive settles at 22.
  EXPECT_NEAR(drive(cfg, 0.06, averaging).settle_along, 30.0 - cfg.settle_distance, 0.3);
}

TEST(Settle, HoldIsBoundedInTime) {
  ControllerConfig cfg;
  cfg.settle_max_time = 12.0;
  // Shrinking, but too slowly to reach settle_sigma within the bound (and fast enough to pass
  // the "still improving" check): the hold ends at settle_max_time.
  const Drive d =
      drive(cfg, 0.3, [](double, bool standing, double s) { return standing ? s * 0.998 : s; });
  EXPECT_EQ(d.status, FollowerStatus::Reached);
  EXPECT_NEAR(d.settle_time, 12.0, 0.2);
}

TEST(Settle, StopsWaitingWhenStandingDoesNotHelp) {
  // A covariance that never shrinks (raw fixes): the hold ends after one check period.
  ControllerConfig cfg;
  const Drive d = drive(cfg, 0.3, [](double, bool, double s) { return s; });
  EXPECT_EQ(d.status, FollowerStatus::Reached);
  EXPECT_GT(d.settle_time, cfg.settle_check_time - 0.1);
  EXPECT_LT(d.settle_time, cfg.settle_check_time + 0.2);
}

TEST(Settle, NoHoldWithExactOrUnfilteredEstimates) {
  const ControllerConfig cfg;
  // Exact localization (sigma 0): the drive is the one without the settle feature.
  ControllerConfig off = cfg;
  off.settle = false;
  const Drive exact = drive(cfg, 0.0, [](double, bool, double s) { return s; });
  const Drive reference = drive(off, 0.0, [](double, bool, double s) { return s; });
  EXPECT_EQ(exact.status, FollowerStatus::Reached);
  EXPECT_EQ(exact.settle_time, 0.0);
  EXPECT_LT(exact.settle_along, 0.0);
  EXPECT_DOUBLE_EQ(exact.duration, reference.duration);
  EXPECT_DOUBLE_EQ(exact.final_x, reference.final_x);
  // Above settle_max_sigma (e.g. raw 1 m fixes): no settle stop either.
  const Drive raw = drive(cfg, 1.0, [](double, bool, double s) { return s; });
  EXPECT_EQ(raw.settle_time, 0.0);
  // Disabled: no hold even where it would help.
  EXPECT_EQ(drive(off, 0.06, averaging).settle_time, 0.0);
}

TEST(Settle, LateralAbortScalesWithTheEstimatesSigma) {
  ControllerConfig cfg;
  cfg.settle = false;
  // The estimate 5 m beside the path: with sigma 0 that is beyond the 3 m limit; with sigma 2 m
  // it is within 6 sigma = 12 m and the follower drives on (and reaches, by its estimate: no).
  const Drive exact = drive(
      cfg, 0.0, [](double, bool, double s) { return s; }, 5.0);
  EXPECT_EQ(exact.status, FollowerStatus::Aborted);
  EXPECT_EQ(exact.abort, AbortReason::LateralErrorLimit);
  const Drive noisy = drive(
      cfg, 2.0, [](double, bool, double s) { return s; }, 5.0);
  EXPECT_NE(noisy.abort, AbortReason::LateralErrorLimit);
  cfg.lateral_abort_sigmas = 1.0;  // 2 m < 5 m: aborts again
  EXPECT_EQ(drive(
                cfg, 2.0, [](double, bool, double s) { return s; }, 5.0)
                .abort,
            AbortReason::LateralErrorLimit);
}
