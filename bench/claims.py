"""The README's figures, written from ensembles and checked against this machine (``python3 dev.py claims``).

A physics figure of omnisim is a distribution (docs/design.md, section 6, ``ensemble``): this command runs the paper
suite as ensembles (``omnisim run scenarios/paper/*.yaml --ensemble 16 --optimal``; and 8 members of it in the
reference loop with the reference-loop example) and writes the README's tables between their markers, each figure
as its median with [p05, p95], with the environment that produced it (:mod:`omnisim.provenance`):

- ``paper``, ``reference``: the paper suite in the direct and in the reference loop;
- ``cbf``: law (11) against the CBF-QP filter of ``examples/controllers/cbf_qp.py`` (8 members each,
  :mod:`claims_cbf`);
- ``optimal``, ``optimal-reference``: T* (one deterministic solve per scenario) and the time to goal over T* of
  the paper ensembles, and of the reference loop tracking the twin or the time-optimal plan (:mod:`claims_optimal`);
- ``bench``: the benchmarks' ratios, measured side by side (:mod:`claims_bench`).

``--check`` writes nothing: it measures here and exits 1 when a median in the README lies outside this machine's
ensemble range [min, max] (widened by half a unit of the printed last digit), when the README says every member
passed and here one did not (or the other way round), when T* moved by more than 0.1 %, or when a benchmark ratio
lies outside its tolerance band (or the benchmark table was edited by hand).

    python bench/claims.py                 # run the ensembles and benchmarks, write the README's tables
    python bench/claims.py --check         # run them, compare with the README (exit 1 on a figure outside)
    python bench/claims.py --check --quick # the quick subset: papers 1 and 2, 2 members each
    python bench/claims.py --table cbf     # one table (paper, reference, cbf, optimal, optimal-reference, bench)
    python bench/claims.py --table reference --from DIR  # one table, from an `omnisim run --ensemble` in DIR

Exit status: 0 done (or every figure checked holds), 1 a figure does not hold here, 2 bad input (no markers).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import claims_bench
import claims_cbf
import claims_optimal
from claims_common import (
    CELL,
    PAPER,
    README,
    REFERENCE,
    Ensemble,
    cell,
    check_cell,
    environment,
    markers,
    read_ensembles,
    replace,
    rows,
    run_ensembles,
    span,
)

__all__ = ["CELL", "QUICK", "TABLES", "Ensemble", "Table", "check", "main", "readme_rows", "replace_block", "table"]
#: A table's figure columns: header, (mode block, figure key), printed decimals.
COLUMNS = (
    ("twin t_goal [s]", ("kinematic", "time_to_goal"), 2),
    ("physics t_goal [s]", ("physics", "time_to_goal"), 2),
    ("physics min clearance [m]", ("physics", "min_clearance"), 3),
    ("tracking error [m]", ("physics", "max_position_error"), 3),
)


class Runner:
    """The ensembles of one invocation, each run once (tables that share one, ``paper`` and ``optimal``, share its
    folder), under one temporary folder."""

    def __init__(self, root: Path, jobs: int, runs: int | None) -> None:
        self.root, self.jobs, self.runs = root, jobs, runs
        self._done: dict[tuple[Any, ...], list[Ensemble]] = {}

    def ensembles(self, paths: Sequence[str], flags: Sequence[str], runs: int) -> list[Ensemble]:
        runs = self.runs or runs
        key = (tuple(paths), tuple(flags), runs)
        if key not in self._done:
            out = self.root / f"ensembles-{len(self._done)}"
            run_ensembles(paths, flags, runs, self.jobs, out)
            self._done[key] = read_ensembles(out)
        return self._done[key]


@dataclass(frozen=True)
class Table:
    """One README table written from ensembles: its marker name, the scenarios, ``omnisim run``'s extra flags
    (``extra``: flags that change no figure of the table, not printed), the members per ensemble and the figure
    columns."""

    key: str
    paths: tuple[str, ...]
    flags: tuple[str, ...]
    runs: int
    columns: tuple[tuple[str, tuple[str, str], int], ...] = COLUMNS
    extra: tuple[str, ...] = ()

    @property
    def begin(self) -> str:
        return markers(self.key)[0]

    @property
    def end(self) -> str:
        return markers(self.key)[1]

    def measure(self, runner: Runner) -> list[Ensemble]:
        return runner.ensembles(self.paths, (*self.flags, *self.extra), self.runs)

    def load(self, folder: Path) -> list[Ensemble]:
        return read_ensembles(folder)

    def render(self, ensembles: Sequence[Ensemble]) -> str:
        return table(ensembles, self)

    def check(self, text: str, ensembles: Sequence[Ensemble]) -> list[str]:
        return check(text, ensembles, self)

    def validate(self, text: str, where: str) -> None:
        span(text, self.key, where)


#: The README's tables: the paper suite (16 members; T* solved beside, for the ``optimal`` table), the paper suite
#: in the reference loop with the reference-loop example (8 members), CBF-QP against law (11), T*, the benchmarks.
TABLES: dict[str, Any] = {
    "paper": Table("paper", PAPER, (), 16, extra=("--optimal",)),
    "reference": Table("reference", REFERENCE, ("--loop", "reference"), 8, extra=("--optimal",)),
    "cbf": claims_cbf.CBF,
    "optimal": claims_optimal.OPTIMAL,
    "optimal-reference": claims_optimal.OPTIMAL_REFERENCE,
    "bench": claims_bench.BENCH,
}
#: The quick subset (the test's): two robust rows of the paper table, 2 members each.
QUICK = Table("paper", tuple(p for p in PAPER if Path(p).stem.startswith(("1-", "2-"))), (), 2)
#: The first table's markers (kept as names: tests and docs use them).
BEGIN, END = TABLES["paper"].begin, TABLES["paper"].end


def table(ensembles: Sequence[Ensemble], spec: Table = TABLES["paper"]) -> str:
    """The README block (markers included): one row per scenario, medians with [p05, p95], and the environment."""
    head = ["scenario", "members passed", *(c[0] for c in spec.columns), "sensitive"]
    lines = [spec.begin, "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for e in ensembles:
        flags = [
            f"{k} ({m})" for m in ("physics", "kinematic") for k in (e.block.get(m) or {}).get("sensitive_figures", ())
        ]
        cells = [cell((e.block.get(mode) or {}).get(key), d) for _, (mode, key), d in spec.columns]
        sensitive = ("**yes**: " + ", ".join(flags)) if e.block["sensitive"] else "no"
        lines.append(
            f"| {e.scenario} | {e.block['members_passed']}/{e.block['runs']} | "
            + " | ".join(cells)
            + f" | {sensitive} |"
        )
    if ensembles:
        lines += ["", environment(ensembles, spec.flags)]
    lines.append(spec.end)
    return "\n".join(lines)


def replace_block(text: str, block: str, where: str = "README.md", spec: Table = TABLES["paper"]) -> str:
    """``text`` with the part between the table's markers (markers included) replaced by ``block``."""
    return replace(text, spec.key, block, where)


