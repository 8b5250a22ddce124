"""Plans run in the MuJoCo physics simulator: a second, physical judge beside
the exact checker.

    >>> from rearrange import sim
    >>> xml = sim.scene(inst)                 # an MJCF model of the table
    >>> report = sim.execute(inst, plan)      # the plan run with a gripper
    >>> report.ok, report.first_failure

`scene` needs nothing beyond this package; `execute` needs MuJoCo, which the
optional extra installs: ``pip install 'rearrange[sim]'``. On the command
line::

    python -m rearrange.sim INSTANCE.json PLAN.json [--report REPORT.json]

exits 0 when the plan ran cleanly, 1 when it did not (the first offending
action is named) and 2 on bad input or when MuJoCo is missing.

The model
---------
The floor is a plane at height 0, the workspace's boundary a wall of thin
prisms just outside each edge (any simple polygon), each obstacle a static
prism; walls and obstacles are twice as tall as the objects. Each object is a
body with a free joint resting on the floor: a cylinder of its own radius for
a disc, a box for a rectangle, a convex prism for a convex polygon, one prism
per triangle of its outline for a polygon that is not convex, and the prism
of the 64-gon inscribed in it for an ellipse (smaller than the ellipse by at
most 0.12% of its semi-axes). Every object is as tall as its equivalent
radius (the radius of the disc of its area, ``HEIGHT_RATIO``), of density
``DENSITY`` (500 kg/m^3, a light wood), with sliding friction ``FRICTION``
(0.5) against the floor and each other.

Lengths: the scene is in metres, and ``unit`` says how many metres an
instance unit is; by default the median object is made 5 cm in equivalent
radius, whatever the units of the file (the report is in the instance's
units). Speeds are in metres and radians per second.

The gripper is a mocap body, welded to the object it carries for the length
of an action: it takes the object where it stands, lifts it by ``LIFT`` of
its height off the floor (so that the floor does not drag it; the walls,
obstacles and other objects are taller than that), drives it along the
action's path (each step of the path with a smooth start and stop, at
``speed`` along a slide and ``turn_speed`` through a turn), lowers it and
lets go; the objects then settle for ``SETTLE_S`` before the next action. A
turn goes through every angle between its two values, as in the plan. The
weld is stiff (its time constant twice the step) but gives a little: with
``grip="rigid"`` the carried object follows the path exactly instead (see
``execute``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ._rearrange import Instance, InstanceError, Plan, PlanError

__all__ = [
    "ActionReport",
    "Report",
    "SimulatorMissingError",
    "execute",
    "scene",
    "main",
]

DENSITY = 500.0
"""kg per cubic metre of every object."""
FRICTION = 0.5
"""Sliding friction of every contact (objects, floor, walls, obstacles)."""
HEIGHT_RATIO = 1.0
"""An object's height over its equivalent radius."""
LIFT = 0.05
"""How far the gripper lifts an object, as a share of its height."""
SETTLE_S = 0.2
"""Seconds the objects are left to settle after each action."""
TIMESTEP = 0.002
"""Seconds per simulation step."""
ELLIPSE_SIDES = 64
"""Sides of the polygon inscribed in an ellipse."""
CARRIED_RGBA = (0.95, 0.55, 0.1, 1.0)
"""The colour of the object the gripper carries (the others are blue)."""
MEDIAN_RADIUS_M = 0.05
"""The median object's equivalent radius in metres when ``unit`` is not given."""

_FLOOR = -1
_WALL = -2
_OBSTACLE = -3  # obstacle k is _OBSTACLE - k


class SimulatorMissingError(ImportError):
    """MuJoCo is not installed: ``pip install 'rearrange[sim]'``."""


def _mujoco() -> Any:
    try:
        import mujoco  # noqa: PLC0415 (optional dependency)
    except ImportError as e:
        raise SimulatorMissingError(
            "rearrange.sim runs plans in MuJoCo, which is not installed: "
            "pip install 'rearrange[sim]' (or pip install mujoco)"
        ) from e
    return mujoco


# ---------------------------------------------------------------- geometry


