"""T* with inertia (rim accelerations bounded, or the torque-limited rigid body) against closed forms (skipped
without casadi).

Oracles, each proved where it is used:
- rest-to-rest motions along one coordinate: T = 2√(D/A) if D < V²/A, else D/V + V/A (speed V, acceleration A);
- with a_max → ∞ the problem becomes the kinematic one: T* ≤ T*_a ≤ T* + K u_max / a_max (K segments);
- a relaxation's T is at most the original's; a feasible construction's time is at least T;
- the plan integrated by scipy's solve_ivp (not the solver's own formulas), from its rim speeds or its forces
  through the world-frame law M q̈ = W(θ)ᵀ f, reaches the goal; every bound holds at every node.
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

pytest.importorskip("casadi")

from omnisim.core.dynamics import RigidDynamics
from omnisim.core.kinematics import jacobian, wheel_matrix
from omnisim.core.optimal import OptimalProblem, time_optimal
from omnisim.core.optimal.bounds import top_speeds, translation_speed
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ParameterError

PAPER = Path(__file__).resolve().parents[1] / "scenarios" / "paper"
U_MAX = 1.5
A_MAX = 2.5
OMNI3 = VehicleGeometry.regular(3)
OMNI4 = VehicleGeometry.regular(4)
DYN = RigidDynamics(mass=28.3, yaw_inertia=9.5565, rim_mass=1.4011, rim_force=50.0)  # omni3's (bench)
FAST = {"bulges": (), "n_start": 40}
SMALL = {"bulges": (), "n_start": 20}  # the closed-form tasks: their bound on the mesh error holds on any mesh
START1, GOAL1 = (1.0, 1.0, 0.5), (0.0, 0.0, 0.0)  # paper simulation 1


def rest_to_rest(distance: float, speed: float, accel: float) -> float:
    """Least time [s] to move ``distance`` from rest to rest with |ẋ| ≤ speed, |ẍ| ≤ accel."""
    if distance < speed**2 / accel:
        return 2.0 * math.sqrt(distance / accel)
    return distance / speed + speed / accel


def to_tolerance(distance: float, speed: float, accel: float, rho: float) -> float:
    """Least time [s] from rest to within ``rho`` of ``distance`` at a speed w ≤ 2√(accel rho) (from which the
    motion stops within 2 rho), |ẋ| ≤ speed, |ẍ| ≤ accel: accelerate, cruise, brake to w at distance - rho."""
    length, w = distance - rho, min(2.0 * math.sqrt(accel * rho), speed)
    if math.sqrt(2.0 * accel * length) <= w:
        return math.sqrt(2.0 * length / accel)
    peak = math.sqrt(accel * length + w * w / 2.0)
    if peak <= speed:
        return (2.0 * peak - w) / accel
    return (2.0 * speed - w) / accel + (length - (2.0 * speed**2 - w * w) / (2.0 * accel)) / speed


def on_mesh(result, expected: float, accel: float, speed: float) -> bool:
    """expected ≤ T ≤ expected + A h² / (4 v) (h = T / N): a plan of one acceleration per interval is a motion of
    the continuous problem, so it is no faster than its optimum; and the optimum's two switches of the acceleration
    (by A each, or one by 2A), each inside an interval, are followed there by the mean acceleration, short of the
    distance by at most A h² / 8 each, made up at the peak speed v."""
    h = result.time / result.n_intervals
    return expected * (1 - 1e-8) <= result.time <= expected + accel * h * h / (4.0 * speed) * (1 + 1e-3) + 1e-8


def primed(geometry: VehicleGeometry) -> tuple[float, float]:
    """m' = m + n j / 2 and I' = I + n d² j of DYN (evenly spaced wheels)."""
    n = geometry.n_wheels
    return DYN.mass + n * DYN.rim_mass / 2.0, DYN.yaw_inertia + n * geometry.d**2 * DYN.rim_mass


@functools.cache
def solved(**kwargs) -> object:
    """time_optimal of paper 1's task with the given problem fields (cached: several tests read one solve)."""
    return time_optimal(OptimalProblem.of(OMNI3, START1, GOAL1, U_MAX, **kwargs), **FAST)


