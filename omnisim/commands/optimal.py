"""``omnisim optimal SCENARIO.yaml ... [--json] [--out DIR] [--tolerance 0.005]``: the time-optimal bound T*.

For each scenario: T* of its task under the rim-speed bound u_max with its obstacles (direct collocation, CasADi +
IPOPT, extra ``optimal``), warm-started from the kinematic twin's path, the straight line and, with obstacles, a
detour on each side of every obstacle near the straight line; the structure of the optimal controls (segments:
spin / arc / axle-translation, switches) and the side of each obstacle. With obstacles T* is a local optimum: the
best homotopy class reached, every class listed in the JSON. The plan (t, q, u, twist) is written to
``DIR/<name>/optimal.json``, beside the run's metrics. ``--json`` prints only a JSON list, one object per scenario.

The wheels of that problem have no inertia: the plan starts at full rim speed. ``--accel A`` also bounds every rim
acceleration, |du_i/dt| ≤ A [m/s²]; the rim speeds are then a state, piecewise linear, at rest at the start and at
the goal (T*_a ≥ T*, and T*_a → T* as A grows). ``--dynamics`` instead takes the torque-limited rigid body of the
scenario's platform, its mass, yaw inertia, wheel inertia and torque limit read from the physics model
(``omnisim.physics.capability``): what the physical platform can do at most, whichever direction it accelerates
in, so no controller of it reaches the goal sooner than that T (as far as the rigid, no-slip model holds: the
measured step accelerations are 1-1.5 % below it). ``--to-tolerance`` (with ``--dynamics``) ends within the
scenario's goal tolerance at a speed from which the platform can still stop inside it, rather than at rest at the
goal: a lower bound on the time to the goal as the runs measure it. For simulation 1 (twin 1.04 s in the reference
loop): T*_a = 1.417 s at A = 2.467 m/s², T = 1.416 s with the dynamics, 1.232 s to the tolerance, so 1.15 × the
twin's time is out of reach (see docs/paper.md).

Every file is loaded before anything is solved, so bad input writes nothing (exit 2, one line). Exit 0 when every
scenario was solved, 1 when IPOPT solved none of the warm starts of one of them.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from pathlib import Path
from typing import Any

from omnisim.commands.printing import emit_json, say, text_wanted
from omnisim.errors import ParameterError, ScenarioError

OPTIMAL_FILE = "optimal.json"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenarios", nargs="+", type=Path, metavar="SCENARIO.yaml", help="scenario files")
    parser.add_argument("--out", type=Path, default=Path("runs"), metavar="DIR", help="output folder (default: runs)")
    parser.add_argument(
        "--tolerance", type=float, default=0.005, help="refine the mesh until T* moves by less than this fraction"
    )
    parser.add_argument("--no-twin", action="store_true", help="do not warm-start from the kinematic twin's path")
    parser.add_argument(
        "--model",
        choices=("rigid", "paper"),
        default="rigid",
        help="wheels: rigid (u = W q̇, no slip; default) or paper (q̇ = K u, the twin's model; differs for 4+ wheels)",
    )
    parser.add_argument(
        "--accel",
        type=float,
        default=None,
        metavar="A",
        help="also bound every rim acceleration |du_i/dt| <= A [m/s²]: start and end at rest",
    )
    parser.add_argument(
        "--dynamics",
        action="store_true",
        help="the torque-limited rigid body of the scenario's platform (from its model) instead: start and end at rest",
    )
    parser.add_argument(
        "--to-tolerance",
        action="store_true",
        help="with --dynamics: end within the goal tolerance, able to stop inside (a lower bound on the time to goal)",
    )


def _twin_start(scenario: Any, problem: Any) -> tuple[Any, float | None]:
    """The twin's path up to its time to the goal as a warm start, and that time [s] (None: never reached)."""
    from omnisim.core.metrics import Tolerance, time_to_goal
    from omnisim.core.optimal import from_trace
    from omnisim.runs.runner import run_twin

    trace = run_twin(scenario)
    tol = scenario.spec.tolerance
    reached = time_to_goal(trace, Tolerance(tol.position, tol.heading))
    return from_trace(trace, problem, reached), reached


def platform_dynamics(scenario: Any) -> Any:
    """The torque-limited rigid-body model of the scenario's physical platform (its physics overrides included)."""
    from omnisim.physics.capability import platform_dynamics as read
    from omnisim.runs.build import physics_world

    return read(physics_world(scenario))


