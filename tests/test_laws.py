"""The paper's other laws through the controller interface: the acceleration law (integrated into rim speeds, its
penalty), the global-local law (its parameters, its plan and sub-goal in the trace and the recording), and a
learned policy that sees the Gymnasium observation."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from omnisim.core.acceleration import AccelerationController
from omnisim.core.control import TANH, Penalty
from omnisim.core.kinematics import jacobian
from omnisim.core.obstacles import Circle, CircleField
from omnisim.errors import ScenarioError
from omnisim.runs.loading import load_scenario
from omnisim.runs.runner import run_scenario

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper"
EXAMPLES = ROOT / "scenarios" / "examples"


def test_the_acceleration_law_with_a_penalty_still_lowers_v_prime(rng, omni3):
    """With ë = -λ2⁻¹(f(λ1 e) + ∂U/∂q) - f(λ2 ė), V' + U has V̇ = -⟨λ2 ė, f(λ2 ė)⟩ ≤ 0 (directional derivative)."""
    field = CircleField(omni3, (Circle((2.0, 0.5), 0.7), Circle((-1.5, 2.0), 0.5)))
    pen = Penalty(20.0, 1.0)
    l2 = np.array([3.0, 3.0, 2.0])
    ctrl = AccelerationController(omni3, [0, 0, 0], [2, 2, 3], l2, penalty=pen)

    def total(q: np.ndarray, qdot: np.ndarray) -> float:
        return ctrl.lyapunov(q, qdot) + pen.energy(field.evaluate(q).distance)

    checked = 0
    for _ in range(400):
        q = rng.uniform(-2.5, 2.5, 3)
        con = field.evaluate(q)
        if np.min(con.distance) <= 0.05 or np.min(np.abs(con.distance - 1.0)) < 0.05:
            continue  # inside an obstacle, or at a zone's edge where U is not twice differentiable
        u = rng.normal(size=3)
        qdot = jacobian(omni3, q[2]) @ u
        out = ctrl(q, qdot, con)
        assert pytest.approx(total(q, qdot), rel=1e-12, abs=1e-12) == out.V
        h = 1e-6
        qdd = (
            jacobian(omni3, q[2] + h * qdot[2]) @ (u + h * out.a)
            - jacobian(omni3, q[2] - h * qdot[2]) @ (u - h * out.a)
        ) / (2 * h)
        vdot = (total(q + h * qdot, qdot + h * qdd) - total(q - h * qdot, qdot - h * qdd)) / (2 * h)
        assert vdot == pytest.approx(-float((l2 * qdot) @ TANH(l2 * qdot)), rel=1e-5, abs=1e-6)
        checked += pen.energy(con.distance) > 0  # the penalty term was there
    assert checked > 20


def test_the_acceleration_law_on_physics_integrates_its_accelerations():
    sc = load_scenario(PAPER / "1-small-displacement.yaml").override(
        controller={"law": "acceleration", "gains2": [1.5, 1.5, 2.0]}, simulation={"duration": 3.0}
    )
    res = run_scenario(sc, "both")
    ctl = sc.spec.controller
    law = AccelerationController(sc.geometry, sc.goal, ctl.gains, ctl.gains2)
    for tr in (res.physics, res.kinematic):
        assert np.array_equal(tr.u[0], np.zeros(3))  # it starts at rest
        dt = np.diff(tr.t)
        # u_k = clip(u_{k-1} + a(q_k, q̇_k) Δt): q̇ measured on physics; the twin's J(q_k) u_{k-1}
        rate = tr.qdot if tr.mode == "physics" else np.array(
            [jacobian(sc.geometry, th) @ u for th, u in zip(tr.q[1:, 2], tr.u[:-1], strict=True)]
        )  # fmt: skip
        rate = rate[1:] if tr.mode == "physics" else rate
        a = np.array([law(q, r).a for q, r in zip(tr.q[1:], rate, strict=True)])
        assert np.allclose(tr.u[1:], np.clip(tr.u[:-1] + a * dt[:, None], -1.5, 1.5), rtol=0, atol=1e-12)
        v_accel = [law.lyapunov(q, r) for q, r in zip(tr.q[1:], rate, strict=True)]
        assert np.array_equal(tr.extra["diag.V_accel"][1:], v_accel)
    # bounded accelerations: |Δu| per period stays within what the law's |a| allows, far below a bang-bang jump
    assert np.max(np.abs(np.diff(res.physics.u, axis=0))) < 0.1 * 1.5
    assert res.metrics["controller"] == "acceleration"


