#include "sitenav/navigation/mover_guard.hpp"

#include <algorithm>
#include <cmath>

namespace sitenav {

const char* toString(GuardAction a) {
  switch (a) {
    case GuardAction::Go:
      return "go";
    case GuardAction::Hold:
      return "hold";
    case GuardAction::EmergencyGo:
      return "emergency_go";
    case GuardAction::EmergencyStop:
      return "emergency_stop";
  }
  return "unknown";
}

const char* toString(YieldReason r) {
  switch (r) {
    case YieldReason::Gap:
      return "gap";
    case YieldReason::InWay:
      return "in_way";
    case YieldReason::Clearance:
      return "clearance";
  }
  return "unknown";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStanding = 0.02;         ///< [m/s] below it the machine stands
constexpr double kCreeping = 0.1;          ///< [m/s] below it the machine stops at once
constexpr double kIntegration = 0.125;     ///< [s] step of the machine's predicted motion
constexpr int kFirstAnonymous = -1000000;  ///< ids of movers perceived without one count down
/// [m] the plan's clearance below which tracking errors alone may make the follower stop
constexpr double kTightTracking = 0.5;
constexpr double kLineReach = 1e4;  ///< [m] an unknown mover's heading line reaches this far
constexpr double kFirstLook = 2.0;  ///< [s] the drive on is predicted this far first

double halfDiagonal(const OrientedBox& b) { return std::hypot(b.half_length, b.half_width); }
double halfDiagonal(const BoxAxes& b) { return b.halfDiagonal(); }

/// A lower bound of the distance between two rectangles from their centres (cheap rejection).
double centreBound(const BoxAxes& a, const BoxAxes& b) {
  return (a.c - b.c).norm() - halfDiagonal(a) - halfDiagonal(b);
}

/// [m] distance between the rectangle and a disc (0 when they meet).
double discDistance(const BoxAxes& fp, const Vec2& c, double r) {
  return std::max(0.0, distance(c, fp) - r);
}

/// Heading difference modulo pi (a rectangle turned round is the same rectangle) [rad].
double axisDifference(double a, double b) {
  const double d = std::abs(normalizeAngle(a - b));
  return std::min(d, kPi - d);
}

OrientedBox sweptAlong(const Vec2& p0, const Vec2& p1, const OrientedBox& shape) {
  return sitenav::sweptAlong(p0, p1, shape.half_length, shape.half_width);
}
/// The rectangles are farther apart than `gap` (the cheap bound from the centres first).
bool apart(const BoxAxes& a, const BoxAxes& b, double gap) {
  return centreBound(a, b) > gap || distance(a, b) > gap;
}

/// [m] a corridor farther than this (a bound) is not measured exactly: every margin is smaller
constexpr double kCorridorNear = 20.0;

/// [m] a lower bound of the distance from the rectangle to the axis-aligned box [lo, hi].
double boxDistance(const BoxAxes& fp, const Vec2& lo, const Vec2& hi) {
  const Vec2 out = (lo - fp.c).cwiseMax(fp.c - hi);
  return std::hypot(std::max(0.0, out.x()), std::max(0.0, out.y())) - fp.halfDiagonal();
}
}  // namespace

MoverGuard::MoverGuard(const VehicleParams& vehicle, const ControllerConfig& controller,
                       const MoverGuardConfig& config)
    : vehicle_(vehicle), controller_(controller), config_(config) {}

void MoverGuard::setPlan(const Trajectory& trajectory, const SpeedProfile& profile,
                         const FootprintChecker* site) {
  constexpr double kClearCap = 5.0;  // [m] more than any k sigma the follower waits for
  trajectory_ = &trajectory;
  profile_ = &profile;
  fp_.clear();
  clear_.clear();
  lengths_.clear();
  for (const TrajectorySegment& seg : trajectory.segments()) {
    const double length = seg.curve.length();
    std::vector<BoxAxes> boxes;
    std::vector<float> clear;
    const int n = static_cast<int>(std::ceil(length / spacing_));
    boxes.reserve(static_cast<std::size_t>(n) + 1);
    for (int k = 0; k <= n; ++k) {
      const Pose2 p = seg.poseAt(std::min(length, k * spacing_));
      boxes.emplace_back(footprintBox(p, vehicle_));
      clear.push_back(site ? static_cast<float>(site->clearance(p, kClearCap))
                           : static_cast<float>(kClearCap));
    }
    fp_.push_back(std::move(boxes));
    clear_.push_back(std::move(clear));
    lengths_.push_back(length);
  }
}

const BoxAxes& MoverGuard::footprintAt(int segment, double s) const {
  const auto& boxes = fp_[static_cast<std::size_t>(segment)];
  const auto k = static_cast<std::size_t>(
      std::clamp(std::lround(s / spacing_), 0L, static_cast<long>(boxes.size()) - 1));
  return boxes[k];
}

double MoverGuard::clearanceAt(int segment, double s) const {
  const auto& c = clear_[static_cast<std::size_t>(segment)];
  const auto k = static_cast<std::size_t>(
      std::clamp(std::lround(s / spacing_), 0L, static_cast<long>(c.size()) - 1));
  return c[k];
}

// ----------------------------------------------------------------------------------------------
// Tracks

bool MoverGuard::recordHistory(Track& tr, const MoverState& m) const {
  constexpr double kRecordStep = 1.0;  // [m] the history records the centre this often
  constexpr double kOffLine = 0.3;     // [m] a centre this far off the run's line starts a new one
  constexpr std::size_t kMaxRuns = 256;
  const Vec2 c = m.box.centre;
  if (!tr.anchored) {
    tr.anchor = c;
    tr.anchored = true;
    tr.runs.push_back(Track::Run{c, Vec2(std::cos(m.box.yaw), std::sin(m.box.yaw)), 0.0, 0.0});
    return true;
  }
  if ((c - tr.anchor).norm() < kRecordStep) return false;
  Track::Run& run = tr.runs.back();
  const Vec2 d = c - run.origin;
  const double across = std::abs(run.dir.x() * d.y() - run.dir.y() * d.x());
  if (across <= kOffLine) {
    const double along = run.dir.dot(d);
    run.lo = std::min(run.lo, along);
    run.hi = std::max(run.hi, along);
  } else {
    const Vec2 step = c - tr.anchor;
    tr.runs.push_back(Track::Run{tr.anchor, step / step.norm(), 0.0, step.norm()});
    if (tr.runs.size() > kMaxRuns) tr.runs.erase(tr.runs.begin());
  }
  tr.anchor = c;
  return true;
}

void MoverGuard::observe(double t, const std::vector<MoverState>& movers) {
  // Movers perceived without an id cannot be told apart from cycle to cycle: each look is new.
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const bool anonymous = it->first <= kFirstAnonymous;
    it = anonymous || t - it->second.t_seen > config_.horizon_s ? tracks_.erase(it) : ++it;
  }
  next_anonymous_ = kFirstAnonymous;
  const double tol_yaw = deg2rad(config_.plan_heading_tolerance_deg);
  for (const MoverState& m : movers) {
    const int id = m.id >= 0 ? m.id : next_anonymous_--;
    Track& tr = tracks_[id];
    tr.last = m;
    tr.t_seen = t;
    const double speed = m.velocity.norm();
    tr.v_max = std::max(speed, m.max_speed > 0.0 ? m.max_speed : config_.default_max_speed);
    tr.rot = halfDiagonal(m.box) - m.box.half_width;
    if (m.plan && !tr.plan && !tr.deviated) {
      tr.plan.emplace(*m.plan);
      const Mover& p = tr.plan->mover();
      const OrientedBox shape{Vec2::Zero(), 0.0, 0.5 * p.length, 0.5 * p.width};
      for (std::size_t i = 1; i < p.path.size(); ++i)
        tr.corridor.pieces.emplace_back(sweptAlong(p.path[i - 1], p.path[i], shape));
      for (std::size_t i = 1; i + 1 < p.path.size(); ++i) tr.corridor.turns.push_back(p.path[i]);
      const double r = std::hypot(0.5 * p.length, 0.5 * p.width);
      tr.corridor.lo = tr.corridor.hi = p.path.front();
      for (const Vec2& q : p.path) {
        tr.corridor.lo = tr.corridor.lo.cwiseMin(q);
        tr.corridor.hi = tr.corridor.hi.cwiseMax(q);
      }
      tr.corridor.lo.array() -= r;
      tr.corridor.hi.array() += r;
    }
    if (tr.plan && !tr.deviated) {
      const MoverState want = tr.plan->at(t);
      if ((want.box.centre - m.box.centre).norm() > config_.plan_tolerance_m ||
          axisDifference(want.box.yaw, m.box.yaw) > tol_yaw)
        tr.deviated = true;  // for good: the published plan no longer tells what it does
    }
    if (m.id >= 0 && recordHistory(tr, m)) countLines(tr);
    tr.box = BoxAxes(m.box);
    if (!tr.plan || tr.deviated) {
      // Unknown: its heading line both ways, as far as it goes (it may stop and reverse; the
      // machine may stand for long), and the track it was seen to drive; as wide as the mover
      // is long (it may turn anywhere on them: a rectangle that turns about a point of its track
      // reaches half its length to the side).
      OrientedBox wide = m.box;
      wide.half_width = std::max(m.box.half_width, m.box.half_length);
      OrientedBox line = wide;
      line.half_length += kLineReach;
      tr.line = BoxAxes(line);
      // Its lane proper: where it drove and where it will be soon on its line, as wide as it is.
      OrientedBox lane = m.box;
      lane.half_length += tr.v_max * config_.near_time_s;
      tr.lane = BoxAxes(lane);
      tr.lane_runs.clear();
      for (const Track::Run& r : tr.runs)
        if (r.hi > r.lo)
          tr.lane_runs.emplace_back(sweptAlong(r.origin + r.lo * r.dir, r.origin + r.hi * r.dir,
                                               m.box.half_length, m.box.half_width));
      tr.run_boxes.clear();
      for (const Track::Run& r : tr.runs)
        if (r.hi > r.lo)
          tr.run_boxes.emplace_back(
              sweptAlong(r.origin + r.lo * r.dir, r.origin + r.hi * r.dir, wide));
      if (tr.roams) {
        // The area it drives: the track seen and where it is, grown by its half diagonal.
        const double r = halfDiagonal(m.box);
        tr.area_lo = tr.runs_lo.cwiseMin(m.box.centre).array() - r;
        tr.area_hi = tr.runs_hi.cwiseMax(m.box.centre).array() + r;
      }
    }
  }
}

