"""``omnisim run --optimal`` and ``controller.reference: optimal`` against what T* is (skipped without casadi).

T* is the least time any controller of rim speeds |u_i| ≤ u_max needs on the kinematic model, so every mode's
time to the goal over T* (the ratio) is at least 1, up to the solver's refinement tolerance. The run solves T*
with ``omnisim optimal``'s solver and defaults, so both give the same number. The problem is homogeneous in time:
the plan under (1 - h)·u_max is the plan under u_max slowed by 1/(1 - h), so the optimal reference takes
T*/(1 - h), and its rim speeds stay within (1 - h)·u_max at every control instant. The reference loop's command is
a function of the reference and the measured state only: replaying the tracker on the logged states gives the
logged commands exactly.
"""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("casadi")

from omnisim.cli import main
from omnisim.core.kinematics import wheel_matrix
from omnisim.core.metrics import tracking_metrics
from omnisim.core.tracking import ReferenceTracker
from omnisim.runs import build
from omnisim.runs.loading import load_scenario
from omnisim.runs.optimal_plan import plan_reference
from omnisim.runs.runner import run_scenario

ROOT = Path(__file__).resolve().parents[1]
PAPER1 = ROOT / "scenarios" / "paper" / "1-small-displacement.yaml"
NAME = "paper-1-small-displacement"
TOLERANCE = 0.005  # omnisim optimal's refinement tolerance: T* is known to this fraction


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """``omnisim optimal`` and ``omnisim run --optimal --json`` (recorded) on paper 1, in this process."""
    from omnisim.recording import writer

    out = tmp_path_factory.mktemp("optimal-run")
    docs = []
    try:
        for args in (["optimal", "--out", str(out / "optimal")], ["run", "--optimal", "--out", str(out / "run")]):
            with contextlib.redirect_stdout(io.StringIO()) as text:
                assert main([*args, str(PAPER1), "--json"]) == 0
            docs.append(json.loads(text.getvalue()))
    finally:
        writer.stop()  # the in-process run started a recording writer; later tests expect none
    solved, summary = docs
    metrics = json.loads((out / "run" / NAME / "metrics.json").read_text())
    return out, solved[0], summary, metrics


def test_run_solves_the_same_t_star_as_omnisim_optimal(batch):
    out, solved, summary, metrics = batch
    block = metrics["optimal"]
    assert block["success"] is True and block["time"] == solved["time"]
    assert block["switches"] == solved["switches"] and block["sides"] == solved["sides"] == []
    assert summary["runs"][0]["t_optimal"] == solved["time"]
    # the plan beside the metrics is the one omnisim optimal writes, wall time apart
    ran = json.loads((out / "run" / NAME / "optimal.json").read_text())
    alone = json.loads((out / "optimal" / NAME / "optimal.json").read_text())
    assert ran.pop("wall_time") >= 0 and alone.pop("wall_time") >= 0
    assert ran == alone and ran["segments"] == solved["segments"]


def test_ratios_are_times_to_goal_over_t_star_and_not_below_one(batch):
    _, _, summary, metrics = batch
    t_star = metrics["optimal"]["time"]
    ratio = metrics["optimal"]["ratio"]
    assert set(ratio) == {"physics", "kinematic"}  # the modes that ran
    for mode in ("physics", "kinematic"):
        assert ratio[mode] == pytest.approx(metrics[mode]["time_to_goal"] / t_star, rel=1e-12)
        assert ratio[mode] >= 1.0 - TOLERANCE  # T* bounds every controller within ±u_max
    row = summary["runs"][0]
    assert (row["ratio_physics"], row["ratio_twin"]) == (ratio["physics"], ratio["kinematic"])


def test_the_recording_holds_the_optimal_path_and_controls(batch):
    rerun_chunk = pytest.importorskip("rerun.chunk")
    out, _, _, _ = batch
    plan = json.loads((out / "run" / NAME / "optimal.json").read_text())
    q, u, t = np.array(plan["q"]), np.array(plan["u"]), np.array(plan["t"])
    static, rows, names = {}, {}, {}
    for chunk in rerun_chunk.RrdReader(out / "run" / NAME / "recording.rrd").store().stream():
        if "optimal" not in chunk.entity_path:
            continue
        batch_ = chunk.to_record_batch()
        if chunk.is_static:
            static[chunk.entity_path] = batch_
        else:
            rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    path = static["/world/optimal/path"].column("LineStrips3D:strips").to_pylist()[-1][0]
    assert np.allclose(np.array(path)[:, :2], q[:, :2], atol=1e-5)  # the chassis' (x, y) over the plan
    names = static["/plots/u/optimal"].column("SeriesLines:names").to_pylist()[-1]
    assert names == [f"u{i} optimal [m/s]" for i in (1, 2, 3)]
    assert rows["/plots/u/optimal"] == rows["/world/optimal/platform"] == t.shape[0] == u.shape[0]