def solve_scenario(
    scenario: Any,
    tolerance: float,
    twin: bool = True,
    model: str = "rigid",
    accel: float | None = None,
    dynamics: bool = False,
    to_tolerance: bool = False,
) -> dict[str, Any]:
    """T* of one loaded scenario: the JSON object of ``--json`` plus the plan's columns under ``trajectory``.

    ``accel`` [m/s²] bounds the rim accelerations; ``dynamics`` takes the platform's torque-limited rigid body;
    ``to_tolerance`` (with it) ends within the scenario's goal tolerance (see the module docstring).
    """
    from omnisim.core.optimal import OptimalProblem, time_optimal
    from omnisim.core.optimal.bounds import time_bounds

    started = time.perf_counter()
    sc, u_max = scenario, scenario.spec.controller.u_max
    rigid = platform_dynamics(sc) if dynamics else None
    goal_tol = (sc.spec.tolerance.position, sc.spec.tolerance.heading) if to_tolerance else None
    problem = OptimalProblem.of(
        sc.geometry,
        sc.start,
        sc.goal,
        u_max,
        sc.obstacles,
        model=model,
        accel_max=accel,
        dynamics=rigid,
        goal_tolerance=goal_tol,
    )
    starts, twin_time = [], None
    if twin:
        warm, twin_time = _twin_start(scenario, problem)
        starts.append(warm)
    result = time_optimal(problem, starts, tolerance=tolerance)
    lower, upper = time_bounds(problem)
    doc = {"scenario": scenario.name, "model": model, **result.to_dict()}
    if problem.goal_tolerance is None:  # the bounds of the motions without inertia: the lower one still holds
        doc["lower_bound"] = lower
    if not problem.obstacles and not problem.inertial:
        doc["upper_bound"] = upper
    if accel is not None:
        doc["accel_max"] = accel
    if rigid is not None:
        doc["dynamics"] = dataclasses.asdict(rigid)
    if goal_tol is not None:
        doc["goal_tolerance"] = list(goal_tol)
    doc["twin_time_to_goal"] = twin_time
    doc["twin_ratio"] = twin_time / result.time if twin_time is not None and result.success else None
    doc["wall_time"] = round(time.perf_counter() - started, 3)
    doc["trajectory"] = {
        "t": result.t.tolist(),
        "q": result.q.tolist(),
        "u": result.u.tolist(),
        "twist": result.twist.tolist(),
    }
    for name in ("node_twist", "accelerations", "forces"):
        if getattr(result, name) is not None:
            doc["trajectory"][name] = getattr(result, name).tolist()
    return doc


def _kinds(doc: dict[str, Any]) -> str:
    names = []
    for s in doc["segments"]:
        name = {"axle-translation": "axle", "translation": "trans"}.get(s["kind"], s["kind"])
        names.append(name + (str(s["wheel"]) if s["wheel"] is not None else ""))
    return " ".join(names) or "-"


def _fmt(x: Any, spec: str) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


HEADER = (
    f"{'scenario':<28} {'T* [s]':>8} {'twin [s]':>8} {'ratio':>6} {'sw':>3} {'clear [m]':>9} {'wall [s]':>8}  "
    "segments; obstacle sides"
)


def format_row(doc: dict[str, Any]) -> str:
    sides = (" ; " + " ".join(doc["sides"])) if doc["sides"] else ""
    return (
        f"{doc['scenario']:<28.28} {_fmt(doc['time'], '.3f'):>8} {_fmt(doc['twin_time_to_goal'], '.2f'):>8} "
        f"{_fmt(doc['twin_ratio'], '.3f'):>6} {doc['switches']:>3} {_fmt(doc['min_clearance'], '.3f'):>9} "
        f"{doc['wall_time']:>8.2f}  {_kinds(doc)}{sides}"
    )


def run(args: argparse.Namespace) -> int:
    from omnisim.atomic import atomic_write_json
    from omnisim.core.optimal import casadi_module
    from omnisim.runs.loading import load_scenario

    if not (math.isfinite(args.tolerance) and 0 < args.tolerance < 1):
        raise ParameterError(f"--tolerance must be a fraction in (0, 1), got {args.tolerance!r}")
    if args.accel is not None and not (math.isfinite(args.accel) and args.accel > 0):
        raise ParameterError(f"--accel must be a positive finite rim acceleration [m/s²], got {args.accel!r}")
    if args.accel is not None and args.dynamics:
        raise ParameterError(f"--accel {args.accel!r} and --dynamics exclude each other (give one)")
    if args.to_tolerance and not args.dynamics:
        raise ParameterError("--to-tolerance needs --dynamics (the platform's stopping distances)")
    if args.dynamics and args.model != "rigid":
        raise ParameterError(f"--dynamics needs --model rigid, got --model {args.model}")
    casadi_module()  # a missing solver is bad input too: say so before anything is loaded or written
    scenarios, names = [], {}
    for path in args.scenarios:
        sc = load_scenario(path)
        if sc.name in names:
            raise ScenarioError(f"{path}: key 'name': run name {sc.name!r} is also the name of {names[sc.name]}")
        names[sc.name] = path
        scenarios.append(sc)
    docs, ok = [], True
    if text_wanted(args):
        print(HEADER)
    for sc in scenarios:
        doc = solve_scenario(
            sc,
            args.tolerance,
            twin=not args.no_twin,
            model=args.model,
            accel=args.accel,
            dynamics=args.dynamics,
            to_tolerance=args.to_tolerance,
        )
        trajectory = doc.pop("trajectory")
        path = args.out / sc.name / OPTIMAL_FILE
        atomic_write_json(path, {"schema": 1, **doc, **trajectory})
        doc["file"] = str(path)
        ok &= bool(doc["success"])
        docs.append(doc)
        if text_wanted(args):
            print(format_row(doc), flush=True)
    emit_json(args, docs)
    say(args, f"{sum(d['success'] for d in docs)} of {len(docs)} solved (T*: local optima); plans in {args.out}")
    return 0 if ok else 1
