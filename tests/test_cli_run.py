"""``omnisim run`` as a user meets it: exit codes 0 / 1 / 2, metrics.json per the contract, nothing lost."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper"

METRIC_KEYS = {
    "reached_goal", "time_to_goal", "final_error", "max_abs_u", "u_max", "min_clearance", "collided",
    "max_active_constraints", "lyapunov_monotone", "steps", "sim_time",
}  # fmt: skip
TRACKING_KEYS = {"max_position_error", "rms_position_error", "max_heading_error", "max_path_deviation"}


def omnisim(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = os.environ | {"OMNISIM_NO_PROGRESS": "1"}
    return subprocess.run(
        [sys.executable, "-m", "omnisim", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=300
    )


def test_kinematic_run_writes_the_metrics_contract(tmp_path):
    res = omnisim(
        "run", str(PAPER / "2-large-displacement.yaml"), "--mode", "kinematic", "--no-record", "--out", str(tmp_path)
    )
    assert res.returncode == 0, res.stderr
    doc = json.loads((tmp_path / "paper-2-large-displacement" / "metrics.json").read_text())
    assert doc["schema"] == 1 and doc["scenario"] == "paper-2-large-displacement" and doc["passed"] is True
    assert doc["expectations"] == {
        "reach_goal": {"expected": True, "met": True},
        "collision_free": {"expected": True, "met": True},
    }
    assert doc["physics"] is None and doc["tracking"] is None
    assert doc["kinematic"].keys() >= METRIC_KEYS
    assert 12.0 < doc["kinematic"]["time_to_goal"] < 15.0 and doc["kinematic"]["min_clearance"] is None
    assert isinstance(doc["wall_time"], float)
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 3 and "paper-2-large-displacement" in lines[1] and "PASS" in lines[1]


def test_both_modes_give_physics_twin_and_tracking(tmp_path):
    res = omnisim("run", str(PAPER / "1-small-displacement.yaml"), "--no-record", "--out", str(tmp_path))
    assert res.returncode == 0, res.stderr + res.stdout
    doc = json.loads((tmp_path / "paper-1-small-displacement" / "metrics.json").read_text())
    assert doc["physics"].keys() >= METRIC_KEYS and doc["kinematic"].keys() >= METRIC_KEYS
    assert doc["tracking"].keys() >= TRACKING_KEYS
    assert doc["physics"]["steps"] == 10000 and doc["physics"]["sim_time"] == 20.0
    assert doc["physics"]["max_abs_u"] <= 1.5
    assert not (tmp_path / "paper-1-small-displacement" / "recording.rrd").exists()


def test_an_unmet_expectation_exits_1(tmp_path):
    text = (PAPER / "2-large-displacement.yaml").read_text().replace("duration: 20.0", "duration: 3.0")
    path = tmp_path / "short.yaml"
    path.write_text(text.replace("name: paper-2-large-displacement", "name: too-short"))
    res = omnisim("run", str(path), "--mode", "kinematic", "--no-record", "--out", str(tmp_path / "out"))
    assert res.returncode == 1
    doc = json.loads((tmp_path / "out" / "too-short" / "metrics.json").read_text())
    assert doc["passed"] is False and doc["expectations"]["reach_goal"]["met"] is False
    assert "FAIL" in res.stdout


BAD_FILES = {
    "unknown-key": ("controller:\n  u_max: 1.5", "controller:\n  speed: 3\n  u_max: 1.5", "controller.speed"),
    "wrong-type": ("u_max: 1.5", "u_max: fast", "controller.u_max"),
    "non-positive-gain": ("gains: [8, 10, 10]", "gains: [8, -10, 10]", "controller.gains[1]"),
    "non-finite": ("u_max: 1.5", "u_max: .inf", "controller.u_max"),
    "start-in-obstacle": ("start: [15.0, 10.0, 3.0]", "start: [12.0, 6.0, 3.0]", "start"),
    "missing-model": ("vehicle: omni3", "vehicle: nowhere/robot.xml", "vehicle"),
}


@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, case):
    old, new, key = BAD_FILES[case]
    text = (PAPER / "4-cluttered.yaml").read_text()
    assert old in text
    bad = tmp_path / f"{case}.yaml"
    bad.write_text(text.replace(old, new, 1))
    out = tmp_path / "out"
    # a good file first: the batch is validated as a whole before anything runs
    res = omnisim("run", str(PAPER / "1-small-displacement.yaml"), str(bad), "--out", str(out))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert str(bad) in lines[0] and f"'{key}'" in lines[0]
    assert "Traceback" not in res.stderr + res.stdout
    assert not out.exists()


def test_missing_scenario_file_exits_2(tmp_path):
    res = omnisim("run", str(tmp_path / "absent.yaml"), "--out", str(tmp_path / "out"))
    assert res.returncode == 2 and "absent.yaml" in res.stderr and "no such scenario file" in res.stderr
    assert "Traceback" not in res.stderr and not (tmp_path / "out").exists()


def test_two_runs_with_one_name_are_refused(tmp_path):
    a = PAPER / "1-small-displacement.yaml"
    res = omnisim("run", str(a), str(a), "--out", str(tmp_path / "out"))
    assert res.returncode == 2 and "name" in res.stderr and not (tmp_path / "out").exists()


def test_unknown_option_exits_2():
    res = omnisim("run", "--frobnicate")
    assert res.returncode == 2 and "Traceback" not in res.stderr
