"""Any controller on the testbed: users' classes from a file outside the package, the built-in laws through the
interface, the sampled-and-held twin, clipping, and what a bad controller does to a run or a batch."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from omnisim.core.control import LyapunovController, Penalty
from omnisim.core.controller import ControlInput
from omnisim.core.driver import ControllerDriver
from omnisim.core.held_twin import held_step, simulate_held_twin
from omnisim.core.kinematics import wheel_matrix
from omnisim.core.laws import LyapunovLaw
from omnisim.core.obstacles import Circle, CircleField
from omnisim.core.trace import sample_times
from omnisim.core.twin import simulate_twin
from omnisim.errors import ScenarioError
from omnisim.runs import build
from omnisim.runs.loading import load_scenario
from omnisim.runs.runner import run_scenario
from omnisim.runs.twin_run import run_twin

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper"

#: A user's file, written outside the package: a proportional law in the world frame, a controller that exceeds
#: u_max on purpose, and the bad ones.
USER_CODE = textwrap.dedent(
    """
    import numpy as np
    from omnisim.core.kinematics import wheel_matrix

    class Proportional:
        def __init__(self, geometry, goal, u_max, k=1.0):
            if not k > 0:
                raise ValueError(f"k must be > 0, got {k!r}")
            self.geometry, self.goal, self.k = geometry, np.asarray(goal, dtype=float), float(k)
            self.calls = 0
            self.diagnostics = {}

        def __call__(self, obs):
            self.calls += 1
            e = obs.q - self.goal
            self.diagnostics = {"distance": float(np.hypot(e[0], e[1])), "calls": float(self.calls)}
            return wheel_matrix(self.geometry, float(obs.q[2])) @ (-self.k * e)

    class TooFast:
        def __init__(self, geometry, goal, u_max):
            self.n, self.u_max = geometry.n_wheels, u_max

        def __call__(self, obs):
            k = round(obs.t * 100)
            return np.full(self.n, (2.0 if k % 3 == 0 else 0.5) * self.u_max * (-1) ** k)

    class WrongShape:
        def __init__(self, geometry, goal, u_max):
            pass

        def __call__(self, obs):
            return np.zeros(2)

    class NotANumber:
        def __init__(self, geometry, goal, u_max):
            self.n = geometry.n_wheels

        def __call__(self, obs):
            return np.full(self.n, np.nan) if obs.t >= 0.5 else np.zeros(self.n)

    class Raises:
        def __init__(self, geometry, goal, u_max):
            pass

        def __call__(self, obs):
            raise RuntimeError("boom")
    """
)

SCENARIO = textwrap.dedent(
    """
    name: user-{name}
    vehicle: omni3
    start: [1.0, 1.0, 0.5]
    controller:
      law: "ctl.py:{cls}"
      params: {params}
      gains: [33, 12, 40]
    simulation: {{mode: both, duration: {duration}}}
    """
)


def omnisim(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = os.environ | {"OMNISIM_NO_PROGRESS": "1", "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "omnisim", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=300
    )


@pytest.fixture
def user_dir(tmp_path: Path) -> Path:
    (tmp_path / "ctl.py").write_text(USER_CODE)
    return tmp_path


def scenario_file(folder: Path, cls: str, params: str = "{}", duration: float = 3.0, name: str | None = None) -> Path:
    path = folder / f"{name or cls.lower()}.yaml"
    path.write_text(SCENARIO.format(name=name or cls.lower(), cls=cls, params=params, duration=duration))
    return path


# --- a user's controller, from a scenario file and from --controller -------------------------------------------


def test_a_users_controller_from_a_scenario_file_drives_both_modes(user_dir):
    sc = load_scenario(scenario_file(user_dir, "Proportional", "{k: 2.0}"))
    res = run_scenario(sc, "both")
    g, k = sc.geometry, 2.0
    for tr in (res.physics, res.kinematic):
        # every command is the class's law at the pose the trace holds (no noise: the measured pose), clipped
        want = np.array([wheel_matrix(g, th) @ (-k * e) for th, e in zip(tr.q[:, 2], tr.e, strict=True)])
        assert np.allclose(tr.u, np.clip(want, -1.5, 1.5), rtol=0, atol=1e-12)
        assert np.array_equal(tr.extra["diag.distance"], np.hypot(tr.e[:, 0], tr.e[:, 1]))
        # a fresh instance per mode: its own call counter starts at 1 in each
        assert np.array_equal(tr.extra["diag.calls"], np.arange(1, tr.n_samples + 1))
        assert tr.info["controller"] == "ctl.py:Proportional"
    # the twin is the ideal model driven at the control rate with u held: each step is the exact held motion
    tw = res.kinematic
    for j in range(tw.n_samples - 1):
        nxt = held_step(tw.q[j], g.body_jacobian @ tw.u[j], float(tw.t[j + 1] - tw.t[j]))
        assert np.allclose(tw.q[j + 1], nxt, rtol=0, atol=1e-12)
    m = res.metrics
    assert m["controller"] == "ctl.py:Proportional"
    assert m["physics"]["reached_goal"] and m["kinematic"]["reached_goal"]
    # the trace's V_c is law (13)'s at the pose (the scenario's λ): the yardstick of every controller
    lam = np.array([33.0, 12.0, 40.0])
    assert np.allclose(tw.V, 0.5 * np.sum(lam * tw.e * tw.e, axis=1), rtol=1e-12, atol=1e-12)


def test_a_users_controller_by_the_command_line_beside_the_built_in_law(user_dir):
    path = scenario_file(user_dir, "Proportional", "{k: 2.0}")
    out = user_dir / "out"
    res = omnisim(
        "run", str(path), "--controller", "lyapunov", "--controller", "ctl.py:Proportional", "--no-record",
        "--out", str(out), cwd=user_dir,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    lines = res.stdout.strip().splitlines()
    assert lines[0].split()[:3] == ["scenario", "controller", "mode"]
    assert [ln.split()[1] for ln in lines[1:3]] == ["lyapunov", "Proportional"]
    mine = json.loads((out / "user-proportional" / "Proportional" / "metrics.json").read_text())
    law = json.loads((out / "user-proportional" / "lyapunov" / "metrics.json").read_text())
    assert mine["controller"] == str(user_dir / "ctl.py") + ":Proportional" and law["controller"] == "lyapunov"
    # the file's own law and params went with it: the same numbers as in this process
    here = run_scenario(load_scenario(path), "both").metrics
    assert {k: v for k, v in mine.items() if k not in ("wall_time", "controller")} == json.loads(
        json.dumps({k: v for k, v in here.items() if k not in ("wall_time", "controller")})
    )
    # law (7) with the file's λ: paper simulation 1's law from this start
    assert law["kinematic"]["time_to_goal"] < mine["kinematic"]["time_to_goal"]
    # one controller: today's layout, no column
    one = omnisim("run", str(path), "--controller", "ctl.py:Proportional", "--mode", "kinematic", "--no-record",
                  "--out", str(user_dir / "one"), cwd=user_dir)  # fmt: skip
    assert one.returncode == 0, one.stderr
    assert (user_dir / "one" / "user-proportional" / "metrics.json").is_file()
    assert one.stdout.splitlines()[0].split()[:2] == ["scenario", "mode"]
    # --json names each controller's own metrics.json
    both = omnisim("run", str(path), "--controller", "lyapunov", "--controller", "ctl.py:Proportional", "--mode",
                   "kinematic", "--no-record", "--json", "--out", str(user_dir / "js"), cwd=user_dir)  # fmt: skip
    assert both.returncode == 0, both.stderr
    rows = json.loads(both.stdout)["runs"]
    assert [Path(r["metrics"]).parent.name for r in rows] == ["lyapunov", "Proportional"]
    assert all(json.loads(Path(r["metrics"]).read_text())["controller"].endswith(r["controller"]) for r in rows)


# --- the built-in law through the interface ----------------------------------------------------------------------


def test_the_built_in_law_through_the_interface_is_lyapunov_controller(rng, omni3):
    field = CircleField(omni3, (Circle((2.0, 1.0), 0.5), Circle((-1.0, 2.5), 0.8)))
    pen = Penalty(10.0, 1.0)
    direct = LyapunovController(omni3, (0.3, -0.2, 0.4), 1.5, (8, 10, 10), penalty=pen)
    law = LyapunovLaw(omni3, (0.3, -0.2, 0.4), 1.5, gains=(8, 10, 10), penalty=pen)
    times = np.arange(200) / 100.0
    driver = ControllerDriver(law, "lyapunov", 3, 1.5, times, field.obstacles, direct)
    for k in range(200):
        q = rng.uniform(-3, 3, 3)
        con = field.evaluate(q)
        want = direct(q, float(times[k]), con)
        u, out = driver.command(k, q.copy(), rng.normal(size=3), con)
        assert np.array_equal(u, want.u) and np.array_equal(out.s, want.s)
        assert (out.V, out.U, out.n_active) == (want.V, want.U, want.n_active)
    assert driver.clipped == 0


@pytest.mark.parametrize("name", ["4-cluttered.yaml", "5-one-obstacle.yaml"])
def test_the_built_in_twin_through_the_interface_is_todays_twin(name):
    sc = load_scenario(PAPER / name).override(simulation={"duration": 6.0})
    ctl = sc.spec.controller
    law = LyapunovController(sc.geometry, sc.goal, ctl.u_max, ctl.gains, penalty=Penalty(sc.penalty_c, sc.epsilon))
    direct = simulate_twin(
        law, sc.start, 6.0, build.twin_field(sc), ctl.rate, clearance_field=CircleField(sc.geometry, sc.obstacles)
    )
    ours = run_twin(sc)
    for col, arr in direct.columns().items():
        assert np.array_equal(arr, ours.columns()[col], equal_nan=True), col


# --- the sampled-and-held twin of law (7) ------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["1-small-displacement.yaml", "2-large-displacement.yaml"])
def test_the_held_twin_of_law_7_lowers_v_within_the_hold_bound(name):
    """Along the held twin, V = ½⟨λe, e⟩ obeys V(t_k+1) ≤ V(t_k) + Δt·V̇(t_k⁺) + ½Δt²·M_k (Taylor with the
    remainder bounded): V̇(t_k⁺) = -u_max⟨s_k, f(s_k)⟩ ≤ 0 and, u held, V̈ = Σλ_i ė_i² + Σλ_i e_i ë_i with
    ė = (R v, ω), ë = (ω R' v, 0), so V̈ ≤ λ_max(|v|² + ω²) + |ω||v| λ_xy (|e_xy(t_k)| + |v|Δt) = M_k."""
    sc = load_scenario(PAPER / name)
    ctl = sc.spec.controller
    law = LyapunovLaw(sc.geometry, sc.goal, ctl.u_max, gains=ctl.gains)
    tr = simulate_held_twin(law, "lyapunov", sc.geometry, sc.start, 20.0, ctl.rate, ctl.u_max, law.law)
    lam = np.asarray(ctl.gains)
    dt = 1.0 / ctl.rate
    e = tr.e
    xi = tr.u @ sc.geometry.body_jacobian.T  # body twists (v_x, v_y, ω), held
    v, w = np.hypot(xi[:, 0], xi[:, 1]), np.abs(xi[:, 2])
    vdot = -ctl.u_max * np.sum(tr.s * np.tanh(0.5 * tr.s), axis=1)
    m = lam.max() * (v * v + w * w) + w * v * lam[:2].max() * (np.hypot(e[:, 0], e[:, 1]) + v * dt)
    rise = np.diff(tr.V) - (dt * vdot[:-1] + 0.5 * dt * dt * m[:-1])
    assert np.all(rise <= 1e-12 * max(1.0, tr.V[0])), float(rise.max())
    assert np.all(vdot <= 0.0)
    # it converges like the continuous twin: at the goal, and not later than a few hold periods behind it
    cont = run_twin(sc)
    from omnisim.core.metrics import Tolerance, time_to_goal

    tol = Tolerance(sc.spec.tolerance.position, sc.spec.tolerance.heading)
    t_held, t_cont = time_to_goal(tr, tol), time_to_goal(cont, tol)
    assert t_held is not None and abs(t_held - t_cont) < 5 * dt
    assert tr.V[-1] < 1e-6 * tr.V[0]


# --- clipping and bad controllers --------------------------------------------------------------------------------


def test_commands_beyond_u_max_are_clipped_and_counted(user_dir):
    sc = load_scenario(scenario_file(user_dir, "TooFast", duration=1.0))
    res = run_scenario(sc, "both")
    times = sample_times(1.0, 100.0)
    fast = np.array([round(t * 100) % 3 == 0 for t in times])
    for mode, tr in (("physics", res.physics), ("kinematic", res.kinematic)):
        assert np.max(np.abs(tr.u)) == 1.5  # clipped at the actuators' bound
        assert np.array_equal(np.abs(tr.u[:, 0]) == 1.5, fast)
        assert np.allclose(np.abs(tr.u[~fast]), 0.75)  # the others pass unchanged
        assert res.metrics[mode]["clipped_commands"] == int(fast.sum()) == tr.info["clipped_commands"]
    # the built-in law never needs it (|u_i| = u_max |tanh| <= u_max): 0 clipped, in a run that saturates
    law = run_scenario(load_scenario(PAPER / "1-small-displacement.yaml").override(simulation={"duration": 0.5}))
    assert law.metrics["physics"]["clipped_commands"] == law.metrics["kinematic"]["clipped_commands"] == 0
    assert law.metrics["physics"]["max_abs_u"] > 0.99 * 1.5


@pytest.mark.parametrize(
    ("law", "params", "message"),
    [
        ("nofile.py:Proportional", "{}", r"key 'controller.law': 'nofile.py:Proportional': cannot load: no such file"),
        ("ctl.py:Missing", "{}", r"key 'controller.law': 'ctl.py:Missing': cannot load: .*has no class 'Missing'"),
        ("ctl.py:Proportional", "{k: -1}", r"rejected its parameters .*'k': -1.*ValueError: k must be > 0"),
        ("ctl.py:Proportional", "{speed: 2}", r"rejected its parameters .*TypeError: .*unexpected keyword"),
        ("no_such_package.mod:Thing", "{}", r"cannot load: no module named 'no_such_package'"),
    ],
)
def test_loading_errors_exit_2_naming_the_key_and_the_spec_before_anything_runs(user_dir, law, params, message):
    good = scenario_file(user_dir, "Proportional", duration=0.5, name="good")
    bad = user_dir / "bad.yaml"
    bad.write_text(SCENARIO.format(name="bad", cls=law.removeprefix("ctl.py:"), params=params, duration=0.5))
    if not law.startswith("ctl.py:"):
        bad.write_text(bad.read_text().replace(f"ctl.py:{law}", law))
    with pytest.raises(ScenarioError, match=message):
        load_scenario(bad)
    res = omnisim("run", str(good), str(bad), "--out", str(user_dir / "out"), cwd=user_dir)
    assert res.returncode == 2 and res.stdout == ""
    assert res.stderr.count("\n") == 1 and str(bad) in res.stderr and "Traceback" not in res.stderr
    assert not (user_dir / "out").exists()  # nothing ran, nothing was written
    # the same spec on the command line names the flag
    flag = omnisim("run", str(good), "--controller", law, "--out", str(user_dir / "out"), cwd=user_dir)
    if "rejected" not in message:
        assert flag.returncode == 2 and f"--controller {law!r}: cannot load" in flag.stderr
        assert not (user_dir / "out").exists()


@pytest.mark.parametrize(
    ("cls", "at", "why"),
    [
        ("WrongShape", 0.0, "returned shape (2,), expected (3,) rim speeds"),
        ("NotANumber", 0.5, "returned a non-finite command [nan, nan, nan]"),
        ("Raises", 0.0, "raised RuntimeError: boom"),
    ],
)
def test_a_controller_failing_in_a_run_fails_that_run_and_the_batch_goes_on(user_dir, cls, at, why):
    good = scenario_file(user_dir, "Proportional", "{k: 4.0}", duration=3.0, name="good")
    bad = scenario_file(user_dir, cls, duration=1.0)
    out = user_dir / "out"
    res = omnisim("run", str(bad), str(good), "--no-record", "--out", str(out), cwd=user_dir)
    assert res.returncode == 1, res.stderr
    doc = json.loads((out / f"user-{cls.lower()}" / "metrics.json").read_text())
    assert doc["passed"] is False
    spec = f"controller ctl.py:{cls} at t = {at:.3f} s: {why}"
    assert doc["error"] == f"{spec} (physics); {spec} (twin)"
    assert doc["physics"]["sim_time"] == at and doc["kinematic"]["sim_time"] == at  # stopped where it failed
    assert "ERROR" in res.stdout and "1 of 2 runs met their expectations" in res.stdout
    assert json.loads((out / "user-good" / "metrics.json").read_text())["passed"] is True


def test_control_input_is_read_only_and_frozen(omni3):
    obs = ControlInput(0.0, np.zeros(3), np.zeros(3), None, ())
    with pytest.raises(AttributeError):
        obs.t = 1.0  # type: ignore[misc]
    times = np.zeros(1)
    seen = {}

    def spy(o: ControlInput) -> np.ndarray:
        seen["writeable"] = (o.q.flags.writeable, o.qdot.flags.writeable)
        return np.zeros(3)

    ControllerDriver(spy, "spy", 3, 1.5, times, (), LyapunovController(omni3, (0, 0, 0), 1.5, (1, 1, 1))).command(
        0, np.ones(3), np.ones(3), None
    )
    assert seen["writeable"] == (False, False)


def test_the_readmes_example_controller_runs_as_documented(tmp_path):
    """The README's class and scenario block, copied out as a user would, drive both modes to the goal."""
    import re

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Any controller") :]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    block = re.search(r"```yaml\n(.*?)```", section, re.DOTALL).group(1)
    assert "class GoStraight" in code and "go_straight.py:GoStraight" in block
    (tmp_path / "go_straight.py").write_text(code)
    (tmp_path / "s.yaml").write_text("vehicle: omni3\nstart: [1.0, 1.0, 0.5]\nsimulation: {duration: 4.0}\n" + block)
    res = run_scenario(load_scenario(tmp_path / "s.yaml"), "both")
    assert res.metrics["passed"] and res.metrics["controller"] == "go_straight.py:GoStraight"
    e = res.kinematic.e
    assert np.array_equal(res.kinematic.extra["diag.distance"], np.hypot(e[:, 0], e[:, 1]))
    from omnisim.runs.build import check_controller

    zero = load_scenario(tmp_path / "s.yaml").override(controller={"params": {"k": 0.0}})
    with pytest.raises(ScenarioError, match=r"rejected its parameters .*k must be > 0"):
        check_controller(zero)
