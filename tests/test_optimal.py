"""T* by direct collocation against oracles that do not use the solver (skipped without casadi).

Independent checks, each stated where it is used:
- closed forms: a pure spin, T* = |Δθ| d / u_max, and a translation along the fastest direction,
  T* = distance / v_fast, with v_fast found from the wheel matrix by brute force over directions;
- bounds any motion obeys (lower) or that a feasible motion gives (upper), computed with scipy's linprog;
- the plan integrated by scipy's solve_ivp (not the solver's own formulas) reaches the goal; |u_i| ≤ u_max;
- a finer mesh solved from scratch agrees within the refinement tolerance;
- the kinematic twin is a feasible motion, so T* cannot exceed its time to the goal (plus what is left there).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import linprog

pytest.importorskip("casadi")

from omnisim.core.kinematics import jacobian
from omnisim.core.metrics import Tolerance, time_to_goal
from omnisim.core.obstacles import Circle, CircleField
from omnisim.core.optimal import OptimalProblem, from_trace, time_optimal
from omnisim.core.optimal.collocation import solve_mesh
from omnisim.core.optimal.solve import CLEARANCE_SLACK
from omnisim.core.optimal.warmstart import on_mesh, straight
from omnisim.core.vehicle import VehicleGeometry

PAPER = Path(__file__).resolve().parents[1] / "scenarios" / "paper"
U_MAX = 1.5
OMNI3 = VehicleGeometry.regular(3)
OMNI4 = VehicleGeometry.regular(4)
FAST = {"bulges": (), "n_start": 40}  # the tests keep to few starts and a small first mesh


def translation_speed(geometry: VehicleGeometry, phi: np.ndarray) -> np.ndarray:
    """Top speed of a pure translation (ω = 0) in body direction φ [rad]: every rim speed u_i = W_i·(v, 0) is at
    most u_max, so s(φ) = u_max / max_i |W_i·(cos φ, sin φ, 0)|."""
    w = geometry.wheel_matrix_body()[:, :2]
    return U_MAX / np.max(np.abs(np.stack([np.cos(phi), np.sin(phi)], axis=-1) @ w.T), axis=-1)


@functools.cache
def v_fast(geometry: VehicleGeometry) -> tuple[float, float]:
    """(v_fast [m/s], its body direction [rad]) by brute force over 72 000 directions."""
    phi = np.linspace(0.0, 2.0 * math.pi, 72_000, endpoint=False)
    s = translation_speed(geometry, phi)
    k = int(np.argmax(s))
    return float(s[k]), float(phi[k])


@functools.cache
def v_any(geometry: VehicleGeometry) -> float:
    """The top translational speed with any ω: max of d·v over the twist polytope |W(0) ξ| ≤ u_max, by linprog,
    over 720 directions d (the polytope's support function, a bound for |ṗ| up to cos(π/720))."""
    w = geometry.wheel_matrix_body()
    a_ub, b_ub = np.vstack([w, -w]), np.full(2 * geometry.n_wheels, U_MAX)
    best = 0.0
    for phi in np.linspace(0.0, 2.0 * math.pi, 720, endpoint=False):
        res = linprog([-math.cos(phi), -math.sin(phi), 0.0], A_ub=a_ub, b_ub=b_ub, bounds=[(None, None)] * 3)
        best = max(best, -res.fun)
    return best / math.cos(math.pi / 720)


def integrate_plan(geometry: VehicleGeometry, result, q0) -> np.ndarray:
    """The end pose of q̇ = J(θ) u with the plan's rim speeds held on each interval, by solve_ivp (RK45)."""
    q = np.asarray(q0, dtype=float)
    for k in range(result.n_intervals):
        u = result.u[k]
        sol = solve_ivp(
            lambda _t, x, u=u: jacobian(geometry, float(x[2])) @ u,
            (result.t[k], result.t[k + 1]),
            q,
            rtol=1e-11,
            atol=1e-12,
        )
        q = sol.y[:, -1]
    return q


def test_fastest_translation_closed_forms() -> None:
    """The brute-force v_fast matches the closed forms: 3 wheels 2 u_max/√3 along an axle, 4 wheels √2 u_max on a
    diagonal (the derivation the translation tests rely on)."""
    s3, phi3 = v_fast(OMNI3)
    assert s3 == pytest.approx(2.0 * U_MAX / math.sqrt(3.0), rel=1e-8)
    assert min(abs(math.sin(phi3 - a)) for a in OMNI3.mounting_angles) < 1e-4  # parallel to an axle
    s4, phi4 = v_fast(OMNI4)
    assert s4 == pytest.approx(math.sqrt(2.0) * U_MAX, rel=1e-8)
    assert abs(math.cos(2.0 * phi4)) < 1e-4  # a diagonal


@pytest.mark.parametrize("geometry", [OMNI3, OMNI4], ids=["omni3", "omni4"])
def test_pure_spin_closed_form(geometry: VehicleGeometry) -> None:
    """Σ_i u_i = n d θ̇ for evenly spaced wheels, so |θ̇| ≤ u_max / d for every motion; the spin about the centre
    attains it: T* = |Δθ| d / u_max."""
    result = time_optimal(OptimalProblem.of(geometry, [0, 0, 0], [0, 0, 1.2], U_MAX), **FAST)
    assert result.success and result.converged
    assert result.time == pytest.approx(1.2 * geometry.d / U_MAX, rel=1e-5)
    assert [s.kind for s in result.segments] == ["spin"]


@pytest.mark.parametrize("geometry", [OMNI3, OMNI4], ids=["omni3", "omni4"])
def test_translation_along_fastest_direction_closed_form(geometry: VehicleGeometry) -> None:
    """T* = distance / v_fast for Δθ = 0 along the fastest direction. Lower bound: with Φ = e·p + ∫ μ(θ) dθ,
    Φ̇ = d·v + μ ω (d = R(θ)ᵀ e) and by LP duality min_μ max_ξ (d·v + μ ω) = max_{ξ, ω=0} d·v ≤ v_fast, so
    |Δp| = ΔΦ ≤ T v_fast; the straight translation attains it."""
    speed, phi = v_fast(geometry)
    goal = [3.0 * math.cos(phi), 3.0 * math.sin(phi), 0.0]
    result = time_optimal(OptimalProblem.of(geometry, [0, 0, 0], goal, U_MAX), **FAST)
    assert result.success and result.converged
    assert result.time == pytest.approx(3.0 / speed, rel=1e-5)
    kinds = {s.kind for s in result.segments}
    assert kinds == ({"axle-translation"} if geometry.n_wheels == 3 else {"translation"})


TASKS = [  # four free-space tasks of our own (the paper's are below)
    (OMNI3, [0.0, 0.0, 0.0], [0.0, 3.0, 0.0]),  # across the axles: faster with a turn than translating
    (OMNI3, [2.0, -1.0, 1.0], [0.0, 0.0, -0.5]),
    (OMNI4, [0.0, 0.0, 0.0], [4.0, 0.0, 0.0]),  # along a wheel's axle, the slow direction of omni4
    (OMNI4, [-3.0, 2.0, 2.0], [0.0, 0.0, 0.0]),
]


@pytest.mark.parametrize("geometry, start, goal", TASKS, ids=["omni3-across", "omni3-turn", "omni4-axle", "omni4-far"])
def test_free_tasks_within_bounds_and_feasible(geometry: VehicleGeometry, start, goal) -> None:
    """Lower bound: T* ≥ max(|Δθ| d / u_max, |Δp| / v_any) (no motion turns or moves faster). Upper bound: a
    translation at its top speed s(φ) then a spin is feasible. The plan respects |u_i| ≤ u_max and, integrated
    independently, ends at the goal."""
    problem = OptimalProblem.of(geometry, start, goal, U_MAX)
    result = time_optimal(problem, **FAST)
    assert result.success and result.converged
    dp = np.subtract(goal[:2], start[:2])
    dtheta = abs(goal[2] - start[2])
    lower = max(dtheta * geometry.d / U_MAX, float(np.linalg.norm(dp)) / v_any(geometry))
    body = math.atan2(dp[1], dp[0]) - start[2]
    upper = float(np.linalg.norm(dp)) / float(translation_speed(geometry, np.array(body))) + dtheta * geometry.d / U_MAX
    assert lower * (1 - 1e-6) <= result.time <= upper * (1 + 1e-6)
    assert np.max(np.abs(result.u)) <= U_MAX * (1 + 1e-7)
    end = integrate_plan(geometry, result, start)
    assert np.max(np.abs(end - goal)) < 1e-5


def test_finer_mesh_from_scratch_agrees() -> None:
    """Paper 1's task solved afresh on twice the final mesh (a cold start, no refinement) gives the same T*
    within the refinement tolerance."""
    problem = OptimalProblem.of(OMNI3, [1.0, 1.0, 0.5], [0.0, 0.0, 0.0], U_MAX)
    result = time_optimal(problem, **FAST)
    finer = solve_mesh(problem, on_mesh(problem, straight(problem, 0.5), 2 * result.n_intervals))
    assert finer.success
    assert abs(finer.time - result.time) <= result.tolerance * finer.time


PAPER_CASES = {  # name: (model, gains); paper 3 in the twin's own model, with gains that make its twin fast
    "1-small-displacement": ("rigid", None),
    "2-large-displacement": ("rigid", None),
    "3-four-wheels": ("paper", [30.0, 30.0, 100.0]),
}


@pytest.fixture(scope="module")
def paper_runs():
    from omnisim.runs.loading import load_scenario
    from omnisim.runs.twin_run import run_twin

    out = {}
    for name, (model, gains) in PAPER_CASES.items():
        sc = load_scenario(PAPER / f"{name}.yaml")
        if gains is not None:
            sc = sc.override(controller={"gains": gains})
        problem = OptimalProblem.of(sc.geometry, sc.start, sc.goal, sc.spec.controller.u_max, model=model)
        trace = run_twin(sc)
        reached = time_to_goal(trace, Tolerance(sc.spec.tolerance.position, sc.spec.tolerance.heading))
        result = time_optimal(problem, [from_trace(trace, problem, reached)], **FAST)
        out[name] = (sc, trace, reached, result)
    return out


@pytest.mark.parametrize("name", list(PAPER_CASES))
def test_papers_not_slower_than_twin(paper_runs, name: str) -> None:
    """The twin is a motion of the model it integrates (q̇ = J u, for four wheels the paper's q̇ = K u with
    |u_i| ≤ u_max). It reaches the tolerance at t_g; from its pose there, a translation at ≥ u_max (the slowest
    direction) and a spin at u_max / d finish the task, so T* ≤ t_g + |e_p| / u_max + |e_θ| d / u_max."""
    sc, trace, reached, result = paper_runs[name]
    assert result.success and result.converged
    k = int(np.searchsorted(trace.t, reached))
    e = trace.q[k] - sc.goal
    u_max = sc.spec.controller.u_max
    rest = math.hypot(e[0], e[1]) / u_max + abs(e[2]) * sc.geometry.d / u_max
    assert result.time <= trace.t[k] + rest
    assert np.max(np.abs(result.u)) <= u_max * (1 + 1e-7)
    if sc.geometry.n_wheels == 3:  # Balkcom et al.: spins, arcs, axle translations, at most 18 switches
        assert result.balkcom


def test_rigid_wheels_are_slower_than_the_papers_model(paper_runs) -> None:
    """Rim speeds of a rigid motion (u = W ξ) are one choice of u in the paper's model (ξ = K u, K W = I), so its
    T* is at least the paper model's; on the square platform it is larger, and the fast twin beats it: the twin's
    K u has rim speeds W K u up to 1.5 u_max, which rolling wheels could not give."""
    sc, _, reached, paper = paper_runs["3-four-wheels"]
    rigid = time_optimal(OptimalProblem.of(sc.geometry, sc.start, sc.goal, sc.spec.controller.u_max), **FAST)
    assert rigid.success
    assert rigid.time > paper.time * (1 + rigid.tolerance)
    assert rigid.time > reached
    w = sc.geometry.wheel_matrix_body()
    assert np.max(np.abs(paper.twist @ w.T)) > 1.2 * sc.spec.controller.u_max  # the paper model's plan slips


def test_obstacle_classes_and_clearance() -> None:
    """One circle across the straight line: both sides are solved as separate classes, the best is no faster than
    free space, the constrained poses are clear (c^j ≥ 0), and so are the sides between them."""
    circle = Circle((3.0, 0.2), 0.5)
    problem = OptimalProblem.of(OMNI3, [0.0, 0.0, 0.0], [6.0, 0.0, 0.0], U_MAX, [circle])
    result = time_optimal(problem, **FAST)
    assert result.success
    assert {c.sides for c in result.classes} == {("left",), ("right",)}
    best = min(result.classes, key=lambda c: c.time)
    assert result.sides == best.sides
    assert best.time * (1 - 1e-7) <= result.time <= best.time * (1 + 1e-3)  # cleared between poses, smoothed
    free = 6.0 / v_fast(OMNI3)[0]  # the closed form of the translation along wheel 1's axle
    assert result.time > free
    nodes = CircleField(OMNI3, [circle]).evaluate_many(result.q)[0]
    assert np.min(nodes) >= -1e-6
    assert result.min_clearance is not None and result.min_clearance >= -CLEARANCE_SLACK  # raised where it cut in


def test_command_json_and_plan_file(tmp_path: Path, capsys) -> None:
    """``omnisim optimal --json``: one object per scenario with the contract keys; the plan saved beside the run
    starts at q0, ends at q_f and keeps |u_i| ≤ u_max."""
    import json

    from omnisim.cli import main

    assert main(["optimal", str(PAPER / "5-one-obstacle.yaml"), "--json", "--out", str(tmp_path)]) == 0
    docs = json.loads(capsys.readouterr().out)
    assert [d["scenario"] for d in docs] == ["paper-5-one-obstacle"]
    doc = docs[0]
    assert {"scenario", "time", "switches", "segments", "sides", "classes", "local_optimum"} <= doc.keys()
    assert doc["local_optimum"] is True and len(doc["sides"]) == 1 and len(doc["classes"]) == 2
    assert doc["twin_ratio"] == pytest.approx(doc["twin_time_to_goal"] / doc["time"])
    plan = json.loads((tmp_path / "paper-5-one-obstacle" / "optimal.json").read_text())
    assert plan["time"] == doc["time"] and plan["schema"] == 1
    q, u = np.array(plan["q"]), np.array(plan["u"])
    assert np.allclose(q[0], [5.0, 3.0, 3.0]) and np.allclose(q[-1], [0.0, 0.0, 0.0], atol=1e-6)
    assert np.max(np.abs(u)) <= 1.5 * (1 + 1e-7)


@pytest.mark.parametrize(
    "args, match",
    [
        (["missing.yaml"], "missing.yaml"),
        ([str(PAPER / "1-small-displacement.yaml"), "--tolerance", "0"], "--tolerance"),
        ([str(PAPER / "1-small-displacement.yaml")] * 2, "key 'name'"),
    ],
)
def test_command_bad_input_exits_2(tmp_path: Path, capsys, args: list[str], match: str) -> None:
    from omnisim.cli import main

    assert main(["optimal", *args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists()
