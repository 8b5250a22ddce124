"""What running a plan in MuJoCo costs beside planning it: the demo's table
(`rearrange demo`: 16 discs at density 0.225, seed 1) and a generated table of 50 discs at
density 0.3 (seed 1), each planned by the default planner and then run by
`rearrange.sim.execute` at the default gripper speed. Prints, per table, the
median planning time and the median simulation time over RUNS runs (both
taken in the same runs), the simulated seconds and the ratio.

    python python/benches/sim.py [RUNS]       # needs the sim extra
"""

import statistics
import sys
import time

import rearrange
from rearrange import sim


def tables():
    demo = rearrange.generate(16, 0.225, seed=1, kind="non-monotone")
    yield "demo (16 discs)", demo
    yield "50 discs, density 0.3", rearrange.generate(50, 0.3, seed=1)


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    for name, inst in tables():
        plan_s, sim_s = [], []
        for _ in range(runs):
            t0 = time.perf_counter()
            plan = rearrange.solve(inst, time_limit=60)
            plan_s.append(time.perf_counter() - t0)
            assert plan.solved, plan.status
            t0 = time.perf_counter()
            report = sim.execute(inst, plan)
            sim_s.append(time.perf_counter() - t0)
            assert report.ok, report.message
        p, s = statistics.median(plan_s), statistics.median(sim_s)
        print(
            f"{name}: {len(plan.actions)} actions, plan {p:.3f} s, simulate {s:.2f} s "
            f"({report.simulated_s:.0f} simulated s, {report.simulated_s / s:.0f}x real time), "
            f"simulation / planning {s / p:.0f}x  (medians of {runs})"
        )


if __name__ == "__main__":
    main()