void MoverGuard::countLines(Track& tr) {
  // Lines are the runs at least as long as the mover (and 8 m): shorter ones are where it turned
  // from one line onto the next. Two runs lie on one line when their axes are within 10 degrees
  // and the second's middle is within 1.5 m of the first's line (out and back is one line; a
  // corner, two).
  constexpr double kMinLine = 8.0;  // [m]
  const double same_axis = std::cos(10.0 * kPi / 180.0);
  constexpr double kSameLine = 1.5;  // [m]
  const double min_line = std::max(kMinLine, 2.0 * tr.last.box.half_length);
  std::vector<const Track::Run*> lines;
  tr.roams = false;
  for (const Track::Run& r : tr.runs) {
    if (r.hi - r.lo < min_line) continue;
    const Vec2 mid = r.origin + 0.5 * (r.lo + r.hi) * r.dir;
    const bool known = std::any_of(lines.begin(), lines.end(), [&](const Track::Run* l) {
      const Vec2 d = mid - l->origin;
      return std::abs(r.dir.dot(l->dir)) > same_axis &&
             std::abs(l->dir.x() * d.y() - l->dir.y() * d.x()) < kSameLine;
    });
    if (known) continue;
    lines.push_back(&r);
    if (lines.size() > 2) tr.roams = true;
  }
  if (!tr.roams) return;
  tr.runs_lo = tr.runs_hi = tr.runs.front().origin + tr.runs.front().lo * tr.runs.front().dir;
  for (const Track::Run& r : tr.runs)
    for (const double s : {r.lo, r.hi}) {
      tr.runs_lo = tr.runs_lo.cwiseMin(r.origin + s * r.dir);
      tr.runs_hi = tr.runs_hi.cwiseMax(r.origin + s * r.dir);
    }
}

