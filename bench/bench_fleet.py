"""The physics loop of several vehicles against the bare ``mj_step`` loop of the same model, side by side.

For N = 1, 2, 4 vehicles (omni3, law (11) with c = 10 and ε = 1 m, 100 Hz, on a circle of radius 6 m, each to the
opposite point): the fleet's physics loop (:func:`omnisim.runs.fleet_loop.run_fleet_physics`: every vehicle's
measurement, constraints with the other vehicles' discs, controller and trace row; its set-up, the model's
compilation, left out) against ``mj_step`` alone on the same compiled model for the same number of steps (every
vehicle driving a constant twist), alternating, median of ``--runs``. The ratio is the loop's cost per physics
step over MuJoCo's own; its growth with N is the Python per vehicle and control instant.

    python bench/bench_fleet.py [--duration 4.0] [--runs 3] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import mujoco
import numpy as np

from omnisim.runs.fleet_loop import run_fleet_physics
from omnisim.runs.loading import scenario_from_mapping

TWIST = (0.7, 0.4, 0.3)  # the bare loop's body twist of every vehicle: v_x, v_y [m/s], ω [rad/s]


def fleet(n: int, duration: float):
    """A fleet of n omni3 vehicles on a circle of radius 6 m, each bound for the opposite point."""
    law = {"gains": [8, 10, 10], "penalty": {"c": 10, "epsilon": 1.0}}
    vehicles = []
    for i in range(n):
        a = 2 * math.pi * i / n + 0.3
        x, y = 6 * math.cos(a), 6 * math.sin(a)
        vehicles.append(
            {"name": f"v{i}", "vehicle": "omni3", "start": [x, y, a], "goal": [-x, -y, a], "controller": law}
        )
    return scenario_from_mapping({"vehicles": vehicles, "simulation": {"duration": duration, "mode": "physics"}})


def measure(n: int, duration: float, runs: int) -> dict[str, float]:
    sc = fleet(n, duration)
    loop, bare = [], []
    for _ in range(runs):
        timings: dict[str, float] = {}
        traces, world = run_fleet_physics(sc, timings)
        loop.append(timings["loop"])
        steps = int(traces[0].info["steps"])
        world.reset()  # every vehicle driving a constant twist, its rollers turning and switching contact
        for view in world.views:
            view.set_rim_speeds(view.geometry.wheel_matrix_body() @ np.asarray(TWIST))
        started = time.perf_counter()
        mujoco.mj_step(world.model, world.data, steps)
        bare.append(time.perf_counter() - started)
    lo, ba = statistics.median(loop), statistics.median(bare)
    return {"vehicles": n, "steps": steps, "loop_s": lo, "bare_s": ba, "ratio": lo / ba}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=4.0, help="simulated time per run [s]")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = [measure(n, args.duration, args.runs) for n in (1, 2, 4)]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"{'vehicles':>8} {'steps':>6} {'loop [s]':>9} {'bare [s]':>9} {'ratio':>6}")
    for r in rows:
        print(f"{r['vehicles']:>8} {r['steps']:>6} {r['loop_s']:>9.3f} {r['bare_s']:>9.3f} {r['ratio']:>6.2f}")


if __name__ == "__main__":
    main()
