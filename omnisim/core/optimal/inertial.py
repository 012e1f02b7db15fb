"""T* with inertia on one mesh: the velocity is a state, the collocation's controls are its rates.

With ``accel_max`` or ``dynamics`` (see :mod:`~omnisim.core.optimal.problem`) the state is x = (q, s): the pose
and a velocity s, the body twist ξ (``rigid``; u = W(0) ξ) or the rim speeds u (``paper``; ξ = K(0) u). The
controls are held constant on each of the N intervals:

- ``accel_max``: the rate ṡ itself, so the rim speeds are piecewise linear and continuous, their accelerations
  piecewise constant, and both bounds, ``|u_i| ≤ u_max`` at the nodes and ``|du_i/dt| ≤ a_max`` per interval, hold
  exactly at every instant (a linear function peaks at an end). This makes s a state rather than u a
  piecewise-linear control with the same effect, so that one collocation serves both limits;
- ``dynamics``: the rim forces f, ``ξ̇ = M⁻¹ Wᵀ f + (ω v_y, -ω v_x, 0)``, ``|f_i| ≤ F`` exactly, the rim speeds
  bounded at the nodes and interval midpoints (between them they are not linear, but nearly).

x(0) = (q0, 0); x(T) = (q_f, 0), or with ``goal_tolerance`` the relaxed end. Hermite-Simpson as in
:mod:`~omnisim.core.optimal.collocation`, on all six (or 3 + n) states; obstacles alike, at the nodes and midpoints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omnisim.core.optimal.collocation import SUCCESS, add_obstacles, casadi_module
from omnisim.core.optimal.problem import OptimalProblem
from omnisim.core.optimal.warmstart import WarmStart, _body_steps


@dataclass(frozen=True)
class InertialGuess:
    """A starting point on an N-interval mesh: poses at the nodes (N + 1, 3) and midpoints (N, 3), the velocity
    state there (N + 1, k) and (N, k) (k = 3 twists, or n rim speeds in the paper model), the controls (N, c) (the
    velocity's rate, or n rim forces [N]) and the time T [s]."""

    nodes: np.ndarray
    midpoints: np.ndarray
    speeds: np.ndarray
    mid_speeds: np.ndarray
    controls: np.ndarray
    time: float

    @property
    def n_intervals(self) -> int:
        """N."""
        return int(self.controls.shape[0])


@dataclass(frozen=True)
class InertialSolution(InertialGuess):
    """What IPOPT returned on one mesh: the fields of :class:`InertialGuess`, its ``status`` and ``iterations``."""

    status: str = ""
    iterations: int = 0

    @property
    def success(self) -> bool:
        """Whether IPOPT reports a (locally) optimal solution."""
        return self.status in SUCCESS

    def as_guess(self) -> InertialGuess:
        """This solution as the starting point of another solve."""
        return InertialGuess(self.nodes, self.midpoints, self.speeds, self.mid_speeds, self.controls, self.time)


def speed_maps(problem: OptimalProblem) -> tuple[np.ndarray, np.ndarray]:
    """(L, Q): the twist ξ = L s and the rim speeds u = Q s of the velocity state s."""
    g = problem.geometry
    if problem.model == "paper":
        return g.body_jacobian, np.eye(g.n_wheels)
    return np.eye(3), g.wheel_matrix_body()


def control_bound(problem: OptimalProblem) -> float:
    """The bound on the controls' effect: a_max [m/s²] on the rim accelerations, or F [N] on the rim forces."""
    return problem.dynamics.rim_force if problem.dynamics is not None else float(problem.accel_max)  # type: ignore[arg-type]


def velocity_rate(problem: OptimalProblem, speeds: np.ndarray, controls: np.ndarray) -> np.ndarray:
    """ṡ (..., k) for velocity states (..., k) and controls (..., c) (numpy)."""
    if problem.dynamics is None:
        return np.asarray(controls, dtype=float)
    return problem.dynamics.body_acceleration(problem.geometry, speeds, controls)


def solve_inertial_mesh(
    problem: OptimalProblem,
    guess: InertialGuess,
    max_iter: int = 3000,
    tol: float = 1e-8,
    smooth_within: float | None = None,
) -> InertialSolution:
    """Minimise T on the mesh of ``guess`` from ``guess``; with ``smooth_within`` = T_max [s] instead the total
    variation of the controls (over their bound) subject to T ≤ T_max, as in
    :func:`~omnisim.core.optimal.collocation.solve_mesh`."""
    ca = casadi_module()
    n = guess.n_intervals
    geometry = problem.geometry
    lmap, qmap = speed_maps(problem)
    k = lmap.shape[1]
    dyn = problem.dynamics
    opti = ca.Opti()
    x = opti.variable(3 + k, n + 1)
    xm = opti.variable(3 + k, n)
    controls = opti.variable(geometry.n_wheels if dyn is not None else k, n)
    t_final = opti.variable()
    h = t_final / n
    lm, qm = ca.DM(lmap), ca.DM(qmap)
    if dyn is not None:
        gain = ca.DM(np.linalg.solve(dyn.mass_matrix(geometry), geometry.wheel_matrix_body().T))

    def f(state, u):
        xi = lm @ state[3:, :]
        c, s = ca.cos(state[2, :]), ca.sin(state[2, :])
        pose = ca.vertcat(c * xi[0, :] - s * xi[1, :], s * xi[0, :] + c * xi[1, :], xi[2, :])
        if dyn is None:
            return ca.vertcat(pose, u)
        turn = ca.vertcat(xi[2, :] * xi[1, :], -xi[2, :] * xi[0, :], ca.DM.zeros(1, state.shape[1]))
        return ca.vertcat(pose, gain @ u + turn)

    f0, f1, fm = f(x[:, :-1], controls), f(x[:, 1:], controls), f(xm, controls)
    opti.subject_to(xm == 0.5 * (x[:, :-1] + x[:, 1:]) + h / 8.0 * (f0 - f1))
    opti.subject_to(x[:, 1:] == x[:, :-1] + h / 6.0 * (f0 + 4.0 * fm + f1))
    opti.subject_to(x[:, 0] == ca.DM([*problem.start, *([0.0] * k)]))
    if problem.goal_tolerance is None:
        opti.subject_to(x[:, -1] == ca.DM([*problem.goal, *([0.0] * k)]))
    else:
        rho, rho_theta = problem.goal_tolerance
        v_end, w_end = problem.terminal_speeds()
        end_xi = lm @ x[3:, -1]
        opti.subject_to(ca.sumsqr(x[:2, -1] - ca.DM(problem.goal[:2])) <= rho**2)
        opti.subject_to(opti.bounded(-rho_theta, x[2, -1] - problem.goal[2], rho_theta))
        opti.subject_to(ca.sumsqr(end_xi[:2]) <= v_end**2)
        opti.subject_to(opti.bounded(-w_end, end_xi[2], w_end))
    opti.subject_to(opti.bounded(-problem.u_max, qm @ x[3:, :], problem.u_max))
    bound = control_bound(problem)
    if dyn is None:
        opti.subject_to(opti.bounded(-bound, qm @ controls, bound))
    else:
        opti.subject_to(opti.bounded(-problem.u_max, qm @ xm[3:, :], problem.u_max))
        opti.subject_to(opti.bounded(-bound, controls, bound))
    opti.subject_to(opti.bounded(1e-3 * guess.time, t_final, 50.0 * guess.time))
    add_obstacles(opti, problem, ca.horzcat(x[:3, :], xm[:3, :]), np.concatenate([guess.nodes, guess.midpoints]).T)

    if smooth_within is None:
        opti.minimize(t_final)
    else:
        opti.subject_to(t_final <= smooth_within)
        jumps = opti.variable(controls.shape[0], n - 1)
        step = controls[:, 1:] - controls[:, :-1]
        opti.subject_to(ca.vec(jumps - step) >= 0)
        opti.subject_to(ca.vec(jumps + step) >= 0)
        opti.minimize(ca.sum1(ca.sum2(jumps)) / bound)
        opti.set_initial(jumps, np.abs(np.diff(guess.controls.T, axis=1)))
    opti.set_initial(x, np.hstack([guess.nodes, guess.speeds]).T)
    opti.set_initial(xm, np.hstack([guess.midpoints, guess.mid_speeds]).T)
    opti.set_initial(controls, guess.controls.T)
    opti.set_initial(t_final, guess.time)
    opti.solver(
        "ipopt",
        {"print_time": False, "error_on_fail": False},
        {"print_level": 0, "sb": "yes", "max_iter": int(max_iter), "tol": float(tol)},
    )
    try:
        value = opti.solve_limited().value
    except RuntimeError:  # IPOPT failed (e.g. an infeasible smoothing): its last iterate, and the status says so
        value = opti.debug.value
    stats = opti.stats()
    time = float(value(t_final))
    xs = np.asarray(value(x), dtype=float).reshape(3 + k, n + 1).T
    xms = np.asarray(value(xm), dtype=float).reshape(3 + k, n).T
    return InertialSolution(
        nodes=xs[:, :3].copy(),
        midpoints=xms[:, :3].copy(),
        speeds=xs[:, 3:].copy(),
        mid_speeds=xms[:, 3:].copy(),
        controls=np.asarray(value(controls), dtype=float).reshape(controls.shape[0], n).T.copy(),
        time=time if math.isfinite(time) else math.nan,
        status=str(stats.get("return_status", "unknown")),
        iterations=int(stats.get("iter_count", 0)),
    )


def _smoothstep(s: np.ndarray) -> np.ndarray:
    """3s² - 2s³: from 0 to 1 with zero slope at both ends (a motion that starts and ends at rest)."""
    return s * s * (3.0 - 2.0 * s)


def inertial_on_mesh(problem: OptimalProblem, warm: WarmStart, n: int) -> InertialGuess:
    """The warm start's path on an N-interval mesh, retimed to start and end at rest: the path parameter follows
    a smoothstep over T = warm.time + 2 u_max / a [s] (a: a_max, or the translation's rim acceleration), the
    velocities and controls from finite differences (the dynamics' forces by least squares, clipped to F)."""
    lmap, qmap = speed_maps(problem)
    if problem.dynamics is not None:
        a = problem.dynamics.translation_rim_acceleration(problem.geometry, 0.0)
    else:
        a = float(problem.accel_max)  # type: ignore[arg-type]
    time = warm.time + 2.0 * problem.u_max / a
    h = time / n
    t = np.linspace(0.0, 1.0, warm.q.shape[0])
    fine_s = np.linspace(0.0, 1.0, 2 * n + 1)
    fine = np.stack([np.interp(_smoothstep(fine_s), t, warm.q[:, i]) for i in range(3)], axis=1)
    fine[0], fine[-1] = problem.q0, problem.qf
    steps = _body_steps(fine) / (0.5 * h)  # body twists between fine samples
    twists = np.vstack([np.zeros(3), 0.5 * (steps[:-1] + steps[1:]), np.zeros(3)])  # at the fine samples
    speeds_fine = np.linalg.lstsq(lmap, twists.T, rcond=None)[0].T
    speeds, mid_speeds = speeds_fine[0::2], speeds_fine[1::2]
    peak = float(np.max(np.abs(speeds_fine @ qmap.T))) / problem.u_max
    if peak > 1.0:
        speeds, mid_speeds = speeds / peak, mid_speeds / peak
    rate = np.diff(speeds, axis=0) / h
    if problem.dynamics is None:
        controls = rate
    else:
        dyn = problem.dynamics
        m = dyn.mass_matrix(problem.geometry)
        turn = dyn.body_acceleration(problem.geometry, mid_speeds, np.zeros((n, problem.geometry.n_wheels)))
        need = (rate - turn) @ m.T
        forces = np.linalg.lstsq(problem.geometry.wheel_matrix_body().T, need.T, rcond=None)[0].T
        controls = np.clip(forces, -dyn.rim_force, dyn.rim_force)
    return InertialGuess(fine[0::2].copy(), fine[1::2].copy(), speeds, mid_speeds, controls, time)


def inertial_doubled(solution: InertialSolution) -> InertialGuess:
    """A solution on N intervals as a guess on 2N: the midpoints become nodes, new midpoints halfway, every
    interval's control kept on both halves."""
    n = solution.n_intervals
    nodes = np.empty((2 * n + 1, 3))
    nodes[0::2], nodes[1::2] = solution.nodes, solution.midpoints
    speeds = np.empty((2 * n + 1, solution.speeds.shape[1]))
    speeds[0::2], speeds[1::2] = solution.speeds, solution.mid_speeds
    return InertialGuess(
        nodes,
        0.5 * (nodes[:-1] + nodes[1:]),
        speeds,
        0.5 * (speeds[:-1] + speeds[1:]),
        np.repeat(solution.controls, 2, axis=0),
        solution.time,
    )