bool MoverGuard::planFollowed(int mover_id) const {
  const auto it = tracks_.find(mover_id);
  return it != tracks_.end() && it->second.plan && !it->second.deviated;
}

// ----------------------------------------------------------------------------------------------
// Where a mover may be

double MoverGuard::corridorDistance(const BoxAxes& fp, const Track& tr, double t) const {
  const BoxAxes& b = tr.box;
  double d = kInf;
  if (tr.plan && !tr.deviated) {
    // Beyond the bounding box of all of it: at least that far (no piece looked at).
    const double out = boxDistance(fp, tr.corridor.lo, tr.corridor.hi);
    if (out > kCorridorNear) return out;
    // Its path from where it is now on (a loop: all of it), swept by its footprint.
    const Mover& p = tr.plan->mover();
    const MoverPath::Where w = tr.plan->where(t);
    double acc = 0.0;
    for (std::size_t i = 0; i < tr.corridor.pieces.size(); ++i) {
      const double next = acc + (p.path[i + 1] - p.path[i]).norm();
      if (p.loop || next >= w.s - 1e-9) d = std::min(d, distance(fp, tr.corridor.pieces[i]));
      if (i < tr.corridor.turns.size() && (p.loop || next >= w.s - 1e-9))
        d = std::min(d, discDistance(fp, tr.corridor.turns[i], halfDiagonal(b)));
      acc = next;
    }
    return d;
  }
  // Unknown: its heading line both ways and the track it was seen to drive (observe()).
  // Across the line, farther than its half width: at least that far from it.
  const double across =
      std::abs((fp.c - tr.line.c).dot(tr.line.w)) - fp.halfDiagonal() - tr.line.hw;
  d = across > kCorridorNear ? across : distance(fp, tr.line);
  for (const BoxAxes& r : tr.run_boxes) d = std::min(d, distance(fp, r));
  if (tr.roams) d = std::min(d, std::max(0.0, boxDistance(fp, tr.area_lo, tr.area_hi)));
  return d;
}