def _area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _ccw(poly: Any) -> np.ndarray:
    p = np.asarray(poly, dtype=float)
    return p if _area(p) > 0 else p[::-1].copy()


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def _is_convex(poly: np.ndarray) -> bool:
    n = len(poly)
    return all(_cross(poly[i], poly[(i + 1) % n], poly[(i + 2) % n]) >= 0 for i in range(n))


def _inside_triangle(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    return _cross(a, b, p) >= 0 and _cross(b, c, p) >= 0 and _cross(c, a, p) >= 0


def _triangulate(poly: Any) -> List[np.ndarray]:
    """Ear clipping of a simple polygon (either orientation) into triangles."""
    p = _ccw(poly)
    idx = list(range(len(p)))
    out: List[np.ndarray] = []
    guard = 0
    while len(idx) > 3 and guard < 10 * len(p) ** 2:
        guard += 1
        for k in range(len(idx)):
            i, j, l = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = p[i], p[j], p[l]
            if _cross(a, b, c) <= 0:
                continue  # reflex or flat: not an ear
            if any(_inside_triangle(p[m], a, b, c) for m in idx if m not in (i, j, l)):
                continue
            out.append(np.array([a, b, c]))
            del idx[k]
            break
        else:
            break  # no ear (numerically degenerate): keep what is left whole
    out.append(p[idx])
    return out


def _convex_pieces(poly: Any) -> List[np.ndarray]:
    p = _ccw(poly)
    return [p] if _is_convex(p) else _triangulate(p)


def _ellipse(a: float, b: float) -> np.ndarray:
    t = np.arange(ELLIPSE_SIDES) * (2 * math.pi / ELLIPSE_SIDES)
    return np.column_stack([a * np.cos(t), b * np.sin(t)])


def _equivalent_radius(shape: Dict[str, Any]) -> float:
    (kind, v), = shape.items()
    if kind == "disc":
        return float(v)
    if kind == "ellipse":
        return math.sqrt(float(v[0]) * float(v[1]))
    if kind == "rectangle":
        return math.sqrt(float(v[0]) * float(v[1]) / math.pi)
    return math.sqrt(abs(_area(np.asarray(v, dtype=float))) / math.pi)


def _shapes(instance: Instance) -> List[Dict[str, Any]]:
    given = instance.shapes
    if given is not None:
        return list(given)
    return [{"disc": float(r)} for r in instance.radii]


def _wall_pieces(workspace: np.ndarray, thickness: float) -> List[np.ndarray]:
    """Convex pieces covering a band of ``thickness`` just outside the
    boundary: per edge, the quadrilateral between the edge and its offset,
    whose ends follow the bisectors at the corners (the band of the offset
    polygon), cut in two triangles where it is not convex."""
    p = _ccw(workspace)
    n = len(p)
    normals = []
    for i in range(n):
        d = p[(i + 1) % n] - p[i]
        d = d / np.linalg.norm(d)
        normals.append(np.array([d[1], -d[0]]))  # outward for a ccw polygon
    offset = []
    for i in range(n):
        n0, n1 = normals[i - 1], normals[i]
        m = n0 + n1
        length = float(np.linalg.norm(m))
        if length <= 1e-12:  # the edges fold back on each other
            offset.append(p[i] + n1 * thickness)
            continue
        bisector = m / length
        reach = thickness / max(float(np.dot(bisector, n1)), 0.25)  # a mitre, capped at 4x on needles
        offset.append(p[i] + bisector * reach)
    pieces = []
    for i in range(n):
        j = (i + 1) % n
        quad = _ccw(np.array([p[i], p[j], offset[j], offset[i]]))
        if _is_convex(quad) and abs(_area(quad)) > 0:
            pieces.append(quad)
        else:
            pieces.extend(t for t in (np.array([p[i], p[j], offset[j]]), np.array([p[i], offset[j], offset[i]])) if abs(_area(t)) > 0)
    return pieces


# ------------------------------------------------------------------- scene


@dataclass
class _Scene:
    xml: str
    unit: float  # metres per instance unit
    heights: List[float]  # each object's half height, metres
    geom_owners: Dict[str, int]  # geom name -> owner code
    shapes: List[Dict[str, Any]]  # each object's outline, as the instance gives it
    radii: List[float]  # each object's equivalent radius, instance units


def _fmt(v: float) -> str:
    return repr(round(float(v), 9))


def _prism_mesh(name: str, poly: np.ndarray, half_height: float) -> str:
    vs = []
    for z in (-half_height, half_height):
        for x, y in poly:
            vs.extend([_fmt(x), _fmt(y), _fmt(z)])
    return f'    <mesh name="{name}" vertex="{" ".join(vs)}"/>'


def _build(instance: Instance, unit: Optional[float]) -> _Scene:
    shapes = _shapes(instance)
    radii = [_equivalent_radius(s) for s in shapes]
    if unit is None:
        median = float(np.median(radii)) if radii else 1.0
        unit = MEDIAN_RADIUS_M / median if median > 0 else 1.0
    if not (math.isfinite(unit) and unit > 0):
        raise ValueError(f"unit must be a positive number of metres, not {unit}")
    s = unit
    starts = np.asarray(instance.starts, dtype=float) * s
    start_angles = np.asarray(instance.start_angles, dtype=float)
    goals = np.asarray(instance.goals, dtype=float) * s
    goal_angles = np.asarray(instance.goal_angles, dtype=float)
    workspace = np.asarray(instance.workspace, dtype=float) * s
    heights = [HEIGHT_RATIO * r * s / 2 for r in radii]  # half heights
    tall = 2 * max(heights, default=0.05)  # walls' and obstacles' half height
    lo, hi = workspace.min(axis=0), workspace.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    thickness = max(min(radii, default=1.0) * s, 1e-3)
    edges = np.linalg.norm(np.roll(workspace, -1, axis=0) - workspace, axis=1)
    thickness = min(thickness, 0.3 * float(edges.min()))

    assets: List[str] = []
    world: List[str] = []
    owners: Dict[str, int] = {}
    world.append(
        f'    <geom name="floor" type="plane" pos="{_fmt(centre[0])} {_fmt(centre[1])} 0" '
        f'size="{_fmt(half[0] + 4 * thickness)} {_fmt(half[1] + 4 * thickness)} 0.1" rgba="0.85 0.83 0.78 1"/>'
    )
    owners["floor"] = _FLOOR
    for k, piece in enumerate(_wall_pieces(workspace, thickness)):
        name = f"wall_{k}"
        assets.append(_prism_mesh(name, piece, tall))
        world.append(f'    <geom name="{name}" type="mesh" mesh="{name}" pos="0 0 {_fmt(tall)}" rgba="0.55 0.55 0.6 1"/>')
        owners[name] = _WALL
    for o, obstacle in enumerate(instance.obstacles):
        for k, piece in enumerate(_convex_pieces(np.asarray(obstacle, dtype=float) * s)):
            name = f"obstacle_{o}_{k}"
            assets.append(_prism_mesh(name, piece, tall))
            world.append(f'    <geom name="{name}" type="mesh" mesh="{name}" pos="0 0 {_fmt(tall)}" rgba="0.4 0.4 0.45 1"/>')
            owners[name] = _OBSTACLE - o
    for i, shape in enumerate(shapes):
        (kind, v), = shape.items()
        h = heights[i]
        colour = "0.2 0.45 0.8 1"
        geoms: List[str] = []
        if kind == "disc":
            geoms.append(f'type="cylinder" size="{_fmt(float(v) * s)} {_fmt(h)}"')
        elif kind == "rectangle":
            geoms.append(f'type="box" size="{_fmt(float(v[0]) * s / 2)} {_fmt(float(v[1]) * s / 2)} {_fmt(h)}"')
        else:
            outline = _ellipse(float(v[0]), float(v[1])) if kind == "ellipse" else np.asarray(v, dtype=float)
            for k, piece in enumerate(_convex_pieces(outline * s)):
                mesh = f"object_{i}_{k}"
                assets.append(_prism_mesh(mesh, piece, h))
                geoms.append(f'type="mesh" mesh="{mesh}"')
        gx, gy = goals[i]
        if kind == "disc":
            marker = f'type="cylinder" size="{_fmt(float(v) * s)} 0.0005"'
        elif kind == "rectangle":
            marker = f'type="box" size="{_fmt(float(v[0]) * s / 2)} {_fmt(float(v[1]) * s / 2)} 0.0005"'
        elif kind == "ellipse":
            marker = f'type="ellipsoid" size="{_fmt(float(v[0]) * s)} {_fmt(float(v[1]) * s)} 0.0005"'
        else:
            marker = f'type="cylinder" size="{_fmt(0.2 * radii[i] * s)} 0.0005"'
        world.append(
            f'    <site name="goal_{i}" {marker} pos="{_fmt(gx)} {_fmt(gy)} 0.0005" '
            f'euler="0 0 {_fmt(goal_angles[i])}" rgba="0.3 0.75 0.4 0.5"/>'
        )
        x, y = starts[i]
        body = [
            f'    <body name="object_{i}" pos="{_fmt(x)} {_fmt(y)} {_fmt(h)}" euler="0 0 {_fmt(start_angles[i])}">',
            f'      <freejoint name="object_{i}"/>',
        ]
        for k, g in enumerate(geoms):
            name = f"object_{i}" if len(geoms) == 1 else f"object_{i}_{k}"
            body.append(f'      <geom name="{name}" {g} rgba="{colour}"/>')
            owners[name] = i
        body.append("    </body>")
        world.extend(body)
    world.append('    <body name="gripper" mocap="true" pos="0 0 0"/>')
    welds = [
        f'    <weld name="grip_{i}" body1="gripper" body2="object_{i}" relpose="0 0 0 1 0 0 0" active="false" solref="{_fmt(2 * TIMESTEP)} 1"/>'
        for i in range(len(shapes))
    ]
    extent = float(np.max(hi - lo))
    xml = "\n".join(
        [
            '<mujoco model="rearrange">',
            '  <compiler angle="radian"/>',
            f'  <option timestep="{TIMESTEP}" integrator="implicitfast"/>',
            f'  <statistic center="{_fmt(centre[0])} {_fmt(centre[1])} 0" extent="{_fmt(extent)}"/>',
            f'  <default><geom density="{DENSITY}" friction="{FRICTION} 0.005 0.0001"/></default>',
            '  <visual><global offwidth="1280" offheight="960"/>'
            '<headlight ambient="0.25 0.25 0.25" diffuse="0.35 0.35 0.35"/></visual>',
            "  <asset>",
            *assets,
            "  </asset>",
            "  <worldbody>",
            f'    <light pos="{_fmt(centre[0])} {_fmt(centre[1])} {_fmt(3 * extent)}" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5"/>',
            *world,
            "  </worldbody>",
            "  <equality>",
            *welds,
            "  </equality>",
            "</mujoco>",
            "",
        ]
    )
    return _Scene(xml, s, heights, owners, shapes, radii)


def scene(instance: Instance, unit: Optional[float] = None) -> str:
    """An MJCF model of the table at the instance's start: the floor, walls
    along the workspace's boundary, obstacles as static prisms, each object a
    body with a free joint named ``object_i`` and its collision geometry, and
    the mocap body ``gripper`` with a weld ``grip_i`` (inactive) to each
    object. ``unit`` is metres per instance unit (by default the median object
    is 5 cm in equivalent radius). Needs no MuJoCo to write."""
    return _build(instance, unit).xml


# ------------------------------------------------------------------ report


@dataclass
class ActionReport:
    """What happened during one action (lengths in the instance's units)."""

    index: int
    object: int
    contacts: int
    """Contact points deeper than the tolerance, summed over the steps."""
    deepest: float
    """The deepest penetration between the carried object and anything but
    the floor, or between two objects, during the action (0 if none)."""
    pair: Optional[Tuple[str, str]]
    """The two bodies of that deepest contact."""
    pushed: float
    """How far the object at rest that moved most was pushed."""
    pushed_object: Optional[int]
    tracking: float
    """The largest distance between the carried object and the gripper."""
    pairs: List[Tuple[str, str, float]] = field(default_factory=list)
    """Every pair in contact deeper than the tolerance, with its deepest
    penetration, deepest first."""

    def to_dict(self) -> Dict[str, Any]:
        return {
            "index": self.index,
            "object": self.object,
            "contacts": self.contacts,
            "deepest": self.deepest,
            "pair": list(self.pair) if self.pair else None,
            "pushed": self.pushed,
            "pushed_object": self.pushed_object,
            "tracking": self.tracking,
            "pairs": [[a, b, d] for a, b, d in self.pairs],
        }


@dataclass
class Report:
    """A plan's run in MuJoCo. ``ok`` when no action had a contact deeper
    than ``contact_tolerance`` (between objects, or of an object with a wall
    or obstacle) and every object ended within ``goal_tolerance`` of its
    goal (lengths in the instance's units)."""

    ok: bool
    actions: List[ActionReport]
    goal_errors: np.ndarray
    """Each object's distance from its goal at the end."""
    angle_errors: np.ndarray
    """Each object's angle off the one its last action put it at (radians;
    0 for a disc, whose angle never matters)."""
    contact_tolerance: float
    goal_tolerance: float
    first_failure: Optional[int]
    """The first action with a contact beyond the tolerance, or ``None``."""
    simulated_s: float
    """Simulated seconds."""
    wall_s: float
    """Seconds the run took."""
    message: str = ""
    unit: float = 1.0
    """Metres per instance unit in the scene."""
    frames: List[Tuple[float, int, np.ndarray]] = field(default_factory=list, repr=False)
    """With ``frame_every``: (simulated second, action index or -1 before
    the first, RGB image of shape (height, width, 3)) per picture."""

    def to_dict(self) -> Dict[str, Any]:
        return {
            "ok": self.ok,
            "message": self.message,
            "first_failure": self.first_failure,
            "contact_tolerance": self.contact_tolerance,
            "goal_tolerance": self.goal_tolerance,
            "max_goal_error": float(self.goal_errors.max(initial=0.0)),
            "goal_errors": [float(e) for e in self.goal_errors],
            "angle_errors": [float(e) for e in self.angle_errors],
            "simulated_s": self.simulated_s,
            "wall_s": self.wall_s,
            "unit_m": self.unit,
            "actions": [a.to_dict() for a in self.actions],
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)

    def __str__(self) -> str:
        return self.message


# --------------------------------------------------------------- execution


def _smooth(u: float) -> float:
    return u * u * (3 - 2 * u)


def _yaw_quat(theta: float) -> np.ndarray:
    return np.array([math.cos(theta / 2), 0.0, 0.0, math.sin(theta / 2)])


def _yaw(quat: np.ndarray) -> float:
    w, x, y, z = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _label(owner: int) -> str:
    if owner >= 0:
        return f"object {owner}"
    if owner == _WALL:
        return "wall"
    if owner == _FLOOR:
        return "floor"
    return f"obstacle {_OBSTACLE - owner}"


def execute(
    instance: Instance,
    plan: Plan,
    speed: float = 0.2,
    turn_speed: float = 1.0,
    contact_tolerance: Optional[float] = None,
    goal_tolerance: Optional[float] = None,
    unit: Optional[float] = None,
    frame_every: Optional[float] = None,
    frame_size: Tuple[int, int] = (480, 640),
    grip: str = "weld",
) -> Report:
    """Runs ``plan`` on ``instance`` in MuJoCo and reports each action's
    contacts, the pushes it gave the objects at rest and how far each object
    ends from its goal. ``speed`` (m/s) and ``turn_speed`` (rad/s) are the
    gripper's top speeds; the tolerances are in the instance's units (by
    default 1% and 5% of the smallest object's equivalent radius).

    Does not check the plan first (``rearrange.check`` does that): an invalid
    move is run as it is and shows as contacts. Raises ``ValueError`` for a
    plan that is not solved or does not fit the instance, and
    ``SimulatorMissingError`` when MuJoCo is not installed.

    With ``frame_every`` (simulated seconds), pictures of the run are taken
    that often, from a camera above the table, into ``Report.frames``
    (``frame_size`` is height and width; needs an OpenGL context, such as
    ``MUJOCO_GL=egl`` on a machine without a display).

    ``grip="weld"`` holds the carried object by MuJoCo's weld constraint,
    as a gripper does: stiff but not rigid, so the object trails the
    gripper by a little (``ActionReport.tracking``, about 3% of a 5 cm
    object at 0.2 m/s along the path) and turns a hair under the forces on
    it; a slide that grazes another object (touching is allowed) can then
    press on it and drag it along by friction. ``grip="rigid"`` sets the
    carried object's pose and velocity to the gripper's at every step: it
    follows the path exactly and the others answer physically, which tells
    the plan's geometry apart from the grip's give."""
    mujoco = _mujoco()
    t0 = time.perf_counter()
    if not (speed > 0 and turn_speed > 0):
        raise ValueError("speed and turn_speed must be positive")
    if grip not in ("weld", "rigid"):
        raise ValueError(f"grip must be 'weld' or 'rigid', not {grip!r}")
    n = instance.n
    if plan.status != "solved":
        raise ValueError(f"the plan's status is '{plan.status}': it has no actions to run")
    for k, a in enumerate(plan.actions):
        if not 0 <= a.object < n:
            raise ValueError(f"action {k} moves object {a.object}, but the instance has {n} objects")
        if len(a.path) == 0:
            raise ValueError(f"action {k} has an empty path")
    sc = _build(instance, unit)
    s = sc.unit
    smallest = min(sc.radii, default=1.0)
    ctol = 0.01 * smallest if contact_tolerance is None else float(contact_tolerance)
    gtol = 0.05 * smallest if goal_tolerance is None else float(goal_tolerance)

    model = mujoco.MjModel.from_xml_string(sc.xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    owner = np.full(model.ngeom, _FLOOR, dtype=int)
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
        owner[g] = sc.geom_owners.get(name, _FLOOR)
    qadr = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"object_{i}")] for i in range(n)]
    qadr_arr = np.array(qadr, dtype=int)
    vadr = [model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"object_{i}")] for i in range(n)]
    rigid = grip == "rigid"
    weld = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, f"grip_{i}") for i in range(n)]
    gripper = int(model.body_mocapid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "gripper")])
    dt = model.opt.timestep
    steps_done = 0
    frames: List[Tuple[float, int, np.ndarray]] = []
    renderer = None
    camera = None
    every = 0
    if frame_every is not None:
        if not frame_every > 0:
            raise ValueError("frame_every must be a positive number of seconds")
        every = max(1, int(round(frame_every / dt)))
        renderer = mujoco.Renderer(model, int(frame_size[0]), int(frame_size[1]))
        camera = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(model, camera)
        camera.elevation = -75.0
        camera.azimuth = 90.0
        camera.distance = 1.9 * float(model.stat.extent)
        camera.lookat[:] = model.stat.center
    current = [-1]

    def positions() -> np.ndarray:
        return np.column_stack([data.qpos[qadr_arr], data.qpos[qadr_arr + 1]])

    def pose(i: int) -> Tuple[np.ndarray, np.ndarray]:
        a = qadr[i]
        return data.qpos[a : a + 3].copy(), data.qpos[a + 3 : a + 7].copy()

    state: Dict[str, Any] = dict(contacts=0, deepest=0.0, pair=None, tracking=0.0, pairs={})

    def step(carried: int) -> None:
        nonlocal steps_done
        mujoco.mj_step(model, data)
        steps_done += 1
        if renderer is not None and steps_done % every == 0:
            renderer.update_scene(data, camera)
            frames.append((steps_done * dt, current[0], renderer.render().copy()))
        ncon = data.ncon
        if ncon:
            con = data.contact
            geom = np.asarray(con.geom)[:ncon] if hasattr(con, "geom") else np.column_stack([con.geom1, con.geom2])[:ncon]
            dist = np.asarray(con.dist)[:ncon]
            o1, o2 = owner[geom[:, 0]], owner[geom[:, 1]]
            # Contacts that matter: object-object, or an object (the carried one,
            # or one pushed) against a wall or obstacle; never the floor.
            keep = (o1 != _FLOOR) & (o2 != _FLOOR) & ((o1 >= 0) | (o2 >= 0))
            if keep.any():
                depth = -dist[keep] / s
                deep = depth > ctol
                if deep.any():
                    state["contacts"] += int(np.count_nonzero(deep))
                    for a, b, d in zip(o1[keep][deep], o2[keep][deep], depth[deep]):
                        key = tuple(sorted((_label(int(a)), _label(int(b)))))
                        if d > state["pairs"].get(key, 0.0):
                            state["pairs"][key] = float(d)
                j = int(np.argmax(depth))
                if depth[j] > state["deepest"]:
                    state["deepest"] = float(depth[j])
                    a, b = int(o1[keep][j]), int(o2[keep][j])
                    state["pair"] = tuple(sorted((_label(a), _label(b))))
        if carried >= 0:
            p, _ = pose(carried)
            gap = float(np.linalg.norm(p[:2] - data.mocap_pos[gripper][:2])) / s
            state["tracking"] = max(state["tracking"], gap)

    def drive(carried: int, frm: np.ndarray, to: np.ndarray, shortest: bool = False) -> None:
        """Moves the gripper from pose ``frm`` to ``to`` ([x, y, z, theta],
        metres), turning through every angle between the two values (the
        plan's turns), or the shorter way round with ``shortest``."""
        dist = float(np.linalg.norm(to[:3] - frm[:3]))
        delta = _wrap(to[3] - frm[3]) if shortest else float(to[3] - frm[3])
        duration = 1.5 * max(dist / speed, abs(delta) / turn_speed)
        count = max(1, int(math.ceil(duration / dt)))
        a, v = qadr[carried], vadr[carried]
        for k in range(1, count + 1):
            u = _smooth(k / count)
            du = (_smooth(k / count) - _smooth((k - 1) / count)) / dt
            data.mocap_pos[gripper] = frm[:3] + (to[:3] - frm[:3]) * u
            data.mocap_quat[gripper] = _yaw_quat(frm[3] + delta * u)
            if rigid:
                data.qpos[a : a + 3] = data.mocap_pos[gripper]
                data.qpos[a + 3 : a + 7] = data.mocap_quat[gripper]
                data.qvel[v : v + 3] = (to[:3] - frm[:3]) * du
                data.qvel[v + 3 : v + 6] = (0.0, 0.0, delta * du)
            step(carried)

    def settle(seconds: float) -> None:
        for _ in range(max(1, int(round(seconds / dt)))):
            step(-1)

    settle(SETTLE_S)
    reports: List[ActionReport] = []
    intended = np.asarray(instance.start_angles, dtype=float).copy()
    for k, action in enumerate(plan.actions):
        i = action.object
        current[0] = k
        state.update(contacts=0, deepest=0.0, pair=None, tracking=0.0, pairs={})
        rest = positions()
        p, q = pose(i)
        h = sc.heights[i]
        lifted = h * (1 + LIFT)
        data.mocap_pos[gripper] = p
        data.mocap_quat[gripper] = q
        data.eq_active[weld[i]] = 1
        geoms_i = owner == i
        colour = model.geom_rgba[geoms_i].copy()
        model.geom_rgba[geoms_i] = CARRIED_RGBA
        path = np.asarray(action.path, dtype=float) * s
        angles = np.asarray(action.angles, dtype=float)
        here = np.array([p[0], p[1], p[2], _yaw(q)])
        first = np.array([path[0][0], path[0][1], lifted, angles[0]])
        drive(i, here, first, shortest=True)
        for j in range(1, len(path)):
            nxt = np.array([path[j][0], path[j][1], lifted, angles[j]])
            drive(i, first, nxt)
            first = nxt
        down = first.copy()
        down[2] = h
        drive(i, first, down)
        data.eq_active[weld[i]] = 0
        model.geom_rgba[geoms_i] = colour
        intended[i] = angles[-1]
        settle(SETTLE_S)
        moved = np.linalg.norm(positions() - rest, axis=1) / s
        moved[i] = 0.0
        pushed_object = int(np.argmax(moved)) if n > 1 else None
        reports.append(
            ActionReport(
                index=k,
                object=i,
                contacts=state["contacts"],
                pairs=sorted(((a, b, d) for (a, b), d in state["pairs"].items()), key=lambda x: -x[2]),
                deepest=state["deepest"],
                pair=state["pair"],
                pushed=float(moved.max(initial=0.0)),
                pushed_object=pushed_object if n > 1 and moved.max() > 0 else None,
                tracking=state["tracking"],
            )
        )
    final = positions() / s
    goals = np.asarray(instance.goals, dtype=float)
    goal_errors = np.linalg.norm(final - goals, axis=1) if n else np.zeros(0)
    angle_errors = np.array(
        [0.0 if "disc" in sc.shapes[i] else abs(_wrap(_yaw(pose(i)[1]) - intended[i])) for i in range(n)]
    )
    if renderer is not None:
        getattr(renderer, "close", lambda: None)()
    first_failure = next((r.index for r in reports if r.contacts > 0), None)
    far = [i for i in range(n) if goal_errors[i] > gtol]
    ok = first_failure is None and not far
    if ok:
        message = (
            f"ok: {len(reports)} actions ran with no contact deeper than {ctol:.3g}; "
            f"every object within {float(goal_errors.max(initial=0.0)):.3g} of its goal"
        )
    elif first_failure is not None:
        bad = reports[first_failure]
        one, other = bad.pair if bad.pair else ("?", "?")
        message = (
            f"not ok: action {bad.index} (object {bad.object}) has {one} and {other} "
            f"{bad.deepest:.3g} deep (tolerance {ctol:.3g})"
        )
    else:
        worst = max(far, key=lambda i: goal_errors[i])
        message = f"not ok: object {worst} ends {goal_errors[worst]:.3g} from its goal (tolerance {gtol:.3g})"
    return Report(
        ok=ok,
        actions=reports,
        goal_errors=goal_errors,
        angle_errors=angle_errors,
        contact_tolerance=ctol,
        goal_tolerance=gtol,
        first_failure=first_failure,
        simulated_s=steps_done * dt,
        wall_s=time.perf_counter() - t0,
        message=message,
        unit=s,
        frames=frames,
    )


