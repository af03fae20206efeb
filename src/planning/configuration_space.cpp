#include "sitenav/planning/configuration_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sitenav {

namespace {

void checkAxleSize(const AxleCells& axle, const GridMap& map, const char* who) {
  if (axle.mask().width != map.width() || axle.mask().height != map.height())
    throw std::invalid_argument(std::string(who) + ": the axle cells are not of the map's size");
}

// Whether a finer fallback's lattice stays within the memory limit (docs/FORMATS.md, "Memory
// limits"); one beyond it is not built (the site's own block map and the other fallbacks
// remain), so that a site the limit allows at its own block size stays usable.
bool fallbackFits(const GridMap& map, int k) {
  return latticeStates(map.width(), map.height(), k) <= prep_limits::kMaxLatticeStates;
}

}  // namespace

ConfigurationSpace::ConfigurationSpace(std::shared_ptr<const PlanningMap> map,
                                       const std::vector<int>& finer_divisors,
                                       const std::vector<int>& coarser_increments,
                                       std::shared_ptr<const FootprintChecker> checker,
                                       std::shared_ptr<const AxleCells> axle)
    : map_(std::move(map)), checker_(std::move(checker)), axle_(std::move(axle)) {
  if (!map_) throw std::invalid_argument("Planner: null PlanningMap");
  if (!checker_)
    checker_ = std::make_shared<const FootprintChecker>(map_->sharedOriginal(), map_->vehicle());
  if (checker_->map().width() != map_->original().width() ||
      checker_->map().height() != map_->original().height())
    throw std::invalid_argument("Planner: the checker is not of the map's size");
  if (!axle_) axle_ = std::make_shared<const AxleCells>(*checker_);
  checkAxleSize(*axle_, map_->original(), "Planner");
  const auto add = [this](int k) {
    fallbacks_.push_back(std::make_shared<const PlanningMap>(*map_, k));
  };
  for (int div : finer_divisors) {
    const int k = map_->blockSize() / std::max(div, 1);
    if (div <= 1 || k < 1 || k == map_->blockSize() || !fallbackFits(map_->original(), k)) continue;
    add(k);
  }
  for (int inc : coarser_increments)
    if (inc > 0) add(map_->blockSize() + inc);
}

ConfigurationSpace ConfigurationSpace::withChanges(const GridMap& original, const CellRect& changed,
                                                   std::shared_ptr<const FootprintChecker> checker,
                                                   std::shared_ptr<const AxleCells> axle) const {
  ConfigurationSpace out = *this;
  out.map_ = std::make_shared<const PlanningMap>(map_->withChanges(original, changed));
  for (auto& f : out.fallbacks_)
    f = std::make_shared<const PlanningMap>(f->withChangesOf(*out.map_, changed));
  out.checker_ = checker ? std::move(checker)
                         : std::make_shared<const FootprintChecker>(
                               checker_->withChanges(out.map_->sharedOriginal(), changed));
  if (out.checker_->map().width() != original.width() ||
      out.checker_->map().height() != original.height())
    throw std::invalid_argument("Planner::withChanges: the checker is not of the map's size");
  out.axle_ = axle ? std::move(axle)
                   : std::make_shared<const AxleCells>(axle_->withChanges(*out.checker_, changed));
  checkAxleSize(*out.axle_, original, "Planner::withChanges");
  return out;
}

bool ConfigurationSpace::mayConnect(const Pose2& start, const Pose2& goal, double clearance) const {
  const FootprintChecker& fc = *checker_;
  if (!fc.prepared()) return true;
  const GridMap& map = fc.map();
  const ObstacleField& field = obstacles();
  const VehicleParams& vehicle = fc.vehicle();
  const int pw = map.width() + 2, ph = map.height() + 2;  // padded (one cell of frame)
  const double res = map.resolution();
  const double reach =
      0.5 * std::min(vehicle.length(), vehicle.width) + std::max(clearance, 0.0);  // [m]
  // A cell may hold the centre unless every point of it is within `reach` of one obstacle
  // square: the farthest point of cell c from square o is res * |o - c| away (corner to corner,
  // |.| in cells), so an obstacle cell at offset (di, dj) with res^2 (di^2 + dj^2) <= reach^2
  // rules c out. A corner of the cell farther than `reach` from every obstacle (the distance
  // field is exact there) lets it in at once.
  const double r_cells = reach / res;
  std::vector<std::pair<int, int>> offsets;
  const int n = static_cast<int>(std::floor(r_cells));
  for (int dj = -n; dj <= n; ++dj)
    for (int di = -n; di <= n; ++di)
      if (double(di) * di + double(dj) * dj <= r_cells * r_cells) offsets.emplace_back(di, dj);
  const auto passable = [&](int I, int J) {  // padded cell (I, J): corners (I, J) .. (I + 1, J + 1)
    if (std::max({field.cornerDistance(I, J), field.cornerDistance(I + 1, J),
                  field.cornerDistance(I, J + 1), field.cornerDistance(I + 1, J + 1)}) > r_cells)
      return true;
    for (const auto& [di, dj] : offsets)
      if (field.occupied(I + di, J + dj)) return false;  // (beyond the map: occupied)
    return true;
  };
  const auto centreCell = [&](const Pose2& p) {
    const Vec2 c = p.position() + 0.5 * (vehicle.length_front - vehicle.length_rear) * p.heading();
    const Cell k = map.worldToCell(c);
    return Cell{k.i + 1, k.j + 1};  // padded
  };
  const auto inPadded = [&](const Cell& c) { return c.i >= 0 && c.j >= 0 && c.i < pw && c.j < ph; };
  const Cell a = centreCell(start), b = centreCell(goal);
  if (!inPadded(a) || !inPadded(b) || !passable(a.i, a.j) || !passable(b.i, b.j))
    return true;  // (the end checks decide)
  // Two floods, one from each end, a step each in turn: the smaller region (an enclosed target,
  // a start in a closed yard) is exhausted first, which proves the ends apart; the floods
  // meeting proves nothing.
  std::vector<unsigned char> seen(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph), 0);
  std::vector<Cell> stacks[2] = {{a}, {b}};
  seen[static_cast<std::size_t>(a.j) * pw + a.i] = 1;
  if (seen[static_cast<std::size_t>(b.j) * pw + b.i]) return true;
  seen[static_cast<std::size_t>(b.j) * pw + b.i] = 2;
  for (;;) {
    for (int side = 0; side < 2; ++side) {
      std::vector<Cell>& stack = stacks[side];
      if (stack.empty()) return false;  // this end's region is exhausted without the other's
      const unsigned char mine = static_cast<unsigned char>(side + 1),
                          theirs = static_cast<unsigned char>(2 - side);
      const Cell c = stack.back();
      stack.pop_back();
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const Cell nb{c.i + di, c.j + dj};
          if (!inPadded(nb)) continue;
          unsigned char& seen_nb = seen[static_cast<std::size_t>(nb.j) * pw + nb.i];
          if (seen_nb == theirs) return true;
          if (seen_nb || !passable(nb.i, nb.j)) continue;
          seen_nb = mine;
          stack.push_back(nb);
        }
    }
  }
}

}  // namespace sitenav