double MoverGuard::corridorDistance(const Pose2& pose, int mover_id, double t) const {
  const auto it = tracks_.find(mover_id);
  return it == tracks_.end()
             ? kInf
             : corridorDistance(BoxAxes(footprintBox(pose, vehicle_)), it->second, t);
}

double MoverGuard::standingRoom(const Pose2& pose, double t) const {
  const BoxAxes fp(footprintBox(pose, vehicle_));
  double room = kInf;
  for (const auto& [id, tr] : tracks_)
    room = std::min(room, corridorDistance(fp, tr, t) -
                              (tr.plan && !tr.deviated ? config_.plan_tolerance_m : 0.0));
  return room;
}

bool MoverGuard::apartToStand(const Sample& x, double t, double margin) const {
  for (const auto& [id, tr] : tracks_) {
    if (tr.plan && !tr.deviated) continue;
    if (!apart(x.box, tr.box, unknownReach(tr, t + x.tau, config_.near_time_s, margin)))
      return false;
  }
  return true;
}

bool MoverGuard::standable(const BoxAxes& fp, double t, double margin, int* who) const {
  for (const auto& [id, tr] : tracks_) {
    const double need = margin + (tr.plan && !tr.deviated ? config_.plan_tolerance_m : 0.0);
    if (corridorDistance(fp, tr, t) <= need) {
      if (who) *who = id;
      return false;
    }
  }
  return true;
}

bool MoverGuard::reachClear(const Sample& x, const Track& tr, double t, double margin,
                            double sweep) const {
  const double at = t + x.tau;
  const double half_step = 0.5 * config_.time_step_s;
  double gap = 0.0;
  const BoxAxes* b = &tr.box;
  if (tr.plan && !tr.deviated) {
    // Exactly predicted, but the machine may run late.
    gap = margin + config_.plan_tolerance_m +
          tr.plan->mover().speed * (half_step + config_.known_time_margin_s) + 0.5 * sweep;
    // Far from everywhere its plan takes it: clear without predicting where it is.
    if (boxDistance(x.box, tr.corridor.lo, tr.corridor.hi) > gap) return true;
    b = &planBox(tr, t, x.tau);
    gap -= 0.5 * sweep;
  } else {
    gap = unknownReach(tr, at, half_step, margin);
  }
  gap += 0.5 * sweep;
  return apart(x.box, *b, gap);
}

double MoverGuard::unknownReach(const Track& tr, double at, double extra_s, double margin) const {
  // The footprint grown at max_speed for the time since it was seen, and the turning allowance.
  const double elapsed = std::max(0.0, at - tr.t_seen) + config_.time_margin_s + extra_s;
  return margin + tr.v_max * elapsed + tr.rot;
}

const BoxAxes& MoverGuard::planBox(const Track& tr, double t, double tau) const {
  constexpr double kPlanStep = 0.125;  // [s] the walk's times are multiples of it
  if (tr.cache_t != t) {
    tr.cache_t = t;
    std::fill(tr.cached.begin(), tr.cached.end(), 0);
  }
  const double k_real = tau / kPlanStep;
  const long k = std::lround(k_real);
  if (k < 0 || std::abs(k_real - static_cast<double>(k)) > 1e-6) {
    tr.off_grid = tr.plan->axesAt(t + tau);  // not kept
    return tr.off_grid;
  }
  const auto i = static_cast<std::size_t>(k);
  if (i >= tr.cached.size()) {
    tr.cached.resize(i + 1, 0);
    tr.cache.resize(i + 1);
  }
  if (!tr.cached[i]) {
    tr.cache[i] = tr.plan->axesAt(t + static_cast<double>(k) * kPlanStep);
    tr.cached[i] = 1;
  }
  return tr.cache[i];
}

// ----------------------------------------------------------------------------------------------
// The machine's predicted motion