def check_nodes(result, accel: float | None = None) -> None:
    """At rest at both ends; |u_i| ≤ u_max at every node; |du_i/dt| ≤ a_max on every interval."""
    assert np.max(np.abs(result.u[0])) < 1e-9 and np.max(np.abs(result.u[-1])) < 1e-7
    assert np.max(np.abs(result.u)) <= U_MAX * (1 + 1e-6)
    if accel is not None:
        rates = np.diff(result.u, axis=0) / np.diff(result.t)[:, None]
        assert np.max(np.abs(rates)) <= accel * (1 + 1e-6)


@pytest.mark.parametrize(
    "geometry, direction, distance",
    [(OMNI3, 0.0, 3.0), (OMNI3, 0.0, 0.5), (OMNI4, math.pi / 4, 3.0)],
    ids=["omni3-trapezoid", "omni3-triangle", "omni4-trapezoid"],
)
def test_translation_along_fastest_direction_closed_form(geometry: VehicleGeometry, direction, distance) -> None:
    """Along a fastest direction (omni3: wheel 1's axle; omni4: a diagonal) the translation's speed is V = v_fast and
    its acceleration A = a_max v_fast / u_max (the rims scale with it). Nothing is faster: the rim speeds start and
    end at rest, so |u_i(t)| ≤ u_max s(t), s = min(1, a t / u_max, a (T - t) / u_max), and by the LP-duality bound of
    the kinematic problem (Φ = e·p + ∫ μ(θ) dθ, homogeneous in the twist) |Δp| ≤ v_fast ∫ s dt, which is the
    triangle or trapezoid."""
    speed = top_speeds(geometry, U_MAX)["v_fast"]
    goal = [distance * math.cos(direction), distance * math.sin(direction), 0.0]
    result = time_optimal(OptimalProblem.of(geometry, [0, 0, 0], goal, U_MAX, accel_max=A_MAX), **SMALL)
    assert result.success and result.converged
    accel = A_MAX * speed / U_MAX
    assert (distance < speed**2 / accel) == (distance == 0.5)  # one triangle, two trapezoids
    assert on_mesh(result, rest_to_rest(distance, speed, accel), accel, min(speed, math.sqrt(accel * distance)))
    check_nodes(result, A_MAX)


def test_spin_closed_forms() -> None:
    """Σ_i u_i = n d ω for evenly spaced wheels, so |ω| ≤ u_max / d and |ω̇| ≤ a_max / d (rim accelerations), or
    |ω̇| ≤ n d F / I' (torques: Σ_i f_i d = I' ω̇); the spin attains both, rest to rest and (torques) to the
    tolerance ρ_θ at |ω| ≤ 2√(α ρ_θ) (a translation cannot help a rotation)."""
    _, inertia = primed(OMNI3)
    alpha = 3 * OMNI3.d * DYN.rim_force / inertia
    omega = U_MAX / OMNI3.d
    turn = [0.0, 0.0, 1.2]
    box = time_optimal(OptimalProblem.of(OMNI3, [0, 0, 0], turn, U_MAX, accel_max=A_MAX), **SMALL)
    assert on_mesh(box, rest_to_rest(1.2, omega, A_MAX / OMNI3.d), A_MAX / OMNI3.d, omega)
    rigid = time_optimal(OptimalProblem.of(OMNI3, [0, 0, 0], turn, U_MAX, dynamics=DYN), **SMALL)
    assert on_mesh(rigid, rest_to_rest(1.2, omega, alpha), alpha, omega)
    relaxed = OptimalProblem.of(OMNI3, [0, 0, 0], turn, U_MAX, dynamics=DYN, goal_tolerance=(0.02, 0.02))
    assert relaxed.terminal_speeds()[1] == pytest.approx(2.0 * math.sqrt(alpha * 0.02), rel=1e-12)
    tol = time_optimal(relaxed, **SMALL)
    assert on_mesh(tol, to_tolerance(1.2, omega, alpha, 0.02), alpha, omega)
    for result in (box, rigid, tol):
        assert result.success and result.converged
        assert np.max(np.abs(result.q[:, :2])) < 1e-6  # a spin about the centre


