"""A run's files: ``DIR/<name>/metrics.json``, ``recording.rrd`` and ``trace.npz`` (the signals for reports,
:mod:`omnisim.runs.trace_file`), each written whole (:mod:`omnisim.atomic`).

A run's folder holds the files of its latest attempt only: :func:`clear_run` removes the old ones before a run
starts (a rerun that fails, is interrupted or writes no recording leaves nothing that looks current), and
:func:`discard_run` removes what an attempt that did not end left (temporary files, the folder if it is empty).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omnisim.atomic import json_text

METRICS_FILE = "metrics.json"
RECORDING_FILE = "recording.rrd"
#: The signals of a run for ``omnisim report`` (:mod:`omnisim.runs.trace_file`), written with the recording.
TRACE_FILE = "trace.npz"
#: The time-optimal plan (``omnisim optimal``, ``omnisim run --optimal``); not one of a run's own files: an
#: ``omnisim optimal`` beside an ``omnisim run`` without ``--optimal`` keeps it.
OPTIMAL_FILE = "optimal.json"
RUN_FILES = (METRICS_FILE, RECORDING_FILE, TRACE_FILE)
#: With several vehicles, each vehicle's own metrics.json and trace.npz: ``DIR/<name>/vehicles/<vehicle>/``.
VEHICLES_DIR = "vehicles"


def metrics_json(metrics: dict[str, Any]) -> str:
    """The metrics document as text: keys in contract order, floats as Python writes them, inf and NaN as null."""
    return json_text(metrics)


def run_dir(out: Path, name: str) -> Path:
    """The folder of run ``name`` under ``out``."""
    return out / name


def clear_run(folder: Path) -> None:
    """Remove the results of an earlier run from ``folder`` (metrics.json, recording.rrd, trace.npz, and those of
    its vehicles in ``vehicles/<name>/``; nothing else)."""
    for name in RUN_FILES:
        with contextlib.suppress(FileNotFoundError, NotADirectoryError):
            (folder / name).unlink()
    _each_vehicle(folder, clear_run)


def discard_run(folder: Path) -> None:
    """Remove what an unfinished run left in ``folder``: the temporary files of its writes and, without its
    metrics.json (written last: the mark of a finished run), the files it finished (recording.rrd, trace.npz: the
    attempt's own, since :func:`clear_run` removed any older ones first), then the folder if it is empty."""
    try:
        entries = list(folder.iterdir())
    except OSError:
        return
    finished = (folder / METRICS_FILE).is_file()
    for entry in entries:
        temporary = any(entry.name.startswith(f".{name}.") and entry.name.endswith(".tmp") for name in RUN_FILES)
        if temporary or (not finished and entry.name in RUN_FILES):
            with contextlib.suppress(OSError):
                entry.unlink()
    _each_vehicle(folder, discard_run)
    with contextlib.suppress(OSError):
        folder.rmdir()  # only if empty


def _each_vehicle(folder: Path, clean: Callable[[Path], None]) -> None:
    """``clean`` the folder of each vehicle of a run of several (``vehicles/<name>/``, never through a link), then
    remove the folders that it left empty."""
    vehicles = folder / VEHICLES_DIR
    if not vehicles.is_dir() or vehicles.is_symlink():
        return
    for sub in vehicles.iterdir():
        if sub.is_dir() and not sub.is_symlink():
            clean(sub)
            with contextlib.suppress(OSError):
                sub.rmdir()  # only if empty
    with contextlib.suppress(OSError):
        vehicles.rmdir()
