"""The time-optimal plan of a scenario: T* solved for a loaded scenario, the plan as a reference to track, and the
``optimal`` block of ``metrics.json``.

:func:`solve_scenario` is the whole per-scenario solve of ``omnisim optimal`` and ``omnisim run --optimal``: the
problem of the scenario's platform, poses, rim-speed bound and obstacles (:mod:`omnisim.core.optimal`, CasADi +
IPOPT, the extra ``optimal``), warm-started from the kinematic twin's path up to its time to the goal (besides the
solver's own starts: the straight line, and detours on each side of the obstacles near it). With ``u_scale`` < 1 the
bound is (``u_scale``·u_max) and the twin of the warm start plans with the same bound, which is how the reference
loop's twin is planned: the plan that ``controller.reference: optimal`` tracks.

:func:`plan_reference` samples a plan at the control instants (the motion between the mesh nodes is exact: a constant
body twist is an arc), the goal held, at rest, after the plan's end; :func:`optimal_block` gives T*, the ratio of
each mode's time to the goal to T*, and the chosen obstacle sides for ``metrics.json``.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from omnisim.core.obstacles import CircleField
from omnisim.core.trace import Trace, TraceBuilder, sample_times
from omnisim.errors import ParameterError, ScenarioError

if TYPE_CHECKING:
    from omnisim.runs.scenario import Scenario

#: The refinement tolerance of ``omnisim optimal`` (relative change of T* between two meshes) [-].
DEFAULT_TOLERANCE = 0.005
#: The wheel model of ``omnisim optimal``: rigid wheels that roll without slip.
DEFAULT_MODEL = "rigid"


@dataclass(frozen=True)
class OptimalPlans:
    """What a run needs of the time-optimal problem, solved once per scenario (plain data: it pickles to a worker).

    Attributes:
        bound: the object of :func:`solve_scenario` at the scenario's u_max (``time`` = T* [s], ``trajectory``).
        reference: the same at (1 - headroom)·u_max, the plan that ``controller.reference: optimal`` tracks, with
            that bound under ``u_max`` [m/s]; None when the run tracks none.
    """

    bound: dict[str, Any]
    reference: dict[str, Any] | None = None


def tracks_optimal(scenario: Scenario) -> bool:
    """Whether the scenario's physics loop tracks the time-optimal plan (``loop: reference``, ``reference:
    optimal``)."""
    ctl = scenario.spec.controller
    return ctl.loop == "reference" and ctl.reference == "optimal"


def problem_of(
    scenario: Scenario,
    u_scale: float = 1.0,
    model: str = DEFAULT_MODEL,
    accel: float | None = None,
    dynamics: bool = False,
    to_tolerance: bool = False,
) -> Any:
    """The :class:`~omnisim.core.optimal.OptimalProblem` of a scenario with the bound ``u_scale``·u_max [m/s].

    ``accel`` [m/s²] also bounds the rim accelerations; ``dynamics`` takes the torque-limited rigid body of the
    scenario's platform (read from its compiled model, physics overrides included); ``to_tolerance`` (with it) ends
    within the scenario's goal tolerance, able to stop inside it (a lower bound on the time to the goal).

    Raises:
        ScenarioError: a task with nothing to solve (start and goal coincide), naming the file.
    """
    from omnisim.core.optimal import OptimalProblem

    sc = scenario
    rigid = platform_dynamics(sc) if dynamics else None
    goal_tol = (sc.spec.tolerance.position, sc.spec.tolerance.heading) if to_tolerance else None
    try:
        return OptimalProblem.of(
            sc.geometry,
            sc.start,
            sc.goal,
            u_scale * sc.spec.controller.u_max,
            sc.obstacles,
            model=model,
            accel_max=accel,
            dynamics=rigid,
            goal_tolerance=goal_tol,
        )
    except ParameterError as exc:
        raise ScenarioError(f"{sc.where}: key 'goal': no time-optimal plan: {exc}") from None


def platform_dynamics(scenario: Scenario) -> Any:
    """The torque-limited rigid-body model (:class:`~omnisim.core.dynamics.RigidDynamics`) of the scenario's
    physical platform (its physics overrides included)."""
    from omnisim.physics.capability import platform_dynamics as read
    from omnisim.runs.build import physics_world

    return read(physics_world(scenario))


def _twin_start(scenario: Scenario, problem: Any, u_scale: float, trace: Trace | None) -> tuple[Any, float | None]:
    """The twin's path up to its time to the goal as a warm start, and that time [s] (None: never reached)."""
    from omnisim.core.metrics import Tolerance, time_to_goal
    from omnisim.core.optimal import from_trace
    from omnisim.runs.twin_run import run_twin

    trace = run_twin(scenario, u_scale=u_scale) if trace is None else trace
    tol = scenario.spec.tolerance
    reached = time_to_goal(trace, Tolerance(tol.position, tol.heading))
    return from_trace(trace, problem, reached), reached


