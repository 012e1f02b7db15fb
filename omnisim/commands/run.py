"""``omnisim run SCENARIO.yaml|NAME [...] [--out DIR] [--mode physics|kinematic|both] [--controller SPEC ...] [-j N]``.

A scenario is a file, or the name of a shipped one (``paper/4-cluttered``, or a glob such as ``paper/*``; a path
that exists wins, see :mod:`omnisim.runs.shipped`). Every file is read once and validated before anything runs (its
controllers loaded and built once), so a bad file or a bad controller in a batch writes nothing (exit 2), a pipe or
a process substitution works, and what runs is what was validated. ``--out`` is checked before anything
runs too. Then each run clears its folder of older results, writes ``DIR/<name>/metrics.json``
(and ``recording.rrd``), atomically, and prints one summary row; with more than one ``--controller``, each
scenario's runs go to ``DIR/<name>/<controller>/`` and the table has a controller column; ``--json`` prints one
document with every row at the end instead, ``-q`` nothing. Exit 0 when every run met its expectations, 1 when one
did not (or failed), 2 on bad input.
``-j N`` runs in N worker processes (:mod:`omnisim.pool`).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omnisim.commands import ensemble_run, run_optimal
from omnisim.commands.controller_flag import Choice, controller_choices, trust_models, with_controller
from omnisim.commands.printing import emit_json, say, text_wanted
from omnisim.commands.run_table import error_line, fit_names, format_row, header, summary_row
from omnisim.errors import OmnisimError, ScenarioError

#: Worker processes per CPU core at most (``-j``): more only share the same cores, each with its own memory.
JOBS_PER_CORE = 4


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "scenarios",
        nargs="+",
        type=Path,
        metavar="SCENARIO",
        help="scenario files, or names of shipped scenarios such as paper/4-cluttered or 'paper/*' (omnisim scenarios)",
    )
    parser.add_argument("--out", type=Path, default=Path("runs"), metavar="DIR", help="output folder (default: runs)")
    parser.add_argument(
        "--mode", choices=("physics", "kinematic", "both"), default=None, help="override simulation.mode"
    )
    parser.add_argument(
        "--loop", choices=("direct", "reference"), default=None, help="override controller.loop (physics loop)"
    )
    parser.add_argument(
        "--controller",
        action="append",
        default=None,
        metavar="SPEC",
        help="run with this controller instead of the file's (repeatable): lyapunov, acceleration, global-local, "
        "path/to/file.py:ClassName, package.module:ClassName, or sb3:PATH.zip",
    )
    parser.add_argument("--no-record", action="store_true", help="write metrics.json only, no recording.rrd")
    parser.add_argument("--report", action="store_true", help="also write DIR/report.html (omnisim report)")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="set a key of every scenario (repeatable; a dot path as in omnisim sweep: physics.friction=0.5)",
    )
    parser.add_argument(
        "--trust-policy",
        action="store_true",
        help="load the models of --controller sb3:PATH.zip as Stable-Baselines3 does, running their pickled entries "
        "(only for trusted files; a scenario file can never switch this on)",
    )
    run_optimal.add_argument(parser)
    ensemble_run.add_argument(parser)
    parser.add_argument(
        "--timeout",
        type=float,
        default=None,
        metavar="S",
        help="wall time one run may take [s]: past it the run is killed and fails, the batch goes on (default: none)",
    )
    parser.add_argument(
        "-j",
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help=f"worker processes (default 1, at most {JOBS_PER_CORE} per CPU core)",
    )


@dataclass(frozen=True)
class Job:
    """One run to do: which file, how, and where to write (``out/name[/folder]``; ``name`` is the validated run
    name); ``document``: the file as read and validated (the file is not read again), None to read it;
    ``optimal``: the scenario's time-optimal plans (:mod:`omnisim.commands.run_optimal`), or why they failed."""

    path: Path
    mode: str | None
    out: Path
    record: bool
    loop: str | None = None
    document: Any = None
    controller: Choice | None = None
    folder: str | None = None
    name: str = ""
    optimal: Any = None
    trace: bool = False  # write trace.npz without a recording (an ensemble's members, for omnisim report)
    timeout: float | None = None


@dataclass(frozen=True)
class Outcome:
    """What a run reports back to the command."""

    name: str
    passed: bool
    row: dict[str, Any]
    error: str | None = None


def execute(job: Job, progress: Any = None) -> Outcome:
    """Load, run and write one scenario (in this process or a worker)."""
    from omnisim.runs.output import clear_run, discard_run

    folder = _job_folder(job, job.name) if job.name else None
    if folder is not None:
        clear_run(folder)  # a rerun that fails or stops leaves no older result that looks current
    try:
        return _execute(job, folder, progress)
    except BaseException:
        if folder is not None:
            discard_run(folder)
        raise