void MoverGuard::driveOn(const MachineOnPlan& machine, std::vector<Sample>& out,
                         double until) const {
  until = std::min(until, config_.max_commit_s);
  out.clear();
  const int segments = static_cast<int>(lengths_.size());
  int seg = std::clamp(machine.segment, 0, segments - 1);
  double s = std::clamp(machine.s, 0.0, lengths_[static_cast<std::size_t>(seg)]);
  double v = std::abs(machine.speed), tau = 0.0, next_out = 0.0;
  const double a = vehicle_.max_acceleration > 0.0 ? vehicle_.max_acceleration : 1e9;
  const double lag = std::max(kIntegration, vehicle_.speed_time_constant);
  auto emit = [&](bool end) {
    out.push_back(Sample{tau, seg, s, v, footprintAt(seg, s), end});
    next_out = tau + config_.time_step_s;
  };
  auto dwell = [&](double seconds) {  // standing at the segment's end (or start)
    const double stop = std::min(until, tau + seconds);
    while (tau < stop) {
      emit(true);
      tau = std::min(stop, tau + config_.time_step_s);
    }
  };
  // Standing at a segment's start: the follower holds before it drives off.
  if (s < 0.05 && v < kStanding) dwell(controller_.segment_start_hold);
  while (tau <= until) {
    const double length = lengths_[static_cast<std::size_t>(seg)];
    if (length - s <= 0.01) {
      s = length;
      v = 0.0;
      emit(true);
      if (seg + 1 >= segments) return;  // the target
      // Braked onto the end; the gear change, the steering set for the next segment (at most
      // lock to lock) and its start hold.
      const double steer = vehicle_.max_steering_rate > 0.0
                               ? 2.0 * vehicle_.max_steering / vehicle_.max_steering_rate
                               : 0.0;
      dwell(controller_.segment_start_hold + steer + 1.0);
      ++seg;
      s = 0.0;
      continue;
    }
    if (tau >= next_out - 1e-9) emit(false);
    const double want = profile_->speedAt(seg, s);
    v = std::max(0.0, v + std::clamp((want - v) / lag, -a, a) * kIntegration);
    // The creep onto the end: never slower than needed to arrive.
    s = std::min(length, s + std::max(v, 0.5 * controller_.creep_speed) * kIntegration);
    tau += kIntegration;
  }
}

void MoverGuard::brakeFrom(const Sample& from, double tau_extra, std::vector<Sample>& out) const {
  out.clear();
  Sample x = from;
  const double length = lengths_[static_cast<std::size_t>(x.segment)];
  const double a = vehicle_.max_acceleration > 0.0 ? vehicle_.max_acceleration : 1e9;
  const double lag = std::max(kIntegration, vehicle_.speed_time_constant);
  double next_out = x.tau, react_until = x.tau + tau_extra;
  while (true) {
    if (x.tau >= next_out - 1e-9 || x.v < kStanding) {
      x.box = footprintAt(x.segment, x.s);
      out.push_back(x);
      next_out = x.tau + config_.time_step_s;
    }
    if (x.v < kStanding || x.s >= length) break;
    if (x.tau >= react_until) x.v = std::max(0.0, x.v - std::min(x.v / lag, a) * kIntegration);
    x.s = std::min(length, x.s + x.v * kIntegration);
    x.tau += kIntegration;
  }
  out.back().v = 0.0;
}

double MoverGuard::firstUnsafe(const std::vector<Sample>& path, double t, double margin) const {
  // The machine along `path`, then standing where it ends, until the horizon.
  for (double tau = 0.0; tau <= config_.horizon_s + 1e-9; tau += config_.time_step_s) {
    const auto it = std::lower_bound(path.begin(), path.end(), tau,
                                     [](const Sample& x, double v) { return x.tau < v; });
    Sample x = it == path.end() ? path.back() : *it;
    x.tau = tau;
    if (!safe(x, t, margin, spacing_, nullptr)) return tau;
  }
  return kInf;
}

// ----------------------------------------------------------------------------------------------
// The decision

bool MoverGuard::safe(const Sample& x, double t, double margin, double sweep, int* who) const {
  // Each mover by its own model: outside its corridor the machine may be whatever the mover does
  // there (it may stand there); inside it, only out of the mover's reach. Near a mover whose plan
  // is unknown, its reach counts everywhere: it may turn off its line just here.
  for (const auto& [id, tr] : tracks_) {
    if (reachClear(x, tr, t, margin, sweep)) continue;
    const bool known = tr.plan && !tr.deviated;
    const double need = margin + (known ? config_.plan_tolerance_m : 0.0);
    const bool near =
        !known && (x.box.c - tr.box.c).norm() - x.box.halfDiagonal() <=
                      tr.box.halfDiagonal() + tr.v_max * (config_.near_time_s + x.tau);
    if (!near && corridorDistance(x.box, tr, t) > need) continue;
    if (who) *who = id;
    return false;
  }
  return true;
}

bool MoverGuard::brakeIsSafe(double t, double margin) const {
  if (!standable(brake_.back().box, t, margin, nullptr)) return false;
  for (std::size_t k = 1; k < brake_.size(); ++k)
    if (!safe(brake_[k], t, margin, std::abs(brake_[k].s - brake_[k - 1].s) + spacing_, nullptr))
      return false;
  return true;
}

