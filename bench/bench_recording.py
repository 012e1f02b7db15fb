"""Recording overhead: ``omnisim run`` of paper simulation 4 with its recording against ``--no-record``.

Whole processes, as a user runs them (interpreter start, imports, both simulations, the files, the exit), timed
from the outside. The two commands alternate, A B A B ..., after one untimed warm-up of each, so that a shared
machine's drift moves both alike; the figure is the median of the pairwise ratios A/B (the ratio of the medians is
printed too), with the CPU time of each process tree beside it. The target is at most 1.10.

    python bench/bench_recording.py [--runs 5] [--scenario PATH] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper" / "4-cluttered.yaml"
TARGET = 1.10


def omnisim_command() -> list[str]:
    """The ``omnisim`` console script of this environment, else ``python -m omnisim.cli``."""
    script = Path(sys.executable).parent / "omnisim"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "omnisim.cli"]


def time_command(cmd: list[str]) -> tuple[float, float]:
    """Wall time and CPU time (user + system, its children included) [s] of one whole process, output discarded.

    A failure to run is an error.
    """
    env = {**os.environ, "OMNISIM_NO_PROGRESS": "1"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, check=False)
    elapsed = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode not in (0, 1):  # 1: a run missed its expectations, still a complete run
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {proc.stderr.decode(errors='replace')[-500:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return elapsed, cpu


def measure(runs: int = 5, scenario: Path = SCENARIO) -> dict[str, Any]:
    """Time the two commands alternately ``runs`` times each; medians [s] and ratios."""
    out = Path(tempfile.mkdtemp(prefix="omnisim-bench-rec-"))
    try:
        base = [*omnisim_command(), "run", str(scenario), "--out", str(out)]
        record, no_record = base, [*base, "--no-record"]
        time_command(record)  # warm-up: page cache, .pyc files, first-run costs
        time_command(no_record)
        recorded: list[float] = []
        plain: list[float] = []
        cpu_rec: list[float] = []
        cpu_plain: list[float] = []
        load_before = os.getloadavg()[0]
        size = None
        for _ in range(runs):
            wall, cpu = time_command(record)
            recorded.append(wall)
            cpu_rec.append(cpu)
            rrd = out / "paper-4-cluttered" / "recording.rrd"  # before the next run clears it (a stale result)
            size = rrd.stat().st_size if scenario == SCENARIO else None
            wall, cpu = time_command(no_record)
            plain.append(wall)
            cpu_plain.append(cpu)
        load_after = os.getloadavg()[0]
    finally:
        shutil.rmtree(out, ignore_errors=True)
    ratios = [a / b for a, b in zip(recorded, plain, strict=True)]
    return {
        "scenario": str(scenario.relative_to(ROOT) if scenario.is_relative_to(ROOT) else scenario),
        "runs": runs,
        "record_s": recorded,
        "no_record_s": plain,
        "median_record_s": statistics.median(recorded),
        "median_no_record_s": statistics.median(plain),
        "ratio_of_medians": statistics.median(recorded) / statistics.median(plain),
        "median_pairwise_ratio": statistics.median(ratios),
        "median_record_cpu_s": statistics.median(cpu_rec),
        "median_no_record_cpu_s": statistics.median(cpu_plain),
        "target": TARGET,
        "recording_bytes": size,
        "cpus": os.cpu_count(),
        "load_avg_1min": [round(load_before, 2), round(load_after, 2)],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs of each command (default 5)")
    parser.add_argument("--scenario", type=Path, default=SCENARIO, help="scenario file (default: paper 4)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    res = measure(args.runs, args.scenario.resolve())
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    load = res["load_avg_1min"]
    print(f"scenario {res['scenario']}, {res['runs']} runs each, alternating; {res['cpus']} CPUs, 1-min load {load}")
    print(f"  with recording   median {res['median_record_s']:.3f} s   {[round(x, 3) for x in res['record_s']]}")
    print(f"  --no-record      median {res['median_no_record_s']:.3f} s   {[round(x, 3) for x in res['no_record_s']]}")
    print(f"  ratio of medians {res['ratio_of_medians']:.3f}")
    cpu_a, cpu_b = res["median_record_cpu_s"], res["median_no_record_cpu_s"]
    print(f"  CPU time (user + sys, writer included): median {cpu_a:.3f} s against {cpu_b:.3f} s")
    verdict = "within" if res["median_pairwise_ratio"] <= TARGET else "ABOVE"
    print(f"  median of pairwise ratios {res['median_pairwise_ratio']:.3f}  ({verdict} the {TARGET:.2f} target)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
