#pragma once
/// \file What changes on a live site (issue 16, docs/NAVIGATION.md): boxes that appear and go
/// (a pile dumped on the haul road, a fence), and machines that move (dumpers, trucks). Value
/// types and geometry only; the Navigator and the simulator use them.
#include <optional>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/core/vehicle.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav {

/// A rectangle centred at (x, y), `length` along `yaw`, `width` across (scenario `add_box`).
struct SiteBox {
  double x = 0.0, y = 0.0;  ///< [m] centre
  double yaw = 0.0;         ///< [rad]
  double length = 1.0;      ///< [m] along yaw
  double width = 1.0;       ///< [m] across
};

/// An oriented rectangle (centre, heading, half extents): boxes, movers and the machine.
struct OrientedBox {
  Vec2 centre = Vec2::Zero();
  double yaw = 0.0;
  double half_length = 0.5, half_width = 0.5;
};

OrientedBox toOrientedBox(const SiteBox& b);

/// A rectangle with its axes computed once: for geometry that tests one rectangle many times.
struct BoxAxes {
  Vec2 c = Vec2::Zero(), u = Vec2::UnitX(), w = Vec2::UnitY();  ///< centre, heading, left
  double hl = 0.5, hw = 0.5;                                    ///< [m] half extents
  BoxAxes() = default;
  explicit BoxAxes(const OrientedBox& b);
  double halfDiagonal() const;
};
bool overlap(const BoxAxes& a, const BoxAxes& b, double margin = 0.0);
double distance(const Vec2& p, const BoxAxes& b);
double distance(const BoxAxes& a, const BoxAxes& b);
/// The area a rectangle of these half extents sweeps when its centre drives from p0 to p1 along
/// the line between them.
OrientedBox sweptAlong(const Vec2& p0, const Vec2& p1, double half_length, double half_width);
/// The machine's footprint at a rear-axle pose.
OrientedBox footprintBox(const Pose2& rear_axle, const VehicleParams& vehicle);
/// True when the rectangles, each grown by `margin` [m] on every side, overlap (separating axes).
bool overlap(const OrientedBox& a, const OrientedBox& b, double margin = 0.0);
/// [m] distance from a point to a rectangle (0 inside).
double distance(const Vec2& p, const OrientedBox& b);
/// [m] distance between two rectangles (0 when they overlap).
double distance(const OrientedBox& a, const OrientedBox& b);

/// An occupied cell of `map` whose square the rectangle overlaps (the lowest row first, then the
/// leftmost column; a cell outside the map counts as occupied and is reported clamped to the
/// border); none when the rectangle touches no occupied cell.
std::optional<Cell> touchedCell(const GridMap& map, const OrientedBox& box);

/// The cells of `map` whose centres lie inside the box (scenario semantics).
std::vector<Cell> cellsInside(const GridMap& map, const SiteBox& box);

/// A box appears (`add`: its cells become occupied) or goes (its cells are as in `original`
/// again, except those a box still `present` holds). Returns the cells of `box`: what changed.
CellRect applyBox(GridMap& map, const GridMap& original, const SiteBox& box, bool add,
                  const std::vector<SiteBox>& present = {});

/// A machine moving on the site: a rectangle whose centre drives along the polyline at `speed`
/// from `start_t` (standing at the first point before), heading along the current piece; with
/// `loop` it drives the polyline back and forth for ever, else it stands at the last point.
struct Mover {
  double length = 8.0, width = 3.0;  ///< [m]
  double speed = 2.0;                ///< [m/s] > 0
  double start_t = 0.0;              ///< [s]
  bool loop = false;
  std::vector<Vec2> path;  ///< [m] at least two points
  /// [m/s] the fastest it may drive (the site's rule for it); <= 0: `speed`. What the navigator
  /// assumes of a mover whose plan it does not know (docs/NAVIGATION.md, "Moving machines").
  double max_speed = 0.0;
  /// The site publishes this plan (path, speed, start_t, loop): the navigator may predict the
  /// mover exactly, as long as it keeps to it.
  bool plan_known = false;
  double maxSpeed() const { return max_speed > 0.0 ? max_speed : speed; }
};

/// What is perceived of a mover at an instant: its rectangle and its velocity, and what the
/// prediction needs besides (the speed limit, the plan when the site publishes it).
struct MoverState {
  OrientedBox box;
  Vec2 velocity = Vec2::Zero();  ///< [m/s]
  int id = -1;                   ///< the same mover keeps its id from cycle to cycle (-1: unknown)
  /// [m/s] the fastest the mover may drive; <= 0: unknown (the navigator's default is taken).
  double max_speed = 0.0;
  /// The mover's published plan (Mover::plan_known), to be compared with what is perceived.
  std::optional<Mover> plan;
};

/// A mover's polyline prepared for many look-ups (the arc length at each point): at(t) is
/// moverAt(m, t) without allocating.
class MoverPath {
 public:
  explicit MoverPath(Mover m);
  MoverState at(double t) const;
  /// The rectangle at time t (as at(t).box), without trigonometry.
  BoxAxes axesAt(double t) const;
  const Mover& mover() const { return m_; }
  double length() const { return acc_.empty() ? 0.0 : acc_.back(); }
  /// [m] the arc length of the centre along the polyline at time t (on a loop: within one pass,
  /// forward or back) and whether it drives back; the piece it is on.
  struct Where {
    double s = 0.0;
    bool back = false;
    bool standing = true;
  };
  Where where(double t) const;

 private:
  Mover m_;
  std::vector<double> acc_;  ///< arc length at each point
  std::vector<Vec2> dir_;    ///< unit direction of each piece
};

/// The mover at time t.
MoverState moverAt(const Mover& m, double t);

/// A scheduled change of the site (scenario `events`): a box appears at t, or a box goes.
struct SiteEvent {
  double t = 0.0;  ///< [s]
  bool add = true;
  SiteBox box;  ///< add: the box; remove: filled with the removed box
  int box_id =
      0;  ///< add: its index among all add_box events (file order); remove: the one removed
};

/// Everything that changes on a site while the machine drives (scenario `events`, `movers`,
/// `perception`).
struct SiteDynamics {
  std::vector<SiteEvent> events;  ///< in time order
  std::vector<Mover> movers;
  /// [m] the machine learns of a change or a mover only within this distance of its rear axle;
  /// <= 0: of everything when it happens.
  double perception_range_m = 0.0;
  bool empty() const { return events.empty() && movers.empty(); }
};

}  // namespace sitenav
