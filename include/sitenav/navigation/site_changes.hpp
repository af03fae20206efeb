#pragma once
/// \file What changes on a live site (issue 16, docs/NAVIGATION.md): boxes that appear and go
/// (a pile dumped on the haul road, a fence), and machines that move (dumpers, trucks). Value
/// types and geometry only; the Navigator and the simulator use them.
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
/// The machine's footprint at a rear-axle pose.
OrientedBox footprintBox(const Pose2& rear_axle, const VehicleParams& vehicle);
/// True when the rectangles, each grown by `margin` [m] on every side, overlap (separating axes).
bool overlap(const OrientedBox& a, const OrientedBox& b, double margin = 0.0);
/// [m] distance from a point to a rectangle (0 inside).
double distance(const Vec2& p, const OrientedBox& b);
/// [m] distance between two rectangles (0 when they overlap).
double distance(const OrientedBox& a, const OrientedBox& b);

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
};

/// What is perceived of a mover at an instant: its rectangle and its velocity.
struct MoverState {
  OrientedBox box;
  Vec2 velocity = Vec2::Zero();  ///< [m/s]
  int id = -1;                   ///< the same mover keeps its id from cycle to cycle (-1: unknown)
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
