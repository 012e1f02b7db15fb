"""The README's benchmark table (``claims:bench``), written and checked by ``bench/claims.py``.

The figures come from the benchmarks themselves (``bench/run.py``'s sections, ``bench/bench_ensemble.py``), each
a median of pairs measured side by side, A then B, in one process or as whole processes in turn. Timings are not
physics: a shared machine's load moves them, so the table names the date, the machine and its load average, and
``--check`` treats its rows in two ways:

- a **ratio** (the physics loop over bare ``mj_step``, recording over ``--no-record``, an ensemble over the same
  runs in sequence) is measured again and must lie within ±:data:`BAND` of the README's (relative): both sides of a
  ratio see the same load, so it moves less than a wall time, but it does move (:data:`BAND`). The ``-j 2``
  ratios, which measure the load as much as the code, are left out; the environment's two ratios (``bench_env``:
  its rates interleaved with bare ``mj_step``) are shown but not held to the band: in five sessions at load
  average 1-3 they gave 0.646-0.967 and 0.674-0.919, more than any band that could still fail;
- an **absolute** figure (steps/s, ms per simulated second, seconds; and those two ratios) is this machine's on
  that date, not checked against another day's: ``--check`` verifies that the table is the command's output, by the
  digest in its last line (a figure edited by hand no longer matches it).
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from claims_common import ROOT, markers, rows, span

#: The relative band a ratio measured here may differ from the README's by: wider than what five sessions at load
#: average 1-3 gave (the loop ratio 1.356-1.616, 19 %; the ensemble's 0.923-1.042, 13 %; recording 1.037-1.102, 6 %).
BAND = 0.25
#: Repetitions (pairs) per figure.
RUNS = 5
_DIGEST = "digest "


def _bench(name: str) -> Any:
    """A module of bench/ (``run.py`` is imported as ``bench_run``: its own name is too common)."""
    bench = str(ROOT / "bench")
    for path in (str(ROOT), bench):
        if path not in sys.path:
            sys.path.insert(0, path)
    if name != "run":
        return __import__(name)
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "bench" / "run.py")
    module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(module)  # type: ignore[union-attr]
    return module


def measure_all(runs: int = RUNS) -> dict[str, Any]:
    """Every figure of the table, with the date, the machine, its load average at the start and at the end."""
    from omnisim.provenance import provenance

    run = _bench("run")
    started = os.getloadavg()[0]
    out: dict[str, Any] = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "provenance": provenance(),
        "cpus": os.cpu_count(),
        "runs": runs,
        "physics": run.physics_rates(runs, 20000),
        "loop": run.loop_ratio(runs),
        "twin": run.twin_costs(runs),
        "recording": run.recording_overhead(runs),
        "env": run.env_ratio(runs),
        "ensemble": _bench("bench_ensemble").measure(16, 3.0, max(2, runs // 2), ("seq", "ensemble -j 1")),
    }
    out["load"] = [round(started, 2), round(os.getloadavg()[0], 2)]
    return out


def figures(m: dict[str, Any]) -> list[tuple[str, str, float | None]]:
    """The table's rows: (figure, value as printed, the ratio checked against :data:`BAND`, None: absolute)."""
    out: list[tuple[str, str, float | None]] = []
    for name, rate in m["physics"].items():
        out.append((f"bare `mj_step`, {name}", f"{rate:,.0f} steps/s", None))
    lp = m["loop"]
    what = f"paper 4 ({lp['steps']:,} steps, control at 100 Hz, no recording)"
    out.append((f"physics loop / bare loop, {what}", f"{lp['loop_ratio']:.3f}×", lp["loop_ratio"]))
    out.append((f"the same, whole run with set-up / bare loop, {what}", f"{lp['run_ratio']:.3f}×", lp["run_ratio"]))
    twin = " / ".join(f"{ms:.1f}" for ms in m["twin"].values())
    out.append(("twin cost per simulated second, paper 1 / 2 / 3 / 4 / 5", f"{twin} ms", None))
    rec = m["recording"]
    out.append(
        (
            "`omnisim run` paper 4 with recording / `--no-record`, whole process",
            f"{rec['ratio']:.3f}× ({rec['a_s']:.2f} s / {rec['b_s']:.2f} s)",
            rec["ratio"],
        )
    )
    env = m.get("env")
    if env:  # not held to the band: they moved by 18-27 % between two sessions at load average 2-3
        out.append(
            ("`OmniNav-v0` steps/s × frame_skip / bare `mj_step`, constant control", f"{env['ratio']:.3f}", None)
        )
        replay = f"{env['ratio_to_replay']:.3f}"
        out.append(("`OmniNav-v0` steps/s × frame_skip / a replay of the env's own controls", replay, None))
    ens = m["ensemble"]
    walls = ens["wall"]
    out.append(
        (
            f"`omnisim run --ensemble {ens['runs']} -j 1` / the same {ens['runs']} runs as files, `-j 1` (paper 1, "
            f"{ens['duration']:g} s simulated, whole processes)",
            f"{ens['ensemble_j1_over_seq']:.3f} ({walls['ensemble -j 1']:.2f} s / {walls['seq']:.2f} s)",
            ens["ensemble_j1_over_seq"],
        )
    )
    return out


