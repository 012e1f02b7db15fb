"""The README's T* tables (``claims:optimal``, ``claims:optimal-reference``; written and checked by
``bench/claims.py``).

T* is deterministic optimisation (direct collocation, CasADi + IPOPT), not a distribution: it is solved once per
scenario, for the file's own start (``omnisim run --optimal``), and ``--check`` holds it to :data:`T_STAR_TOLERANCE`.
The times to goal over it are the ensembles' (their medians and [p05, p95] over that one T*):

- ``optimal``: T* of each paper simulation and the twin's and the physics' time to goal over it, from the paper
  table's ensembles (the same run);
- ``optimal-reference``: the reference loop tracking the twin (the reference table's ensembles) against tracking the
  time-optimal plan (``--set controller.reference=optimal``: ensembles of :data:`PLAN_RUNS`, each member planning
  from its own start: two solves a member), papers 1-3 and the reference-loop example.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from claims_common import PAPER, REFERENCE, Ensemble, cell, check_cell, environment, markers, read_ensembles, rows, span

#: T* may move by this fraction between builds (one deterministic solve; IPOPT's own tolerance is far finer).
T_STAR_TOLERANCE = 1e-3


class OptimalTable:
    """The README's ``optimal`` table: T* per paper simulation, and the time to goal / T* of the paper ensembles
    (the ``paper`` table's run, with ``--optimal``; ``--from DIR``: such a run)."""

    key = "optimal"
    runs = 16

    def measure(self, runner: Any) -> list[Ensemble]:
        return runner.ensembles(PAPER, ("--optimal",), self.runs)

    def load(self, folder: Path) -> list[Ensemble]:
        return read_ensembles(folder)

    def validate(self, text: str, where: str) -> None:
        span(text, self.key, where)

    def render(self, ensembles: Sequence[Ensemble]) -> str:
        begin, end = markers(self.key)
        lines = [
            begin,
            "| scenario | T* [s] | obstacle sides | time to goal / T*: twin | physics |",
            "|---|---|---|---|---|",
        ]
        for e in ensembles:
            t_star = _t_star(e)
            if t_star is None:
                lines.append(f"| {e.scenario} | – | – | – | – |")
                continue
            twin, phys = ((e.block.get(m) or {}).get("time_to_goal") for m in ("kinematic", "physics"))
            sides = ", ".join((e.optimal or {}).get("sides") or []) or "-"
            lines.append(
                f"| {e.scenario} | {t_star:.3f} | {sides} | {cell(twin, 3, t_star)} | {cell(phys, 3, t_star)} |"
            )
        if ensembles:
            lines += [
                "",
                "T* is one solve per scenario, of the file's own start (deterministic optimisation: the same warm "
                "starts give the same local optimum on one build; `--check` holds it to "
                f"{100 * T_STAR_TOLERANCE:g} % and its sides exactly). The ratios are the times to goal of the paper "
                "table's ensembles over that T*. " + environment(ensembles),
            ]
        lines.append(end)
        return "\n".join(lines)

    def check(self, text: str, ensembles: Sequence[Ensemble]) -> list[str]:
        found = rows(text, self.key, 5)
        problems = []
        for e in ensembles:
            cells, t_star = found.get(e.scenario), _t_star(e)
            if cells is None:
                problems.append(f"optimal: {e.scenario}: not in the README's table")
                continue
            if t_star is None:
                if cells[0] != "–":
                    problems.append(f"optimal: {e.scenario}: README T* {cells[0]}, here no solution")
                continue
            problems += _check_time(f"optimal: {e.scenario}: README T*", cells[0], t_star)
            sides = ", ".join((e.optimal or {}).get("sides") or []) or "-"
            if cells[1] != sides:
                problems.append(f"optimal: {e.scenario}: README obstacle sides {cells[1]!r}, here {sides!r}")
            for label, mode, text_cell in (("twin", "kinematic", cells[2]), ("physics", "physics", cells[3])):
                why = check_cell(text_cell, (e.block.get(mode) or {}).get("time_to_goal"), 3, t_star)
                if why:
                    problems.append(f"optimal: {e.scenario}: {label} / T*: {why} ({e.block['runs']} members)")
        return problems


def _t_star(e: Ensemble | None) -> float | None:
    opt = (e.optimal if e is not None else None) or {}
    return float(opt["time"]) if opt.get("success") and opt.get("time") else None


def _plan_time(e: Ensemble | None) -> float | None:
    opt = (e.optimal if e is not None else None) or {}
    return float(opt["reference_time"]) if opt.get("reference_time") else None


def _check_time(where: str, text: str, here: float | None) -> list[str]:
    """A solve's time in the README against this machine's, to :data:`T_STAR_TOLERANCE` (or half a printed unit)."""
    if here is None:
        return [] if text == "–" else [f"{where} {text} s, here no solution"]
    if text == "–" or abs(float(text) - here) > max(T_STAR_TOLERANCE * here, 5e-4):
        return [f"{where} {text} s, here {here:.4f} s"]
    return []


#: The optimal-reference table's scenarios, and the members of its plan-tracking ensembles (each plans twice).
PLAN_SCENARIOS = tuple(p for p in REFERENCE if Path(p).stem.startswith(("1-", "2-", "3-", "reference-loop")))
PLAN_RUNS = 4
PLAN_FLAGS = ("--set", "controller.loop=reference", "--set", "controller.reference=optimal")


class OptimalReferenceTable:
    """The README's ``optimal-reference`` table: the reference loop tracking the twin (the reference table's run,
    with ``--optimal``) against tracking the time-optimal plan (``--from DIR``: DIR/twin and DIR/plan)."""

    key = "optimal-reference"
    runs = 8
    arms = (("twin", "reference: twin"), ("plan", "reference: optimal plan"))

    def measure(self, runner: Any) -> list[tuple[Ensemble | None, Ensemble | None]]:
        names = {Path(p).stem for p in PLAN_SCENARIOS}
        twin = [e for e in runner.ensembles(REFERENCE, ("--loop", "reference", "--optimal"), self.runs)]
        plan = runner.ensembles(PLAN_SCENARIOS, PLAN_FLAGS, PLAN_RUNS)
        return _pair([e for e in twin if any(e.scenario.endswith(n) for n in names)], plan)

    def load(self, folder: Path) -> list[tuple[Ensemble | None, Ensemble | None]]:
        return _pair(read_ensembles(folder / "twin"), read_ensembles(folder / "plan"))

    def validate(self, text: str, where: str) -> None:
        span(text, self.key, where)

    def render(self, pairs: Sequence[tuple[Ensemble | None, Ensemble | None]]) -> str:
        begin, end = markers(self.key)
        head = "| scenario | T* [s] | reference: twin — physics t_goal [s] | / T* | tracking [m] | reference: optimal "
        head += "— plan [s] | physics t_goal [s] | / T* | tracking [m] |"
        lines = [begin, head, "|" + "---|" * 9]
        for twin, plan in pairs:
            name = (twin or plan).scenario  # type: ignore[union-attr]
            t_star = _t_star(twin) or _t_star(plan)
            plan_time = _plan_time(plan)
            cells = [f"{t_star:.3f}" if t_star else "–"]
            for e in (twin, plan):
                if e is plan:
                    cells.append(f"{plan_time:.3f}" if plan_time else "–")
                fig = (e.block.get("physics") or {}) if e else {}
                cells += [
                    cell(fig.get("time_to_goal"), 2),
                    cell(fig.get("time_to_goal"), 2, t_star) if t_star else "–",
                    cell(fig.get("max_position_error"), 3),
                ]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        twins = [t for t, _ in pairs if t is not None]
        plans = [p for _, p in pairs if p is not None]
        if twins and plans:
            lines += [
                "",
                "T* and the plan (at (1 − headroom)·u_max) are one solve each, of the file's own start. Tracking the "
                f"twin: the reference table's ensembles ({twins[0].block['runs']} members); tracking the plan "
                f"(`{' '.join(PLAN_FLAGS)}`): ensembles of {plans[0].block['runs']} members, each member planning "
                "from its own start. " + environment(plans),
            ]
        lines.append(end)
        return "\n".join(lines)

    def check(self, text: str, pairs: Sequence[tuple[Ensemble | None, Ensemble | None]]) -> list[str]:
        found = rows(text, self.key, 9)
        problems = []
        for twin, plan in pairs:
            name = (twin or plan).scenario  # type: ignore[union-attr]
            cells = found.get(name)
            if cells is None:
                problems.append(f"{self.key}: {name}: not in the README's table")
                continue
            t_star = _t_star(twin) or _t_star(plan)
            problems += _check_time(f"{self.key}: {name}: README T*", cells[0], t_star)
            problems += _check_time(f"{self.key}: {name}: README plan", cells[4], _plan_time(plan))
            for label, e, (t, ratio, track) in (("twin", twin, cells[1:4]), ("plan", plan, cells[5:8])):
                if e is None:
                    continue
                fig = e.block.get("physics") or {}
                checks = [("t_goal", t, "time_to_goal", 2, 1.0), ("tracking", track, "max_position_error", 3, 1.0)]
                if t_star:
                    checks.append(("t_goal / T*", ratio, "time_to_goal", 2, t_star))
                for header, text_cell, key, decimals, scale in checks:
                    why = check_cell(text_cell, fig.get(key), decimals, scale)
                    if why:
                        problems.append(f"{self.key}: {name}: {label}: {header}: {why} ({e.block['runs']} members)")
        return problems


def _pair(twin: Sequence[Ensemble], plan: Sequence[Ensemble]) -> list[tuple[Ensemble | None, Ensemble | None]]:
    first, second = {e.scenario: e for e in twin}, {e.scenario: e for e in plan}
    return [(first.get(n), second.get(n)) for n in [*first, *(n for n in second if n not in first)]]


OPTIMAL = OptimalTable()
OPTIMAL_REFERENCE = OptimalReferenceTable()
