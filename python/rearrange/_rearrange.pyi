"""Type stubs of the native module (see the package docstring)."""

from os import PathLike
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
from typing_extensions import final

__all__ = [
    "Action",
    "DEFAULT_PLANNER",
    "Instance",
    "InstanceError",
    "InvalidPlanError",
    "Plan",
    "PlanError",
    "check",
    "generate",
    "planners",
    "render_svg",
    "solve",
    "viewer_html",
]

Points = npt.NDArray[np.float64]
"""An `(n, 2)` float64 array of points."""

PlannerName = Literal[
    "lazy",
    "informed",
    "dfs-dp",
    "mrs",
    "fmrs",
    "ip",
    "rrt-mrs",
    "rrt-fmrs",
    "rrt-dfs-dp",
    "supernode-rrt",
    "optimal",
]
"""The registered planners' names (`planners()` lists them)."""

Kind = Literal["any", "monotone", "non-monotone"]
"""The kinds of instance the generator is asked for."""

Status = Literal["solved", "not_monotone", "infeasible", "exhausted", "timeout"]
"""What a planner concluded."""

DEFAULT_PLANNER: PlannerName
"""Name of the default planner."""

class InstanceError(ValueError):
    """An instance was rejected: the message names the object, field or position at fault.
    (A file that cannot be read raises OSError, e.g. FileNotFoundError.)"""

class PlanError(ValueError):
    """A plan's JSON could not be read."""

class InvalidPlanError(ValueError):
    """A plan breaks the rules: the message says which action and why."""

@final
class Instance:
    """A rearrangement instance, validated on creation."""

    def __new__(
        cls,
        workspace: Mapping[str, Any],
        starts: Any,
        goals: Any,
        radius: Optional[float] = None,
        radii: Optional[Any] = None,
        obstacles: Optional[Any] = None,
        buffers: Optional[Any] = None,
        shapes: Optional[Sequence[Mapping[str, Any]]] = None,
    ) -> "Instance":
        """An instance from its fields, as in the JSON format (radius, radii per object, or shapes)."""

    @staticmethod
    def from_json(text: str) -> "Instance":
        """An instance from its JSON text."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> "Instance":
        """An instance from a dict of the JSON format (lists or numpy arrays)."""
    @staticmethod
    def load(path: Union[str, "PathLike[str]"]) -> "Instance":
        """An instance from a JSON file."""
    @staticmethod
    def from_trlb(start: Union[str, "PathLike[str]"], goal: Union[str, "PathLike[str]"]) -> "Instance":
        """An instance from two TRLB arrangement files (start, goal)."""
    @staticmethod
    def generate(
        objects: int,
        density: float,
        seed: int = 0,
        kind: Kind = "any",
        workspace_width: Optional[float] = None,
        sizes: Optional[Sequence[float]] = None,
        mix: Optional[Sequence[float]] = None,
        shapes: Optional[Sequence[Union[str, Dict[str, Any]]]] = None,
    ) -> "Instance":
        """A seeded instance in a square workspace (see `generate`)."""
    @property
    def radius(self) -> float:
        """The discs' radius (the largest, when they differ)."""
    @property
    def radii(self) -> "npt.NDArray[np.float64]":
        """Each object's radius, (n,)."""
    @property
    def n(self) -> int:
        """Number of objects."""
    @property
    def density(self) -> float:
        """The paper's density, n pi r^2 / area."""
    @property
    def shapes(self) -> Optional[List[Dict[str, Any]]]:
        """Each object's outline as in the JSON format, or None for discs."""
    @property
    def start_angles(self) -> "npt.NDArray[np.float64]":
        """The angle of each start (radians), (n,)."""
    @property
    def goal_angles(self) -> "npt.NDArray[np.float64]":
        """The angle of each goal (radians), (n,)."""
    @property
    def starts(self) -> Points:
        """Start centres, (n, 2)."""
    @property
    def goals(self) -> Points:
        """Goal centres, (n, 2)."""
    @property
    def buffers(self) -> Points:
        """The instance's own buffer spots, (b, 2)."""
    @property
    def obstacles(self) -> List[Points]:
        """Obstacle polygons, each (k, 2)."""
    @property
    def workspace(self) -> Points:
        """The workspace boundary, (k, 2), counter-clockwise."""
    def to_json(self) -> str:
        """The JSON text of the instance."""
    def _repr_svg_(self) -> str: ...

@final
class Action:
    """One transfer: an object carried along the polyline of its centre."""

    @property
    def object(self) -> int:
        """The object moved."""
    @property
    def path(self) -> Points:
        """The centre's polyline, (k, 2): where it stands first, where it is put last."""
    @property
    def angles(self) -> "npt.NDArray[np.float64]":
        """The object's angle at each point of path (radians), (k,)."""

@final
class Plan:
    """A planner's answer."""

    @staticmethod
    def from_json(text: str) -> "Plan":
        """A plan from its JSON text."""
    @property
    def status(self) -> Status:
        """solved, not_monotone, infeasible, exhausted or timeout."""
    @property
    def solved(self) -> bool:
        """Whether the status is solved."""
    @property
    def planner(self) -> PlannerName:
        """The planner that made the plan."""
    @property
    def actions(self) -> List[Action]:
        """The actions, in order (empty unless solved)."""
    @property
    def buffers_used(self) -> int:
        """Moves to a buffer: actions that put an object down somewhere other than where it ends, that is every action but each object's last (an object parked twice counts two)."""
    @property
    def stats(self) -> Dict[str, Any]:
        """Figures of the run: time_s, lower_bound, nodes, config, ..."""
    def to_json(self) -> str:
        """The JSON text of the plan."""
    def check(self, instance: Instance) -> None:
        """Replays the plan on the instance; raises InvalidPlanError."""
    def _repr_svg_(self) -> Optional[str]: ...
    def __len__(self) -> int: ...

def solve(
    instance: Instance,
    planner: Optional[PlannerName] = None,
    time_limit: Optional[float] = 60.0,
    seed: int = 0,
    max_nodes: Optional[int] = None,
    keep_improving: bool = False,
) -> Plan:
    """Plans with `planner` (default: DEFAULT_PLANNER) within `time_limit` seconds
    (None: no limit) and `max_nodes` search nodes. The default planner returns
    once further search has stopped paying; with `keep_improving` it improves
    its plan until the limit. Releases the GIL; Ctrl-C stops the planner and
    raises KeyboardInterrupt."""

def check(instance: Instance, plan: Plan) -> None:
    """Replays the plan on the instance; raises InvalidPlanError."""

def planners() -> List[Dict[str, Any]]:
    """The planners, default first: name, default, monotone, complete, uses_buffers, optimal."""

def generate(
    objects: int,
    density: float,
    seed: int = 0,
    kind: Kind = "any",
    workspace_width: Optional[float] = None,
    sizes: Optional[Sequence[float]] = None,
    mix: Optional[Sequence[float]] = None,
    shapes: Optional[Sequence[Union[str, Dict[str, Any]]]] = None,
) -> Instance:
    """A seeded instance in a square workspace; kind: any, monotone or non-monotone;
    sizes: radii of discs of several sizes, shapes: outlines ("rect:2x1" or
    {"rectangle": [2, 1]}) at random angles, mix: their shares of the objects."""

def render_svg(instance: Instance, plan: Optional[Plan] = None, regions: bool = False) -> str:
    """The instance (and its regions, a plan) as an SVG picture."""

def viewer_html(instance: Instance, plan: Plan) -> str:
    """A self-contained HTML page that plays the plan move by move."""
