// Closed loop on hand-made trajectories (exact localization): the golden targets of issue 5,
// determinism, monotone trace, clearance and collision detection.
#include <gtest/gtest.h>

#include <cmath>

#include "sitenav/simulation/simulator.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

using namespace sitenav;

namespace {

/// Appends an arc of radius r turning the direction of travel by `turn` (left positive).
void arc(std::vector<Pose2>& w, double r, double turn, int n, Gear g) {
  const Pose2 p = w.back();
  const double dir = g == Gear::Forward ? 0.0 : kPi;
  const double th = p.yaw + dir;
  const double sgn = turn > 0 ? 1.0 : -1.0;
  const Vec2 c = p.position() + r * sgn * Vec2(-std::sin(th), std::cos(th));
  for (int i = 1; i <= n; ++i) {
    const double a = th + turn * i / n;
    const Vec2 q = c - r * sgn * Vec2(-std::sin(a), std::cos(a));
    w.push_back({q.x(), q.y(), normalizeAngle(a - dir)});
  }
}
void line(std::vector<Pose2>& w, double l, Gear g) {
  const Pose2 p = w.back();
  const Vec2 d = p.heading() * sign(g);
  w.push_back({p.x + l * d.x(), p.y + l * d.y(), p.yaw});
}

std::vector<PathSegment> course(int which) {
  const Gear F = Gear::Forward, B = Gear::Backward;
  const double R = 10.0;
  std::vector<PathSegment> s;
  switch (which) {
    case 0:  // a bend
      s.push_back({F, {{5, 5, 0}}});
      line(s[0].waypoints, 10, F);
      arc(s[0].waypoints, R, kPi / 2, 6, F);
      line(s[0].waypoints, 20, F);
      break;
    case 1:  // parallel move: forward S out, reverse S back
      s.push_back({F, {{5, 5, 0}}});
      line(s[0].waypoints, 3, F);
      arc(s[0].waypoints, R, kPi / 4, 3, F);
      arc(s[0].waypoints, R, -kPi / 4, 3, F);
      line(s[0].waypoints, 4, F);
      s.push_back({B, {s[0].waypoints.back()}});
      line(s[1].waypoints, 4, B);
      arc(s[1].waypoints, R, kPi / 4, 3, B);
      arc(s[1].waypoints, R, -kPi / 4, 3, B);
      line(s[1].waypoints, 8, B);
      break;
    default:  // reverse around a bend, then forward around another
      s.push_back({B, {{40, 40, 0}}});
      line(s[0].waypoints, 5, B);
      arc(s[0].waypoints, R, -kPi / 2, 6, B);
      line(s[0].waypoints, 5, B);
      s.push_back({F, {s[0].waypoints.back()}});
      line(s[1].waypoints, 5, F);
      arc(s[1].waypoints, R, kPi / 2, 6, F);
      line(s[1].waypoints, 15, F);
      break;
  }
  return s;
}

SimulationProblem problemFor(const std::vector<PathSegment>& segs) {
  SimulationProblem p;
  p.trajectory = interpolatePath(segs);
  p.start = segs.front().waypoints.front();
  p.goal = segs.back().waypoints.back();
  return p;
}

void expectGolden(const SimResult& r, const std::string& what) {
  EXPECT_EQ(r.status, SimStatus::Reached) << what << ": " << r.message;
  EXPECT_LE(r.final_position_error_m, 0.10) << what;
  EXPECT_LE(r.final_heading_error_deg, 1.0) << what;
  EXPECT_LE(r.rms_lateral_error_m, 0.15) << what;
  EXPECT_LE(r.max_lateral_error_m, 0.5) << what;
  ASSERT_FALSE(r.trace.empty());
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    const TraceRow& t = r.trace[i];
    ASSERT_TRUE(std::isfinite(t.t) && std::isfinite(t.x) && std::isfinite(t.y) &&
                std::isfinite(t.yaw) && std::isfinite(t.v) && std::isfinite(t.steer))
        << what << " row " << i;
    if (i > 0) {
      ASSERT_GT(t.t, r.trace[i - 1].t) << what << " row " << i;
    }
  }
  EXPECT_EQ(r.trace.size(), r.estimates.size());
}

}  // namespace