def _execute(job: Job, folder: Path | None, progress: Any) -> Outcome:
    from omnisim.atomic import atomic_write, atomic_write_text
    from omnisim.runs.loading import load_scenario, scenario_from_mapping
    from omnisim.runs.output import METRICS_FILE, RECORDING_FILE, metrics_json
    from omnisim.runs.runner import run_scenario

    if job.record:  # a writer process imports Rerun while this one simulates (see omnisim.recording.writer)
        from omnisim.recording.writer import prepare_recording

        prepare_recording()
    base = load_scenario(job.path) if job.document is None else scenario_from_mapping(job.document, job.path)
    scenario = with_controller(base, job.controller)
    if job.loop is not None:
        scenario = scenario.override(controller={"loop": job.loop})
    started = time.perf_counter()
    result = run_scenario(scenario, job.mode, progress=progress, optimal=job.optimal or False, timeout=job.timeout)
    folder = folder or _job_folder(job, scenario.name)
    if job.record:
        from omnisim.recording.writer import write_recording

        atomic_write(folder / RECORDING_FILE, lambda tmp: write_recording(result, tmp))
    if job.record or job.trace:
        from omnisim.runs.trace_file import TRACE_FILE, write_trace  # the signals for omnisim report

        atomic_write(folder / TRACE_FILE, lambda tmp: write_trace(result, tmp))
    for member in result.fleet or ():  # several vehicles: each one's own files, for omnisim report
        _write_vehicle(folder, result, member, job.record or job.trace)
    result.metrics["wall_time"] = round(time.perf_counter() - started, 3)
    atomic_write_text(folder / METRICS_FILE, metrics_json(result.metrics))
    return Outcome(
        job.name or scenario.name, bool(result.metrics["passed"]), summary_row(result.metrics, result.mode, job.folder)
    )


def _write_vehicle(folder: Path, result: Any, member: Any, trace: bool) -> None:
    """One vehicle's files of a run with several: ``folder/vehicles/<name>/metrics.json`` (its own document, its
    ``scenario`` the run's name and ``vehicle_name`` its own) and, with ``trace``, its ``trace.npz``."""
    from omnisim.atomic import atomic_write, atomic_write_text
    from omnisim.runs.output import METRICS_FILE, TRACE_FILE, VEHICLES_DIR, metrics_json
    from omnisim.runs.trace_file import write_trace

    name = member.scenario.name
    sub = folder / VEHICLES_DIR / name
    sub.mkdir(parents=True, exist_ok=True)
    if trace:
        atomic_write(sub / TRACE_FILE, lambda tmp: write_trace(member, tmp))
    doc = {**member.metrics, "scenario": result.scenario.name, "vehicle_name": name}
    atomic_write_text(sub / METRICS_FILE, metrics_json(doc))


def _execute_quietly(job: Job, progress: Any = None) -> Outcome:
    """A run whose unexpected failure becomes a failed outcome, so that one run never stops the batch."""
    if isinstance(job.optimal, str):  # its scenario's time-optimal solve failed
        return _failed(job, job.optimal)
    try:
        return execute(job, progress)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a bug or an environment failure in this run only
        return _failed(job, f"{type(exc).__name__}: {exc}")


def _failed(job: Job, error: str) -> Outcome:
    """The outcome of a run that ended in an error: named by its run name, the error by its file."""
    name = job.name or job.path.stem
    return Outcome(name if job.folder is None else f"{name} {job.folder}", False, {}, error=f"{job.path}: {error}")


def validate_all(
    paths: Sequence[Path],
    choices: Sequence[Choice | None] = (None,),
    loop: str | None = None,
    fixed: Sequence[str] = (),
) -> tuple[list[str], list[Any]]:
    """Read and validate every file first, each once, with every controller, the ``--loop`` and the ``--set KEY=VALUE``
    of ``fixed`` (bad input: exit 2 before anything runs); the run names must be unique. Returns the run names and
    the documents as read (``--set`` applied), in order, for the runs."""
    import copy

    from omnisim.campaign.dotpath import check_path, set_path
    from omnisim.commands.sweep import parse_set
    from omnisim.runs.loading import read_document, scenario_from_mapping
    from omnisim.runs.schema import ScenarioSpec

    sets = []
    for text in fixed:  # every --set checked against the schema before any file is read
        key, value = parse_set(text)
        sets.append((key, check_path(ScenarioSpec, key, f"--set {key}"), value))
    names: dict[str, Path] = {}
    documents = []
    for path in paths:
        doc = read_document(path)
        if isinstance(doc, dict):  # (a document that is not a mapping is the file's error, named below)
            for key, parts, value in sets:
                set_path(doc, parts, copy.deepcopy(value), f"--set {key}")
        sc = scenario_from_mapping(doc, path)
        for choice in choices:
            with_controller(sc, choice)
        if loop is not None:
            try:
                sc.override(controller={"loop": loop})
            except ScenarioError as exc:
                raise ScenarioError(f"--loop {loop}: {exc}") from None
        if sc.name in names:
            raise ScenarioError(f"{sc.where}: key 'name': run name {sc.name!r} is also the name of {names[sc.name]}")
        names[sc.name] = path
        documents.append(doc)
    return list(names), documents