def readme_rows(text: str, where: str = "README.md", spec: Table = TABLES["paper"]) -> dict[str, list[str]]:
    """The rows of the README's block: scenario -> its cells (members passed, then the figure columns)."""
    return {k: v[:-1] for k, v in rows(text, spec.key, 3 + len(spec.columns), where).items()}


def check(text: str, ensembles: Sequence[Ensemble], spec: Table = TABLES["paper"]) -> list[str]:
    """The README's figures that do not hold here: a median outside this machine's [min, max] (± half a printed
    unit), a verdict that differs; one line each. A scenario of the README not measured here is not checked."""
    found = readme_rows(text, spec=spec)
    problems = []
    for e in ensembles:
        cells = found.get(e.scenario)
        if cells is None:
            problems.append(f"{spec.key}: {e.scenario}: not in the README's table")
            continue
        passed, total = (int(v) for v in cells[0].split("/"))
        here = f"{e.block['members_passed']}/{e.block['runs']}"
        if (passed == total) != (e.block["members_passed"] == e.block["runs"]):
            problems.append(f"{spec.key}: {e.scenario}: README says {cells[0]} members passed, here {here}")
        for (header, (mode, key), decimals), text_cell in zip(spec.columns, cells[1:], strict=True):
            why = check_cell(text_cell, (e.block.get(mode) or {}).get(key), decimals)
            if why:
                problems.append(f"{spec.key}: {e.scenario}: {header}: {why} ({e.block['runs']} members)")
    return problems


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="claims", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare the README with this machine; write nothing")
    parser.add_argument("--quick", action="store_true", help="the quick subset (papers 1 and 2, 2 members)")
    parser.add_argument("--table", choices=(*TABLES, "all"), default="all", help="which table (default: all)")
    parser.add_argument(
        "--from", dest="source", type=Path, default=None, metavar="DIR", help="results already measured (one --table)"
    )
    parser.add_argument("--runs", type=int, default=None, metavar="N", help="members per ensemble")
    parser.add_argument("-j", "--jobs", type=int, default=min(2, os.cpu_count() or 1), metavar="N")
    parser.add_argument("--readme", type=Path, default=README, metavar="FILE")
    args = parser.parse_args(argv)
    specs = [QUICK] if args.quick else list(TABLES.values()) if args.table == "all" else [TABLES[args.table]]
    if args.source is not None and len(specs) != 1:
        print("claims: --from DIR holds one table's results: name it with --table", file=sys.stderr)
        return 2
    try:
        text = args.readme.read_text(encoding="utf-8")
        for spec in specs:
            spec.validate(text, str(args.readme))
        data = {spec.key: spec.load(args.source) for spec in specs} if args.source is not None else {}
    except (OSError, ValueError) as exc:
        print(f"claims: {exc}", file=sys.stderr)
        return 2
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="omnisim-claims-") as tmp:
        runner = Runner(Path(tmp), args.jobs, args.runs)
        for spec in specs:
            started = time.perf_counter()
            measured = data[spec.key] if spec.key in data else spec.measure(runner)
            took = f" ({time.perf_counter() - started:.0f} s)"
            size = getattr(spec, "size", len)(measured)
            if not measured:
                print(f"claims: {spec.key}: no results", file=sys.stderr)
                return 2
            if args.check:
                found = spec.check(text, measured)
                problems += found
                print(f"claims: {spec.key}: {size} rows checked, {len(found)} figures do not hold here{took}")
            else:
                text = replace(text, spec.key, spec.render(measured), str(args.readme))
                print(f"claims: {args.readme}: the {spec.key} table written from {size} rows{took}")
    for line in problems:
        print(f"claims: {line}")
    if not args.check:
        args.readme.write_text(text, encoding="utf-8")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