def _digest(lines: Sequence[str]) -> str:
    return hashlib.sha256("\n".join(lines).encode("utf-8")).hexdigest()[:16]


class BenchTable:
    """The README's ``bench`` table (``--from DIR``: DIR/bench.json, a :func:`measure_all` document)."""

    key = "bench"
    width = 3

    def measure(self, runner: Any) -> dict[str, Any]:
        m = measure_all()
        (runner.root / "bench.json").write_text(json.dumps(m, indent=1), encoding="utf-8")
        for figure, value, _ in figures(m):  # what this machine measured, written or not
            print(f"claims: bench: here {figure}: {value}", file=sys.stderr)
        return m

    def size(self, m: dict[str, Any]) -> int:
        """The table's rows."""
        return len(figures(m))

    def load(self, folder: Path) -> dict[str, Any]:
        return json.loads((folder / "bench.json").read_text(encoding="utf-8"))

    def validate(self, text: str, where: str) -> None:
        span(text, self.key, where)

    def render(self, m: dict[str, Any]) -> str:
        begin, end = markers(self.key)
        body = ["| figure | value | `--check` |", "|---|---|---|"]
        for figure, value, ratio in figures(m):
            body.append(
                f"| {figure} | {value} | {'ratio, ±%g %%' % (100 * BAND) if ratio is not None else 'this machine'} |"
            )
        p = m["provenance"]
        commit = f", {p['git_commit'][:10]}" if p.get("git_commit") else ""
        body += [
            "",
            f"Measured by `python3 dev.py claims` on {m['date']}: {p.get('cpu')}, {m['cpus']} CPUs, load average "
            f"{m['load'][0]:g} at the start and {m['load'][1]:g} at the end; MuJoCo {p.get('mujoco')}, NumPy "
            f"{p.get('numpy')}, Python {p.get('python')}, omnisim {p.get('omnisim')}{commit}. Medians of "
            f"{m['runs']} pairs (the ensemble row: of {m['ensemble']['repeats']}), A then B.",
        ]
        return "\n".join([begin, *body, f"<!-- claims:bench {_DIGEST}{_digest(body)} -->", end])

    def check(self, text: str, m: dict[str, Any]) -> list[str]:
        start, stop = span(text, self.key, "README.md")
        lines = text[start:stop].splitlines()[1:]
        said = next((ln for ln in lines if ln.startswith(f"<!-- claims:bench {_DIGEST}")), None)
        body = [ln for ln in lines if not ln.startswith("<!-- claims:bench ")]
        problems = []
        if said is None or said.split(_DIGEST)[1].rstrip(" ->") != _digest(body):
            problems.append("bench: the table is not the command's output (its digest does not match: edited by hand?)")
        found = rows(text, self.key, self.width)
        for figure, _, ratio in figures(m):
            cells = found.get(figure)
            if cells is None:
                problems.append(f"bench: {figure}: not in the README's table")
                continue
            if ratio is None:
                continue
            readme = float(cells[0].split()[0].rstrip("×").replace(",", ""))
            if abs(ratio / readme - 1.0) > BAND:
                problems.append(
                    f"bench: {figure}: README {readme:g}, here {ratio:.3f}: outside ±{100 * BAND:g} % "
                    f"(load average here {m['load'][0]:g}-{m['load'][1]:g})"
                )
        return problems


BENCH = BenchTable()