@pytest.fixture(scope="module")
def optimal_reference():
    """Paper 1 tracking the time-optimal plan (reference loop), 3 s: the plan ends before 1 s."""
    sc = load_scenario(PAPER1).override(
        controller={"loop": "reference", "reference": "optimal"}, simulation={"duration": 3.0}
    )
    return sc, run_scenario(sc)


def test_the_optimal_reference_runs_from_start_to_goal_within_the_reduced_bound(optimal_reference):
    sc, res = optimal_reference
    ctl = sc.spec.controller
    h, u_max = ctl.headroom, ctl.u_max
    ref, plan = res.reference, res.optimal.reference
    assert res.metrics["reference"] == "optimal" and res.metrics["loop"] == "reference"
    assert np.array_equal(ref.t, res.physics.t)  # sampled at the control instants
    assert np.array_equal(ref.q[0], sc.start)
    after = ref.t >= plan["time"]
    assert after.any() and np.all(ref.q[after] == sc.goal) and np.all(ref.qdot[after] == 0.0)  # the goal held
    # time scaling: the plan under (1 - h)·u_max is T* slowed by 1/(1 - h)
    t_star = res.metrics["optimal"]["time"]
    assert plan["time"] == pytest.approx(t_star / (1 - h), rel=2 * TOLERANCE)
    assert res.metrics["optimal"]["reference_time"] == plan["time"]
    # its rim speeds W(θ_ref) q̇_ref = W(0) ξ at every control instant are the plan's, within (1 - h)·u_max
    rims = np.array([wheel_matrix(sc.geometry, float(ref.q[k, 2])) @ ref.qdot[k] for k in range(ref.n_samples)])
    assert np.max(np.abs(rims)) <= (1 - h) * u_max * (1 + 1e-7)
    assert np.allclose(rims, ref.u, atol=1e-9)
    # sampled at the plan's own nodes, the reference is the solver's replayed poses
    nodes = np.array(plan["trajectory"]["t"][:-1])
    assert np.allclose(plan_reference(plan, sc, nodes).q, np.array(plan["trajectory"]["q"][:-1]), atol=1e-9)


def test_physics_tracks_the_optimal_reference_within_u_max(optimal_reference):
    sc, res = optimal_reference
    ctl = sc.spec.controller
    phys, ref = res.physics, res.reference
    assert np.max(np.abs(phys.u)) <= ctl.u_max * (1 + 1e-12) and res.metrics["physics"]["clipped_commands"] == 0
    geometry = build.physics_world(sc).geometry  # as the loop read it from the world's model, to the last bit
    tracker = ReferenceTracker(
        geometry, ref.q, ref.qdot, ctl.u_max, ctl.feedback_gains, ctl.feedback_damping, ctl.braking
    )
    replay = np.array([tracker(k, phys.q[k], phys.qdot[k]) for k in range(phys.n_samples)])
    assert np.array_equal(replay, phys.u)  # the command of every instant came from this reference
    assert res.metrics["tracking"] == tracking_metrics(phys, ref)  # measured against the plan, not the twin
    assert res.metrics["physics"]["reached_goal"] and res.metrics["optimal"]["ratio"]["physics"] >= 1 - TOLERANCE


def test_one_t_star_per_scenario_with_workers_and_controllers(batch, tmp_path: Path, capsys):
    """Two scenarios solved in two workers, each run by two controllers: one T* per scenario, the serial one."""
    copy = tmp_path / "copy.yaml"
    copy.write_text(PAPER1.read_text().replace(f"name: {NAME}", "name: copy"))
    out = tmp_path / "out"
    args = ["run", str(PAPER1), str(copy), "--optimal", "--mode", "kinematic", "--no-record", "--json", "-j", "2"]
    assert main([*args, "--controller", "lyapunov", "--controller", "acceleration", "--out", str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    serial = batch[3]["optimal"]["time"]
    for name in (NAME, "copy"):
        plan = json.loads((out / name / "optimal.json").read_text())
        assert plan["time"] == serial  # the same problem, solved in a worker: the same T*, to the last bit
        for c in ("lyapunov", "acceleration"):
            m = json.loads((out / name / c / "metrics.json").read_text())
            assert m["optimal"]["time"] == serial and set(m["optimal"]["ratio"]) == {"kinematic"}  # the mode run
            assert m["optimal"]["ratio"]["kinematic"] == pytest.approx(m["kinematic"]["time_to_goal"] / serial)
    assert [r["t_optimal"] for r in doc["runs"]] == [serial] * 4


def test_loop_direct_on_a_file_that_tracks_the_plan_is_exit_2(tmp_path: Path, capsys):
    path = tmp_path / "tracks.yaml"
    tracking = "  rate: 100\n  loop: reference\n  reference: optimal\n"
    path.write_text(PAPER1.read_text().replace("  rate: 100\n", tracking))
    assert load_scenario(path).spec.controller.reference == "optimal"
    assert main(["run", str(path), "--loop", "direct", "--out", str(tmp_path / "out")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "--loop direct" in line and str(path) in line and "'controller.reference'" in line
    assert not (tmp_path / "out").exists()