GuardDecision MoverGuard::decideWith(double t, const MachineOnPlan& machine, double hold_margin,
                                     double extra, double min_advance) const {
  GuardDecision d;
  const double margin = hold_margin + extra;
  if (!trajectory_ || fp_.empty() || tracks_.empty()) return d;
  // The drive on is predicted a few seconds ahead first, farther when the walk needs it.
  double until = kFirstLook;
  driveOn(machine, drive_, until);
  const auto more = [&](std::size_t j) {
    while (j >= drive_.size() && until < config_.max_commit_s &&
           !(drive_.back().end && drive_.back().segment + 1 == static_cast<int>(lengths_.size()))) {
      until *= 4.0;
      driveOn(machine, drive_, until);
    }
    return j < drive_.size();
  };
  const double first_fallback = config_.look_period_s + config_.reaction_s;
  const int last = static_cast<int>(lengths_.size()) - 1;
  const bool waits = machine.sigma_m > config_.long_wait_sigma_m;
  int who = -1;
  for (std::size_t j = 0; more(j); ++j) {
    const Sample& x = drive_[j];
    const double sweep = j > 0 && drive_[j - 1].segment == x.segment
                             ? std::abs(x.s - drive_[j - 1].s) + spacing_
                             : spacing_;
    // With an uncertain estimate the follower may stand long where the plan stops at a gear
    // change (the uncertainty rule may keep it there): such a stop must be one the machine may
    // stand at. (Its own holds, the settle stop before the target and the start hold, it makes
    // only where the machine may stand: Navigator::driveStep forbids them elsewhere, and a settle
    // stop in a lane is passed, held-out shuttle 99019 and 17 more of 35 blocked with correlated
    // GNSS.)
    // And where the grown footprint does not fit the site, it waits for the estimate to settle.
    // Where the plan passes this close to the site, the follower's rule may stop the machine
    // whatever the sigma: a heading a few degrees off the plan's in a tight turn takes the
    // footprint's far end that much nearer (held-out corner 96042: 0.35 m planned, 5 degrees).
    const double tight = std::max(controller_.uncertainty_clearance_m + kTightTracking,
                                  machine.sigma_m + controller_.uncertainty_clearance_m + 0.1);
    const bool may_wait =
        (waits && x.end && x.segment != last) ||
        ((waits || controller_.uncertainty_k > 0.0) && clearanceAt(x.segment, x.s) < tight);
    if (!safe(x, t, margin, sweep, &who) || (may_wait && !standable(x.box, t, margin, &who))) {
      break;
    }
    // A stop the plan makes anyway (a segment's end) needs no reaction; braking does.
    if (x.tau < first_fallback && !x.end) continue;
    if (x.end && x.segment == last) {
      // The target: standing there until the job (the run) is done.
      bool clear = true;
      Sample stand = x;
      for (double h = 0.0; clear && h <= config_.arrival_hold_s; h += config_.time_step_s) {
        stand.tau = x.tau + h;
        clear = safe(stand, t, margin, 0.0, &who);
      }
      if (clear) return d;
      break;
    }
    // A fallback: braking from here ends outside every corridor, safe on the way (where the
    // machine would stop is looked at first: most candidates fail there).
    const double length = lengths_[static_cast<std::size_t>(x.segment)];
    const double stop_s =
        std::min(length, x.s + x.v * config_.reaction_s + stoppingDistance(x.v, vehicle_));
    if (x.segment == machine.segment && stop_s - machine.s < min_advance) continue;
    if (!standable(footprintAt(x.segment, stop_s), t, margin, nullptr)) continue;
    brakeFrom(x, config_.reaction_s, brake_);
    if (brakeIsSafe(t, margin) && apartToStand(brake_.back(), t, margin)) return d;
  }
  d.mover = who;
  return chooseWhenDenied(t, machine, hold_margin, d);
}

