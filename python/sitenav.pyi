"""Type stubs of the sitenav module (installed beside it): maps, the planner, the simulator.

Poses are (x [m], y [m], yaw [rad]) of the rear-axle centre in the world frame; numbers must be
numbers (int or float: a str or a bool raises TypeError naming the argument); bad values raise
ValueError with the CLI's message; a failed plan is a status, not an exception.
"""
from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike]
_Pose = Sequence[float]
_Settings = Union[None, _Path, Dict[str, Any]]

class GridMap:
    """A binary occupancy grid (occupied = True); cell (i, j) = (column, row from the bottom)."""

    @staticmethod
    def from_array(
        occupied: npt.ArrayLike,
        resolution: float = 1.0,
        origin: Tuple[float, float] = (0.0, 0.0),
        *,
        threshold: Optional[float] = None,
    ) -> GridMap:
        """A map from an array [row, col], row 0 = the bottom row: bool, or uint8 of 0 and 1;
        any other real array only with threshold= (occupied where value >= threshold)."""
    @staticmethod
    def load(path: _Path) -> GridMap:
        """Loads a ROS map_server .yaml, a MovingAI .map or an ASCII .grid."""
    def save(self, path: _Path) -> None:
        """Writes a .yaml (ROS map_server, with a .pgm beside it) or a .grid."""
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> Tuple[float, float]: ...
    def to_array(self) -> npt.NDArray[np.bool_]:
        """The occupancy as a bool array [row, col], row 0 = the bottom row."""

def load_map(path: _Path) -> GridMap:
    """Loads a ROS map_server .yaml, a MovingAI .map or an ASCII .grid, as the CLI does."""

class PlanResult:
    """The outcome of Planner.plan (the words of plan.json)."""

    @property
    def status(self) -> str: ...
    @property
    def reason(self) -> str: ...
    @property
    def message(self) -> str: ...
    @property
    def ok(self) -> bool: ...
    def __bool__(self) -> bool: ...
    @property
    def stats(self) -> Dict[str, Any]:
        """plan.json's stats."""
    @property
    def samples(self) -> npt.NDArray[np.float64]:
        """(N, 7): s, x, y, yaw, curvature, direction (+1 / -1), segment; every <= 0.25 m."""
    @property
    def segments(self) -> List[Dict[str, Any]]:
        """Per gear segment: 'direction', 'waypoints' (K, 3) x, y, yaw, 'length_m'."""
    def to_json(self) -> str:
        """The plan.json text, as sitenav plan -o writes it."""
    def to_mcap(self, path: _Path) -> None:
        """Writes the plan as a Foxglove MCAP log (as sitenav plan --mcap)."""

class Planner:
    """The planner on one site: map, grown and block maps prepared once."""

    def __init__(self, map: GridMap, vehicle: _Settings = None, config: _Settings = None) -> None:
        """vehicle: None (Thor), a vehicle YAML path or a dict of its keys; config: None, a
        planner YAML path or a dict of its keys (with an optional 'trajectory' dict)."""
    def plan(self, start: _Pose, goal: _Pose, time_budget_s: Optional[float] = None) -> PlanResult:
        """Plans from start to goal; time_budget_s: one deadline for the query."""
    @property
    def map(self) -> GridMap: ...

class SimulationResult(Dict[str, Any]):
    """result.json as a dict ('trace' numpy (N, 6) t, x, y, yaw, v, steer; 'estimates' (N, 3))."""

    def to_mcap(self, path: _Path) -> None:
        """Writes the run as a Foxglove MCAP log (as sitenav simulate --mcap); one run only."""

@overload
def simulate(
    scenario_or_map: _Path,
    *,
    runs: int = 1,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
) -> SimulationResult: ...
@overload
def simulate(
    scenario_or_map: GridMap,
    start: _Pose,
    goal: _Pose,
    *,
    vehicle: _Settings = None,
    planner: Optional[Dict[str, Any]] = None,
    controller: Optional[Dict[str, Any]] = None,
    localization: Optional[Dict[str, Any]] = None,
    simulation: Optional[Dict[str, Any]] = None,
    events: Optional[List[Dict[str, Any]]] = None,
    movers: Optional[List[Dict[str, Any]]] = None,
    perception: Optional[Dict[str, Any]] = None,
    navigation: Optional[Dict[str, Any]] = None,
    runs: int = 1,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
) -> SimulationResult: ...
