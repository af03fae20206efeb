#include "sitenav/planning/curve_shortcut.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "planning/lattice.hpp"
#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDense = 0.05;              // [m] sampling of the curves before even re-spacing
constexpr std::size_t kReedsSheppWords = 4;  // Reeds-Shepp words tried per connection
// [m] how far beyond the demanded clearance a pose near an obstacle is measured: farther lets the
// walk skip further, but the measurement scans more cells (0.5 was fastest on both the sites and
// TPCAP among 0.25, 0.5, 1 and 2).
constexpr double kLook = 0.5;
// [m] smallest step of the walk (the resolution of the planner's fine verification).
constexpr double kMinStep = 0.002;
// [m] longest interval of one swept test, and how far beyond its need the swept clearance is
// measured (a cap just above the need prunes almost every square).
constexpr double kSweepLength = 2.0;
constexpr int kSweepSplits = 2;  // a failed swept test is halved this often before the fine walk
constexpr double kSweptSlack = 1e-3;
}  // namespace

double curveCost(const CurvePath& path, int gear_before, const CurveRules& rules) {
  double cost = 0.0;
  int gear = gear_before;
  for (const PathPiece& p : path.pieces) {
    const int g = sign(p.gear);
    cost += p.length * (g > 0 ? 1.0 : rules.backward_factor);
    if (gear != 0 && g != gear) cost += rules.gear_change_cost;
    gear = g;
  }
  return cost;
}

bool curveIsClear(const CurvePath& path, const FootprintChecker& checker, const CurveRules& rules) {
  return curveIsClearFrom(path, checker, rules, std::numeric_limits<double>::quiet_NaN(), nullptr);
}

namespace {

// Per metre driven by the rear axle, no footprint point moves further than this along `path`:
// a point at (x, y) in the machine's frame moves at |(1 - k y, k x)| for curvature k, a norm of
// an affine function, so its maximum over the rectangle lies at a corner; 1 on straights.
double footprintSpeed(const CurvePath& path, const VehicleParams& v) {
  double speed = 1.0;
  for (const PathPiece& piece : path.pieces) {
    if (piece.steer == Steer::Straight) continue;
    const double k = 1.0 / std::max(path.radius, 1e-9);
    for (double x : {-v.length_rear, v.length_front})
      for (double y : {-0.5 * v.width, 0.5 * v.width})
        speed = std::max(speed, std::hypot(1.0 - k * y, k * x));
  }
  return speed;
}

// The walk of curveIsClearFrom along one curve.
class CurveWalk {
 public:
  CurveWalk(const CurvePath& path, const FootprintChecker& checker, const CurveRules& rules)
      : path_(path),
        checker_(checker),
        rules_(rules),
        lipschitz_(footprintSpeed(path, checker.vehicle())),  // per metre, no point moves further
        total_(path.length()),
        floor_(rules.clearance_m - rules.end_relief_m),
        // The farthest footprint point from the turning centre, for either turning direction.
        rho_(std::hypot(std::max(std::abs(checker.vehicle().length_front),
                                 std::abs(checker.vehicle().length_rear)),
                        path.radius + 0.5 * checker.vehicle().width)) {}

  bool run(double start_clearance, double* end_clearance) const;

 private:
  // A proven prefix [a, end] of an interval [a, b]: every pose in it keeps more than the demand,
  // c bounds the clearance at `end` from below; or a pose with no more than its demand (blocked);
  // failed_to: where the interval that could not be proven ends.
  struct Prefix {
    double end = 0.0, c = 0.0;
    bool blocked = false;
    double failed_to = 0.0;
  };

  // Demanded clearance at arc length s: clearance_m, relieved near the ends down to floor_.
  double demand(double s) const {
    const double near_end = std::min(s, total_ - s);
    return rules_.clearance_m -
           rules_.end_relief_m * std::max(0.0, 1.0 - near_end / std::max(rules_.end_taper_m, 1e-9));
  }
  double measure(const AxlePose& p) const {
    return checker_.clearanceAbove(p, rules_.clearance_m, rules_.clearance_m + kLook);
  }
  // Poses along one piece from its pose at arc length s0: a translation on a straight, a
  // rotation about the turning centre on an arc (one sine and cosine per pose).
  struct PieceMotion {
    AxlePose from;
    double s0 = 0.0, steer = 0.0, gear = 1.0, radius = 1.0;
    AxlePose at(double s) const {
      const double ds = gear * (s - s0);
      if (steer == 0.0) return {from.position + ds * from.heading, from.heading};
      const double dyaw = steer * ds / radius;
      const Vec2& f = from.heading;
      const Vec2 q = -steer * radius * Vec2(-f.y(), f.x());  // from the turning centre
      const double cs = std::cos(dyaw), sn = std::sin(dyaw);
      const auto rot = [&](const Vec2& v) {
        return Vec2(cs * v.x() - sn * v.y(), sn * v.x() + cs * v.y());
      };
      return {from.position - q + rot(q), rot(f)};
    }
  };
  Prefix provePrefix(const PieceMotion& mo, double a, const AxlePose& pa, double b,
                     const AxlePose& pb, int depth) const;