def summary_document(outcomes: Sequence[Outcome], names: Sequence[str], out: Path) -> dict[str, Any]:
    """The ``--json`` document: one object per run (in the order given), the count that met expectations, ``out``.

    A run's object has the summary row's keys (:func:`summary_row`), ``metrics`` (the path of its metrics.json)
    and ``error`` (null, or why the run failed unexpectedly).
    """
    from omnisim.runs.output import METRICS_FILE, run_dir

    order = {name: i for i, name in enumerate(names)}
    runs = []
    for o in sorted(outcomes, key=lambda o: order.get(o.name, len(order))):
        if o.error:
            runs.append({"scenario": o.name, "result": "ERROR", "metrics": None, "error": o.error})
        else:
            folder = run_dir(out, o.name)
            if o.row.get("controller"):  # several controllers: out/<name>/<controller>/
                folder = folder / o.row["controller"]
            runs.append({**o.row, "metrics": str(folder / METRICS_FILE), "error": None})
    met = sum(o.passed for o in outcomes)
    return {"runs": runs, "met": met, "total": len(outcomes), "passed": met == len(outcomes), "out": str(out)}


def check_outputs(out: Path, names: Sequence[str] = (), record: bool = False) -> None:
    """Before any run: ``--out`` and the folders of runs ``names`` can be written, and a recording can be made if
    asked for.

    Raises:
        OmnisimError: one of them cannot (the flag, the path, why).
    """
    from omnisim.commands.paths import check_output_dir
    from omnisim.runs.output import run_dir

    rerun = os.environ.get("RERUN", "")
    if record and rerun.strip().lower() in ("0", "false", "off", "no"):
        raise OmnisimError(
            f"RERUN={rerun}: Rerun's logging is off, so no recording can be written: unset RERUN or pass --no-record"
        )
    check_output_dir(out, "--out")
    for name in names:
        if os.path.lexists(run_dir(out, name)):
            check_output_dir(run_dir(out, name), "--out")


def run(args: argparse.Namespace) -> int:
    from omnisim.runs.shipped import resolve_scenarios

    cores = os.cpu_count() or 1
    if not 1 <= args.jobs <= JOBS_PER_CORE * cores:
        raise ScenarioError(f"--jobs: must be 1 to {JOBS_PER_CORE * cores} ({JOBS_PER_CORE} per core), got {args.jobs}")
    timeout = getattr(args, "timeout", None)
    if timeout is not None and not (timeout > 0 and timeout < float("inf")):
        raise ScenarioError(f"--timeout: must be a positive number of seconds, got {timeout!r}")
    record = not args.no_record
    check_outputs(args.out, record=record)  # at once, before the models are loaded
    if getattr(args, "report", False):
        _check_report(args)
    run_optimal.check_solver(args)
    paths = resolve_scenarios(args.scenarios)
    choices = controller_choices(args.controller)
    if getattr(args, "trust_policy", False):
        trust_models(choices)
    names, documents = validate_all(paths, choices, args.loop, args.set)
    check_outputs(args.out, names)
    plans = run_optimal.prepare(args, paths, documents, names)  # one T* per scenario, before any run
    several = len(choices) > 1
    out = args.out.absolute()  # once: a controller that changes the working directory does not move the output
    jobs = [
        Job(p, args.mode, out, record, args.loop, d, c, c.label if several and c else None, name, plans.get(name))
        for p, d, name in zip(paths, documents, names, strict=True)
        for c in choices
    ]
    if timeout is not None:
        jobs = [dataclasses.replace(job, timeout=timeout) for job in jobs]
    jobs, ensembles = ensemble_run.expand(jobs, args.ensemble)  # each ensemble's members after its run
    ensemble_run.clear_stale(args.out, ensembles)
    show = text_wanted(args)
    fit_names(names, [c.label for c in choices if c is not None] if several else ())
    say(args, header(several, bool(plans)))
    outcomes = _run_parallel(jobs, args.jobs, show) if args.jobs > 1 and len(jobs) > 1 else _run_serial(jobs, show)
    failed = [o for o in outcomes if not o.passed]
    document = summary_document(outcomes, names, args.out)
    if ensembles:  # before the report: the nominal runs' metrics.json get their ensemble blocks
        document["ensembles"] = ensemble_run.finish(args.out, ensembles)
        say(args, "", *ensemble_run.table(document["ensembles"]))
    if getattr(args, "report", False):
        from omnisim.errors import ReportError
        from omnisim.report.build import write_batch

        runs = [(j.name, j.folder) for j in jobs if not ensemble_run.is_member(j.name)]  # members: in their run's
        try:
            say(args, f"report written to {write_batch(args.out, runs)}")
        except ReportError as exc:  # e.g. every run ended in an error: the results stand, the status is theirs
            print(f"omnisim run: no report: {exc}", file=sys.stderr)
    emit_json(args, document)
    say(args, f"{len(outcomes) - len(failed)} of {len(outcomes)} runs met their expectations; results in {args.out}")
    return 0 if not failed else 1