# ------------------------------------------------------------ command line


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m rearrange.sim INSTANCE PLAN [--report FILE.json]``: 0 ok,
    1 not ok (the first offending action named), 2 bad input or no MuJoCo."""
    parser = argparse.ArgumentParser(
        prog="python -m rearrange.sim",
        description="Runs a plan in the MuJoCo physics simulator and reports the contacts between objects.",
    )
    parser.add_argument("instance", help="the instance file (JSON)")
    parser.add_argument("plan", help="the plan file (JSON), as `rearrange solve` writes it")
    parser.add_argument("--report", help="write the report here as JSON")
    parser.add_argument("--speed", type=float, default=0.2, help="the gripper's top speed, m/s (default 0.2)")
    parser.add_argument("--turn-speed", type=float, default=1.0, help="its top turning speed, rad/s (default 1)")
    parser.add_argument("--contact-tolerance", type=float, help="instance units (default 1%% of the smallest object)")
    parser.add_argument("--goal-tolerance", type=float, help="instance units (default 5%% of the smallest object)")
    parser.add_argument("--unit", type=float, help="metres per instance unit (default: the median object 5 cm)")
    parser.add_argument(
        "--grip",
        choices=["weld", "rigid"],
        default="weld",
        help="weld: the gripper holds by a stiff weld (default); rigid: the carried object follows the path exactly",
    )
    parser.add_argument("--scene", help="write the MJCF model here and stop")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        instance = Instance.load(args.instance)
    except (InstanceError, OSError) as e:
        print(f"error: {args.instance}: {e}", file=sys.stderr)
        return 2
    try:
        if args.scene:
            _write(args.scene, scene(instance, unit=args.unit))
            return 0
        with open(args.plan, encoding="utf-8") as f:
            plan = Plan.from_json(f.read())
    except (PlanError, OSError, ValueError) as e:
        print(f"error: {args.plan}: {e}", file=sys.stderr)
        return 2
    try:
        report = execute(
            instance,
            plan,
            speed=args.speed,
            turn_speed=args.turn_speed,
            contact_tolerance=args.contact_tolerance,
            goal_tolerance=args.goal_tolerance,
            unit=args.unit,
            grip=args.grip,
        )
    except SimulatorMissingError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"error: {args.plan}: {e}", file=sys.stderr)
        return 2
    if args.report:
        _write(args.report, report.to_json() + "\n")
    print(report.message)
    return 0 if report.ok else 1


def _write(path: str, text: str) -> None:
    """Writes whole or not at all: a temporary file beside ``path``, renamed."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".rearrange-sim-")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


if __name__ == "__main__":
    sys.exit(main())
