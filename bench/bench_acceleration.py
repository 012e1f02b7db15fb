"""The platform's acceleration capability: rim-speed steps on the MuJoCo physics against the rigid-body theory.

For a built-in platform (or a vehicle file), the parameters the theory needs, read from the compiled model
(omnisim.physics.capability.platform_dynamics: mass, yaw inertia, a wheel's spin inertia, torque limit), the
limits that follow (omnisim.core.dynamics.RigidDynamics: the fastest rim of a pure translation, a spin, the largest
chassis acceleration of any forces), and a full rim-speed step from rest (the fastest wheel at u_max) in each body
direction 0°, 30°, ..., 330° and as a spin: the rim accelerations and the chassis' ξ̇ measured while the commanded
wheels are at their torque limit (omnisim.physics.capability.measure_step), beside the theory's.

    python bench/bench_acceleration.py [--platform omni3] [--u-max 1.5] [--json]
    python bench/bench_acceleration.py --drive [SCENARIO.yaml] [--json]   (default: paper simulation 1)

``--drive`` solves the scenario's task with the platform's torque-limited rigid body (``omnisim optimal
--dynamics``, rest to rest, and ``--to-tolerance``, the lower bound on the time to the goal) and drives the MuJoCo
physics open loop with the rest-to-rest plan's rim speeds at the control rate: the time to the goal it reaches
(the runs' metric: within the tolerance from then on) is one that a controller of the physical platform attains.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def measure(platform: str, u_max: float) -> dict[str, Any]:
    sys.path.insert(0, str(ROOT))
    import numpy as np

    from omnisim.physics.capability import full_speed_step, measure_step, platform_dynamics
    from omnisim.physics.world import World

    world = World(platform)
    g = world.geometry
    dyn = platform_dynamics(world)
    n = g.n_wheels
    peak, spin = dyn.peak_accelerations(g)
    theory = {
        "mass": dyn.mass,
        "yaw_inertia": dyn.yaw_inertia,
        "rim_mass": dyn.rim_mass,
        "rim_force": dyn.rim_force,
        "translation_mass": dyn.mass + n * dyn.rim_mass / 2.0,
        "spin_inertia": dyn.yaw_inertia + n * g.d**2 * dyn.rim_mass,
        "translation_rim_acceleration": dyn.translation_rim_acceleration(g, 0.0),
        "spin_rim_acceleration": spin * g.d,
        "peak_chassis_acceleration": peak,
        "peak_spin_acceleration": spin,
    }
    rows = []
    for direction in [*range(0, 360, 30), None]:
        phi = None if direction is None else math.radians(direction)
        target = full_speed_step(world, u_max, phi)
        m = measure_step(world, target)
        rims, rate = dyn.step_response(g, target)
        scale = float(np.max(np.abs(rims)))
        rows.append(
            {
                "motion": "spin" if direction is None else f"{direction}°",
                "target": target.tolist(),
                "rim_measured": m.rim_acceleration.tolist(),
                "rim_theory": rims.tolist(),
                "rate_measured": m.body_acceleration.tolist(),
                "rate_theory": rate.tolist(),
                "fastest_measured": float(np.max(np.abs(m.rim_acceleration))),
                "fastest_theory": scale,
                "worst_error": float(np.max(np.abs(m.rim_acceleration - rims))) / scale,
                "saturated_for": m.saturated_for,
                "rise_time": m.rise_time,
            }
        )
    return {"platform": platform, "u_max": u_max, "theory": theory, "steps": rows}


def drive(scenario_path: Path) -> dict[str, Any]:
    """T of the rigid body (rest to rest, to the tolerance) and the physics driven open loop by its plan."""
    sys.path.insert(0, str(ROOT))
    import numpy as np

    from omnisim.core.metrics import _last_exit
    from omnisim.core.optimal import OptimalProblem, time_optimal
    from omnisim.physics.capability import platform_dynamics
    from omnisim.runs.build import physics_world
    from omnisim.runs.loading import load_scenario

    sc = load_scenario(scenario_path)
    world = physics_world(sc)
    dyn = platform_dynamics(world)
    tol = sc.spec.tolerance
    u_max, rate = sc.spec.controller.u_max, sc.spec.controller.rate
    common = (world.geometry, sc.start, sc.goal, u_max, sc.obstacles)
    plan = time_optimal(OptimalProblem.of(*common, dynamics=dyn))
    bound = time_optimal(OptimalProblem.of(*common, dynamics=dyn, goal_tolerance=(tol.position, tol.heading)))
    steps = round(1.0 / (rate * world.model.opt.timestep))
    times = np.arange(0.0, plan.time + 2.0, 1.0 / rate)
    _, rims = plan.sample(times)
    world.reset()
    poses = []
    for u in rims:
        poses.append(world.pose())
        world.set_rim_speeds(u)
        world.step(steps)
    e = np.array(poses) - np.asarray(sc.goal)
    reached = [
        _last_exit(times, np.hypot(e[:, 0], e[:, 1]), tol.position),
        _last_exit(times, np.abs(e[:, 2]), tol.heading),
    ]
    return {
        "scenario": sc.name,
        "dynamics": {k: getattr(dyn, k) for k in ("mass", "yaw_inertia", "rim_mass", "rim_force")},
        "rest_to_rest": plan.time,
        "to_tolerance": bound.time,
        "open_loop_time_to_goal": None if None in reached else max(reached),
        "open_loop_final_error": e[-1].tolist(),
        "rate": rate,
    }


def show_drive(doc: dict[str, Any]) -> None:
    print(f"{doc['scenario']}: torque-limited rigid body, T rest to rest {doc['rest_to_rest']:.4f} s, to the tolerance")
    print(f"  (lower bound on the time to the goal) {doc['to_tolerance']:.4f} s")
    reached = doc["open_loop_time_to_goal"]
    err = ", ".join(f"{x:+.4f}" for x in doc["open_loop_final_error"])
    shown = "never" if reached is None else f"{reached:.3f} s"
    print(f"  physics driven open loop by the plan's rim speeds at {doc['rate']:g} Hz: time to goal {shown},")
    print(f"  end error ({err})")


def show(doc: dict[str, Any]) -> None:
    t = doc["theory"]
    print(f"{doc['platform']}: m = {t['mass']:.3f} kg, I = {t['yaw_inertia']:.4f} kg·m²,")
    print(f"  j = J/r² = {t['rim_mass']:.4f} kg, F = τ_max/r = {t['rim_force']:.3f} N")
    print(f"  m' = m + n j/2 = {t['translation_mass']:.3f} kg, I' = I + n d² j = {t['spin_inertia']:.3f} kg·m²")
    print(f"  pure translation, fastest rim: {t['translation_rim_acceleration']:.3f} m/s² (any direction)")
    print(f"  spin, every rim: {t['spin_rim_acceleration']:.3f} m/s²;  largest |p̈| of any forces: ", end="")
    print(f"{t['peak_chassis_acceleration']:.3f} m/s², |θ̈| {t['peak_spin_acceleration']:.3f} rad/s²")
    print(f"\nstep to the fastest rim at u_max = {doc['u_max']} m/s, from rest:")
    head = f"{'motion':>7} {'fastest rim measured / theory [m/s²]':>38} {'worst error':>12}"
    print(f"{head} {'at limit [s]':>13} {'rise [s]':>9}")
    for r in doc["steps"]:
        print(
            f"{r['motion']:>7} {r['fastest_measured']:>18.3f} / {r['fastest_theory']:<17.3f} "
            f"{100 * r['worst_error']:>11.2f}% {r['saturated_for']:>13.3f} {r['rise_time']:>9.3f}"
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--platform", default="omni3", help="omni3, omni4 or a vehicle file (default omni3)")
    parser.add_argument("--u-max", type=float, default=1.5, help="rim speed of the fastest wheel [m/s]")
    parser.add_argument("--json", action="store_true", help="print JSON instead of the table")
    parser.add_argument(
        "--drive",
        nargs="?",
        type=Path,
        const=ROOT / "scenarios" / "paper" / "1-small-displacement.yaml",
        metavar="SCENARIO.yaml",
        help="drive the physics by the rigid body's time-optimal plan (default: paper simulation 1)",
    )
    args = parser.parse_args()
    doc = drive(args.drive) if args.drive else measure(args.platform, args.u_max)
    if args.json:
        print(json.dumps(doc, indent=1))
    else:
        (show_drive if args.drive else show)(doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
