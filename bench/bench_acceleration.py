"""The platform's acceleration capability: rim-speed steps on the MuJoCo physics against the rigid-body theory.

For a built-in platform (or a vehicle file), the parameters the theory needs, read from the compiled model
(omnisim.physics.capability.platform_dynamics: mass, yaw inertia, a wheel's spin inertia, torque limit), the
limits that follow (omnisim.core.dynamics.RigidDynamics: the fastest rim of a pure translation, a spin, the largest
chassis acceleration of any forces), and a full rim-speed step from rest (the fastest wheel at u_max) in each body
direction 0°, 30°, ..., 330° and as a spin: the rim accelerations and the chassis' ξ̇ measured while the commanded
wheels are at their torque limit (omnisim.physics.capability.measure_step), beside the theory's.

    python bench/bench_acceleration.py [--platform omni3] [--u-max 1.5] [--json]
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
    args = parser.parse_args()
    doc = measure(args.platform, args.u_max)
    if args.json:
        print(json.dumps(doc, indent=1))
    else:
        show(doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
