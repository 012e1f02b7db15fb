"""``python3 dev.py claims``: the README's tables are written from ensembles (and the benchmarks) and checked against
this machine: a figure moved outside this machine's range fails the check."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("omnisim_bench_claims", ROOT / "bench" / "claims.py")
claims = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = claims  # (its dataclass looks its module up)
_spec.loader.exec_module(claims)
claims_cbf, claims_optimal, claims_bench = (sys.modules[m] for m in ("claims_cbf", "claims_optimal", "claims_bench"))


def _fig(lo: float, mid: float, hi: float) -> dict:
    return {"median": mid, "p05": lo, "p95": hi, "min": lo, "max": hi}


def _ensemble(name: str, t_phys=(9.0, 10.0, 11.0), passed: int = 4) -> claims.Ensemble:
    block = {
        "runs": 4,
        "members_passed": passed,
        "sensitive": False,
        "sensitive_fraction": 0.05,
        "perturbation": {"start": [0.001, 0.001, 0.001], "seed": 0},
        "physics": {"time_to_goal": _fig(*t_phys), "min_clearance": None, "max_position_error": _fig(0.5, 0.6, 0.7)},
        "kinematic": {"time_to_goal": _fig(5.0, 5.0, 5.0), "min_clearance": None},
    }
    return claims.Ensemble(name, block, {"mujoco": "x", "cpu": "y"})


def test_a_written_table_checks_and_a_figure_outside_the_range_does_not():
    readme = f"intro\n{claims.BEGIN}\nold\n{claims.END}\nrest\n"
    measured = [_ensemble("a"), _ensemble("b")]
    text = claims.replace_block(readme, claims.table(measured))
    assert text.startswith("intro\n") and text.endswith("\nrest\n") and "old" not in text
    assert claims.check(text, measured) == []
    # this machine's range moved: b's README median 10.00 lies outside [10.2, 10.8]
    problems = claims.check(text, [_ensemble("a"), _ensemble("b", (10.2, 10.5, 10.8))])
    assert len(problems) == 1 and problems[0].startswith("paper: b: physics t_goal")
    # the README's last printed digit is a tolerance: a range that ends 0.004 below 10.00 still holds
    assert claims.check(text, [_ensemble("a"), _ensemble("b", (9.0, 9.5, 9.996))]) == []
    flipped = claims.check(text, [_ensemble("a", passed=3), _ensemble("b")])
    assert flipped == ["paper: a: README says 4/4 members passed, here 3/4"]


def test_check_passes_on_this_machine_for_the_quick_subset():
    env = os.environ | {"OMNISIM_NO_PROGRESS": "1", "PYTHONPATH": str(ROOT)}
    res = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "claims.py"), "--check", "--quick"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    assert "paper: 2 rows checked, 0 figures do not hold here" in res.stdout


def _write_run(folder: Path, name: str, t=(9.0, 10.0, 11.0), reached: int = 4, touched: int = 0, optimal=None) -> None:
    """A synthetic ``omnisim run --ensemble 4`` folder: the nominal metrics.json with its ensemble block, and the
    members' metrics.json (``reached`` of the 4 reached the goal, ``touched`` of them collided)."""
    block = _ensemble(name, t).block | {"members_passed": reached}
    block["physics"] = block["physics"] | {"min_clearance": _fig(0.10, 0.11, 0.12)}
    members = [
        {"physics": {"reached_goal": k < reached, "collided": k < touched}, "kinematic": {"reached_goal": True}}
        for k in range(4)
    ]
    nominal = members[0] | {"scenario": name, "ensemble": block, "provenance": {"mujoco": "x"}, "optimal": optimal}
    (folder / name).mkdir(parents=True)
    (folder / name / "metrics.json").write_text(json.dumps(nominal))
    for k, doc in enumerate(members[1:], start=1):
        (folder / name / "members" / f"{k:02d}").mkdir(parents=True)
        (folder / name / "members" / f"{k:02d}" / "metrics.json").write_text(json.dumps(doc))


