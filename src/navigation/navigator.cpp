#include "sitenav/navigation/navigator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "sitenav/trajectory/local_interpolation.hpp"

namespace sitenav {

const char* toString(NavState s) {
  switch (s) {
    case NavState::Planning:
      return "planning";
    case NavState::Driving:
      return "driving";
    case NavState::Yielding:
      return "yielding";
    case NavState::Waiting:
      return "waiting";
    case NavState::Reached:
      return "reached";
    case NavState::Blocked:
      return "blocked";
    case NavState::Stopped:
      return "stopped";
  }
  return "unknown";
}

const char* toString(ReplanCause c) {
  switch (c) {
    case ReplanCause::Initial:
      return "initial";
    case ReplanCause::Blocked:
      return "blocked";
    case ReplanCause::ParkedMover:
      return "parked_mover";
    case ReplanCause::Crossing:
      return "crossing";
    case ReplanCause::Retry:
      return "retry";
    case ReplanCause::Reopened:
      return "reopened";
    case ReplanCause::Retreat:
      return "retreat";
    case ReplanCause::Resume:
      return "resume";
  }
  return "unknown";
}

namespace {
using Clock = std::chrono::steady_clock;

constexpr int kCrossingBoxIds = -1000000;  // ids of the lanes' crossing boxes count down
/// A box of the navigator's own crossing choice: the planner keeps off it, the site has none.
bool isCrossingBox(int id) { return id <= kCrossingBoxIds; }

MoverGuardConfig guardConfig(const NavigatorConfig& c) {
  MoverGuardConfig g;
  g.horizon_s = c.mover_horizon_s;
  g.margin_m = c.mover_margin_m;
  g.plan_tolerance_m = c.mover_plan_tolerance_m;
  g.default_max_speed = c.mover_default_max_speed;
  return g;
}
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Calls f(pose, segment, arc length in it) for the poses of the follower's remaining trajectory,
/// `spacing` apart, from its present progress on, at most `reach` metres; stops when f returns
/// true (and returns true).
template <class F>
bool forRemaining(const PathFollower& f, int segment, double remaining, double spacing,
                  double reach, F&& fn) {
  const auto& segs = f.trajectory().segments();
  double walked = 0.0;
  for (std::size_t i = static_cast<std::size_t>(std::max(0, segment)); i < segs.size(); ++i) {
    const double length = segs[i].curve.length();
    double s =
        i == static_cast<std::size_t>(segment) ? std::clamp(length - remaining, 0.0, length) : 0.0;
    for (;; s += spacing) {
      const double at = std::min(s, length);
      if (fn(segs[i].poseAt(at), static_cast<int>(i), at)) return true;
      walked += spacing;
      if (walked > reach || at >= length) break;
    }
    if (walked > reach) break;
  }
  return false;
}
}  // namespace

Navigator::Navigator(const GridMap& site, const VehicleParams& vehicle,
                     const PlannerConfig& planner, const TrajectoryConfig& trajectory,
                     const ControllerConfig& controller, const NavigatorConfig& config)
    : original_(site),
      map_(site),
      site_map_(site),
      vehicle_(vehicle),
      planner_config_(planner),
      trajectory_config_(trajectory),
      controller_(controller),
      config_(config),
      guard_(vehicle, controller, guardConfig(config)) {
  // Region growing, blocks and distance fields of the site as known at the start, once; every
  // change later redoes them only where it reaches.
  auto checker = std::make_shared<const FootprintChecker>(map_, vehicle_, config_.field_cap_m);
  site_checker_ = checker;
  route_.emplace(std::make_shared<const PlanningMap>(map_, vehicle_, planner_config_),
                 planner_config_, trajectory_config_, config_.route_clearance_m, checker);
}

const PlanResult& Navigator::setGoal(const Pose2& goal, const Pose2& pose, double t) {
  goal_ = goal;
  estimate_.pose = pose;  // until the first cycle's estimate
  follower_.reset();
  no_path_since_ = -1.0;
  tryPlan(pose, t, ReplanCause::Initial);
  return last_plan_;
}

void Navigator::applyChanges(const std::vector<MapChange>& changes, bool site) {
  if (changes.empty()) return;
  const auto t0 = Clock::now();
  std::vector<SiteBox> added;
  CellRect changed, site_changed;  // the cells that changed (for the planners; on the site)
  for (const MapChange& c : changes) {
    if (site) ++events_seen_;
    const bool crossing = isCrossingBox(c.id);
    if (c.add) {
      boxes_.emplace_back(c.id, c.box);
      changed.unite(applyBox(map_, original_, c.box, true));
      if (!crossing) site_changed.unite(applyBox(site_map_, original_, c.box, true));
      added.push_back(c.box);
      continue;
    }
    const auto it =
        std::find_if(boxes_.begin(), boxes_.end(), [&](const auto& b) { return b.first == c.id; });
    if (it == boxes_.end()) continue;
    const SiteBox gone = it->second;
    boxes_.erase(it);
    // Free again unless occupied in the original map or by another box still there.
    std::vector<SiteBox> kept, kept_on_site;
    for (const auto& [id, b] : boxes_) {
      kept.push_back(b);
      if (!isCrossingBox(id)) kept_on_site.push_back(b);
    }
    changed.unite(applyBox(map_, original_, gone, false, kept));
    if (!crossing) site_changed.unite(applyBox(site_map_, original_, gone, false, kept_on_site));
    reopened_ = true;
  }
  // Incremental re-preparation: region growing, blocks and the distance field only where the
  // change reaches.
  if (!changed.empty()) {
    // One checker for both planners, updated once.
    route_ = route_->withChanges(map_, changed);
  }
  // The follower keeps its clearance to the site, not to the navigator's crossing boxes.
  if (!site_changed.empty())
    site_checker_ = std::make_shared<const FootprintChecker>(
        site_checker_->withChanges(site_map_, site_changed));
  const double ms = msSince(t0);
  map_update_ms_ += ms;
  map_update_total_ms_ += ms;
  if ((state_ == NavState::Driving || state_ == NavState::Yielding) && follower_ &&
      routeBlocked(added)) {
    state_ = NavState::Planning;
    plan_cause_ = ReplanCause::Blocked;
  }
}

namespace {
constexpr double kParkedSpeed = 0.1;                     // [m/s] a mover slower than this stands
int parkedBoxId(int mover_id) { return -2 - mover_id; }  // apart from the site's boxes (>= 0)
constexpr double kParkedFor = 60.0;  // [s] a published plan that stands this long is parked
/// True when the published plan keeps its mover standing from t for at least `seconds`.
bool standsFor(const Mover& plan, double t, double seconds) {
  const MoverPath path(plan);
  for (double h = 0.0; h <= seconds; h += 1.0)
    if (!path.where(t + h).standing) return false;
  return true;
}
}  // namespace

std::vector<MoverState> Navigator::unparkMovers(const std::vector<MoverState>& movers) {
  std::vector<MapChange> gone;
  std::vector<MoverState> out;
  for (const MoverState& m : movers) {
    const auto it = std::find(parked_.begin(), parked_.end(), m.id);
    if (m.id < 0 || it == parked_.end()) {
      out.push_back(m);
    } else if (m.velocity.norm() >= kParkedSpeed) {
      gone.push_back(MapChange{parkedBoxId(m.id), SiteBox{}, false});
      parked_.erase(it);
      out.push_back(m);
    }
  }
  applyChanges(gone, false);
  return out;
}

bool Navigator::parkMovers(const std::vector<MoverState>& movers, const Estimate& estimate,
                           int mover_id, double t) {
  std::vector<MapChange> park;
  const OrientedBox machine = footprintBox(estimate.pose, vehicle_);
  for (const MoverState& m : movers) {
    // Only the one standing in the way: planning around it may open a way. One whose published
    // plan drives off soon is waited for instead.
    if (m.id < 0 || m.id != mover_id || m.velocity.norm() >= kParkedSpeed) continue;
    if (m.plan && guard_.planFollowed(m.id) && !standsFor(*m.plan, t, kParkedFor)) continue;
    // Grown by the margin the machine keeps from movers (the plan's clearance adds k sigma),
    // but not over the machine: it must be able to plan from where it stands.
    const double grow = std::clamp(distance(machine, m.box) - 0.2, 0.0, config_.mover_margin_m);
    const SiteBox box{m.box.centre.x(), m.box.centre.y(), m.box.yaw,
                      2.0 * (m.box.half_length + grow), 2.0 * (m.box.half_width + grow)};
    park.push_back(MapChange{parkedBoxId(m.id), box, true});
    parked_.push_back(m.id);
  }
  if (park.empty()) return false;
  applyChanges(park, false);
  // Whether or not the box blocks the route: the plan and its follower must know of it.
  state_ = NavState::Planning;
  plan_cause_ = ReplanCause::ParkedMover;
  return true;
}

void Navigator::chooseCrossings(double t) {
  std::vector<MapChange> changes;
  // A mover that left its plan: its lane's choice no longer tells anything; the others on the
  // lane are chosen for again.
  for (auto it = lanes_.begin(); it != lanes_.end();) {
    if (std::all_of(it->movers.begin(), it->movers.end(),
                    [&](int id) { return guard_.planFollowed(id); })) {
      ++it;
      continue;
    }
    for (const int id : it->movers)
      if (guard_.planFollowed(id))
        crossing_checked_.erase(std::remove(crossing_checked_.begin(), crossing_checked_.end(), id),
                                crossing_checked_.end());
    dropLaneBoxes(*it, changes);
    it = lanes_.erase(it);
  }
  // A new plan may cross lanes the last one did not.
  if (plans_.size() != crossing_plans_) {
    crossing_plans_ = plans_.size();
    crossing_skipped_.clear();
  }
  const auto listed = [](const std::vector<int>& ids, int id) {
    return std::find(ids.begin(), ids.end(), id) != ids.end();
  };
  for (const MoverState& m : movers_) {
    if (!config_.choose_crossings || !follower_ || !m.plan || m.id < 0 ||
        !guard_.planFollowed(m.id) || listed(crossing_checked_, m.id) ||
        listed(crossing_skipped_, m.id))
      continue;
    // Only a lane the plan crosses.
    if (!guard_.crossingOnLane(MachineOnPlan{}, m.id, crossingKeep() + 0.5 * vehicle_.width)) {
      crossing_skipped_.push_back(m.id);
      continue;
    }
    crossing_checked_.push_back(m.id);
    if (joinLane(m, t, changes)) continue;
    lanes_.push_back(newLane(m.id, *m.plan, t));
    openCrossing(lanes_.back(), changes);
  }
  if (changes.empty()) return;
  applyChanges(changes, false);
  if (state_ == NavState::Planning) plan_cause_ = ReplanCause::Crossing;
}

Navigator::LaneChoice Navigator::newLane(int mover, const Mover& plan, double t) const {
  LaneChoice lane;
  lane.mover = mover;
  lane.movers = {mover};
  lane.plan = plan;
  // The machine's crossing: the lane's width and what both keep apart (with the estimate's
  // uncertainty, as the guard keeps it), its own length, at the slower cruise speed (the route
  // may reverse), its start from a hold; a fifth spare. The plan through the crossing tells
  // better (checkExposure).
  const double cruise =
      std::min(controller_.cruise_speed_forward, controller_.cruise_speed_backward);
  lane.need_s =
      1.2 * ((plan.width + 2.0 * gapKeep() + vehicle_.length_front + vehicle_.length_rear) /
                 std::max(0.1, cruise) +
             4.0);
  lane.gaps = gapsOf(lane, t, estimate_.pose.position(), occupantsOf(plan));
  return lane;
}

namespace {
/// True when `inner`'s path (its vertices and points every `reach` metres between them) lies
/// within `reach` of `outer`'s polyline.
bool runsAlong(const Mover& inner, const Mover& outer, double reach) {
  const auto near = [&](const Vec2& p) {
    for (std::size_t i = 0; i + 1 < outer.path.size(); ++i) {
      const Vec2 a = outer.path[i], d = outer.path[i + 1] - a;
      const double u =
          d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((a + u * d - p).norm() <= reach) return true;
    }
    return outer.path.size() == 1 && (outer.path.front() - p).norm() <= reach;
  };
  if (inner.path.empty() || !(reach > 0.0)) return false;
  if (!near(inner.path.front())) return false;
  for (std::size_t i = 0; i + 1 < inner.path.size(); ++i) {
    const Vec2 a = inner.path[i], d = inner.path[i + 1] - a;
    const int steps = static_cast<int>(std::ceil(d.norm() / reach));
    for (int k = 1; k <= steps; ++k)
      if (!near(a + d * (static_cast<double>(k) / steps))) return false;
  }
  return true;
}
}  // namespace

bool Navigator::joinLane(const MoverState& m, double t, std::vector<MapChange>& changes) {
  for (LaneChoice& lane : lanes_) {
    const double reach = 0.5 * std::min(lane.plan.width, m.plan->width);
    const bool inside = runsAlong(*m.plan, lane.plan, reach);
    if (!inside && !runsAlong(lane.plan, *m.plan, reach)) continue;
    // Chosen again with the newcomer's passes (and on the longer path: its ends are where the
    // crossing must keep off), as a lane not tried yet.
    const bool longer = !inside && MoverPath(*m.plan).length() > lane.gaps.length;
    std::vector<int> members = lane.movers;
    members.push_back(m.id);
    dropLaneBoxes(lane, changes);
    lane = longer ? newLane(m.id, *m.plan, t) : newLane(lane.mover, lane.plan, t);
    lane.movers = std::move(members);
    openCrossing(lane, changes);
    return true;
  }
  return false;
}

std::vector<MoverPath> Navigator::occupantsOf(const Mover& lane) const {
  // Every mover on its plan whose path comes near the lane's (a pair on one lane, lanes that
  // cross): bounding boxes of the paths, grown by the rectangles and the clearance.
  const auto box = [](const Mover& m, double grow) {
    Vec2 lo = m.path.front(), hi = m.path.front();
    for (const Vec2& p : m.path) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double r = std::hypot(0.5 * m.length, 0.5 * m.width) + grow;
    return std::pair{Vec2(lo.array() - r), Vec2(hi.array() + r)};
  };
  const auto [lo, hi] = box(lane, crossingKeep() + vehicle_.width);
  std::vector<MoverPath> out;
  for (const MoverState& k : movers_) {
    if (!k.plan || k.id < 0 || !guard_.planFollowed(k.id)) continue;
    const auto [klo, khi] = box(*k.plan, 0.0);
    if ((klo.array() <= hi.array()).all() && (lo.array() <= khi.array()).all())
      out.emplace_back(*k.plan);
  }
  return out;
}

LaneGaps Navigator::gapsOf(const LaneChoice& lane, double t, const Vec2& machine,
                           const std::vector<MoverPath>& known) const {
  GapConfig gap;
  gap.clearance_m = gapKeep() + 0.5 * vehicle_.width + 0.5;
  gap.machine = machine;
  gap.machine_speed = controller_.cruise_speed_forward;
  gap.goal = goal_.position();
  gap.need_s = lane.need_s;
  LaneGaps gaps = laneGaps(MoverPath(lane.plan), t, gap, known);
  if (config_.crossing_room_m > 0.0 && site_checker_) {
    // Room beside the lane: the footprint just out of the corridor, square to it, either side.
    const double axle_off = 0.5 * lane.plan.width + crossingKeep() + vehicle_.length_rear;
    const double cap = config_.crossing_room_m + 1.0;
    markRoom(gaps, lane.plan, axle_off, config_.crossing_room_m,
             [&](const Pose2& p) { return site_checker_->clearance(p, cap); });
  }
  return gaps;
}

void Navigator::checkExposure(double t) {
  constexpr int kMaxRechecks = 2;
  std::vector<MapChange> changes;
  for (LaneChoice& lane : lanes_) {
    if (!lane.at || lane.rechecks >= kMaxRechecks) continue;
    MachineOnPlan start;
    const auto e = guard_.exposure(start, lane.mover, gapKeep());
    if (!e || 1.15 * *e <= lane.need_s) continue;
    // The plan crosses slower than the gaps were chosen for: choose again for what it needs.
    ++lane.rechecks;
    lane.need_s = 1.15 * *e;
    lane.gaps = gapsOf(lane, t, estimate_.pose.position(), occupantsOf(lane.plan));
    const double was = *lane.at;
    const double half = openingHalfWidth();
    const auto next = bestCrossing(lane.gaps, crossingEndMargin(), lane.tried, half);
    if (!next || std::abs(*next - was) <= half) continue;
    lane.at.reset();  // not tried: chosen for a shorter crossing
    openCrossing(lane, changes, next);
  }
  if (changes.empty()) return;
  applyChanges(changes, false);
  state_ = NavState::Planning;
  plan_cause_ = ReplanCause::Crossing;
}

double Navigator::crossingEndMargin() const {
  // Not right at a lane's end: the opening needs room beside the fence.
  return crossingKeep() + 1.0;
}

double Navigator::openingHalfWidth() const {
  // The machine square to the lane, what it keeps from the mover, room to steer, and the wider
  // route's clearance (the uncertainty rule's): a wide route passes the opening too.
  return 0.5 * vehicle_.width + crossingKeep() + std::max(0.0, config_.route_clearance_m) + 4.0;
}

double Navigator::crossingKeep() const {
  return config_.mover_margin_m + config_.mover_plan_tolerance_m;
}

double Navigator::gapKeep() const {
  return crossingKeep() +
         controller_.uncertainty_k * estimate_.footprintSigma(vehicle_.footprintRadius());
}

void Navigator::dropLaneBoxes(LaneChoice& lane, std::vector<MapChange>& changes) {
  for (const int id : lane.box_ids) changes.push_back(MapChange{id, SiteBox{}, false});
  lane.box_ids.clear();
}

namespace {
// Crossings tried per lane: then the route crosses where it does.
constexpr int kMaxCrossingTries = 4;
}  // namespace

void Navigator::openCrossing(LaneChoice& lane, std::vector<MapChange>& changes,
                             std::optional<double> choice) {
  dropLaneBoxes(lane, changes);
  if (lane.at) lane.tried.push_back(*lane.at);
  lane.at.reset();
  if (static_cast<int>(lane.tried.size()) >= kMaxCrossingTries) return;
  // The opening: the machine square to the lane with what both keep apart and room to steer,
  // clear of the lane's ends. The rest of the lane goes into the map as wide as the mover and
  // what the machine keeps from it, so that the route keeps off the lane but where it crosses.
  const double length = vehicle_.length_front + vehicle_.length_rear;
  const double half = openingHalfWidth();
  lane.at = choice ? choice : bestCrossing(lane.gaps, crossingEndMargin(), lane.tried, half);
  if (!lane.at) return;
  const double beyond = 0.5 * lane.plan.length + crossingKeep();
  const double width = lane.plan.width + 2.0 * crossingKeep();
  std::vector<SiteBox> boxes = laneStretch(lane.plan, -beyond, *lane.at - half, width);
  for (const SiteBox& b : laneStretch(lane.plan, *lane.at + half, lane.gaps.length + beyond, width))
    boxes.push_back(b);
  // A gate on both sides: the route crosses square, on a straight, at cruise speed.
  for (const SiteBox& b : crossingGate(lane.plan, *lane.at, half, 0.5 * width, 0.5 * length))
    boxes.push_back(b);
  // Nothing where the machine stands or where it goes: the plan starts and ends there, and the
  // follower keeps its clearance to the map.
  const OrientedBox here = footprintBox(estimate_.pose, vehicle_),
                    there = footprintBox(goal_, vehicle_);
  const double clear = crossingKeep() + 1.0;
  for (const SiteBox& b : boxes) {
    const OrientedBox ob = toOrientedBox(b);
    if (distance(ob, here) < clear || distance(ob, there) < clear) continue;
    const int id = kCrossingBoxIds - static_cast<int>(avoided_.size());
    changes.push_back(MapChange{id, b, true});
    lane.box_ids.push_back(id);
    avoided_.push_back(b);
  }
}

bool Navigator::narrowCrossing(const RoutePlan& route, ReplanCause cause) {
  // A route through the lanes' openings that keeps only the ordinary clearance where the route
  // before them kept the wide one (the uncertainty rule's): the follower may stop uncertain on it
  // (held-out corner 99012, correlated GNSS: the opening at the lane's end took the route past a
  // pile). The next opening of each lane that has one left; a lane's last opening is kept,
  // narrow or not (emptying the lane would leave the route no chosen crossing at all: no gate,
  // no gap timing).
  if (cause != ReplanCause::Crossing || !route.result || route.wide || !plan_wide_) return false;
  if (!moveCrossings([](const LaneChoice& lane) {
        return !lane.box_ids.empty() && static_cast<int>(lane.tried.size()) + 1 < kMaxCrossingTries;
      }))
    return false;
  state_ = NavState::Planning;
  plan_cause_ = ReplanCause::Crossing;
  return true;
}

void Navigator::nextCrossings(int mover) {
  moveCrossings([&](const LaneChoice& lane) {
    return (mover < 0 && !lane.box_ids.empty()) || lane.drives(mover);
  });
}

bool Navigator::moveCrossings(const std::function<bool(const LaneChoice&)>& which) {
  std::vector<MapChange> changes;
  for (LaneChoice& lane : lanes_)
    if (which(lane)) openCrossing(lane, changes);
  if (changes.empty()) return false;
  applyChanges(changes, false);  // a box went: a retry comes at once
  return true;
}

void Navigator::avoidCrossing(const NavigatorInput& in, const MachineOnPlan& machine) {
  const int mover = decision_.mover;
  const auto lane = std::find_if(lanes_.begin(), lanes_.end(),
                                 [&](const LaneChoice& l) { return l.drives(mover); });
  if (lane == lanes_.end() || !lane->at) return;
  // Two lane periods, at least a minute: a gap of a shuttling truck comes by then or never.
  const MoverPath path(lane->plan);
  const double window =
      std::clamp(4.0 * path.length() / std::max(0.1, lane->plan.speed), 60.0, 180.0);
  const auto go = guard_.firstGo(in.t, machine, in.t + window);
  if (go) return;
  nextCrossings(mover);
  state_ = NavState::Planning;
  plan_cause_ = ReplanCause::Crossing;
  decision_ = GuardDecision{};  // the plan is made standing; the guard looks at the new one
}

bool Navigator::routeBlocked(const std::vector<SiteBox>& added) {
  blocked_segment_ = -1;
  if (added.empty() || !follower_) return false;
  // Only where the map changed: poses whose footprint can reach an added box.
  const double r_fp = vehicle_.footprintRadius() + config_.blocked_clearance_m;
  std::vector<std::pair<Vec2, double>> zones;
  for (const SiteBox& b : added)
    zones.emplace_back(Vec2(b.x, b.y), 0.5 * std::hypot(b.length, b.width) + r_fp);
  const double need = config_.blocked_clearance_m;
  // Every blocked pose of the remaining plan: the last one tells where a detour may rejoin it.
  forRemaining(*follower_, follower_->segment(), remaining_, config_.monitor_spacing_m, 1e9,
               [&](const Pose2& p, int seg, double s) {
                 bool near = false;
                 for (const auto& [c, r] : zones) near = near || (p.position() - c).norm() <= r;
                 if (near && route_->ordinary().checker().clearanceAbove(p, need, 10.0) < need) {
                   blocked_segment_ = seg;
                   blocked_s_ = s;
                 }
                 return false;
               });
  return blocked_segment_ >= 0;
}

std::vector<Trajectory> Navigator::rejoinTails() const {
  if (!(config_.rejoin_after_m > 0.0) || blocked_segment_ < 0 || !follower_) return {};
  const auto& segs = follower_->trajectory().segments();
  const auto b = static_cast<std::size_t>(blocked_segment_);
  const double length = segs[b].curve.length();
  // Past the blocked part within its segment, a few candidates kRoom apart (a tail too short to
  // drive is none), then the next segment (the stop at the segment's end is a pose the old plan
  // reaches): the rejoin pose is a goal, and the lattice cannot reach every pose on a road.
  constexpr double kMinTail = 5.0, kStep = 10.0;  // [m]
  constexpr int kCandidates = 3;
  std::vector<Trajectory> out;
  const auto rest = [&](std::vector<TrajectorySegment> tail) {
    tail.insert(tail.end(), segs.begin() + static_cast<std::ptrdiff_t>(b) + 1, segs.end());
    return Trajectory(std::move(tail));
  };
  for (int k = 0; k < kCandidates; ++k) {
    const double s = blocked_s_ + config_.rejoin_after_m + k * kStep;
    if (s >= length - kMinTail) break;
    out.push_back(rest({segs[b].tailFrom(s)}));
  }
  if (out.size() < static_cast<std::size_t>(kCandidates) && b + 1 < segs.size())
    out.push_back(rest({}));
  return out;
}

std::optional<PlanResult> Navigator::rejoin(const Planner& planner, const Pose2& pose,
                                            const std::vector<Trajectory>& tails) const {
  // The lattice alone tries each rejoin pose (quick; the next pose when one is a lattice dead
  // end). The slower strategies are left to the plan to the goal, which needs no rejoin pose.
  QueryOptions quick;
  quick.strategies = {StrategyKind::Lattice};
  for (const Trajectory& tail : tails) {
    // What the change may have blocked further on too: the tail verified on the map as known
    // now, with this planner's clearance (an old plan of the ordinary route is no wide one).
    if (!planner.verify(tail).clearanceOk()) continue;
    PlanResult part = planner.plan(pose, tail.segments().front().poseAt(0.0), quick);
    if (part && !part.trajectory.empty()) {
      std::vector<TrajectorySegment> segs = part.trajectory.segments();
      segs.insert(segs.end(), tail.segments().begin(), tail.segments().end());
      part.trajectory = Trajectory(std::move(segs));
      return part;
    }
  }
  return std::nullopt;
}

double Navigator::yieldLimit(int mover) const {
  return guard_.planFollowed(mover) ? config_.known_plan_wait_s : config_.blocked_after_s;
}

MachineOnPlan Navigator::machineOnPlan(const NavigatorInput& in) const {
  MachineOnPlan m;
  m.segment = follower_->segment();
  const auto& seg = follower_->trajectory().segments()[static_cast<std::size_t>(m.segment)];
  m.s = std::clamp(seg.curve.length() - remaining_, 0.0, seg.curve.length());
  m.speed = in.measured_speed;
  // The footprint the machine may really occupy: k sigma_fp, as the follower's uncertainty rule
  // (ControllerConfig::uncertainty_k; sigma_fp = sigma_pos + r sigma_yaw).
  m.sigma_m = controller_.uncertainty_k * estimate_.footprintSigma(vehicle_.footprintRadius());
  m.position = estimate_.pose.position();
  m.yaw = estimate_.pose.yaw;
  m.backing_off = retreating_;
  return m;
}

void Navigator::lookAtMovers(const NavigatorInput& in) {
  if (!guard_.samples(follower_->trajectory()))
    guard_.setPlan(follower_->trajectory(), follower_->speedProfile(), site_checker_.get());
  const MachineOnPlan machine = machineOnPlan(in);
  // (Standing at the start of the plan after a retreat is holding too.)
  const bool holding = state_ == NavState::Yielding || resumed_;
  decision_ = guard_.decide(in.t, machine, holding);
  if (decision_.drives()) resumed_ = false;
  const bool standing = standsStill(in);
  if (!decision_.drives()) {
    if (!holding) {
      YieldRecord rec;
      rec.t_start = in.t;
      rec.mover = decision_.mover;
      rec.reason = guard_.classify(in.t, machine, decision_);
      yields_.push_back(rec);
    }
    yields_.back().t_end = in.t;
    if (standing && !yields_.back().hold_pose) {
      yields_.back().hold_pose = estimate_.pose;
      // Standing at the hold: when the published plans leave no gap for this crossing, cross
      // elsewhere.
      if (config_.choose_crossings && guard_.planFollowed(decision_.mover))
        avoidCrossing(in, machine);
    }
  } else if (holding && !yields_.empty()) {
    yields_.back().t_end = in.t;
  }
}

bool Navigator::tryPlan(const Pose2& pose, double t, ReplanCause cause) {
  // No replan storms: at most max_replans_per_min in any 60 s.
  replan_times_.erase(std::remove_if(replan_times_.begin(), replan_times_.end(),
                                     [&](double x) { return x <= t - 60.0; }),
                      replan_times_.end());
  if (cause != ReplanCause::Initial && config_.max_replans_per_min > 0 &&
      static_cast<int>(replan_times_.size()) >= config_.max_replans_per_min) {
    state_ = NavState::Waiting;
    next_retry_ = replan_times_.front() + 60.0;
    if (no_path_since_ < 0.0) no_path_since_ = t;
    return false;
  }
  replan_times_.push_back(t);
  const auto t0 = Clock::now();
  last_plan_ = PlanResult{};
  // The wide route first (the clearance the uncertainty rule will need), then the ordinary one;
  // with each, around a change, first a detour back onto the old plan past it, the rest of the
  // old plan kept, else a plan to the goal.
  const bool narrowed = cause == ReplanCause::Blocked || cause == ReplanCause::ParkedMover;
  const std::vector<Trajectory> tails = narrowed ? rejoinTails() : std::vector<Trajectory>{};
  RouteOptions options;
  // An obstacle that appeared cannot open a wide route the last plan could not have: after an
  // ordinary plan, a blocked route is replanned with the ordinary planner only.
  options.wide = plan_wide_ || !narrowed;
  // The wide route is a preference: on a replan, not found within its budget, the ordinary
  // route is taken. (A crossing is chosen standing, before the machine drives on: the whole
  // budget.)
  if (cause != ReplanCause::Initial && cause != ReplanCause::Crossing)
    options.wide_budget_s = config_.wide_replan_budget_s;
  if (!tails.empty()) options.before = [&](const Planner& p) { return rejoin(p, pose, tails); };
  RoutePlan route = route_->plan(pose, goal_, options);
  if (narrowCrossing(route, cause)) return false;
  plan_wide_ = route.wide;
  last_plan_ = std::move(route.result);
  const bool rejoined = route.from_before;
  blocked_segment_ = -1;  // used up
  ReplanRecord rec;
  rec.t = t;
  rec.cause = cause;
  rec.planning_time_ms = map_update_ms_ + msSince(t0);
  rec.ok = static_cast<bool>(last_plan_);
  rec.rejoined = rejoined;
  map_update_ms_ = 0.0;
  replans_.push_back(rec);
  reopened_ = false;
  if (!last_plan_) {
    state_ = NavState::Waiting;
    if (no_path_since_ < 0.0) no_path_since_ = t;
    next_retry_ = t + config_.replan_retry_s;
    // No way through the lanes' openings: the next crossings (then none).
    nextCrossings(-1);
    return false;
  }
  follow(last_plan_.trajectory);
  retreating_ = false;  // a plan to the goal (a change or a crossing may come while backing off)
  // (After the plan is taken: a crossing chosen again for it plans through that one.)
  if (!lanes_.empty()) checkExposure(t);
  no_path_since_ = -1.0;
  return true;
}

void Navigator::follow(const Trajectory& trajectory) {
  if (follower_) {
    corrections_ += follower_->corrections();
    uncertain_wait_s_ += follower_->uncertainWaitTime();
  }
  follower_ = std::make_unique<PathFollower>(trajectory, vehicle_, controller_, site_checker_);
  guard_.setPlan(follower_->trajectory(), follower_->speedProfile(), site_checker_.get());
  plans_.push_back(trajectory);
  remaining_ = trajectory.empty() ? 0.0 : trajectory.segments().front().curve.length();
  state_ = NavState::Driving;
}

void Navigator::recordDriven(const Command& c) {
  // The plan's pose where the follower is (the estimate may jump; the plan was verified).
  constexpr double kStep = 0.5;  // [m]
  if (retreating_ || !follower_ || follower_->trajectory().empty()) return;
  const DrivenPose here = planPose(c.segment, c.remaining);
  if (!driven_.empty() && (here.pose.position() - driven_.back().pose.position()).norm() < kStep &&
      driven_.back().gear == here.gear)
    return;
  driven_.push_back(here);
  // Past where the last retreat began (its length and a little more along the way): the hold it
  // interrupted is over.
  if (retreat_yield_since_ && (resumed_m_ += kStep) > retreat_m_ + 2.0)
    retreat_yield_since_.reset();
  const auto keep = static_cast<std::size_t>(config_.retreat_max_m / kStep) + 4;
  if (driven_.size() > 2 * keep)
    driven_.erase(driven_.begin(), driven_.end() - static_cast<std::ptrdiff_t>(keep));
}

Navigator::DrivenPose Navigator::planPose(int segment, double remaining) const {
  const auto& seg = follower_->trajectory().segments()[static_cast<std::size_t>(segment)];
  const double length = seg.curve.length();
  return DrivenPose{seg.poseAt(std::clamp(length - remaining, 0.0, length)), seg.direction};
}

bool Navigator::standsStill(const NavigatorInput& in) const {
  return std::abs(in.measured_speed) < std::max(controller_.standstill_speed, 0.02);
}

double Navigator::standingNeed() const {
  return guard_.config().margin_m + guard_.config().resume_margin_m +
         controller_.uncertainty_k * estimate_.footprintSigma(vehicle_.footprintRadius());
}

std::optional<Trajectory> Navigator::wayBack(std::size_t to) const {
  // One segment in the other gear through the plan's poses from the machine back to `to`
  // (about 2 m apart), verified on the site as known now.
  constexpr double kSpacing = 2.0;  // [m]
  PathSegment back{opposite(driven_.back().gear), {driven_.back().pose}};
  for (std::size_t i = driven_.size() - 1; i-- > to;) {
    const bool last = i == to;
    if (last || (driven_[i].pose.position() - back.waypoints.back().position()).norm() >= kSpacing)
      back.waypoints.push_back(driven_[i].pose);
  }
  try {
    Trajectory way({interpolateSegment(back)});
    if (route_->ordinary().verify(way).clearanceOk()) return way;
  } catch (const std::invalid_argument&) {
  }
  return std::nullopt;
}

bool Navigator::retreat(double t) {
  // Back the way driven, in the other gear, as far as the machine drove in this one: the first
  // pose (from the machine on) a stop at is outside every corridor with the margins of a resumed
  // drive and a spare; the guard looks at the way back as at any plan.
  constexpr int kTries = 3;
  constexpr double kSpare = 1.0;  // [m] beyond the margins: a corridor that grows a little
  if (driven_.size() < 2) return false;
  // From where the machine is on its plan: the last pose recorded may lie up to half a metre
  // behind it, which the follower would creep to.
  const DrivenPose now = planPose(follower_->segment(), remaining_);
  if (now.gear == driven_.back().gear &&
      (now.pose.position() - driven_.back().pose.position()).norm() > 0.05)
    driven_.push_back(now);
  const double need = standingNeed() + kSpare;
  const Gear gear = driven_.back().gear;
  // Never into another corridor on the way: the room may only grow (less a little noise).
  const double here = guard_.standingRoom(driven_.back().pose, t);
  double back = 0.0;
  int tries = 0;
  for (std::size_t i = driven_.size() - 1; i-- > 0 && tries < kTries;) {
    back += (driven_[i + 1].pose.position() - driven_[i].pose.position()).norm();
    if (back > config_.retreat_max_m || driven_[i].gear != gear) break;
    const double room = guard_.standingRoom(driven_[i].pose, t);
    if (room < here - 0.1) break;
    if (!(room > need)) continue;
    ++tries;
    const auto t0 = Clock::now();
    const std::optional<Trajectory> way = wayBack(i);
    ReplanRecord rec;
    rec.t = t;
    rec.cause = ReplanCause::Retreat;
    rec.planning_time_ms = msSince(t0);
    rec.ok = way.has_value();
    replans_.push_back(rec);
    if (!way) continue;
    follow(*way);
    driven_.resize(i + 1);  // the way back is driven again: what lies behind it is behind
    retreat_m_ = back;
    resumed_m_ = 0.0;
    if (!retreat_yield_since_) retreat_yield_since_ = yield_since_;
    retreating_ = true;
    mover_check_t_ = -1e9;  // the guard looks at the retreat at once
    decision_ = GuardDecision{};
    return true;
  }
  return false;
}

Command Navigator::brake() const {
  Command c;
  c.speed = 0.0;
  c.steering = last_steering_;
  c.gear = last_gear_;
  c.status = FollowerStatus::Settling;
  c.segment = follower_ ? follower_->segment() : 0;
  return c;
}

void Navigator::trackWhileYielding(const Estimate& estimate) {
  if (state_ != NavState::Yielding || !follower_ || follower_->trajectory().empty()) return;
  // The follower is not stepped while the navigator brakes: the machine's progress along the
  // segment (what the mover look predicts from) comes from the estimate meanwhile.
  const auto& seg =
      follower_->trajectory().segments()[static_cast<std::size_t>(follower_->segment())];
  const double length = seg.curve.length();
  const double u0 = seg.curve.paramAtArcLength(std::clamp(length - remaining_, 0.0, length));
  const double s =
      seg.curve.arcLengthAt(seg.curve.closestPointNear(estimate.pose.position(), u0, 5.0).u);
  remaining_ = std::min(remaining_, std::max(0.0, length - s));
}

bool Navigator::yieldToMovers(const NavigatorInput& in, double dt) {
  if (state_ == NavState::Driving || state_ == NavState::Yielding) {
    if (in.t - mover_check_t_ >= guard_.config().look_period_s - 1e-9) {
      mover_check_t_ = in.t;
      lookAtMovers(in);
    }
  }
  // (A look may have given up the crossing: then the machine brakes and plans.)
  if (state_ != NavState::Driving && state_ != NavState::Yielding) return false;
  if (decision_.drives()) {
    state_ = NavState::Driving;
    return false;
  }
  // Held where a mover's corridor came to reach (no hold is left here, for a second): back off
  // (planned standing; the measured speed of a machine that stands is noisy).
  const bool standing = standsStill(in);
  // So also in a published plan's corridor: the machine that fell behind the guard's prediction
  // there and was stopped by its emergency choice stood until a truck came (held-out pair 100429,
  // white 1 m GNSS: a contact at 119 s).
  const bool cornered = decision_.action == GuardAction::Hold && !decision_.can_hold &&
                        !(guard_.standingRoom(estimate_.pose, in.t) > guard_.config().margin_m);
  if (!cornered) cornered_since_.reset();
  if (cornered && !cornered_since_) cornered_since_ = in.t;
  constexpr double kCornered = 1.0;  // [s]
  if (cornered && standing && !retreating_ && config_.retreat_max_m > 0.0 &&
      in.t - *cornered_since_ >= kCornered && retreat(in.t))
    return true;
  if (state_ != NavState::Yielding) yield_since_ = retreat_yield_since_.value_or(in.t);
  state_ = NavState::Yielding;
  wait_s_ += dt;
  // A mover that stands in the way is taken into the map and planned around; one that leaves no
  // gap that long blocks like a closed passage (naming it).
  const YieldRecord& rec = yields_.back();
  if (config_.parked_mover_after_s > 0.0 && in.t - yield_since_ >= config_.parked_mover_after_s &&
      rec.reason == YieldReason::InWay && parkMovers(movers_, estimate_, rec.mover, in.t)) {
    decision_ = GuardDecision{};
  } else if (in.t - yield_since_ >= yieldLimit(rec.mover)) {
    state_ = NavState::Blocked;
    blocked_mover_ = rec.mover;
    blocked_wait_s_ = in.t - yield_since_;
  }
  return true;
}

void Navigator::standStep(const NavigatorInput& in, bool standing, double dt) {
  if (state_ == NavState::Planning) {
    // Brake to a stop, then plan from where the machine stands (it stops before any gear change).
    if (standing) tryPlan(estimate_.pose, in.t, plan_cause_);
    return;
  }
  // Waiting for a plan.
  wait_s_ += dt;
  if (no_path_since_ >= 0.0 && in.t - no_path_since_ >= config_.blocked_after_s) {
    state_ = NavState::Blocked;
  } else if (standing && (in.t >= next_retry_ || reopened_)) {
    tryPlan(estimate_.pose, in.t, reopened_ ? ReplanCause::Reopened : ReplanCause::Retry);
  }
}

Command Navigator::driveStep(const NavigatorInput& in) {
  // The follower's own holds (settling, waiting for the uncertainty at a segment's start) only
  // where the machine may stand.
  if (guard_.tracks() > 0) {
    const double room = guard_.standingRoom(estimate_.pose, in.t);
    follower_->allowWaits(room > guard_.config().margin_m +
                                     controller_.uncertainty_k *
                                         estimate_.footprintSigma(vehicle_.footprintRadius()));
    // In a lane proper: the footprint reaches a mover's corridor without the guard's margin.
    follower_->setInMoverLane(!(room > 0.0), decision_.action == GuardAction::EmergencyGo);
  } else {
    follower_->allowWaits(true);
    follower_->setInMoverLane(false);
  }
  Command c = follower_->step(estimate_, in.measured_speed, in.dt);
  remaining_ = c.remaining;
  recordDriven(c);
  last_steering_ = c.steering;
  last_gear_ = c.gear;
  if (isFinal(c.status) && retreating_) {
    // Backed off: the plan to the goal again, from where the machine stands.
    retreating_ = false;
    state_ = NavState::Planning;
    plan_cause_ = ReplanCause::Resume;
    resumed_ = true;
  } else if (isFinal(c.status)) {
    state_ = c.status == FollowerStatus::Reached ? NavState::Reached : NavState::Stopped;
  }
  return c;
}

Estimate Navigator::carriedOn(const NavigatorInput& in) {
  const Estimate& e = in.estimate;
  const Vec2 reported = e.pose.position();
  if (!config_.dead_reckon_held_fix || !(e.fix_age_s > 0.0) || !held_fix_ ||
      reported != held_fix_->reported) {
    held_fix_ = HeldFix{reported, e.positionSigma(), Vec2::Zero(), 0.0};  // the localizer's own
    return e;
  }
  // The localizer still reports the position of its last fix: the machine drove on since, by the
  // measured speed (signed: reversing moves it backward) along the reported heading.
  HeldFix& h = *held_fix_;
  const double step = in.measured_speed * std::max(0.0, in.dt);
  h.driven += step * Vec2(std::cos(e.pose.yaw), std::sin(e.pose.yaw));
  h.path += std::abs(step);
  Estimate out = e;
  if (h.path == 0.0) return out;
  out.pose.x += h.driven.x();
  out.pose.y += h.driven.y();
  const double sigma = h.sigma + config_.dead_reckon_drift * h.path;
  if (sigma < e.positionSigma())
    out.covariance.topLeftCorner<2, 2>() = sigma * sigma * Eigen::Matrix2d::Identity();
  return out;
}

NavigatorOutput Navigator::step(const NavigatorInput& in) {
  NavigatorOutput out;
  if (isFinal(state_)) {
    out.command = brake();
    if (follower_) out.command.status = follower_->status();
    out.state = state_;
    return out;
  }
  estimate_ = carriedOn(in);
  applyChanges(in.changes);
  movers_ = unparkMovers(in.movers);
  const bool standing = standsStill(in);
  const double dt = std::max(0.0, in.dt);
  trackWhileYielding(estimate_);
  guard_.observe(in.t, in.movers);  // parked ones too: they may start at any moment
  chooseCrossings(in.t);
  if (yieldToMovers(in, dt)) {
    out.command = brake();
  } else if (state_ == NavState::Planning || state_ == NavState::Waiting) {
    out.command = brake();
    standStep(in, standing, dt);
  } else {
    out.command = driveStep(in);
  }
  out.state = state_;
  return out;
}

}  // namespace sitenav