def solve_scenario(
    scenario: Scenario,
    tolerance: float = DEFAULT_TOLERANCE,
    twin: bool = True,
    model: str = DEFAULT_MODEL,
    u_scale: float = 1.0,
    twin_trace: Trace | None = None,
    accel: float | None = None,
    dynamics: bool = False,
    to_tolerance: bool = False,
) -> dict[str, Any]:
    """T* of one loaded scenario under the bound ``u_scale``·u_max: the JSON object of ``omnisim optimal --json``
    plus the plan's columns under ``trajectory`` (t [s], q [m, m, rad], u [m/s], twist [m/s, m/s, rad/s]; with
    inertia also ``node_twist``, ``accelerations`` [m/s²] and ``forces`` [N] where the solve has them).

    ``twin_trace``: the twin at that bound, if already run (it is run otherwise, unless ``twin`` is False).
    ``accel``, ``dynamics``, ``to_tolerance``: the problem with inertia (see :func:`problem_of`).
    """
    from omnisim.core.optimal import time_optimal
    from omnisim.core.optimal.bounds import time_bounds

    started = time.perf_counter()
    problem = problem_of(scenario, u_scale, model, accel=accel, dynamics=dynamics, to_tolerance=to_tolerance)
    starts, twin_time = [], None
    if twin:
        warm, twin_time = _twin_start(scenario, problem, u_scale, twin_trace)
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
    if problem.dynamics is not None:
        doc["dynamics"] = dataclasses.asdict(problem.dynamics)
    if problem.goal_tolerance is not None:
        doc["goal_tolerance"] = list(problem.goal_tolerance)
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


def plan_file(doc: dict[str, Any]) -> dict[str, Any]:
    """The ``optimal.json`` document of a solve (as ``omnisim optimal`` writes it): the object, then the columns."""
    rest = {k: v for k, v in doc.items() if k != "trajectory"}
    return {"schema": 1, **rest, **doc["trajectory"]}


def solve_plans(
    scenario: Scenario,
    reference: bool | None = None,
    twin_trace: Trace | None = None,
    known: OptimalPlans | None = None,
) -> OptimalPlans:
    """T* of a scenario at its u_max and, with ``reference`` (default: when it tracks the optimal plan), the plan
    at (1 - headroom)·u_max; what ``known`` holds already is kept. ``twin_trace``: the twin at the full bound, if
    already run (the first warm start of T*)."""
    reference = tracks_optimal(scenario) if reference is None else reference
    bound = known.bound if known is not None else solve_scenario(scenario, twin_trace=twin_trace)
    plan = known.reference if known is not None else None
    if reference and plan is None:
        scale = 1.0 - scenario.spec.controller.headroom
        plan = {**solve_scenario(scenario, u_scale=scale), "u_max": scale * scenario.spec.controller.u_max}
    return OptimalPlans(bound, plan)


def plan_reference(doc: dict[str, Any], scenario: Scenario, times: np.ndarray | None = None) -> Trace:
    """A plan (an object of :func:`solve_scenario`) sampled at ``times`` (default: the scenario's control instants)
    as a trace: q, q̇ = R(θ) ξ and the plan's u on the active mesh interval; before the plan's end the motion is the
    exact arc of its constant twist from the interval's node, at and after the end the goal q_f, at rest.

    Raises:
        ScenarioError: the plan is not a solution (IPOPT solved none of its warm starts).
    """
    if not doc["success"]:
        raise ScenarioError(f"{scenario.where}: key 'controller.reference': no optimal plan to track: {doc['status']}")
    from omnisim.core.kinematics import integrate_twist

    spec = scenario.spec
    times = sample_times(spec.simulation.duration, spec.controller.rate) if times is None else np.asarray(times)
    traj = doc["trajectory"]
    t, nodes = np.asarray(traj["t"], dtype=float), np.asarray(traj["q"], dtype=float)
    u, twist = np.asarray(traj["u"], dtype=float), np.asarray(traj["twist"], dtype=float).reshape(-1, 3)
    n = twist.shape[0]
    k = np.clip(np.searchsorted(t, times, side="right") - 1, 0, n - 1)
    inside = (times >= 0.0) & (times < t[n])
    q = integrate_twist(nodes[k], twist[k], np.maximum(times - t[k], 0.0))
    q = np.where(inside[:, None], q, np.where((times < 0.0)[:, None], nodes[0], scenario.goal))
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    tw = np.where(inside[:, None], twist[k], 0.0)
    rows = TraceBuilder(times, scenario.geometry.n_wheels, 0)
    rows.q[:] = q
    rows.qdot[:] = np.column_stack([c * tw[:, 0] - s * tw[:, 1], s * tw[:, 0] + c * tw[:, 1], tw[:, 2]])
    rows.u[:] = np.where(inside[:, None], u[k], 0.0)
    info = {"reference": "optimal", "plan_time": float(doc["time"])}
    u_plan = float(doc.get("u_max", np.max(np.abs(u))))
    return rows.build("kinematic", scenario.goal, u_plan, CircleField(scenario.geometry, scenario.obstacles), info=info)


def _ratio(time_to_goal: float | None, t_star: float | None) -> float | None:
    return None if time_to_goal is None or t_star is None else time_to_goal / t_star


def optimal_block(plans: OptimalPlans, blocks: dict[str, dict[str, Any] | None]) -> dict[str, Any]:
    """The ``optimal`` block of ``metrics.json``: T* [s] and the plan's facts, each mode's time to the goal over T*
    (``ratio``, null for a mode that did not reach the goal or when T* failed), the obstacle sides chosen, and with
    an optimal reference the time of the plan tracked [s] and its bound [m/s]."""
    b = plans.bound
    ok = bool(b["success"]) and isinstance(b["time"], float) and math.isfinite(b["time"]) and b["time"] > 0
    t_star = float(b["time"]) if ok else None
    out: dict[str, Any] = {
        "time": t_star,
        "success": ok,
        "status": b["status"],
        "model": b["model"],
        "tolerance": b["tolerance"],
        "converged": b["converged"],
        "ratio": {mode: _ratio(block["time_to_goal"], t_star) for mode, block in blocks.items() if block is not None},
        "sides": list(b["sides"]),
        "switches": b["switches"],
        "lower_bound": b["lower_bound"],
    }
    ref = plans.reference
    if ref is not None:
        out["reference_time"] = float(ref["time"]) if ref["success"] else None
        out["reference_u_max"] = ref["u_max"]
    return out
