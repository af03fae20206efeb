#pragma once
// The one closed loop of simulate() and simulateNavigation() (internal header): the world (the
// true site), a driver (what decides the commands from what the machine learns) and
// runClosedLoop, which owns the machine, its sensors and localizer, the timing, the trace, the
// true lateral error, the contacts and the ending.
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "sitenav/navigation/navigator.hpp"
#include "sitenav/navigation/site_changes.hpp"
#include "sitenav/simulation/simulator.hpp"

namespace sitenav::detail {

/// The site as it truly is: the original map with the boxes present now (the events happen at
/// their times), the movers on their true paths, and what the machine perceives of them. A
/// static site is a world without events and movers.
class ClosedLoopWorld {
 public:
  /// `vehicle`: the true machine, standing at `start` at t = 0; `checker`: the obstacle checker
  /// of the original map (null: nothing to touch, and no events). \throws std::invalid_argument
  /// for events without a checker.
  ClosedLoopWorld(const VehicleParams& vehicle, const Pose2& start,
                  std::shared_ptr<const FootprintChecker> checker, SiteDynamics dynamics = {});

  const VehicleParams& vehicle() const { return vehicle_; }
  const Pose2& start() const { return start_; }
  /// The checker of the site as it is now (null: nothing to touch).
  const FootprintChecker* checker() const { return checker_.get(); }

  /// The events up to `t` happen on the true site.
  void advance(double t);
  /// The contact of the footprint at `pose`: an obstacle of the original map or a box present.
  CollisionRecord contact(double t, const Pose2& pose) const;
  /// Updates r's closest approach to a mover; true when the footprint at `pose` overlaps one.
  bool moverContact(double t, const Pose2& pose, SimResult& r) const;
  /// What the machine with its rear axle at `pose` learns at `t` (into `in`): the events that
  /// have happened within its perception range (each once), and the movers it sees.
  void perceive(double t, const Pose2& pose, NavigatorInput& in);

 private:
  void apply(const SiteEvent& e);

  VehicleParams vehicle_;
  Pose2 start_;
  std::shared_ptr<const FootprintChecker> original_;  ///< of the original map
  std::shared_ptr<const FootprintChecker> checker_;   ///< of the site now
  std::optional<GridMap> map_;                        ///< the site now, after the first event
  SiteDynamics dynamics_;
  std::vector<MoverPath> paths_;
  std::vector<SiteEvent> boxes_;  ///< present now
  std::size_t next_event_ = 0;    ///< the next event to happen
  std::vector<bool> told_;        ///< the machine has learnt of event i
};

/// The segment a driver drives (the reference of the true lateral error): its curve parameter
/// restarts whenever (`plan`, `index`) changes.
struct DrivenSegment {
  const TrajectorySegment* segment = nullptr;  ///< none: no lateral error at this tick
  std::size_t plan = 0;
  int index = -1;
};

/// How a driver ended the run.
struct DriverEnding {
  SimStatus status = SimStatus::Aborted;
  AbortReason abort_reason = AbortReason::None;
};

/// What decides the commands at each control tick from what the machine learns: a follower of
/// a fixed plan (simulate) or the Navigator (simulateNavigation).
class ClosedLoopDriver {
 public:
  virtual ~ClosedLoopDriver() = default;
  /// The target (the final errors are measured against it).
  virtual const Pose2& goal() const = 0;
  /// The controller's settings (its rate; the true lateral error's window and standstill).
  virtual const ControllerConfig& controller() const = 0;
  /// The machine's gear at the start.
  virtual Gear startGear() const = 0;
  /// The command of one control tick from what the machine learns.
  virtual VehicleCommand tick(const NavigatorInput& in) = 0;
  /// The segment driven at the last tick.
  virtual DrivenSegment driving() const = 0;
  /// Set when the last tick ended the run.
  virtual std::optional<DriverEnding> ending() const = 0;
  /// Records the driver's own state at a traced tick at `t` (none by default).
  virtual void trace(double /*t*/, SimResult& /*r*/) const {}
  /// The driver's part of the result after the run (r holds the loop's part, r.status too).
  virtual void finish(SimResult& r) const = 0;
};

/// One deterministic run of `driver` in `world`, stepped at config.dt, the driver at its
/// controller's rate: sensing and localization every step, the movers' contact every step (a
/// contact between two ticks ends the run at once), the site's contact at the ticks, the time
/// limit config.max_time. r.segments_driven counts the segments the lateral error restarted on.
SimResult runClosedLoop(ClosedLoopWorld& world, ClosedLoopDriver& driver,
                        const SimulationConfig& config);

}  // namespace sitenav::detail