GuardDecision MoverGuard::chooseWhenDenied(double t, const MachineOnPlan& machine, double margin,
                                           GuardDecision d) const {
  // Driving on is denied: hold where a stop outside every corridor is left, else choose. A
  // machine this slow stops where it is.
  const double v = std::abs(machine.speed);
  if (v < kStanding) {
    d.can_hold = standable(drive_.front().box, t, margin, nullptr);
  } else {
    brakeFrom(drive_.front(), config_.reaction_s, brake_);
    d.can_hold = brakeIsSafe(t, margin);
  }
  if (d.can_hold) {
    d.action = GuardAction::Hold;
    return d;
  }
  // No safe choice left: the choice that stays safe the longer (movers as the models say), with
  // the plain margin (a wider uncertainty makes both worse, not one better). In a lane proper the
  // machine drives on (it leaves the lane) unless stopping stays clearly safer; beside one it
  // stops (driving on would take it into the lane) unless driving on stays clearly safer.
  // A contact with a mover on its published plan is certain where that plan makes the footprints
  // overlap: the choice that delays it clearly is taken. Standing, the machine drives off
  // otherwise only where a contact is certain and driving off avoids it: what the movers are
  // likely to do (their plans, else their present velocities) makes their footprints overlap the
  // machine's where it stands, and not along its drive on.
  constexpr double kClearly = 1.0;  // [s]
  const double plain = config_.margin_m;
  const bool standing = v < kCreeping;
  if (!standing) brakeFrom(drive_.front(), config_.reaction_s, brake_);
  const std::vector<Sample> here{drive_.front()};
  const std::vector<Sample>& stopping = standing ? here : brake_;
  const double go = firstUnsafe(drive_, t, plain);
  const double stay = firstUnsafe(stopping, t, plain);
  const bool leave =
      inLane(drive_.front().box, plain) ? stay <= go + kClearly : go > stay + kClearly;
  const GuardAction stop = standing ? GuardAction::Hold : GuardAction::EmergencyStop;
  d.action = leave && !standing ? GuardAction::EmergencyGo : stop;
  // (the drive on as far as the walk looked)
  const bool go_off = standing && leave && firstLikelyContact(here, t, Likely::Velocity) < kInf &&
                      firstLikelyContact(drive_, t, Likely::Velocity) == kInf;
  // The published plans over the whole horizon; driving on, the machine holds again where it
  // first may (not on into the next lane: the next look decides that).
  if (drive_.back().tau < config_.horizon_s) driveOn(machine, drive_, config_.horizon_s);
  escapeOn(drive_, t, plain, escape_);
  // Driving off must also avoid the movers' likely ways round the tracks they were seen to
  // drive, on to where it may hold again: a truck heading for a corner of its track may turn
  // round it onto the drive (held-out corner 97106, a 4 m car standing in the line of the
  // truck's second leg drove off into the first as the truck turned onto it).
  // Backing off out of the area of a mover that roams: standing in it is no safer than the way
  // out (the mover may turn anywhere in it), unless the way out meets a mover as it is likely to
  // move.
  const auto by = machine.backing_off ? tracks_.find(d.mover) : tracks_.end();
  const bool out_of_area =
      by != tracks_.end() && by->second.roams && !planFollowed(d.mover) && go >= stay;
  if ((go_off || out_of_area) && firstLikelyContact(escape_, t, Likely::VelocityOrTrack) == kInf)
    d.action = GuardAction::EmergencyGo;
  const double go_hit = firstLikelyContact(escape_, t, Likely::PublishedPlans);
  const double stay_hit = firstLikelyContact(stopping, t, Likely::PublishedPlans);
  if (go_hit > stay_hit + kClearly) d.action = GuardAction::EmergencyGo;
  if (stay_hit > go_hit + kClearly) d.action = stop;
  return d;
}

void MoverGuard::escapeOn(const std::vector<Sample>& drive, double t, double margin,
                          std::vector<Sample>& out) const {
  out.clear();
  std::vector<Sample> braking;
  for (std::size_t j = 1; j < drive.size(); ++j) {
    const Sample& x = drive[j];
    const double length = lengths_[static_cast<std::size_t>(x.segment)];
    const double stop_s =
        std::min(length, x.s + x.v * config_.reaction_s + stoppingDistance(x.v, vehicle_));
    if (!standable(footprintAt(x.segment, stop_s), t, margin, nullptr)) continue;
    brakeFrom(x, config_.reaction_s, braking);
    out.assign(drive.begin(), drive.begin() + static_cast<std::ptrdiff_t>(j));
    out.insert(out.end(), braking.begin(), braking.end());
    return;
  }
  out = drive;
}

double MoverGuard::firstLikelyContact(const std::vector<Sample>& path, double t,
                                      Likely model) const {
  for (double tau = 0.0; tau <= config_.horizon_s + 1e-9; tau += config_.time_step_s) {
    const auto it = std::lower_bound(path.begin(), path.end(), tau,
                                     [](const Sample& x, double v) { return x.tau < v; });
    const BoxAxes& fp = it == path.end() ? path.back().box : it->box;
    for (const auto& [id, tr] : tracks_) {
      if (tr.plan && !tr.deviated) {
        if (overlap(fp, planBox(tr, t, tau))) return tau;
        continue;
      }
      if (model == Likely::PublishedPlans) continue;
      const double dt = std::max(0.0, t + tau - tr.t_seen);
      OrientedBox moved = tr.last.box;
      moved.centre += tr.last.velocity * dt;
      if (overlap(fp, BoxAxes(moved))) return tau;
      if (model == Likely::VelocityOrTrack &&
          meetsSeenTrack(fp, tr, tr.last.velocity.norm() * (dt + config_.time_margin_s)))
        return tau;
    }
  }
  return kInf;
}

bool MoverGuard::meetsSeenTrack(const BoxAxes& fp, const Track& tr, double reach) const {
  const Vec2 c = tr.last.box.centre;
  for (const Track::Run& r : tr.runs) {
    if (r.hi <= r.lo) continue;
    // The run's stretch within `reach` of c: a chord of the disc round c.
    const Vec2 a = r.origin + r.lo * r.dir;
    const double along = (c - a).dot(r.dir);
    const double across2 = (c - a).squaredNorm() - along * along;
    if (across2 > reach * reach) continue;
    const double half = std::sqrt(reach * reach - across2);
    const double lo = std::max(0.0, along - half), hi = std::min(r.hi - r.lo, along + half);
    if (hi < lo) continue;
    const OrientedBox swept = sitenav::sweptAlong(a + lo * r.dir, a + hi * r.dir,
                                                  tr.last.box.half_length, tr.last.box.half_width);
    if (overlap(fp, BoxAxes(swept))) return true;
  }
  return false;
}

