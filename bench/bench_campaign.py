"""Campaign benchmarks: ``omnisim sweep`` against sequential ``omnisim run --no-record`` of the same cases, Ray against
the local workers, and a worker killed mid-campaign.

    python bench/bench_campaign.py [--cases 1000] [--duration 1.0] [--parts seq,local1,local2,ray,kill] [--json F]

The campaign: paper simulation 4 in physics mode for ``--duration`` simulated seconds, 10 frictions × cases/10
samples with sensor noise drawn per sample (so that every case differs). Each case is also written as a scenario file
(named by its case) for the sequential baseline, one ``omnisim run --no-record -j 1`` process over all of them.
Figures are whole-process wall times; per worker: (cases / wall / workers) / (cases / sequential wall).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from omnisim.campaign.expand import expand  # noqa: E402
from omnisim.campaign.schema import load_campaign  # noqa: E402

P4 = ROOT / "scenarios" / "paper" / "4-cluttered.yaml"
ENV = os.environ | {"OMNISIM_NO_PROGRESS": "1", "PYTHONPATH": str(ROOT)}


PARTS = ("seq", "local1", "local2", "ray", "kill")


def campaign_file(folder: Path, cases: int, duration: float) -> Path:
    doc = {
        "name": "bench",
        "scenarios": [str(P4)],
        "vary": {
            "physics.friction": [round(0.5 + 0.05 * i, 2) for i in range(10)],
            "noise.position": {"uniform": [0.0, 0.005]},
        },
        "set": {"simulation.mode": "physics", "simulation.duration": duration},
        "samples": max(1, cases // 10),
    }
    path = folder / "bench.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def export_scenarios(campaign: Path, folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for case in expand(load_campaign(campaign)):
        path = folder / f"{case.case}.yaml"
        path.write_text(yaml.safe_dump(case.mapping | {"name": case.case}, sort_keys=False))
        paths.append(path)
    return paths


def timed(cmd: list[str]) -> float:
    started = time.perf_counter()
    res = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
    wall = time.perf_counter() - started
    if res.returncode not in (0, 1):
        raise RuntimeError(f"{cmd[:4]}... exited {res.returncode}: {res.stderr[-2000:]}")
    return wall


def sweep(campaign: Path, out: Path, jobs: int, *extra: str) -> list[str]:
    return [sys.executable, "-m", "omnisim", "sweep", str(campaign), "--out", str(out), "-j", str(jobs), *extra]


def kill_mid_campaign(campaign: Path, out: Path, backend: str, n_cases: int) -> dict[str, Any]:
    """Start a -j 2 sweep, kill -9 one busy worker once a tenth of the rows is in, let it finish; count rows."""
    import psutil
    import pyarrow.parquet as pq

    proc = subprocess.Popen(sweep(campaign, out, 2, "--backend", backend), env=ENV, stdout=subprocess.PIPE, text=True)
    part = out / "bench" / "results.part.jsonl"
    deadline = time.monotonic() + 900
    while time.monotonic() < deadline and not (part.exists() and part.read_text().count("\n") >= n_cases // 10):
        time.sleep(0.05)
    victims = []
    for p in psutil.Process(proc.pid).children(recursive=True) if backend == "local" else psutil.process_iter():
        try:
            cmd = " ".join(p.cmdline())
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        if "omnisim.campaign.worker" in cmd or cmd.startswith("ray::execute_case"):
            victims.append(p)
    os.kill(victims[0].pid, signal.SIGKILL)
    proc.communicate(timeout=1800)
    rows = pq.read_table(out / "bench" / "results.parquet").to_pylist()
    errors = [r for r in rows if r["status"] == "error"]
    return {
        "backend": backend,
        "cases": n_cases,
        "rows": len(rows),
        "error_rows": len(errors),
        "errors": sorted({r["error"] for r in errors}),
        "exit": proc.returncode,
    }


def measure(cases: int = 1000, duration: float = 1.0, parts: Sequence[str] = PARTS) -> dict[str, Any]:
    """The wall times [s] of the ``parts`` asked for, and their ratios (see the module docstring)."""
    out: dict[str, Any] = {"cases": cases, "duration": duration, "load_before": os.getloadavg()}
    with tempfile.TemporaryDirectory(prefix="omnisim-bench-campaign-") as tmp:
        folder = Path(tmp)
        campaign = campaign_file(folder, cases, duration)
        if "seq" in parts:
            files = export_scenarios(campaign, folder / "scenarios")
            cmd = [sys.executable, "-m", "omnisim", "run", *map(str, files), "--no-record", "-j", "1"]
            out["sequential_wall"] = timed([*cmd, "--out", str(folder / "seq")])
        for jobs in (1, 2):
            if f"local{jobs}" in parts:
                out[f"local_j{jobs}_wall"] = timed(sweep(campaign, folder / f"local{jobs}", jobs))
        if "ray" in parts:
            out["ray_j2_wall"] = timed(sweep(campaign, folder / "ray", 2, "--backend", "ray"))
        if "kill" in parts:
            out["kill_local"] = kill_mid_campaign(campaign, folder / "kill-local", "local", cases)
            if "ray" in parts:
                out["kill_ray"] = kill_mid_campaign(campaign, folder / "kill-ray", "ray", cases)
    seq = out.get("sequential_wall")
    for jobs in (1, 2):
        if seq and f"local_j{jobs}_wall" in out:
            out[f"per_worker_ratio_j{jobs}"] = seq / (jobs * out[f"local_j{jobs}_wall"])
    if "ray_j2_wall" in out and "local_j2_wall" in out:
        out["ray_over_local_j2"] = out["ray_j2_wall"] / out["local_j2_wall"]
    out["load_after"] = os.getloadavg()
    return out


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000)
    parser.add_argument("--duration", type=float, default=1.0)
    parser.add_argument("--parts", default=",".join(PARTS))
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)
    text = json.dumps(measure(args.cases, args.duration, args.parts.split(",")), indent=2)
    print(text)
    if args.json:
        args.json.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