  const CurvePath& path_;
  const FootprintChecker& checker_;
  const CurveRules& rules_;
  double lipschitz_, total_, floor_, rho_;
};

// One swept test of [a, b] (within one piece), halved up to `depth` times where it fails. The
// hull of the footprints at the ends of a straight is exactly its swept area; on an arc the
// hull of the footprints at the ends and the middle keeps every footprint point within `bulge`
// of it (the sagitta of a quarter of the turn at the farthest corner's radius about the
// turning centre). A hull farther than the largest demand on [a, b] proves every pose of it.
CurveWalk::Prefix CurveWalk::provePrefix(const PieceMotion& mo, double a, const AxlePose& pa,
                                         double b, const AxlePose& pb, int depth) const {
  const double m = 0.5 * (a + b);
  const AxlePose pm = mo.at(m);
  std::array<AxlePose, 3> poses{pa, pb, AxlePose{}};
  std::size_t n = 2;
  double bulge = 0.0;
  if (mo.steer != 0.0) {
    poses = {pa, pm, pb};
    n = 3;
    bulge = rho_ * (1.0 - std::cos(0.25 * (b - a) / std::max(path_.radius, 1e-9)));
  }
  const double need = demand(std::clamp(0.5 * total_, a, b)) + bulge;  // demand peaks mid-curve
  Vec2 nearest = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  const double swept = checker_.sweptClearance(std::span<const AxlePose>(poses.data(), n),
                                               need + kSweptSlack, need, &nearest);
  if (swept > need) return {b, swept, false, b};  // the end footprint lies in the hull
  // The square that failed the hull often blocks the interval's end pose (a real violation).
  if (std::isfinite(nearest.x()) && checker_.squareDistance(pb, nearest, demand(b)) <= demand(b))
    return {a, 0.0, true, b};
  if (depth == 0) return {a, 0.0, false, b};
  // Else it is measured (once, before the halves: they share that end).
  if (depth == kSweepSplits && measure(pb) <= demand(b)) return {a, 0.0, true, b};
  const Prefix left = provePrefix(mo, a, pa, m, pm, depth - 1);
  if (left.blocked || left.end < m) return left;
  const Prefix right = provePrefix(mo, m, pm, b, pb, depth - 1);
  if (right.blocked || right.end > m) return right;
  return {m, left.c, false, right.failed_to};
}

bool CurveWalk::run(double start_clearance, double* end_clearance) const {
  double s = 0.0, c = start_clearance;
  double sweep_from = 0.0;  // no swept test starts before this (one failed up to there)
  for (;;) {
    if (std::isnan(c)) c = measure(AxlePose::of(path_.poseAt(s)));
    if (c <= demand(s)) return false;
    if (s >= total_) {
      if (end_clearance) *end_clearance = c;
      return true;
    }
    // The next pose is at most as far as the clearance above the floor proves (1-Lipschitz
    // clearance, footprint points moving <= lipschitz per metre), so the whole curve keeps
    // more than the floor; far from obstacles that is a long skip, close to them kMinStep.
    const double next = std::min(total_, s + std::max(kMinStep, (c - floor_) / lipschitz_));
    if (next < total_ && s >= sweep_from) {
      // Close to obstacles: swept tests instead of many short steps, within the current piece.
      double piece_end = 0.0;
      const PathPiece* piece = nullptr;
      for (const PathPiece& pc : path_.pieces) {
        piece_end += pc.length;
        piece = &pc;
        if (s < piece_end) break;
      }
      const double e = std::min({total_, piece_end, s + kSweepLength});
      if (piece && e > next) {
        const PieceMotion mo{AxlePose::of(path_.poseAt(s)), s, static_cast<double>(piece->steer),
                             static_cast<double>(sign(piece->gear)), path_.radius};
        const Prefix p = provePrefix(mo, s, mo.from, e, mo.at(e), kSweepSplits);
        if (p.blocked) return false;
        sweep_from = p.failed_to;
        if (p.end > s) {
          s = p.end;
          c = p.c;
          continue;
        }
      }
    }
    s = next;
    c = std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

bool curveIsClearFrom(const CurvePath& path, const FootprintChecker& checker,
                      const CurveRules& rules, double start_clearance, double* end_clearance) {
  return CurveWalk(path, checker, rules).run(start_clearance, end_clearance);
}

std::optional<CurvePath> connectPoses(const Pose2& a, int gear_before, const Pose2& b,
                                      double max_cost, const FootprintChecker& checker,
                                      const CurveRules& rules, int arrival_gear) {
  // Candidates: the Dubins paths in either gear and the shortest Reeds-Shepp words (the
  // runners-up matter when the shortest touches an obstacle, e.g. turning in a corridor).
  std::array<std::optional<CurvePath>, 2 + kReedsSheppWords> cand;
  cand[0] = shortestDubins(a, b, rules.radius, Gear::Forward);
  if (rules.allow_backward) {
    cand[1] = shortestDubins(a, b, rules.radius, Gear::Backward);
    std::vector<CurvePath> rs = reedsSheppPaths(a, b, rules.radius, kReedsSheppWords);
    for (std::size_t k = 0; k < rs.size(); ++k) cand[2 + k] = std::move(rs[k]);
  }
  std::array<double, 2 + kReedsSheppWords> cost;
  for (std::size_t k = 0; k < cand.size(); ++k) {
    const bool arrives = !cand[k] || arrival_gear == 0 || cand[k]->pieces.empty() ||
                         sign(cand[k]->pieces.back().gear) == arrival_gear;
    cost[k] = cand[k] && arrives ? curveCost(*cand[k], gear_before, rules) : kInf;
  }
  // Cheapest first; a clear curve ends the search.
  for (std::size_t r = 0; r < cand.size(); ++r) {
    std::size_t k = 0;
    for (std::size_t m = 1; m < cand.size(); ++m)
      if (cost[m] < cost[k]) k = m;
    if (!std::isfinite(cost[k]) || !(cost[k] <= max_cost)) break;
    cost[k] = kInf;
    if (curveIsClear(*cand[k], checker, rules)) return std::move(cand[k]);
  }
  return std::nullopt;
}

std::vector<PathAnchor> latticeAnchors(const LatticePlanResult& lat, const PlanningMap& map,
                                       const SearchConfig& config, const Pose2& start,
                                       const Pose2& goal) {
  std::vector<PathAnchor> out;
  out.push_back({start, 0, 0.0});
  const double block_len = map.blockLength();
  const lattice::Costs costs(config, block_len);
  if (lat.stats.trivial || lat.states.empty()) {
    out.push_back({goal, sign(lat.stats.arrival), lat.stats.cost});
    return out;
  }
  const GridMap& blocks = map.blocks();
  double cost = 0.0;
  for (std::size_t k = 1; k < lat.states.size(); ++k) {
    const LatticeState& s = lat.states[k];
    const LatticeState& prev = lat.states[k - 1];
    // The motion that led here (heading change of at most one step), costed by the
    // lattice's own table.
    const int dh = (s.heading - prev.heading + lattice::kHeadings) % lattice::kHeadings;
    const lattice::Motion m{s.gear, static_cast<std::int8_t>(dh == 0 ? 0 : dh == 1 ? 1 : -1)};
    cost += costs.motion(prev.gear, m, prev.heading);
    const Vec2 c = blocks.cellCenter(s.bx, s.by);
    out.push_back({Pose2{c.x(), c.y(), lattice::headingYaw(s.heading)}, s.gear, cost});
  }
  out.push_back({goal, sign(lat.stats.arrival), cost + lat.stats.approach_cost});
  return out;
}

namespace {

std::optional<std::vector<CurvePath>> shortcutGreedy(const std::vector<PathAnchor>& anchors,
                                                     const FootprintChecker& checker,
                                                     const CurveRules& rules, double slack,
                                                     bool keep_gears) {
  std::vector<CurvePath> out;
  if (anchors.size() < 2) return out;
  const std::size_t last = anchors.size() - 1;
  std::size_t i = 0;
  int gear = 0;  // gear the machine arrives in at anchor i
  while (i < last) {
    const PathAnchor& a = anchors[i];
    auto tryTo = [&](std::size_t j) {
      const int arrival = keep_gears && j < last ? anchors[j].gear : 0;
      return connectPoses(a.pose, gear, anchors[j].pose, anchors[j].cost - a.cost + slack, checker,
                          rules, arrival);
    };
    std::optional<CurvePath> best;
    std::size_t best_j = 0;
    if (auto c = tryTo(last)) {
      best = std::move(c);
      best_j = last;
    } else {
      // Gallop: i+1, i+2, i+4, ... while connections succeed; then bisect towards the first
      // failure. The neighbours right after a tight lattice turn may be unreachable while a
      // later anchor is, so the first few are all tried before giving up.
      std::size_t ok = i, fail = last;
      for (std::size_t j = i + 1; j < std::min(last, i + 4) && !best; ++j) {
        if (auto c = tryTo(j)) {
          best = std::move(c);
          best_j = ok = j;
        }
      }
      if (!best) return std::nullopt;
      for (std::size_t stepn = 2 * (ok - i); ok + 1 < fail;) {
        const std::size_t j = std::min(fail - 1, i + stepn);
        if (j <= ok) break;
        if (auto c = tryTo(j)) {
          best = std::move(c);
          best_j = ok = j;
          stepn *= 2;
        } else {
          fail = j;
          break;
        }
      }
      while (ok + 1 < fail) {
        const std::size_t j = ok + (fail - ok) / 2;
        if (auto c = tryTo(j)) {
          best = std::move(c);
          best_j = ok = j;
        } else {
          fail = j;
        }
      }
    }
    if (!best->pieces.empty()) {
      gear = sign(best->pieces.back().gear);
      out.push_back(std::move(*best));
    }
    i = best_j;
  }
  return out;
}

}  // namespace

std::optional<std::vector<CurvePath>> shortcutAnchors(const std::vector<PathAnchor>& anchors,
                                                      const FootprintChecker& checker,
                                                      const CurveRules& rules, double slack) {
  if (auto chain = shortcutGreedy(anchors, checker, rules, slack, false)) return chain;
  // Between two anchors there are no intermediate gears to keep: the repeat would be the same.
  if (anchors.size() <= 2) return std::nullopt;
  return shortcutGreedy(anchors, checker, rules, slack, true);
}

double chainCost(const std::vector<CurvePath>& curves, const CurveRules& rules) {
  double cost = 0.0;
  int gear = 0;
  for (const CurvePath& c : curves) {
    cost += curveCost(c, gear, rules);
    if (!c.pieces.empty()) gear = sign(c.pieces.back().gear);
  }
  return cost;
}

std::vector<PathSegment> curvesToSegments(const std::vector<CurvePath>& curves, double spacing) {
  std::vector<PathSegment> out;
  for (const CurvePath& c : curves) {
    for (PathSegment& s : c.toSegments(spacing)) {
      if (s.waypoints.size() < 2) continue;
      if (!out.empty() && out.back().direction == s.direction) {
        // Same gear across the junction of two curves: one drive, the shared pose once.
        out.back().waypoints.insert(out.back().waypoints.end(), s.waypoints.begin() + 1,
                                    s.waypoints.end());
      } else {
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

Trajectory curveTrajectory(const std::vector<CurvePath>& curves, double spacing,
                           bool exact_tangents, std::vector<PathSegment>* segments) {
  std::vector<PathSegment> segs = curvesToSegments(curves, exact_tangents ? spacing : kDense);
  if (!exact_tangents) {
    // Eq. 1 estimates tangents from the neighbouring chords: it wants evenly spaced waypoints,
    // so pick them at equal arc length from a dense sampling (not at the piece boundaries).
    for (PathSegment& s : segs) {
      const std::vector<Pose2>& d = s.waypoints;
      if (d.size() < 3) continue;
      std::vector<double> cum(d.size(), 0.0);
      for (std::size_t i = 1; i < d.size(); ++i)
        cum[i] = cum[i - 1] + (d[i].position() - d[i - 1].position()).norm();
      const int n = std::max(1, static_cast<int>(std::lround(cum.back() / spacing)));
      std::vector<Pose2> w = {d.front()};
      std::size_t k = 0;
      for (int m = 1; m < n; ++m) {
        const double target = cum.back() * m / n;
        while (k + 1 < d.size() && cum[k + 1] <= target) ++k;
        const std::size_t pick =
            k + 1 < d.size() && cum[k + 1] - target < target - cum[k] ? k + 1 : k;
        if (pick > 0 && pick + 1 < d.size()) w.push_back(d[pick]);
      }
      w.push_back(d.back());
      s.waypoints = std::move(w);
    }
  }
  std::vector<TrajectorySegment> ts;
  ts.reserve(segs.size());
  for (PathSegment& s : segs) {
    s.waypoints = removeRepeatedWaypoints(s.waypoints);
    if (s.waypoints.size() < 2) continue;
    std::vector<Vec2> pts, tan;
    pts.reserve(s.waypoints.size());
    tan.reserve(s.waypoints.size());
    for (const Pose2& w : s.waypoints) {
      pts.push_back(w.position());
      tan.push_back(travelDirection(w, s.direction));
    }
    TrajectorySegment t;
    t.direction = s.direction;
    t.curve = exact_tangents ? interpolateWithTangents(pts, tan)
                             : interpolateWaypoints(s.waypoints, s.direction);
    t.waypoints = s.waypoints;
    ts.push_back(std::move(t));
  }
  if (segments) {
    segs.erase(std::remove_if(segs.begin(), segs.end(),
                              [](const PathSegment& s) { return s.waypoints.size() < 2; }),
               segs.end());
    *segments = std::move(segs);
  }
  return Trajectory(std::move(ts));
}

}  // namespace sitenav
