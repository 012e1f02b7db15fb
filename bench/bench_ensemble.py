"""The cost of an ensemble: ``omnisim run --ensemble 16`` against the same 16 runs as ordinary scenario files.

    python bench/bench_ensemble.py [--runs 16] [--duration 4.0] [--repeats 3] [--json]

The scenario: paper simulation 1 in physics mode for ``--duration`` simulated seconds (it reaches the goal at
2.4 s). Its ensemble's members (omnisim.runs.ensemble.member_documents: the same starts and seeds) are also written
as scenario files, and three whole processes are timed side by side, in turn, ``--repeats`` times (medians):

- ``seq``: ``omnisim run m00.yaml ... m15.yaml --no-record -j 1``, the 16 runs one after another;
- ``ensemble -j 1``: ``omnisim run p1.yaml --ensemble 16 --no-record -j 1``: ratio to ``seq`` ~ 1 when the
  ensemble costs its N runs and nothing more (drawing the members, the summary);
- ``ensemble -j 2``: the same in two workers: ``seq`` over it is the speed-up (at most 2 on two free cores);
- ``files -j 2``: the 16 files in two workers, the ordinary batch: ``ensemble -j 2`` over it ~ 1 when the
  ensemble's members cost what the same runs cost in the workers.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from omnisim.runs.ensemble import Perturbation, member_documents  # noqa: E402
from omnisim.runs.loading import read_document, scenario_from_mapping  # noqa: E402

P1 = ROOT / "scenarios" / "paper" / "1-small-displacement.yaml"
ENV = os.environ | {"OMNISIM_NO_PROGRESS": "1", "PYTHONPATH": str(ROOT)}


def _wall(args: list[str], out: Path) -> float:
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "omnisim", "run", *args, "--no-record", "-q", "--out", str(out)],
        env=ENV,
        timeout=3600,
        check=False,
    )
    if done.returncode not in (0, 1):
        raise SystemExit(f"bench_ensemble: omnisim run {' '.join(args)}: exit status {done.returncode}")
    return time.perf_counter() - started


#: The commands timed, in turn.
CONFIGS = ("seq", "ensemble -j 1", "ensemble -j 2", "files -j 2")


def measure(
    runs: int = 16, duration: float = 4.0, repeats: int = 3, configs: tuple[str, ...] = CONFIGS
) -> dict[str, Any]:
    """Whole-process wall times [s] (medians of ``repeats``) of ``configs`` (default all four) and their ratios
    (those whose two sides were timed)."""
    doc = read_document(P1)
    doc = {
        **doc,
        "name": "bench-ensemble",
        "simulation": {**doc["simulation"], "mode": "physics", "duration": duration},
    }
    with tempfile.TemporaryDirectory(prefix="omnisim-bench-ensemble-") as tmp:
        folder = Path(tmp)
        base = folder / "bench-ensemble.yaml"
        base.write_text(yaml.safe_dump(doc), encoding="utf-8")
        members, _ = member_documents(
            doc, "bench-ensemble", Perturbation(runs), lambda d: scenario_from_mapping(d, base)
        )
        files = []
        for k, member in enumerate(members):
            path = folder / f"m{k:02d}.yaml"
            path.write_text(yaml.safe_dump({**member, "name": f"m{k:02d}"}), encoding="utf-8")
            files.append(str(path))
        commands = {
            "seq": [*files, "-j", "1"],
            "ensemble -j 1": [str(base), "--ensemble", str(runs), "-j", "1"],
            "ensemble -j 2": [str(base), "--ensemble", str(runs), "-j", "2"],
            "files -j 2": [*files, "-j", "2"],
        }
        walls: dict[str, list[float]] = {name: [] for name in CONFIGS if name in configs}
        for r in range(repeats):
            for k, name in enumerate(walls):
                walls[name].append(_wall(commands[name], folder / f"c{k}-{r}"))
    med = {k: statistics.median(v) for k, v in walls.items()}
    out: dict[str, Any] = {"runs": runs, "duration": duration, "repeats": repeats, "cpus": os.cpu_count(), "wall": med}
    for key, (a, b) in {
        "ensemble_j1_over_seq": ("ensemble -j 1", "seq"),
        "seq_over_ensemble_j2": ("seq", "ensemble -j 2"),
        "ensemble_j2_over_files_j2": ("ensemble -j 2", "files -j 2"),
    }.items():
        if a in med and b in med:
            out[key] = med[a] / med[b]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=16)
    parser.add_argument("--duration", type=float, default=4.0, help="simulated seconds per run [s]")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    result = measure(args.runs, args.duration, args.repeats)
    if args.json:
        print(json.dumps(result, indent=1))
        return
    for name, wall in result["wall"].items():
        print(f"{name:<16} {wall:8.2f} s  ({args.runs} runs of {args.duration:g} s, median of {args.repeats})")
    print(f"ensemble -j 1 / seq: {result['ensemble_j1_over_seq']:.3f}   (1: the ensemble costs its runs, no more)")
    print(f"seq / ensemble -j 2: {result['seq_over_ensemble_j2']:.2f}x  (on {result['cpus']} CPUs)")
    print(f"ensemble -j 2 / files -j 2: {result['ensemble_j2_over_files_j2']:.3f}   (1: the same runs in the workers)")


if __name__ == "__main__":
    main()
