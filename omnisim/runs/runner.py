"""One run of a scenario: the kinematic twin and the physics loop, each into a Trace; then the metrics.

The twin runs first when the physics loop tracks it (``controller.loop: reference``); with
``controller.reference: optimal`` the loop tracks the time-optimal plan instead (:mod:`omnisim.runs.optimal_plan`),
solved before the physics runs, and the twin runs as in the direct loop. Nothing here writes files: see
:mod:`omnisim.runs.output`.
"""

from __future__ import annotations

import time

from omnisim.physics.visual import platform_visual
from omnisim.runs.fleet_scenario import FleetScenario
from omnisim.runs.optimal_plan import OptimalPlans, plan_reference, solve_plans
from omnisim.runs.physics_loop import Progress, run_physics
from omnisim.runs.result import RunResult
from omnisim.runs.scenario import Scenario
from omnisim.runs.twin_run import run_twin
from omnisim.runs.verdict import build_metrics


def _detached(scenario: Scenario, mode: str | None, optimal: OptimalPlans | bool) -> RunResult:
    """A run in an isolated child, its result without the scenario (the parent has it)."""
    result = run_scenario(scenario, mode, None, optimal)
    result.scenario = None  # type: ignore[assignment]
    for member in result.fleet or ():
        member.scenario = None  # type: ignore[assignment]
    return result


def run_scenario(
    scenario: Scenario,
    mode: str | None = None,
    progress: Progress | None = None,
    optimal: OptimalPlans | bool = False,
    timeout: float | None = None,
) -> RunResult:
    """Run a scenario in its mode (or ``mode``), and compute its metrics.

    ``optimal``: the scenario's time-optimal plans if solved already, True to solve T* here (``omnisim run
    --optimal``: the ``optimal`` block of the metrics), False for only what the scenario needs (with
    ``reference: optimal``: T* and the plan it tracks).

    A user's controller (:func:`omnisim.runs.build.is_user_code`), and any run given a ``timeout`` [s], runs in a
    child process of its own (:mod:`omnisim.isolation`; ``progress`` is then not called): whatever the controller
    does (exits, never returns, starts threads or processes, prints, changes the working directory) fails this run
    only, with an :class:`~omnisim.isolation.IsolatedError` naming the controller.
    """
    from omnisim import isolation
    from omnisim.runs.build import is_user_code

    members = scenario.members if isinstance(scenario, FleetScenario) else (scenario,)  # each vehicle's
    laws = [m.spec.controller.law for m in members]
    law = next((lw for lw in laws if is_user_code(lw)), laws[0])
    if isolation.available() and (timeout is not None or is_user_code(law)):
        try:
            result = isolation.call(_detached, scenario, mode, optimal, timeout=timeout)
        except isolation.IsolatedError as exc:
            raise type(exc)(f"controller {law!r}: {exc}") from None
        result.scenario = scenario  # this process has it: not pickled back (its platform is most of the bytes)
        for member, sc in zip(result.fleet or (), members, strict=False):
            member.scenario = sc
        return result
    if isinstance(scenario, FleetScenario):  # several vehicles (omnisim.runs.fleet_run, loaded when one runs)
        from omnisim.runs.fleet_run import run_fleet

        return run_fleet(scenario, mode)
    started = time.perf_counter()
    mode = mode or scenario.spec.simulation.mode
    ctl = scenario.spec.controller
    reference_loop = ctl.loop == "reference"
    optimal_reference = reference_loop and ctl.reference == "optimal"
    twin_reference = reference_loop and not optimal_reference
    runs_physics = mode in ("physics", "both")
    kinematic = physics = platform = model = reference = plans = None
    if mode in ("kinematic", "both") or (mode == "physics" and twin_reference):
        kinematic = run_twin(scenario, u_scale=(1.0 - ctl.headroom) if twin_reference else 1.0)
    if optimal is not False or optimal_reference:
        known = optimal if isinstance(optimal, OptimalPlans) else None
        twin = None if twin_reference else kinematic  # the twin at the full bound: T*'s first warm start
        plans = solve_plans(scenario, optimal_reference and runs_physics, twin_trace=twin, known=known)
    if runs_physics:
        if optimal_reference:
            reference = plan_reference(plans.reference, scenario)  # type: ignore[union-attr, arg-type]
        tracked = reference if optimal_reference else kinematic if twin_reference else None
        physics, world = run_physics(scenario, reference=tracked, progress=progress)
        platform = platform_visual(world.model)
        model = world.model
    if mode == "physics":
        kinematic = None
    metrics = build_metrics(scenario, physics, kinematic, reference=reference, optimal=plans)
    metrics["wall_time"] = round(time.perf_counter() - started, 3)
    return RunResult(
        scenario,
        mode,
        physics,
        kinematic,
        metrics,
        platform or platform_visual(scenario.platform.model),
        model,
        plans,
        reference,
    )
