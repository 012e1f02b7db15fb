"""What a path given to ``omnisim report`` holds, read and checked before anything is drawn.

A *run folder* has ``metrics.json`` and ``trace.npz`` (:mod:`omnisim.runs.trace_file`); with an ``ensemble`` block
in its metrics, the run folders below it are its members (``members/NN/``), and without a trace of its own it is
drawn from its first member's. A folder whose sub-folders are run folders is a batch
(``omnisim run --out``); a sub-folder without ``metrics.json`` whose own sub-folders are run folders is one
scenario run with several controllers (``DIR/<name>/<controller>/``). A folder with ``campaign.json`` is a campaign
(``omnisim sweep --out``). Anything else, or a file missing from one of these, is a :class:`ReportError` naming the
folder and what is missing.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from omnisim.errors import ReportError
from omnisim.runs.output import METRICS_FILE, RECORDING_FILE, TRACE_FILE, VEHICLES_DIR

CAMPAIGN_FILE = "campaign.json"
SUMMARY_FILE = "summary.json"
#: The keys of metrics.json a report reads (schema 1's original ones).
METRIC_KEYS = ("schema", "scenario", "passed", "expectations", "physics", "kinematic")
MEMBERS_MOST = 256


@dataclass
class Run:
    """One run folder, read.

    Attributes:
        folder: the run folder.
        metrics: its metrics.json.
        meta: the trace archive's meta (name, mode, epsilon, scenario text, ...).
        arrays: the trace archive's arrays by name.
        controller: the controller's folder name when the scenario ran with several (a campaign's case: ``case
            <name>``), else None.
        members: an ensemble's member runs (empty for a single run).
    """

    folder: Path
    metrics: dict[str, Any]
    meta: dict[str, Any]
    arrays: dict[str, np.ndarray]
    controller: str | None = None
    members: list[Run] = field(default_factory=list)

    @property
    def name(self) -> str:
        """The run's name (``metrics.json``'s ``scenario``)."""
        return str(self.metrics["scenario"])

    @property
    def title(self) -> str:
        """The section's title: the name, and the controller with several."""
        return self.name if self.controller is None else f"{self.name} / {self.controller}"

    @property
    def recording(self) -> Path | None:
        """The run's recording.rrd, if it has one."""
        path = self.folder / RECORDING_FILE
        return path if path.is_file() else None

    def modes(self) -> list[str]:
        """The traces held, of ``physics``, ``twin``, ``reference``."""
        return [m for m in self.meta.get("modes", []) if f"{m}.t" in self.arrays]


@dataclass
class Group:
    """A scenario run with several controllers: one :class:`Run` per controller (``kind`` "controller"); or a run
    of several vehicles: one per vehicle (``kind`` "vehicle")."""

    folder: Path
    runs: list[Run]
    kind: str = "controller"

    @property
    def name(self) -> str:
        return self.runs[0].name


@dataclass
class Campaign:
    """A campaign folder, read: campaign.json, summary.json, the rows of results.parquet, the case folders."""

    folder: Path
    doc: dict[str, Any]
    summary: dict[str, Any]
    rows: list[dict[str, Any]]
    plots: list[Path]
    cases: dict[str, Run]

    @property
    def name(self) -> str:
        return str(self.doc.get("campaign", self.folder.name))


Source = Run | Group | Campaign