def test_global_local_takes_its_parameters_and_logs_its_plan(tmp_path):
    sc = load_scenario(EXAMPLES / "local-minimum-global.yaml")
    fine = sc.override(controller={"params": {"spacing": 0.5, "switch_radius": 0.3}}, simulation={"duration": 4.0})
    res = run_scenario(fine, "both")
    # LSODA fails at the switches of this fine plan: the twin is the held one, and says so
    assert "twin_fallback" in res.kinematic.info and "error" not in res.kinematic.info
    for tr in (res.physics, res.kinematic):
        plans = tr.info["paths"]
        assert plans and plans[0]["t"] == 0.0
        pts = np.asarray(plans[0]["points"])
        assert np.allclose(pts[0], sc.start[:2]) and np.allclose(pts[-1], sc.goal[:2])
        sub = tr.extra["subgoal"]
        assert sub.shape == (tr.n_samples, 3) and np.all(np.isfinite(sub))
        # the sub-goals lie on the plan, at most `spacing` apart along it (0.5 m, not the default 1 m)
        steps = np.hypot(*np.diff(np.unique(sub[:, :2], axis=0), axis=0).T)
        assert steps.size >= 3 and np.max(steps) <= 0.5 + 1e-9
    with pytest.raises(ScenarioError, match=r"rejected its parameters .*switch_radius"):
        load_scenario_text(tmp_path, sc, {"switch_radius": -1.0})
    with pytest.raises(ScenarioError, match=r"key 'controller.params': law lyapunov takes no params"):
        sc.override(controller={"law": "lyapunov", "params": {"spacing": 1.0}})
    rerun_chunk = pytest.importorskip("rerun.chunk")
    from omnisim.recording.writer import write_recording

    path = tmp_path / "rec.rrd"
    write_recording(res, path)
    entities = {c.entity_path for c in rerun_chunk.RrdReader(path).store().stream()}
    assert {"/world/physics/plan", "/world/physics/subgoal", "/world/twin/plan", "/world/twin/subgoal"} <= entities


def load_scenario_text(folder: Path, sc, params: dict) -> object:
    import yaml

    data = yaml.safe_load(sc.path.read_text())
    data["controller"]["params"] = params
    path = folder / "gl.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_scenario(path)


def test_diagnostics_are_logged_in_the_recording(tmp_path):
    rerun_chunk = pytest.importorskip("rerun.chunk")
    from omnisim.recording.writer import write_recording

    sc = load_scenario(PAPER / "1-small-displacement.yaml").override(
        controller={"law": "acceleration"}, simulation={"duration": 1.0}
    )
    res = run_scenario(sc, "both")
    path = tmp_path / "rec.rrd"
    write_recording(res, path)
    rows = {}
    for chunk in rerun_chunk.RrdReader(path).store().stream():
        if not chunk.is_static:
            rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    assert rows["/plots/diagnostics/physics"] == res.physics.n_samples
    assert rows["/plots/diagnostics/twin"] == res.kinematic.n_samples


def test_a_learned_policy_sees_the_environments_observation(tmp_path):
    sb3 = pytest.importorskip("stable_baselines3", reason="the learn extra (stable-baselines3) is not installed")
    from omnisim.core.controller import ControlInput
    from omnisim.gym.env import make_env
    from omnisim.learn.controller import SB3Controller

    scenario = PAPER / "5-one-obstacle.yaml"
    env = make_env(scenario)
    from stable_baselines3.common.logger import Logger

    model = sb3.PPO("MlpPolicy", env, n_steps=32, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.set_logger(Logger(folder=None, output_formats=[]))  # SB3's default makes a SB3-<date> folder in /tmp
    model.learn(32)
    path = tmp_path / "policy.zip"
    model.save(path)
    sc = load_scenario(scenario)
    ctrl = SB3Controller(sc.geometry, sc.goal, sc.spec.controller.u_max, model=str(path))
    obs, _ = env.reset(seed=1)
    base = env.unwrapped
    for _ in range(5):  # the env's observation rebuilt from the pose, the rate and the constraints it measured
        q, qdot = base.world.pose(), base.world.pose_rate()
        con = base.field.evaluate(q)
        mine = ctrl(ControlInput(0.0, q, qdot, con, sc.obstacles))
        action, _ = model.predict(obs, deterministic=True)
        assert np.allclose(mine, np.clip(action, -1, 1) * 1.5, rtol=0, atol=1e-6)
        obs, *_ = env.step(action)
    env.close()
    # and by the command line, beside law (11), on physics and on its own twin (2 s of them: it must run)
    out = tmp_path / "out"
    res = subprocess.run(
        [sys.executable, "-m", "omnisim", "run", str(scenario), "--controller", f"sb3:{path}", "--controller",
         "lyapunov", "--no-record", "--out", str(out), "--set", "simulation.duration=2.0"],
        capture_output=True, text=True, env=os.environ | {"OMNISIM_NO_PROGRESS": "1"}, timeout=300,
    )  # fmt: skip
    assert res.returncode in (0, 1), res.stderr  # an untrained policy may well fail the task; it must run
    assert (out / "paper-5-one-obstacle" / "sb3-policy" / "metrics.json").is_file()
    assert "sb3-policy" in res.stdout and "ERROR" not in res.stdout