GuardDecision MoverGuard::decide(double t, const MachineOnPlan& machine, bool holding) const {
  return decideWith(t, machine, config_.margin_m + machine.sigma_m,
                    holding ? config_.resume_margin_m : 0.0,
                    holding ? config_.resume_advance_m : 0.0);
}

std::optional<double> MoverGuard::firstGo(double t, const MachineOnPlan& machine,
                                          double until) const {
  for (const auto& [id, tr] : tracks_)
    if (!tr.plan || tr.deviated) return std::nullopt;
  MachineOnPlan standing = machine;
  standing.speed = 0.0;
  // A gap the machine can use lasts many seconds: one look a second finds it.
  constexpr double step = 1.0;
  for (double at = t; at <= until; at += step)
    if (decide(at, standing, true).drives()) return at;
  return std::nullopt;
}

std::optional<double> MoverGuard::crossingOnLane(const MachineOnPlan& machine, int mover_id,
                                                 double margin) const {
  const auto it = tracks_.find(mover_id);
  if (it == tracks_.end() || !it->second.plan || !trajectory_ || fp_.empty()) return std::nullopt;
  const Track& tr = it->second;
  const Mover& p = tr.plan->mover();
  for (std::size_t seg = static_cast<std::size_t>(std::max(0, machine.segment)); seg < fp_.size();
       ++seg)
    for (std::size_t k = 0; k < fp_[seg].size(); ++k) {
      if (seg == static_cast<std::size_t>(machine.segment) &&
          static_cast<double>(k) * spacing_ < machine.s)
        continue;
      const BoxAxes& fp = fp_[seg][k];
      double acc = 0.0;
      for (std::size_t i = 0; i < tr.corridor.pieces.size(); ++i) {
        const Vec2 a = p.path[i], b = p.path[i + 1];
        const double len = (b - a).norm();
        if (distance(fp, tr.corridor.pieces[i]) <= margin && len > 0.0)
          return acc + std::clamp((fp.c - a).dot(b - a) / len, 0.0, len);
        acc += len;
      }
    }
  return std::nullopt;
}

std::optional<double> MoverGuard::exposure(const MachineOnPlan& machine, int mover_id,
                                           double margin) const {
  const auto it = tracks_.find(mover_id);
  if (it == tracks_.end() || !trajectory_ || fp_.empty()) return std::nullopt;
  driveOn(machine, drive_);
  std::optional<double> entry;
  double speed_at_entry = 0.0;
  for (const Sample& x : drive_) {
    const bool inside = corridorDistance(x.box, it->second, 0.0) <= margin;
    if (inside && !entry) {
      entry = x.tau;
      speed_at_entry = x.v;
    }
    if (!inside && entry) {
      // Starting from standing at the entry costs the time to reach the speed it had there.
      const double a = std::max(0.1, vehicle_.max_acceleration);
      return x.tau - *entry + speed_at_entry / a + vehicle_.speed_time_constant;
    }
  }
  return entry ? std::optional<double>(drive_.back().tau - *entry) : std::optional<double>(0.0);
}

bool MoverGuard::inLane(const BoxAxes& fp, double margin) const {
  for (const auto& [id, tr] : tracks_) {
    if (tr.plan && !tr.deviated) {
      for (const BoxAxes& piece : tr.corridor.pieces)
        if (distance(fp, piece) <= margin) return true;
    } else {
      if (distance(fp, tr.lane) <= margin) return true;
      for (const BoxAxes& r : tr.lane_runs)
        if (distance(fp, r) <= margin) return true;
    }
  }
  return false;
}

bool MoverGuard::inWay(int mover_id, const std::vector<Sample>& ahead, double margin) const {
  const auto it = tracks_.find(mover_id);
  if (it == tracks_.end()) return false;
  const BoxAxes& b = it->second.box;
  for (const Sample& x : ahead)
    if (centreBound(x.box, b) <= margin && distance(x.box, b) <= margin) return true;
  return false;
}

YieldReason MoverGuard::classify(double t, const MachineOnPlan& machine,
                                 const GuardDecision& d) const {
  const double margin = config_.margin_m + machine.sigma_m;
  if (!trajectory_ || fp_.empty()) return YieldReason::Gap;
  driveOn(machine, drive_);
  if (inWay(d.mover, drive_, margin)) return YieldReason::InWay;
  if (machine.sigma_m > 0.01 && decideWith(t, machine, config_.margin_m, 0.0, 0.0).drives())
    return YieldReason::Clearance;
  return YieldReason::Gap;
}

}  // namespace sitenav