def _check_report(args: argparse.Namespace) -> None:
    """``--report`` can be written: it draws the recordings' traces with matplotlib (before anything runs)."""
    from omnisim.commands.paths import check_output_file
    from omnisim.report.build import REPORT_FILE
    from omnisim.report.figures import pyplot

    if args.no_record:
        raise ScenarioError("--report draws the runs' traces, written with their recordings: drop --no-record")
    check_output_file(args.out / REPORT_FILE, "--report")
    pyplot()


def _line(outcome: Outcome) -> str:
    """The summary line of a finished run (or of one that failed with an unexpected error)."""
    return error_line(outcome.name, outcome.error) if outcome.error else format_row(outcome.row)


def _report(outcome: Outcome) -> None:
    print(_line(outcome), flush=True)


def _stop_writer() -> None:
    """End this process's recording writer now, if it has one (a worker exiting, a batch interrupted)."""
    writer = sys.modules.get("omnisim.recording.writer")
    if writer is not None:
        writer.abort()


def _job_folder(job: Job, name: str) -> Path:
    """Where run ``name`` of ``job`` writes: ``out/name``, or ``out/name/<controller>`` with several controllers."""
    from omnisim.runs.output import run_dir

    folder = run_dir(job.out, name)
    return folder if job.folder is None else folder / job.folder


def _discard(job: Job) -> None:
    """Remove what a run whose worker died or was stopped left (temporary files, an empty folder)."""
    from omnisim.runs.output import discard_run

    if job.name:
        discard_run(_job_folder(job, job.name))


def _run_serial(jobs: list[Job], show: bool = True) -> list[Outcome]:
    outcomes = []
    show_progress = show and sys.stderr.isatty() and not os.environ.get("OMNISIM_NO_PROGRESS")
    from omnisim.interrupts import check

    try:
        for job in jobs:
            check()  # an interrupt swallowed during the last run (by a library) stops the batch here
            if show_progress:
                from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

                with Progress(
                    TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), transient=True
                ) as bar:
                    task = bar.add_task(job.path.stem, total=1.0)
                    outcome = _execute_quietly(job, progress=lambda f, t=task: bar.update(t, completed=f))
            else:
                outcome = _execute_quietly(job)
            if show:
                _report(outcome)
            outcomes.append(outcome)
    except BaseException:  # interrupted, or stdout closed: the writer goes now, not at exit
        _stop_writer()
        raise
    return outcomes


def _run_parallel(jobs: list[Job], workers: int, show: bool = True) -> list[Outcome]:
    from omnisim.pool import Lost, WorkerPool

    def outcome_of(index: int, result: Any) -> Outcome:
        return _failed(jobs[index], result.reason) if isinstance(result, Lost) else result

    outcomes = []
    show_progress = show and sys.stderr.isatty() and not os.environ.get("OMNISIM_NO_PROGRESS")
    with WorkerPool(_execute_quietly, min(workers, len(jobs)), cleanup=_stop_writer, discard=_discard) as pool:
        if show_progress:
            from rich.progress import Progress

            with Progress(transient=True) as bar:
                task = bar.add_task("runs", total=len(jobs))
                for index, result in pool.run(jobs):
                    outcome = outcome_of(index, result)
                    bar.console.print(_line(outcome))
                    bar.advance(task)
                    outcomes.append(outcome)
        else:
            for index, result in pool.run(jobs):
                outcome = outcome_of(index, result)
                if show:
                    _report(outcome)
                outcomes.append(outcome)
    return outcomes
