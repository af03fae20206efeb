#include "planning/post_process.hpp"

#include "planning/lattice.hpp"

namespace sitenav {

std::vector<std::size_t> simplifyStraightRuns(const std::vector<LatticeState>& states) {
  std::vector<std::size_t> kept;
  if (states.empty()) return kept;
  kept.push_back(0);
  const std::size_t n = states.size();
  // State i is the end of motion i (heading and gear of states[i]) and the start of motion i+1.
  // Inside a straight run both motions are identical, so the state lies on the straight line
  // between its neighbours and carries no information (Fig. 7).
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (states[i].heading != states[i + 1].heading || states[i].gear != states[i + 1].gear)
      kept.push_back(i);
  if (n > 1) kept.push_back(n - 1);
  return kept;
}

std::vector<PathSegment> postProcess(const std::vector<LatticeState>& states, const GridMap& blocks,
                                     const Pose2& start, const Pose2& target, Gear arrival) {
  std::vector<PathSegment> segments;
  if (states.empty()) return segments;
  const auto pose = [&](const LatticeState& s) {
    const Vec2 c = blocks.cellCenter(s.bx, s.by);
    return Pose2{c.x(), c.y(), lattice::headingYaw(s.heading)};
  };
  const std::vector<std::size_t> kept = simplifyStraightRuns(states);
  if (kept.size() == 1) {
    // The start state is already the alternate goal: only the final approach remains.
    segments.push_back(PathSegment{arrival, {start, target}});
    return segments;
  }
  // Every motion between two kept states has the gear of the later one (the dropped states in
  // between share it), so a gear change shows as a kept state whose gear differs from the
  // segment's: the previous kept state ends one segment and starts the next.
  Gear current = states[kept[1]].gear > 0 ? Gear::Forward : Gear::Backward;
  segments.push_back(PathSegment{current, {start}});  // actual start pose replaces states[0]
  for (std::size_t n = 1; n < kept.size(); ++n) {
    const LatticeState& s = states[kept[n]];
    const Gear g = s.gear > 0 ? Gear::Forward : Gear::Backward;
    if (g != current) {
      const Pose2 handover = segments.back().waypoints.back();
      segments.push_back(PathSegment{g, {handover}});
      current = g;
    }
    segments.back().waypoints.push_back(pose(s));
  }
  // The search ended at the alternate goal; the final straight approach runs in its gear.
  if (segments.back().direction == arrival) {
    segments.back().waypoints.push_back(target);
  } else {
    // Cannot happen for a search that ended in the arrival gear; kept for robustness: the
    // approach becomes its own segment.
    segments.push_back(PathSegment{arrival, {segments.back().waypoints.back(), target}});
  }
  // Orientation hand-over at segment ends (paper section II, post-processing).
  for (std::size_t n = 0; n + 1 < segments.size(); ++n)
    segments[n].waypoints.back().yaw = segments[n + 1].waypoints.front().yaw;
  return segments;
}

}  // namespace sitenav