def _json(path: Path) -> dict[str, Any]:
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ReportError(f"{path.parent}: {path.name} missing") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ReportError(f"{path}: not readable JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise ReportError(f"{path}: not a JSON object")
    return doc


def read_run(folder: Path, controller: str | None = None, members: bool = True) -> Run:
    """The run in ``folder``, checked: metrics.json with its keys, trace.npz of this format; an ensemble's members.

    Raises:
        ReportError: a file or a key is missing, or unreadable (names the folder and which).
    """
    from omnisim.runs.trace_file import read_trace

    metrics = _json(folder / METRICS_FILE)
    missing = [k for k in METRIC_KEYS if k not in metrics]
    if missing:
        raise ReportError(f"{folder / METRICS_FILE}: key {missing[0]!r} missing (written by an older omnisim?)")
    ensemble = members and isinstance(metrics.get("ensemble"), dict)
    found: list[Run] = []
    if ensemble:
        folders = sorted(p.parent for p in folder.glob(f"*/**/{METRICS_FILE}"))[:MEMBERS_MOST]
        found = [read_run(p, members=False) for p in folders if (p / TRACE_FILE).is_file()]
    trace = folder / TRACE_FILE
    if not trace.is_file() and found:  # an ensemble without a trace of its own: its first member's figures
        first = found[0]
        return Run(folder, metrics, first.meta, first.arrays, controller, found)
    if not trace.is_file():
        why = "written by an omnisim older than reports, or run with --no-record"
        raise ReportError(f"{folder}: {TRACE_FILE} missing ({why}): run it again to report it")
    try:
        meta, arrays = read_trace(trace)
    except (OSError, ValueError, EOFError) as exc:
        raise ReportError(f"{trace}: not a trace archive of this omnisim ({exc})") from None
    if found:  # omnisim run --ensemble: the nominal run (member 0) is this folder's own trace
        found = [Run(folder, metrics, meta, arrays, controller), *found]
    return Run(folder, metrics, meta, arrays, controller, found)


def read_campaign(folder: Path) -> Campaign:
    """The campaign in ``folder``, checked complete.

    Raises:
        ReportError: it is half-written (no summary, no results, or a summary that says it is unfinished).
    """
    from omnisim.campaign.results import CASES_DIR, RESULTS_FILE, read_rows

    doc = _json(folder / CAMPAIGN_FILE)
    rerun = "rerun its omnisim sweep to finish it"
    if not (folder / SUMMARY_FILE).is_file():
        raise ReportError(f"{folder}: {SUMMARY_FILE} missing: the campaign is half-written ({rerun})")
    summary = _json(folder / SUMMARY_FILE)
    if not summary.get("complete", False):
        done = f"{summary.get('rows', '?')} of {summary.get('cases', '?')} cases"
        raise ReportError(
            f"{folder / SUMMARY_FILE}: 'complete' is false ({done}): the campaign is half-written ({rerun})"
        )
    if not (folder / RESULTS_FILE).is_file():
        raise ReportError(f"{folder}: {RESULTS_FILE} missing: the campaign is half-written ({rerun})")
    by_case = read_rows(folder)
    order = [c.get("case") for c in doc.get("cases", [])]
    rows = [by_case[c] for c in order if c in by_case] or list(by_case.values())
    cases = {}
    for path in sorted((folder / CASES_DIR).glob(f"*/{TRACE_FILE}")):
        if (path.parent / METRICS_FILE).is_file():
            cases[path.parent.name] = read_run(path.parent, controller=f"case {path.parent.name}", members=False)
    plots = sorted(folder.glob("success-*.png")) + sorted(folder.glob("map-*.png"))
    return Campaign(folder, doc, summary, rows, plots, cases)


def _is_run(folder: Path) -> bool:
    return (folder / METRICS_FILE).is_file()


def read_run_or_fleet(folder: Path) -> Run | Group:
    """The run in ``folder``; a run of several vehicles as a :class:`Group` of its vehicles' runs
    (``vehicles/<name>/``, each section titled ``<run> / <vehicle>``), when they were written."""
    run = read_run(folder)
    names = run.metrics.get("vehicles")
    if not isinstance(names, dict):
        return run
    subs = [folder / VEHICLES_DIR / str(n) for n in names]
    runs = [read_run(s, controller=s.name) for s in subs if _is_run(s) and (s / TRACE_FILE).is_file()]
    return Group(folder, runs, "vehicle") if len(runs) == len(subs) else run


def find_sources(path: Path) -> list[Source]:
    """What ``path`` holds, read and checked.

    Raises:
        ReportError: it does not exist, holds no run or campaign, or one of them is incomplete.
    """
    path = Path(path)
    if not path.exists():
        raise ReportError(f"{path}: no such file or folder")
    if path.is_file():
        if path.name in (METRICS_FILE, CAMPAIGN_FILE):
            return find_sources(path.parent)
        raise ReportError(f"{path}: not a run or campaign folder (give the folder)")
    if (path / CAMPAIGN_FILE).is_file():
        return [read_campaign(path)]
    if _is_run(path):
        return [read_run_or_fleet(path)]
    found: list[Source] = []
    for child in sorted(p for p in path.iterdir() if p.is_dir() and not p.name.startswith(".")):
        if (child / CAMPAIGN_FILE).is_file():
            found.append(read_campaign(child))
        elif _is_run(child):
            found.append(read_run_or_fleet(child))
        else:
            runs = [read_run(g, controller=g.name) for g in sorted(child.iterdir()) if g.is_dir() and _is_run(g)]
            if runs:
                found.append(Group(child, runs))
    if not found:
        raise ReportError(f"{path}: no run found (no {METRICS_FILE} or {CAMPAIGN_FILE} in it or in its sub-folders)")
    return found