TEST(ClosedLoop, GoldenTargetsOnHandMadeCourses) {
  for (int c = 0; c < 3; ++c) {
    const auto segs = course(c);
    const SimResult r = simulate(problemFor(segs), SimulationConfig{});
    expectGolden(r, "course " + std::to_string(c));
    EXPECT_EQ(r.segments_driven, static_cast<int>(segs.size()));
  }
}

TEST(ClosedLoop, DeterministicAndStepIndependentArrival) {
  const auto segs = course(1);
  const SimResult a = simulate(problemFor(segs), SimulationConfig{});
  const SimResult b = simulate(problemFor(segs), SimulationConfig{});
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_EQ(a.trace[i].x, b.trace[i].x);
    ASSERT_EQ(a.trace[i].yaw, b.trace[i].yaw);
  }
  SimulationConfig fine;
  fine.dt = 0.005;
  expectGolden(simulate(problemFor(segs), fine), "dt 0.005");
}

TEST(ClosedLoop, ClearanceOnTrueFootprintAndCollision) {
  // An open 60 x 30 yard with a wall at x = 40..41 across y 0..30.
  GridMap map(60, 30, 1.0);
  for (int j = 0; j < 30; ++j) map.set(40, j, true);
  std::vector<PathSegment> segs{{Gear::Forward, {{14, 15, 0}, {25, 15, 0}}}};
  SimulationProblem p = problemFor(segs);
  p.map = &map;
  SimResult r = simulate(p, SimulationConfig{});
  EXPECT_EQ(r.status, SimStatus::Reached);
  // Front of the machine at 25 + 6 = 31 m, the wall at 40 m; the map edge (outside counts as
  // occupied) 14 - 3 = 11 m behind and 15 - 1.275 = 13.7 m beside: the wall is nearest, 9 m.
  EXPECT_NEAR(r.min_clearance_m, 9.0, 0.15);
  // Driving through the wall is detected on the true footprint (the paper's follower, without
  // the uncertainty rule, which would stop before the wall).
  segs = {{Gear::Forward, {{14, 15, 0}, {45, 15, 0}}}};
  p = problemFor(segs);
  p.map = &map;
  p.controller.uncertainty_k = 0.0;
  r = simulate(p, SimulationConfig{});
  EXPECT_EQ(r.status, SimStatus::Collision);
  EXPECT_LE(r.min_clearance_m, 0.0);
  EXPECT_LT(r.final_pose.x, 40.0 - 5.9);
  // With the rule the machine stops before the wall, keeps the clearance and says why.
  p.controller = ControllerConfig{};
  p.controller.uncertainty_wait_max_s = 5.0;
  r = simulate(p, SimulationConfig{});
  EXPECT_EQ(r.status, SimStatus::StoppedUncertain);
  EXPECT_EQ(r.abort_reason, AbortReason::Localization);
  EXPECT_GE(r.min_clearance_m, p.controller.uncertainty_clearance_m);
  EXPECT_LT(r.min_clearance_m, 0.6);
  EXPECT_GE(r.uncertain_wait_s, 4.9);  // sigma 0 does not shrink: waiting ends at the first check
}

TEST(ClosedLoop, TimeoutAndEmptyTrajectory) {
  const auto segs = course(0);
  SimulationConfig c;
  c.max_time = 5.0;
  const SimResult r = simulate(problemFor(segs), c);
  EXPECT_EQ(r.status, SimStatus::Timeout);
  EXPECT_NEAR(r.duration_s, 5.0, 1e-9);
  SimulationProblem empty;  // nothing to drive, and the machine stands on the target: reached
  EXPECT_EQ(simulate(empty, SimulationConfig{}).status, SimStatus::Reached);
  empty.goal = Pose2{10.0, 0.0, 0.0};  // nothing to drive towards a target 10 m away: no path
  EXPECT_EQ(simulate(empty, SimulationConfig{}).status, SimStatus::NoPath);
  EXPECT_STREQ(toString(SimStatus::StoppedShort), "stopped_short");
}