def test_large_accel_tends_to_kinematic() -> None:
    """Paper 1. The kinematic plan is K = 3 constant twists (spin, arc, spin); followed on the same path with a speed
    factor λ(t) ∈ [0, 1], |λ̇| ≤ a_max / u_max, each costs at most u_max / a_max more, so T* ≤ T*_a ≤ T* + 3 u_max /
    a_max; and T*_a falls as a_max grows (a larger bound relaxes the problem)."""
    kinematic = solved()
    assert [s.kind for s in kinematic.segments] == ["spin", "arc", "spin"]
    slow, fast = solved(accel_max=20.0), solved(accel_max=60.0)
    for a, result in ((20.0, slow), (60.0, fast)):
        assert result.success and result.converged
        assert kinematic.time * (1 - 1e-6) <= result.time <= kinematic.time + 3 * U_MAX / a
        check_nodes(result, a)
    assert fast.time < slow.time


def test_bounded_plan_replayed_independently() -> None:
    """Paper 1 at a_max = 2.467 m/s² (omni3's translation limit): both bounds hold at every node; the rim speeds,
    linear between the nodes, integrated by solve_ivp through q̇ = J(θ) u end at the goal; T*_a ≥ T*."""
    result = solved(accel_max=2.467)
    assert result.success and result.converged
    check_nodes(result, 2.467)
    assert result.time > solved().time + U_MAX / 2.467  # at least the ramps at both ends (the triangle's half)

    def rate(t, q):
        k = min(int(t / result.t[1]), result.n_intervals - 1)
        w = (t - result.t[k]) / (result.t[k + 1] - result.t[k])
        return jacobian(OMNI3, float(q[2])) @ ((1 - w) * result.u[k] + w * result.u[k + 1])

    mids = result.t[:-1] + 0.5 * result.t[1]
    ivp = solve_ivp(rate, (0.0, result.time), START1, rtol=1e-11, atol=1e-12, max_step=result.t[1], t_eval=mids)
    end = solve_ivp(rate, (0.0, result.time), START1, rtol=1e-11, atol=1e-12, max_step=result.t[1]).y[:, -1]
    assert np.max(np.abs(end - GOAL1)) < 1e-5
    q, u = result.sample(mids)  # between the nodes: the poses a tracking loop would be given
    assert np.max(np.abs(q - ivp.y.T)) < 1e-5
    assert np.allclose(u, 0.5 * (result.u[:-1] + result.u[1:]), rtol=0, atol=1e-12)


def test_rigid_dynamics_bounds_and_replay() -> None:
    """Paper 1 with the torque-limited rigid body. Lower bound: along the start-goal direction |p̈| ≤ A (the peak of
    any forces) and |ṗ| ≤ v_any, so T ≥ rest_to_rest(|Δp|, v_any, A). Upper bound: a pure translation in the body
    direction of Δp (top speed s(φ), top acceleration A(φ) by linear programs), then a spin, is feasible. The forces
    stay in the box; driven through the world-frame law M q̈ = W(θ)ᵀ f by solve_ivp they end at rest at the goal."""
    result = solved(dynamics=DYN)
    assert result.success and result.converged
    peak, _ = DYN.peak_accelerations(OMNI3)
    distance, turn = math.hypot(*START1[:2]), START1[2]
    lower = rest_to_rest(distance, top_speeds(OMNI3, U_MAX)["v_any"], peak)
    phi = math.atan2(-START1[1], -START1[0]) - START1[2]
    upper = rest_to_rest(distance, translation_speed(OMNI3, U_MAX, phi), DYN.translation_acceleration(OMNI3, phi))
    upper += rest_to_rest(turn, U_MAX / OMNI3.d, DYN.spin_acceleration(OMNI3))
    assert lower < result.time < upper
    check_nodes(result)
    assert np.max(np.abs(result.forces)) <= DYN.rim_force * (1 + 1e-7)
    m = DYN.mass_matrix(OMNI3)

    def rate(t, x):
        k = min(int(t / result.t[1]), result.n_intervals - 1)
        return np.r_[x[3:], np.linalg.solve(m, wheel_matrix(OMNI3, float(x[2])).T @ result.forces[k])]

    span = (0.0, result.time)
    end = solve_ivp(rate, span, np.r_[START1, 0, 0, 0], rtol=1e-11, atol=1e-12, max_step=result.t[1]).y[:, -1]
    assert np.max(np.abs(end - np.r_[GOAL1, 0, 0, 0])) < 1e-5


