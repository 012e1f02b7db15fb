"""``omnisim run --optimal``, and ``controller.reference: optimal`` in a batch: the time-optimal plans of each
scenario, solved once before any run (one T* per scenario, whatever its ``--controller``s; in the ``-j`` workers
too), written as ``DIR/<name>/optimal.json`` (the plan, as ``omnisim optimal`` writes it) and handed to every run of
the scenario, whose ``metrics.json`` gets the ``optimal`` block (:func:`omnisim.runs.optimal_plan.optimal_block`).

Each solve is :func:`omnisim.runs.optimal_plan.solve_scenario` with ``omnisim optimal``'s defaults (rigid wheels,
tolerance 0.5 %, the twin of the file's own controller as a warm start). A scenario that tracks the optimal plan
gets that plan too, solved at (1 - headroom)·u_max. Without casadi, ``--optimal`` is exit 2 before anything is
loaded; a solve that fails unexpectedly fails the runs of its scenario (ERROR rows), the batch goes on.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from omnisim.errors import OmnisimError


def add_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--optimal",
        action="store_true",
        help="also solve each scenario's time-optimal bound T* (extra optimal): optimal.time and optimal.ratio in "
        "metrics.json, optimal.json beside it, the optimal path in the recording",
    )


def check_solver(args: argparse.Namespace) -> None:
    """With ``--optimal``, the solver must be installed: else one line naming the extra (exit 2)."""
    if not args.optimal:
        return
    from omnisim.core.optimal import SolverUnavailableError, casadi_module

    try:
        casadi_module()
    except SolverUnavailableError as exc:
        raise OmnisimError(f"--optimal: {exc}") from None


def _scenario(path: Path, document: Any, loop: str | None) -> Any:
    """The scenario as the batch runs it, with the file's own controller (``--loop`` applied)."""
    from omnisim.runs.loading import scenario_from_mapping

    scenario = scenario_from_mapping(document, path)
    return scenario if loop is None else scenario.override(controller={"loop": loop})


def _task(path: Path, document: Any, args: argparse.Namespace) -> tuple[Path, Any, str | None, bool] | None:
    """What to solve for one file: (path, document, loop, the tracked plan too), or None for nothing; checks that
    the task has something to solve (start and goal apart: exit 2)."""
    from omnisim.runs.optimal_plan import problem_of, tracks_optimal

    if document.get("vehicles") is not None:  # several vehicles: no time-optimal plan (their loop is the direct one)
        if args.optimal:
            raise OmnisimError(f"--optimal: {path}: T* is a single vehicle's bound; this scenario has vehicles")
        return None
    if not args.optimal and document["controller"].get("reference") != "optimal":
        return None  # validated: a run that tracks the plan has the key in its file
    scenario = _scenario(path, document, args.loop)
    tracked = tracks_optimal(scenario)
    if not (args.optimal or tracked):
        return None
    problem_of(scenario)
    mode = args.mode or scenario.spec.simulation.mode
    return path, document, args.loop, tracked and mode in ("physics", "both")


def one_line(text: str) -> str:
    """``text`` on one line (CasADi's errors span several: the row of a run stays one line of the table)."""
    return " ".join(text.split())


def _solve(task: tuple[Path, Any, str | None, bool]) -> Any:
    """The plans of one task, or the error that stopped them (text)."""
    from omnisim.runs.optimal_plan import solve_plans

    path, document, loop, reference = task
    try:
        return solve_plans(_scenario(path, document, loop), reference=reference)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a bug or an environment failure: the runs of this scenario fail, the batch goes on
        return one_line(f"time-optimal plan: {type(exc).__name__}: {exc}")


def prepare(
    args: argparse.Namespace, paths: Sequence[Path], documents: Sequence[Any], names: Sequence[str]
) -> dict[str, Any]:
    """The plans of every scenario that needs them, by run name (an :class:`~omnisim.runs.optimal_plan.OptimalPlans`,
    or the text of the error that stopped its solve); each T* written to ``DIR/<name>/optimal.json``.

    Raises:
        OmnisimError: bad input found before any solve (a task with nothing to solve), naming the file.
    """
    from omnisim.atomic import atomic_write_json
    from omnisim.runs.optimal_plan import OptimalPlans, plan_file
    from omnisim.runs.output import OPTIMAL_FILE, run_dir

    tasks = {}
    for path, document, name in zip(paths, documents, names, strict=True):
        task = _task(path, document, args)
        if task is not None:
            tasks[name] = task
    order = list(tasks)
    results: dict[str, Any] = {}
    if args.jobs > 1 and len(order) > 1:
        from omnisim.pool import Lost, WorkerPool

        with WorkerPool(_solve, min(args.jobs, len(order))) as pool:
            for index, got in pool.run([tasks[n] for n in order]):
                results[order[index]] = one_line(f"time-optimal plan: {got.reason}") if isinstance(got, Lost) else got
    else:
        results = {name: _solve(tasks[name]) for name in order}
    for name in order:  # in the order given, whatever order the workers finished in
        plans = results[name]
        if isinstance(plans, OptimalPlans):
            atomic_write_json(run_dir(args.out, name) / OPTIMAL_FILE, plan_file(plans.bound))
    return {name: results[name] for name in order}


def row_columns(metrics: dict[str, Any]) -> dict[str, Any]:
    """The summary row's T* [s] and ratios of the time to the goal to T* (physics, twin); none without a block."""
    block = metrics.get("optimal")
    if not block:
        return {}
    ratio = block["ratio"]
    return {"t_optimal": block["time"], "ratio_physics": ratio.get("physics"), "ratio_twin": ratio.get("kinematic")}


HEADER = f" {'T* [s]':>7} {'ratio phys/twin':>15}"


def _fmt(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def format_columns(row: dict[str, Any]) -> str:
    """The row's T* columns as text ("" for a row without them)."""
    if "t_optimal" not in row:
        return ""
    ratios = f"{_fmt(row['ratio_physics'], '.3f')}/{_fmt(row['ratio_twin'], '.3f')}"
    return f" {_fmt(row['t_optimal'], '.3f'):>7} {ratios:>15}"
