"""What the README's claims tables share (``bench/claims.py``): the ensembles read back from ``omnisim run
--ensemble``, the markers a table sits between, and a figure's cell, "median [p05, p95]", printed and checked.

A cell holds when its median lies within this machine's ensemble range [min, max], widened by half a unit of the
printed last digit (the rounding of the README's own figure); ``scale`` divides a figure first (a time over T*).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAPER = tuple(sorted(str(p) for p in (ROOT / "scenarios" / "paper").glob("*.yaml")))
#: The reference table's scenarios: the paper suite and the reference-loop example.
REFERENCE = (*PAPER, str(ROOT / "scenarios" / "examples" / "reference-loop.yaml"))
CELL = re.compile(r"^(-?\d+(?:\.\d+)?) \[(-?\d+(?:\.\d+)?), (-?\d+(?:\.\d+)?)\]$")


@dataclass(frozen=True)
class Ensemble:
    """One scenario's ensemble block, the provenance of its nominal run, its ``optimal`` block (``--optimal``; None
    without) and, per mode, how many members reached the goal and how many touched (None: members not read)."""

    scenario: str
    block: dict[str, Any]
    provenance: dict[str, Any]
    optimal: dict[str, Any] | None = None
    reached: dict[str, int] | None = None
    collided: dict[str, int] | None = None


def markers(key: str) -> tuple[str, str]:
    """The begin and end markers of the README table ``key``."""
    begin = (
        f"<!-- claims:{key} begin: written by `python3 dev.py claims`, checked by `python3 dev.py claims --check` -->"
    )
    return begin, f"<!-- claims:{key} end -->"


def span(text: str, key: str, where: str) -> tuple[int, int]:
    """Where table ``key`` begins and where its end marker begins in ``text``.

    Raises:
        ValueError: the markers are missing (naming ``where`` and the markers).
    """
    begin, end = markers(key)
    start, stop = text.find(begin), text.find(end)
    if start < 0 or stop < start:
        raise ValueError(f"{where}: no claims markers ({begin!r} ... {end!r})")
    return start, stop


def replace(text: str, key: str, block: str, where: str = "README.md") -> str:
    """``text`` with table ``key`` (markers included) replaced by ``block``."""
    start, stop = span(text, key, where)
    return text[:start] + block + text[stop + len(markers(key)[1]) :]


def rows(text: str, key: str, width: int, where: str = "README.md") -> dict[str, list[str]]:
    """The rows of table ``key`` that have ``width`` cells: first cell -> the others (the header left out)."""
    start, stop = span(text, key, where)
    out = {}
    for line in text[start:stop].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| ") and len(cells) == width and cells[0] not in ("scenario", "figure"):
            out[cells[0]] = cells[1:]
    return out


def cell(fig: dict[str, float] | None, decimals: int, scale: float = 1.0) -> str:
    """ "median [p05, p95]" of a figure over ``scale``, or "–" without one."""
    if not fig:
        return "–"
    return (
        f"{fig['median'] / scale:.{decimals}f} [{fig['p05'] / scale:.{decimals}f}, {fig['p95'] / scale:.{decimals}f}]"
    )


def check_cell(text: str, fig: dict[str, float] | None, decimals: int, scale: float = 1.0) -> str | None:
    """Why the README's cell ``text`` does not hold against this machine's figure (None: it holds): a median outside
    [min, max] / scale widened by half a printed unit, or a figure on one side only ("–" against a value)."""
    match = CELL.match(text)
    if match is None or fig is None:
        if (match is None) != (fig is None):
            return f"README {text!r}, here {cell(fig, decimals, scale)!r}"
        return None
    median, half = float(match.group(1)), 0.5 * 10.0**-decimals
    lo, hi = fig["min"] / scale, fig["max"] / scale
    if lo - half <= median <= hi + half:
        return None
    digits = decimals + 2
    return f"README median {match.group(1)} lies outside this machine's range [{lo:.{digits}f}, {hi:.{digits}f}]"


def run_ensembles(paths: Sequence[str], flags: Sequence[str], runs: int, jobs: int, out: Path) -> None:
    """``omnisim run PATHS [FLAGS] --ensemble RUNS -j JOBS --no-record --out OUT`` (exit 0 or 1: a run that failed
    its expectations is a figure, not an error)."""
    cmd = [sys.executable, "-m", "omnisim", "run", *paths, *flags, "--ensemble", str(runs), "-j", str(jobs)]
    cmd += ["--no-record", "--out", str(out), "-q"]
    env = os.environ | {"OMNISIM_NO_PROGRESS": "1", "PYTHONPATH": str(ROOT)}
    done = subprocess.run(cmd, env=env, timeout=3600, check=False)
    if done.returncode not in (0, 1):
        raise SystemExit(f"claims: {' '.join(cmd)} ended with exit status {done.returncode}")


def _counts(folder: Path, nominal: dict[str, Any], key: str) -> dict[str, int] | None:
    members = [nominal]
    for path in sorted(folder.glob("members/*/metrics.json")):
        members.append(json.loads(path.read_text(encoding="utf-8")))
    if len(members) != nominal["ensemble"]["runs"]:
        return None  # members missing: the counts would not be the ensemble's
    return {
        mode: sum(bool((m.get(mode) or {}).get(key)) for m in members)
        for mode in ("physics", "kinematic")
        if nominal.get(mode)
    }


def read_ensembles(folder: Path) -> list[Ensemble]:
    """Every run folder under ``folder`` (one or two levels down) whose metrics.json has an ensemble block, by path."""
    found = []
    for metrics in sorted([*folder.glob("*/metrics.json"), *folder.glob("*/*/metrics.json")]):
        doc = json.loads(metrics.read_text(encoding="utf-8"))
        if doc.get("ensemble"):
            found.append(
                Ensemble(
                    doc["scenario"],
                    doc["ensemble"],
                    doc.get("provenance") or {},
                    doc.get("optimal"),
                    _counts(metrics.parent, doc, "reached_goal"),
                    _counts(metrics.parent, doc, "collided"),
                )
            )
    return found


def environment(ensembles: Sequence[Ensemble], flags: Sequence[str] = ()) -> str:
    """The sentence under a table: the members, their perturbation and the environment that produced them."""
    p, pert = ensembles[0].provenance, ensembles[0].block["perturbation"]
    dx, dy, dth = (1000 * v for v in pert["start"])
    commit = f", {p['git_commit'][:10]}" if p.get("git_commit") else ""
    return (
        f"Medians and [p05, p95] of {ensembles[0].block['runs']} members each (the file's start, and starts moved "
        f"uniformly by up to {dx:g} mm, {dy:g} mm, {dth:g} mrad, seed {pert['seed']}), measured with MuJoCo "
        f"{p.get('mujoco')}, NumPy {p.get('numpy')}, Python {p.get('python')} on {p.get('cpu')} "
        f"(omnisim {p.get('omnisim')}{commit}). A figure is "
        f"sensitive when its p95 − p05 exceeds {100 * ensembles[0].block['sensitive_fraction']:g} % of its median "
        "or the verdict differs between members." + (f" Runs with `{' '.join(flags)}`." if flags else "")
    )
