"""The README's CBF-QP table (``claims:cbf``, written and checked by ``bench/claims.py``).

Every scenario of the table as two ensembles of 8, the scenario's own law (11) and the CBF-QP safety filter of
``examples/controllers/cbf_qp.py`` (the shipped name ``examples/cbf_qp.py:CBFQP``, with the scenario's λ,
α = 2 /s, margin 0.1 m: ``--set controller.law=... --set controller.params=...``, one batch per λ), both modes: per
controller the members that reached the goal, the physics time to goal, the smallest clearance (and the members
that touched), the tracking error, as medians with [p05, p95].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from claims_common import PAPER, ROOT, Ensemble, cell, check_cell, environment, markers, read_ensembles, rows, span

EXAMPLES = ROOT / "scenarios" / "examples"
#: The CBF-QP table's scenarios: the paper suite and the examples with obstacles, a cup, noise or a soft start.
CBF_SCENARIOS = (
    *PAPER,
    *(
        str(EXAMPLES / f"{name}.yaml")
        for name in (
            "local-minimum-global",
            "local-minimum",
            "omni4-cluttered",
            "penalty-auto-cluttered",
            "reference-loop",
            "sensor-noise",
            "soft-start",
            "wheel-contact",
        )
    ),
)
#: The filter by its shipped name, its α [1/s] and margin [m].
CBF_LAW, CBF_ALPHA, CBF_MARGIN = "examples/cbf_qp.py:CBFQP", 2.0, 0.1
ARMS = ("law11", "cbf-qp")
LABELS = {"law11": "law (11)", "cbf-qp": "CBF-QP"}
#: (header, figure key, decimals) of each controller's physics figures.
FIGURES = (
    ("t [s]", "time_to_goal", 2),
    ("clearance [m]", "min_clearance", 3),
    ("tracking [m]", "max_position_error", 3),
)


def _by_gains(paths: Sequence[str]) -> dict[tuple[float, ...], list[str]]:
    """The scenarios grouped by their λ (``controller.gains``): one batch per λ gets the filter with that λ."""
    groups: dict[tuple[float, ...], list[str]] = {}
    for path in paths:
        doc = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
        groups.setdefault(tuple(float(g) for g in doc["controller"]["gains"]), []).append(path)
    return groups


def cbf_flags(gains: Sequence[float]) -> tuple[str, ...]:
    """``omnisim run``'s flags that put the CBF-QP filter with λ = ``gains`` in place of a scenario's law."""
    params = f"{{gains: [{', '.join(f'{g:g}' for g in gains)}], alpha: {CBF_ALPHA:g}, margin: {CBF_MARGIN:g}}}"
    return ("--mode", "both", "--set", f"controller.law={CBF_LAW}", "--set", f"controller.params={params}")


@dataclass(frozen=True)
class Pair:
    """One scenario's two ensembles (None: that controller's ensemble is missing)."""

    scenario: str
    law11: Ensemble | None
    cbf: Ensemble | None

    def arm(self, name: str) -> Ensemble | None:
        return self.law11 if name == "law11" else self.cbf


def _pairs(law: Sequence[Ensemble], cbf: Sequence[Ensemble]) -> list[Pair]:
    first = {e.scenario: e for e in law}
    second = {e.scenario: e for e in cbf}
    names = list(first) + [n for n in second if n not in first]
    return [Pair(n, first.get(n), second.get(n)) for n in names]


def _goal(e: Ensemble) -> str:
    reached = (e.reached or {}).get("physics")
    return "–" if reached is None else f"{reached}/{e.block['runs']}"


def _clearance(e: Ensemble) -> str:
    text = cell((e.block.get("physics") or {}).get("min_clearance"), 3)
    touched = (e.collided or {}).get("physics") or 0
    return text + (f", contact {touched}/{e.block['runs']}" if touched else "")


def _arm_cells(e: Ensemble | None) -> list[str]:
    if e is None:
        return ["–"] * (1 + len(FIGURES))
    fig = e.block.get("physics") or {}
    return [_goal(e), cell(fig.get("time_to_goal"), 2), _clearance(e), cell(fig.get("max_position_error"), 3)]


def _sensitive(p: Pair) -> str:
    parts = []
    for name in ARMS:
        e = p.arm(name)
        figures = ((e.block.get("physics") or {}).get("sensitive_figures") or []) if e else []
        if figures:
            parts.append(f"{LABELS[name]}: {', '.join(figures)}")
    return ("**yes**: " + "; ".join(parts)) if parts else "no"


class CBFTable:
    """The README's ``cbf`` table: law (11) against the CBF-QP filter, ensembles of 8 (``--from DIR``: DIR/law11
    and DIR/cbf-qp, each holding ``omnisim run --ensemble`` folders)."""

    key = "cbf"
    runs = 8

    def measure(self, runner: Any) -> list[Pair]:
        law = runner.ensembles(CBF_SCENARIOS, ("--mode", "both"), self.runs)
        cbf = [
            e
            for gains, paths in _by_gains(CBF_SCENARIOS).items()
            for e in runner.ensembles(paths, cbf_flags(gains), self.runs)
        ]
        return _pairs(law, cbf)  # in law (11)'s order, the files' order

    def load(self, folder: Path) -> list[Pair]:
        return _pairs(read_ensembles(folder / "law11"), read_ensembles(folder / "cbf-qp"))

    def validate(self, text: str, where: str) -> None:
        span(text, self.key, where)

    def render(self, pairs: Sequence[Pair]) -> str:
        head = ["scenario"] + [
            f"{LABELS[a]}: goal" if k == 0 else h
            for a in ARMS
            for k, h in enumerate(["goal", *(f[0] for f in FIGURES)])
        ]
        head.append("sensitive")
        begin, end = markers(self.key)
        lines = [begin, "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for p in pairs:
            cells = [*_arm_cells(p.law11), *_arm_cells(p.cbf)]
            lines.append(f"| {p.scenario} | " + " | ".join(cells) + f" | {_sensitive(p)} |")
        measured = [e for p in pairs for e in (p.law11, p.cbf) if e is not None]
        if measured:
            lines += [
                "",
                "Physics figures of each controller: goal, the members that reached the goal; the time to it; the "
                "smallest clearance of the platform's sides (contact k/N: the members in which a part of the "
                "platform touched an obstacle); the largest tracking error (physics against its own twin at the "
                f"same instant). Law (11): the scenario's own controller; CBF-QP: the shipped `{CBF_LAW}` in its place "
                f"(`--set controller.law`, `--set controller.params`) with the scenario's λ, α = {CBF_ALPHA:g} /s, "
                f"margin {CBF_MARGIN:g} m; both with `--mode both`. " + environment(measured),
            ]
        lines.append(end)
        return "\n".join(lines)

    def check(self, text: str, pairs: Sequence[Pair]) -> list[str]:
        found = rows(text, self.key, 2 + 4 * len(ARMS))
        problems = []
        for p in pairs:
            cells = found.get(p.scenario)
            if cells is None:
                problems.append(f"cbf: {p.scenario}: not in the README's table")
                continue
            for k, name in enumerate(ARMS):
                e = p.arm(name)
                if e is not None:
                    problems += _check_arm(p.scenario, LABELS[name], cells[4 * k : 4 * k + 4], e)
        return problems


def _check_arm(scenario: str, label: str, cells: Sequence[str], e: Ensemble) -> list[str]:
    where, runs = f"cbf: {scenario}: {label}", e.block["runs"]
    problems = []
    reached = (e.reached or {}).get("physics")
    if cells[0] != "–" and reached is not None:
        said, total = (int(v) for v in cells[0].split("/"))
        if (said == total) != (reached == runs) or (said == 0) != (reached == 0):
            problems.append(f"{where}: README says {cells[0]} members reached the goal, here {reached}/{runs}")
    clearance, _, contact = cells[2].partition(", contact ")
    touched = (e.collided or {}).get("physics") or 0
    if bool(contact) != bool(touched):
        problems.append(f"{where}: README says contact {contact or 'in none'}, here {touched}/{runs} members touched")
    fig = e.block.get("physics") or {}
    for (header, key, decimals), text in zip(FIGURES, (cells[1], clearance, cells[3]), strict=True):
        why = check_cell(text, fig.get(key), decimals)
        if why:
            problems.append(f"{where}: {header}: {why} ({runs} members)")
    return problems


CBF = CBFTable()
