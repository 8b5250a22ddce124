"""rearrange.sim: plans run in MuJoCo, against the exact checker's verdicts."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rearrange
from rearrange import sim

# CI requires the Python tests, and with them MuJoCo (the `sim` extra).
if os.environ.get("REARRANGE_REQUIRE_PYTHON"):
    import mujoco
else:
    mujoco = pytest.importorskip("mujoco")

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data"
BINARY = os.environ.get("REARRANGE_BIN", str(REPO / "target" / "release" / "rearrange"))


def solved(inst: rearrange.Instance) -> rearrange.Plan:
    plan = rearrange.solve(inst, time_limit=60)
    assert plan.solved, plan.status
    plan.check(inst)
    return plan


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """The files of `rearrange demo` (a built-in seeded table and its plan)."""
    if not Path(BINARY).exists():
        pytest.skip(f"no command line at {BINARY}")
    out = tmp_path_factory.mktemp("demo")
    subprocess.run([BINARY, "demo", "--out", str(out)], check=True, capture_output=True)
    return out / "instance.json", out / "plan.json"


def run_cli(*args: str, hide_mujoco: bool = False) -> subprocess.CompletedProcess:
    code = "import sys\n"
    if hide_mujoco:
        code += "sys.modules['mujoco'] = None\n"
    code += "from rearrange import sim\nsys.exit(sim.main(sys.argv[1:]))\n"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True)


def test_the_demo_plan_runs_with_no_contact_and_ends_at_its_goals(demo, tmp_path):
    instance, plan = demo
    report_file = tmp_path / "report.json"
    done = subprocess.run(
        [sys.executable, "-m", "rearrange.sim", str(instance), str(plan), "--report", str(report_file)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.startswith("ok:")
    report = json.loads(report_file.read_text())
    assert report["ok"] and report["first_failure"] is None
    assert len(report["actions"]) == len(json.loads(plan.read_text())["actions"])
    assert report["max_goal_error"] <= report["goal_tolerance"]
    for a in report["actions"]:
        assert a["contacts"] == 0
        assert a["deepest"] <= report["contact_tolerance"]
        assert a["pushed"] < report["goal_tolerance"]


@pytest.mark.parametrize(
    "name",
    ["ring5.json", "tangent.json", "pocket_swap.json", "two_rings.json", "obstacle_room.json", "shapes_swap.json", "room"],
)
def test_the_fixtures_plans_run_cleanly(name):
    if name == "room":
        # The L-shaped room with a pillar of the format's docs: walls along
        # a polygon that is not convex.
        inst = rearrange.Instance(
            {"polygon": [[0, 0], [12, 0], [12, 5], [5, 5], [5, 12], [0, 12]]},
            [[2, 10], [10.5, 2.5]],
            [[10.5, 2.5], [2, 10]],
            radius=1.0,
            obstacles=[[[7, 1.8], [8, 1.8], [8, 2.8], [7, 2.8]]],
        )
    else:
        inst = rearrange.Instance.load(DATA / name)
    report = sim.execute(inst, solved(inst))
    assert report.ok, report.message
    assert all(a.contacts == 0 for a in report.actions)
    assert report.goal_errors.max() <= report.goal_tolerance
    assert report.angle_errors.max() < 0.01


def test_the_rigid_grip_follows_the_path_exactly(demo):
    instance, plan_file = demo
    inst = rearrange.Instance.load(instance)
    plan = rearrange.Plan.from_json(Path(plan_file).read_text())
    weld = sim.execute(inst, plan)
    rigid = sim.execute(inst, plan, grip="rigid")
    assert weld.ok and rigid.ok
    assert max(a.tracking for a in rigid.actions) < 1e-3  # one step of motion
    assert max(a.tracking for a in weld.actions) > 1e-3  # the weld gives a little
    # The plan's paths only touch: the rigid replay pushes nothing and puts
    # every disc on its goal (to the settling of the contacts).
    assert max(a.pushed for a in rigid.actions) < 1e-3
    assert rigid.goal_errors.max() < 1e-3 <= weld.goal_errors.max() + 1e-3
    with pytest.raises(ValueError, match="grip"):
        sim.execute(inst, plan, grip="magnetic")


def test_objects_of_any_shape_run_cleanly():
    # Boxes, an L-bracket (not convex: a prism per triangle), ellipses, discs.
    inst = rearrange.generate(
        8,
        0.2,
        seed=2,
        shapes=["rect:2x0.8", "polygon:-1:-0.5/1:-0.5/1:0.5/0:0.5/0:1/-1:1", "ellipse:1.2x0.6", "disc:0.7"],
    )
    plan = solved(inst)
    report = sim.execute(inst, plan)
    assert report.ok, report.message
    assert any(np.any(np.diff(a.angles) != 0) for a in plan.actions), "no action turns"
    assert report.angle_errors.max() < 0.01


def test_a_move_through_another_disc_is_reported_with_its_action_and_pair(demo, tmp_path):
    instance_file, plan_file = demo
    inst = rearrange.Instance.load(instance_file)
    plan = json.loads(plan_file.read_text())
    # The third action goes straight to its end instead, through whatever is
    # in the way: the first disc whose centre lies near that segment.
    k = 2
    action = plan["actions"][k]
    a, b = np.array(action["path"][0][:2]), np.array(action["path"][-1][:2])
    mover = action["object"]
    before = {}
    for earlier in plan["actions"][:k]:
        before[earlier["object"]] = earlier["path"][-1][:2]
    where = {i: before.get(i, inst.starts[i]) for i in range(inst.n) if i != mover}
    r = inst.radii

    def gap(i: int) -> float:
        p = np.asarray(where[i])
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
        return float(np.linalg.norm(a + t * (b - a) - p)) - r[i] - r[mover]

    hit = min(where, key=gap)
    if gap(hit) > -0.5:
        # No disc stands across that segment: go through the nearest one.
        p = np.asarray(where[hit])
        action["path"] = [a.tolist(), p.tolist(), b.tolist()]
    else:
        action["path"] = [a.tolist(), b.tolist()]
    edited = tmp_path / "edited.json"
    edited.write_text(json.dumps(plan))
    with pytest.raises(rearrange.InvalidPlanError):
        rearrange.check(inst, rearrange.Plan.from_json(edited.read_text()))
    report = sim.execute(inst, rearrange.Plan.from_json(edited.read_text()))
    assert not report.ok
    assert report.first_failure == k
    bad = report.actions[k]
    # The struck disc is shoved aside, so how deep the two meet depends on
    # the plan (0.03 to over 0.1 here); deeper than the tolerance a clean run
    # keeps within, and the push, are what the report must show.
    assert bad.contacts > 0 and bad.deepest > report.contact_tolerance
    assert f"object {mover}" in bad.pair, bad.pair
    assert f"object {hit}" in bad.pair, (bad.pair, hit)
    assert bad.pushed > report.goal_tolerance and bad.pushed_object is not None
    # The command line names the action and exits 1; the report is written.
    out = tmp_path / "report.json"
    done = run_cli(str(instance_file), str(edited), "--report", str(out))
    assert done.returncode == 1, done.stdout + done.stderr
    assert f"action {k}" in done.stdout and f"object {hit}" in done.stdout
    assert json.loads(out.read_text())["first_failure"] == k


def test_a_tray_of_touching_discs_is_no_false_alarm():
    # Four discs in a row, each touching the next and the tray's floor and
    # back walls: the last slides along the front wall to the far end, still
    # touching the wall, and the first slides into the gap it left.
    inst = rearrange.Instance(
        {"width": 12, "height": 2},
        [[1, 1], [3, 1], [5, 1], [7, 1]],
        [[3, 1], [5, 1], [7, 1], [11, 1]],
        radius=1,
    )
    plan = solved(inst)
    report = sim.execute(inst, plan)
    assert report.ok, report.message
    # The discs did touch (deepest contact at most the tolerance, but not nothing).
    assert 0 < max(a.deepest for a in report.actions) <= report.contact_tolerance


def test_the_scene_is_a_model_of_the_table():
    inst = rearrange.Instance.load(DATA / "l_room.json")
    xml = sim.scene(inst)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert model.nbody == 1 + inst.n + 1  # the world, the objects, the gripper
    for i in range(inst.n):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"object_{i}")
        assert body >= 0
        assert np.allclose(data.xpos[body][:2], inst.starts[i] * 0.05 / inst.radii[i])
    # No wall covers a point of the room: a ray straight down onto points
    # spread over the workspace meets the floor, never a wall.
    ws = inst.workspace
    unit = 0.05 / float(np.median(inst.radii))
    floor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    lo, hi = ws.min(axis=0), ws.max(axis=0)
    geomid = np.zeros(1, dtype=np.int32)
    checked = 0
    for x in np.linspace(lo[0] + 1e-3, hi[0] - 1e-3, 25):
        for y in np.linspace(lo[1] + 1e-3, hi[1] - 1e-3, 25):
            if not inside(ws, x, y):
                continue
            d = mujoco.mj_ray(model, data, np.array([x * unit, y * unit, 10.0]), np.array([0, 0, -1.0]), None, 1, -1, geomid)
            assert d > 0
            hit = int(geomid[0])
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, hit)
            assert hit == floor or name.startswith(("object_", "obstacle_")), (x, y, name)
            checked += 1
    assert checked > 100
    # The scene needs no MuJoCo to write: the same text without it.
    code = (
        "import sys; sys.modules['mujoco'] = None\n"
        "import rearrange\nfrom rearrange import sim\n"
        f"print(sim.scene(rearrange.Instance.load({str(DATA / 'l_room.json')!r})), end='')\n"
    )
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == xml


def inside(poly: np.ndarray, x: float, y: float) -> bool:
    n, c = len(poly), False
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            c = not c
    return c


def test_without_mujoco_the_message_names_the_extra(demo, monkeypatch):
    instance, plan = demo
    done = run_cli(str(instance), str(plan), hide_mujoco=True)
    assert done.returncode == 2
    assert "rearrange[sim]" in done.stderr, done.stderr
    monkeypatch.setitem(sys.modules, "mujoco", None)
    inst = rearrange.Instance.load(instance)
    with pytest.raises(sim.SimulatorMissingError, match=r"rearrange\[sim\]"):
        sim.execute(inst, rearrange.Plan.from_json(Path(plan).read_text()))
    assert isinstance(sim.SimulatorMissingError(), ImportError)


def test_bad_input_exits_2_and_writes_no_report(demo, tmp_path):
    instance, plan = demo
    out = tmp_path / "report.json"
    cases = [
        (str(tmp_path / "missing.json"), str(plan)),
        (str(instance), str(tmp_path / "missing.json")),
    ]
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    cases.append((str(instance), str(broken)))
    wrong = json.loads(Path(plan).read_text())
    wrong["actions"][0]["object"] = 99
    wrong_file = tmp_path / "wrong.json"
    wrong_file.write_text(json.dumps(wrong))
    cases.append((str(instance), str(wrong_file)))
    unsolved = tmp_path / "timeout.json"
    unsolved.write_text(json.dumps({"status": "timeout", "planner": "lazy", "actions": [], "stats": {}}))
    cases.append((str(instance), str(unsolved)))
    for inst_arg, plan_arg in cases:
        done = run_cli(inst_arg, plan_arg, "--report", str(out))
        assert done.returncode == 2, (inst_arg, plan_arg, done.stdout, done.stderr)
        assert done.stderr.startswith("error:"), done.stderr
        assert "Traceback" not in done.stderr
        assert not out.exists()
    assert "99" in run_cli(str(instance), str(wrong_file)).stderr


def test_frames_of_a_run_picture_the_table_and_the_carried_object():
    # Offscreen pictures need an OpenGL context (EGL here); a machine with no
    # such library skips, saying so.
    code = (
        "import json, numpy as np, rearrange\n"
        "from rearrange import sim\n"
        f"inst = rearrange.Instance.load({str(DATA / 'ring5.json')!r})\n"
        "plan = rearrange.solve(inst, time_limit=60)\n"
        "r = sim.execute(inst, plan, frame_every=0.25, frame_size=(60, 80))\n"
        "orange = [int(((f[:, :, 0] > 200) & (f[:, :, 1] > 90) & (f[:, :, 1] < 180) & (f[:, :, 2] < 70)).sum()) for _, _, f in r.frames]\n"
        "print(json.dumps({'ok': r.ok, 'frames': len(r.frames), 'shape': list(r.frames[0][2].shape),\n"
        "  'actions': sorted({k for _, k, _ in r.frames}), 'orange': orange, 'n': len(plan.actions)}))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env={**os.environ, "MUJOCO_GL": "egl"}
    )
    if done.returncode != 0 and ("OpenGL" in done.stderr or "EGL" in done.stderr or "GL" in done.stderr):
        pytest.skip(f"no OpenGL context for offscreen pictures: {done.stderr.strip().splitlines()[-1]}")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["ok"] and out["shape"] == [60, 80, 3]
    assert out["frames"] > 10
    assert set(range(out["n"])) <= set(out["actions"])  # a picture during every action
    # The carried object shows in the carried colour during the run, and none
    # is carried in the last picture (after the last object settled).
    assert max(out["orange"]) > 0 and out["orange"][-1] == 0