def test_tolerance_relaxes_the_rest_to_rest_problem() -> None:
    """Ending within (ρ, ρ_θ) at a speed that can stop inside relaxes "at rest at the goal" (T falls), and the 1D
    bound of the start-goal direction with that end, |p̈| ≤ A and |ṗ| ≤ v_any, still holds below it."""
    rigid, relaxed = solved(dynamics=DYN), solved(dynamics=DYN, goal_tolerance=(0.02, 0.02))
    assert relaxed.success and relaxed.converged
    peak, _ = DYN.peak_accelerations(OMNI3)
    distance = math.hypot(*START1[:2])
    assert to_tolerance(distance, top_speeds(OMNI3, U_MAX)["v_any"], peak, 0.02) < relaxed.time < rigid.time
    end = relaxed.q[-1] - np.array(GOAL1)
    assert math.hypot(end[0], end[1]) <= 0.02 + 1e-6 and abs(end[2]) <= 0.02 + 1e-6  # replayed: 1e-6 of the nodes
    v_end, w_end = OptimalProblem.of(
        OMNI3, START1, GOAL1, U_MAX, dynamics=DYN, goal_tolerance=(0.02, 0.02)
    ).terminal_speeds()
    last = relaxed.node_twist[-1]
    assert math.hypot(last[0], last[1]) <= v_end + 1e-6 and abs(last[2]) <= w_end + 1e-6


def test_failed_solve_returns_its_status() -> None:
    """Smoothing within a time below the optimum is infeasible: the mesh solve reports IPOPT's failure (success
    False, which the solver's assembly checks before using it) instead of raising."""
    from omnisim.core.optimal.inertial import inertial_on_mesh, solve_inertial_mesh
    from omnisim.core.optimal.warmstart import straight

    problem = OptimalProblem.of(OMNI3, [0, 0, 0], [0, 0, 1.2], U_MAX, accel_max=A_MAX)
    sol = solve_inertial_mesh(problem, inertial_on_mesh(problem, straight(problem), 20), smooth_within=1.0)
    assert not sol.success and sol.status != ""


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"accel_max": 0.0}, "accel_max"),
        ({"accel_max": float("nan")}, "accel_max"),
        ({"accel_max": 2.0, "dynamics": DYN}, "exclude"),
        ({"dynamics": DYN, "model": "paper"}, "rigid model"),
        ({"goal_tolerance": (0.02, 0.02)}, "needs dynamics"),
        ({"dynamics": DYN, "goal_tolerance": (0.02, -1.0)}, "heading"),
        ({"dynamics": 3.0}, "RigidDynamics"),
    ],
)
def test_problem_validation(kwargs: dict, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        OptimalProblem.of(OMNI3, START1, GOAL1, U_MAX, **kwargs)


def test_command_accel_json(tmp_path: Path, capsys) -> None:
    """``omnisim optimal --accel A --json``: T*_a, the bound in the document, a plan at rest at both ends whose rim
    accelerations keep within A."""
    from omnisim.cli import main

    scenario = str(PAPER / "1-small-displacement.yaml")
    assert main(["optimal", scenario, "--accel", "2.467", "--json", "--out", str(tmp_path), "--no-twin"]) == 0
    doc = json.loads(capsys.readouterr().out)[0]
    assert doc["accel_max"] == 2.467 and doc["time"] > doc["lower_bound"] and "upper_bound" not in doc
    plan = json.loads((tmp_path / "paper-1-small-displacement" / "optimal.json").read_text())
    u, acc = np.array(plan["u"]), np.array(plan["accelerations"])
    assert np.max(np.abs(u[[0, -1]])) < 1e-7 and np.max(np.abs(acc)) <= 2.467 * (1 + 1e-6)


@pytest.mark.parametrize(
    "args, match",
    [
        (["--accel", "0"], "--accel"),
        (["--accel", "-1"], "--accel"),
        (["--accel", "nan"], "--accel"),
        (["--accel", "inf"], "--accel"),
        (["--accel", "2", "--dynamics"], "--dynamics"),
        (["--to-tolerance"], "--to-tolerance"),
    ],
)
def test_command_bad_inertia_flags_exit_2(tmp_path: Path, capsys, args: list[str], match: str) -> None:
    from omnisim.cli import main

    out = tmp_path / "out"
    assert main(["optimal", str(PAPER / "1-small-displacement.yaml"), *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1
    if args[0] == "--accel":
        assert args[1] in err or str(float(args[1])) in err
    assert not out.exists()