def _claims(*args: str) -> subprocess.CompletedProcess:
    env = os.environ | {"OMNISIM_NO_PROGRESS": "1", "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, str(ROOT / "bench" / "claims.py"), *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=60)


def _readme(tmp_path: Path, key: str) -> Path:
    begin, end = claims.markers(key)
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{begin}\nold\n{end}\nrest\n", encoding="utf-8")
    return readme


def test_the_cbf_table_is_written_from_two_ensembles_and_a_moved_cell_or_a_contact_fails_the_check(tmp_path):
    runs = tmp_path / "runs"
    _write_run(runs / "law11", "a", touched=1)
    _write_run(runs / "law11", "b", reached=0, t=(0, 0, 0))
    _write_run(runs / "cbf-qp" / "g0", "a", t=(7.0, 7.5, 8.0))
    _write_run(runs / "cbf-qp" / "g1", "b")
    readme = _readme(tmp_path, "cbf")
    done = _claims("--table", "cbf", "--from", str(runs), "--readme", str(readme))
    assert done.returncode == 0, done.stdout + done.stderr
    text = readme.read_text(encoding="utf-8")
    row = next(line for line in text.splitlines() if line.startswith("| a |"))
    assert row.split(" | ")[1:5] == [
        "4/4",
        "10.00 [9.00, 11.00]",
        "0.110 [0.100, 0.120], contact 1/4",
        "0.600 [0.500, 0.700]",
    ]
    assert row.split(" | ")[5:7] == ["4/4", "7.50 [7.00, 8.00]"]
    assert _claims("--table", "cbf", "--from", str(runs), "--readme", str(readme), "--check").returncode == 0
    # the CBF-QP's time of a moved beyond this ensemble's [7.0, 8.0]: exit 1, naming it
    readme.write_text(text.replace("7.50 [7.00, 8.00]", "8.60 [7.00, 8.00]"), encoding="utf-8")
    done = _claims("--table", "cbf", "--from", str(runs), "--readme", str(readme), "--check")
    assert done.returncode == 1 and "cbf: a: CBF-QP: t [s]: README median 8.60 lies outside" in done.stdout
    # a README that hides law (11)'s contact, or says b reached the goal
    readme.write_text(text.replace(", contact 1/4", ""), encoding="utf-8")
    done = _claims("--table", "cbf", "--from", str(runs), "--readme", str(readme), "--check")
    assert done.returncode == 1 and "cbf: a: law (11): README says contact in none, here 1/4" in done.stdout
    b_row = next(line for line in text.splitlines() if line.startswith("| b |"))
    readme.write_text(text.replace(b_row, b_row.replace("| 0/4 |", "| 4/4 |", 1)), encoding="utf-8")
    done = _claims("--table", "cbf", "--from", str(runs), "--readme", str(readme), "--check")
    assert (
        done.returncode == 1 and "cbf: b: law (11): README says 4/4 members reached the goal, here 0/4" in done.stdout
    )


def test_the_optimal_table_holds_t_star_to_its_tolerance_and_the_ratios_to_the_ensemble(tmp_path):
    optimal = {"time": 4.0, "success": True, "sides": ["left"]}
    _write_run(tmp_path / "runs", "p", t=(8.0, 10.0, 12.0), optimal=optimal)
    ensembles = claims_optimal.read_ensembles(tmp_path / "runs")
    text = claims.replace(
        f"{claims.markers('optimal')[0]}\n{claims.markers('optimal')[1]}",
        "optimal",
        claims_optimal.OPTIMAL.render(ensembles),
    )
    assert "| p | 4.000 | left | 1.250 [1.250, 1.250] | 2.500 [2.000, 3.000] |" in text
    assert claims_optimal.OPTIMAL.check(text, ensembles) == []
    moved = [claims.Ensemble("p", e.block, {}, {**optimal, "time": 4.02}) for e in ensembles]  # T* 0.5 % longer
    problems = claims_optimal.OPTIMAL.check(text, moved)  # T* and, over it, the twin's ratio (1.244) moved
    assert problems[0] == "optimal: p: README T* 4.000 s, here 4.0200 s" and "twin / T*" in problems[1]
    sides = [claims.Ensemble("p", e.block, {}, {**optimal, "sides": ["right"]}) for e in ensembles]
    assert claims_optimal.OPTIMAL.check(text, sides) == ["optimal: p: README obstacle sides 'left', here 'right'"]
    far = text.replace("2.500 [2.000, 3.000]", "3.100 [2.000, 3.000]")  # physics 12.4 s > this ensemble's 12 s
    assert claims_optimal.OPTIMAL.check(far, ensembles)[0].startswith("optimal: p: physics / T*: README median 3.100")


def _bench(scale: float = 1.0) -> dict:
    return {
        "date": "2026-12-21 18:00 UTC",
        "provenance": {"cpu": "cpu", "mujoco": "4.2.0"},
        "cpus": 2,
        "runs": 5,
        "load": [1.0, 2.0],
        "physics": {"omni3": 34000.0},
        "loop": {"steps": 12500, "loop_ratio": 1.2 * scale, "run_ratio": 1.3},
        "twin": {"a": 1.0},
        "recording": {"ratio": 1.03, "a_s": 2.1, "b_s": 2.0},
        "env": None,
        "ensemble": {
            "runs": 16,
            "duration": 3.0,
            "repeats": 3,
            "ensemble_j1_over_seq": 0.99,
            "wall": {"seq": 8.0, "ensemble -j 1": 7.9},
        },
    }


def test_the_bench_table_checks_its_ratios_in_a_band_and_its_digest():
    table = claims_bench.BENCH.render(_bench())
    assert (
        "| physics loop / bare loop, paper 4 (12,500 steps, control at 100 Hz, no recording) | 1.200× | ratio, ±25 % |"
        in table
    )
    assert claims_bench.BENCH.check(table, _bench()) == []
    assert claims_bench.BENCH.check(table, _bench(1.2)) == []  # 20 % slower loop: inside the band
    slower = claims_bench.BENCH.check(table, _bench(1.3))  # 30 % slower: outside
    assert len(slower) == 1 and slower[0].startswith("bench: physics loop / bare loop") and "outside ±25 %" in slower[0]
    edited = table.replace("34,000 steps/s", "40,000 steps/s")  # an absolute figure changed by hand
    assert claims_bench.BENCH.check(edited, _bench()) == [
        "bench: the table is not the command's output (its digest does not match: edited by hand?)"
    ]


def test_the_optimal_reference_table_checks_the_plan_time_and_each_loops_ensemble(tmp_path):
    runs = tmp_path / "runs"
    _write_run(runs / "twin", "r", t=(14.0, 14.5, 15.0), optimal={"time": 10.0, "success": True, "sides": []})
    plan = {"time": 10.0, "success": True, "sides": [], "reference_time": 11.0}
    _write_run(runs / "plan", "r", t=(13.0, 13.5, 14.0), optimal=plan)
    readme = _readme(tmp_path, "optimal-reference")
    assert _claims("--table", "optimal-reference", "--from", str(runs), "--readme", str(readme)).returncode == 0
    text = readme.read_text(encoding="utf-8")
    row = (
        "| r | 10.000 | 14.50 [14.00, 15.00] | 1.45 [1.40, 1.50] | 0.600 [0.500, 0.700] | 11.000 | 13.50 [13.00, 14.00]"
    )
    assert row in text
    assert (
        _claims("--table", "optimal-reference", "--from", str(runs), "--readme", str(readme), "--check").returncode == 0
    )
    readme.write_text(text.replace("| 11.000 |", "| 11.200 |"), encoding="utf-8")  # the plan 1.8 % longer
    done = _claims("--table", "optimal-reference", "--from", str(runs), "--readme", str(readme), "--check")
    assert done.returncode == 1 and "optimal-reference: r: README plan 11.200 s, here 11.0000 s" in done.stdout
