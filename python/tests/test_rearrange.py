"""The Python package against known answers, the command line and itself."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import rearrange

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data"


def fixture(name: str) -> rearrange.Instance:
    return rearrange.Instance.load(DATA / name)


def test_a_ring_of_five_needs_six_actions():
    inst = fixture("ring5.json")
    for planner in ["optimal", None]:
        plan = rearrange.solve(inst, planner=planner, time_limit=60)
        assert plan.status == "solved"
        assert len(plan.actions) == 6
        assert plan.buffers_used == 1
        assert plan.stats["lower_bound"] == 6
    assert rearrange.solve(inst, planner="dfs-dp").status == "not_monotone"


def test_instances_expose_numpy_arrays_and_round_trip():
    inst = rearrange.generate(10, 0.2, seed=4)
    assert inst.n == 10
    assert inst.starts.shape == (10, 2) and inst.starts.dtype == np.float64
    assert inst.goals.shape == (10, 2)
    assert inst.buffers.shape == (0, 2)
    assert abs(inst.density - 0.2) < 1e-12
    again = rearrange.Instance.from_json(inst.to_json())
    assert np.array_equal(again.starts, inst.starts)
    # From a dict holding numpy arrays.
    d = json.loads(inst.to_json())
    d["starts"] = np.array(d["starts"])
    made = rearrange.Instance.from_dict(d)
    assert np.array_equal(made.goals, inst.goals)
    monotone = rearrange.Instance.generate(8, 0.1, seed=1, kind="monotone")
    assert rearrange.solve(monotone, planner="dfs-dp").status == "solved"


def test_objects_of_any_shape_slide_and_turn():
    # An arrow-like polygon in a corridor must face the other way: it turns
    # only in the room past x = 6.
    inst = rearrange.Instance(
        {"width": 12, "height": 6},
        [[2, 3, 0], [9, 1]],
        [[2, 3, np.pi], [9, 5]],
        obstacles=[[[0, 0], [6, 0], [6, 2.3], [0, 2.3]], [[0, 3.7], [6, 3.7], [6, 6], [0, 6]]],
        shapes=[{"polygon": [[-1.5, -0.5], [1.5, -0.5], [1.5, 0.5], [-0.5, 0.5]]}, {"disc": 0.6}],
    )
    assert inst.shapes[1] == {"disc": 0.6}
    assert np.allclose(inst.goal_angles, [np.pi, 0.0])
    assert np.allclose(inst.start_angles, [0.0, 0.0])
    plan = rearrange.solve(inst, planner="lazy")
    assert plan.status == "solved" and len(plan.actions) == 2
    turn = next(a for a in plan.actions if a.object == 0)
    assert turn.angles.shape == (len(turn.path),)
    assert abs(turn.angles[-1] - np.pi) < 1e-9
    steps = np.flatnonzero(np.diff(turn.angles) != 0)
    assert len(steps) > 0 and all(turn.path[k][0] > 7.5 for k in steps)
    rearrange.check(inst, plan)
    assert fixture("ring5.json").shapes is None


def test_the_generator_makes_objects_of_any_shape():
    made = rearrange.generate(
        6, 0.2, seed=4, shapes=["rect:2x1", {"ellipse": [1.5, 0.8]}], mix=[2, 1]
    )
    assert made.shapes[:4] == [{"rectangle": [2.0, 1.0]}] * 4
    assert made.shapes[4:] == [{"ellipse": [1.5, 0.8]}] * 2
    assert abs(made.density - 0.2) < 1e-9
    assert not np.allclose(made.start_angles, made.goal_angles)
    again = rearrange.generate(6, 0.2, seed=4, shapes=["rect:2x1", "ellipse:1.5x0.8"], mix=[2, 1])
    assert again.to_json() == made.to_json()
    plan = rearrange.solve(made, planner="lazy", time_limit=30)
    assert plan.status == "solved"
    rearrange.check(made, plan)
    with pytest.raises(rearrange.InstanceError, match="unknown kind"):
        rearrange.generate(6, 0.2, shapes=["star:5"])
    with pytest.raises(rearrange.InstanceError, match="not both"):
        rearrange.generate(6, 0.2, sizes=[1, 2], shapes=["disc:1"])

def test_a_bad_instance_names_its_culprit():
    text = json.dumps(
        {
            "radius": 1,
            "workspace": {"width": 10, "height": 8},
            "starts": [[2, 2], [3, 2]],
            "goals": [[2, 6], [5, 6]],
        }
    )
    with pytest.raises(rearrange.InstanceError, match="starts of objects 0 and 1 overlap"):
        rearrange.Instance.from_json(text)
    with pytest.raises(ValueError, match="radios"):
        rearrange.Instance.from_json(text.replace('"radius"', '"radius": 1, "radios"'))
    with pytest.raises(ValueError, match="unknown planner"):
        rearrange.solve(fixture("ring5.json"), planner="nope")
    with pytest.raises(ValueError, match="finite"):
        rearrange.solve(fixture("ring5.json"), time_limit=float("inf"))


def test_a_time_limit_gives_timeout():
    inst = rearrange.generate(30, 0.3, seed=2)
    plan = rearrange.solve(inst, planner="informed", time_limit=0)
    assert plan.status == "timeout"
    assert plan.actions == []


def test_an_interrupt_stops_a_solve_and_leaves_the_interpreter_usable():
    # The paper's informed search does not finish this table within a minute.
    inst = rearrange.generate(50, 0.3, seed=7)
    # Python keeps SIGINT ignored when it starts ignored (a background job of a
    # shell): give it the handler an interactive session has.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    main = threading.main_thread().ident
    timer = threading.Timer(0.5, lambda: signal.pthread_kill(main, signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            rearrange.solve(inst, planner="informed", time_limit=120)
    finally:
        stopped = time.monotonic() - t0
        timer.join()
        signal.signal(signal.SIGINT, previous)
    # Well before the 120 s limit: the interrupt, not the limit, stopped it
    # (typically within 30 ms of the signal; the bound is for a loaded machine).
    assert stopped < 0.5 + 30, f"stopped after {stopped:.2f} s"
    # Still usable.
    assert rearrange.solve(fixture("ring5.json"), planner="optimal").status == "solved"


def test_plans_round_trip_through_json_and_pass_the_checker():
    inst = fixture("two_rings.json")
    plan = rearrange.solve(inst, time_limit=60)
    assert plan.solved
    plan.check(inst)
    rearrange.check(inst, plan)
    again = rearrange.Plan.from_json(plan.to_json())
    assert again.status == plan.status and len(again) == len(plan)
    for a, b in zip(again.actions, plan.actions):
        assert a.object == b.object
        assert np.array_equal(a.path, b.path)
    again.check(inst)
    # A broken plan is rejected with the action and the reason.
    broken = json.loads(plan.to_json())
    broken["actions"] = broken["actions"][1:]
    with pytest.raises(rearrange.InvalidPlanError, match="action|unfinished"):
        rearrange.Plan.from_json(json.dumps(broken)).check(inst)
    with pytest.raises(rearrange.PlanError):
        rearrange.Plan.from_json("{")


def test_results_equal_the_command_lines():
    binary = os.environ.get("REARRANGE_BIN", str(REPO / "target" / "release" / "rearrange"))
    if not Path(binary).exists():
        pytest.skip(f"no rearrange binary at {binary}")
    inst_path = DATA / "two_rings.json"
    inst = rearrange.Instance.load(inst_path)
    for planner in ["lazy", "informed", "dfs-dp", "optimal"]:
        out = subprocess.run(
            [binary, "solve", str(inst_path), "--planner", planner, "--seed", "3",
             "--max-nodes", "50000", "--stable", "--quiet"],
            capture_output=True, text=True, check=False,
        )
        cli = json.loads(out.stdout)
        plan = rearrange.solve(inst, planner=planner, seed=3, max_nodes=50000)
        assert plan.status == cli["status"], planner
        ours = json.loads(plan.to_json())
        assert ours["actions"] == cli["actions"], planner


def test_solves_run_in_threads_at_once():
    instances = [rearrange.generate(12, 0.25, seed=s) for s in range(4)]
    alone = [rearrange.solve(i, planner="informed", max_nodes=20000, time_limit=120) for i in instances]
    with ThreadPoolExecutor(max_workers=4) as pool:
        together = list(
            pool.map(lambda i: rearrange.solve(i, planner="informed", max_nodes=20000, time_limit=120), instances)
        )
    for a, b in zip(alone, together):
        assert a.status == b.status
        assert a.to_json().split('"stats"')[0] == b.to_json().split('"stats"')[0]


def test_pictures_and_the_viewer():
    inst = fixture("ring5.json")
    plan = rearrange.solve(inst, time_limit=30)
    assert inst._repr_svg_().startswith("<svg")
    assert plan._repr_svg_().startswith("<svg")
    assert "data-region" in rearrange.render_svg(inst, regions=True)
    assert "data-move" in rearrange.render_svg(inst, plan)
    html = rearrange.viewer_html(inst, plan)
    assert html.startswith("<!DOCTYPE html>") and "const DATA" in html
    # A plan read from a file has no instance to be drawn on.
    assert rearrange.Plan.from_json(plan.to_json())._repr_svg_() is None


def test_planners_state_their_promises():
    info = {p["name"]: p for p in rearrange.planners()}
    assert rearrange.planners()[0]["name"] == rearrange.DEFAULT_PLANNER
    assert info["dfs-dp"]["monotone"] and info["dfs-dp"]["complete"]
    assert info["optimal"]["optimal"] and info["optimal"]["uses_buffers"]
    assert not info["lazy"]["monotone"]
    assert set(info) >= {"lazy", "informed", "dfs-dp", "mrs", "fmrs", "ip", "optimal",
                         "rrt-mrs", "rrt-fmrs", "rrt-dfs-dp", "supernode-rrt"}


def test_discs_of_two_sizes_from_a_dict_and_from_the_generator():
    inst = rearrange.Instance.from_dict(
        {
            "workspace": {"width": 12, "height": 9},
            "obstacles": [
                [[5.5, 0], [6.5, 0], [6.5, 2.4], [5.5, 2.4]],
                [[5.5, 3.6], [6.5, 3.6], [6.5, 6.6], [5.5, 6.6]],
            ],
            "radii": np.array([0.5, 1.0]),
            "starts": [[2, 3], [2, 1.2]],
            "goals": [[10, 3], [10, 1.2]],
        }
    )
    assert inst.radius == 1.0
    assert inst.radii.dtype == np.float64 and inst.radii.tolist() == [0.5, 1.0]
    assert "radii 0.5 to 1" in repr(inst)
    plan = rearrange.solve(inst, time_limit=30)
    assert plan.status == "solved" and len(plan.actions) == 2
    rearrange.check(inst, plan)
    same = rearrange.Instance(
        workspace={"width": 12, "height": 9},
        obstacles=[
            [[5.5, 0], [6.5, 0], [6.5, 2.4], [5.5, 2.4]],
            [[5.5, 3.6], [6.5, 3.6], [6.5, 6.6], [5.5, 6.6]],
        ],
        radii=[0.5, 1.0],
        starts=np.array([[2, 3], [2, 1.2]]),
        goals=[[10, 3], [10, 1.2]],
    )
    assert same.to_json() == inst.to_json()
    with pytest.raises(rearrange.InstanceError, match="1 radii for 2 objects"):
        rearrange.Instance(
            workspace={"width": 12, "height": 9},
            radii=[1.0],
            starts=[[2, 3], [6, 3]],
            goals=[[10, 3], [6, 6]],
        )
    mixed = rearrange.generate(10, 0.25, seed=3, sizes=[1, 1.5], mix=[0.5, 0.5])
    assert sorted(set(mixed.radii.tolist())) == [1.0, 1.5]
    assert abs(mixed.density - 0.25) < 1e-9
    uniform = rearrange.generate(10, 0.25, seed=3)
    assert uniform.radii.tolist() == [1.0] * 10
    with pytest.raises(ValueError, match="one share per size"):
        rearrange.generate(10, 0.25, sizes=[1, 1.5], mix=[1])


def test_a_file_that_cannot_be_read_raises_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        rearrange.Instance.load(tmp_path / "missing.json")
    with pytest.raises(OSError):
        rearrange.Instance.from_trlb(tmp_path / "a.json", tmp_path / "b.json")
    # A file that is there but wrong is an instance error.
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    with pytest.raises(rearrange.InstanceError, match="invalid instance JSON"):
        rearrange.Instance.load(bad)


def test_bad_generator_input_raises_instance_error():
    with pytest.raises(rearrange.InstanceError, match="kind"):
        rearrange.generate(10, 0.2, kind="sometimes")
    with pytest.raises(rearrange.InstanceError, match="one share per size"):
        rearrange.generate(10, 0.2, sizes=[1, 2], mix=[1, 2, 3])
    with pytest.raises(rearrange.InstanceError, match="density"):
        rearrange.generate(10, 1.5)


def test_the_stubs_name_every_planner_and_kind():
    import ast

    stub = ast.parse((Path(rearrange.__file__).parent / "_rearrange.pyi").read_text())
    literals = {}
    for node in stub.body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Subscript):
            name = node.targets[0].id
            args = node.value.slice
            elts = args.elts if isinstance(args, ast.Tuple) else [args]
            literals[name] = [e.value for e in elts]
    assert literals["PlannerName"] == [p["name"] for p in rearrange.planners()]
    assert literals["Kind"] == ["any", "monotone", "non-monotone"]
    assert set(literals["Status"]) >= {rearrange.solve(fixture("ring5.json")).status}


def test_an_interrupt_before_the_bounds_exist_leaves_no_panic():
    # In a process of its own, so that its stderr can be read: a Rust panic
    # in the planner's thread prints there and is otherwise silent.
    script = (
        "import signal, threading, time, rearrange\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "inst = rearrange.generate(50, 0.3, seed=7)\n"
        "main = threading.main_thread().ident\n"
        "for delay in (0.05, 0.3, 0.6):\n"
        "    timer = threading.Timer(delay, lambda: signal.pthread_kill(main, signal.SIGINT))\n"
        "    timer.start()\n"
        "    try:\n"
        "        rearrange.solve(inst, planner='informed', time_limit=120)\n"
        "        print('finished')\n"
        "    except KeyboardInterrupt:\n"
        "        print('interrupted')\n"
        "    timer.join()\n"
        f"ring = rearrange.Instance.load({str(DATA / 'ring5.json')!r})\n"
        "print(rearrange.solve(ring, planner='dfs-dp', time_limit=60).status)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=600, check=False
    )
    assert out.returncode == 0, out.stderr
    assert "panicked" not in out.stderr, out.stderr
    assert out.stdout.split() == ["interrupted"] * 3 + ["not_monotone"], out.stdout
