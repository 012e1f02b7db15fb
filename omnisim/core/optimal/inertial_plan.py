"""An inertial plan driven open loop: its controls integrated from the start by RK4, independently of the
collocation's formulas, give the poses and rim speeds the result reports (and the end error it reports).

The state is x = (q, s) (see :mod:`~omnisim.core.optimal.inertial`); a plan is N intervals of length h [s], each
with its control held constant.
"""

from __future__ import annotations

import numpy as np

from omnisim.core.optimal.inertial import InertialSolution, speed_maps, velocity_rate
from omnisim.core.optimal.problem import OptimalProblem

SUBSTEPS = 8
"""RK4 steps per interval (per half interval for the midpoints): an error near 1e-10 m on the paper's plans."""


def state_rate(problem: OptimalProblem, x: np.ndarray, controls: np.ndarray) -> np.ndarray:
    """ẋ (M, 3 + k) for states x (M, 3 + k) and controls (M, c)."""
    lmap, _ = speed_maps(problem)
    xi = x[:, 3:] @ lmap.T
    c, s = np.cos(x[:, 2]), np.sin(x[:, 2])
    pose = np.stack([c * xi[:, 0] - s * xi[:, 1], s * xi[:, 0] + c * xi[:, 1], xi[:, 2]], axis=1)
    return np.hstack([pose, velocity_rate(problem, x[:, 3:], controls)])


def advance(problem: OptimalProblem, x: np.ndarray, controls: np.ndarray, dt: float, steps: int) -> list[np.ndarray]:
    """The states (M, 3 + k) after 0, dt / steps, ..., dt [s] from x under constant controls (RK4)."""
    out = [x]
    step = dt / steps
    for _ in range(steps):
        k1 = state_rate(problem, x, controls)
        k2 = state_rate(problem, x + 0.5 * step * k1, controls)
        k3 = state_rate(problem, x + 0.5 * step * k2, controls)
        k4 = state_rate(problem, x + step * k3, controls)
        x = x + step / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        out.append(x)
    return out


def replay(problem: OptimalProblem, controls: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """The states at the N + 1 nodes and the N midpoints of the plan driven from rest at the start."""
    lmap, _ = speed_maps(problem)
    n = controls.shape[0]
    x = np.concatenate([problem.q0, np.zeros(lmap.shape[1])])[None]
    nodes, mids = [x[0]], []
    for k in range(n):
        half = advance(problem, x, controls[k : k + 1], 0.5 * h, SUBSTEPS)[-1]
        mids.append(half[0])
        x = advance(problem, half, controls[k : k + 1], 0.5 * h, SUBSTEPS)[-1]
        nodes.append(x[0])
    return np.array(nodes), np.array(mids)


def dense_poses(problem: OptimalProblem, sol: InertialSolution, per: int) -> np.ndarray:
    """Poses ((N per + 1), 3) along a solution, ``per`` per interval, each interval integrated from its own node."""
    h = sol.time / sol.n_intervals
    x = np.hstack([sol.nodes[:-1], sol.speeds[:-1]])
    states = advance(problem, x, sol.controls, h, per)
    poses = np.stack([s[:, :3] for s in states[:-1]], axis=1).reshape(-1, 3)
    return np.vstack([poses, sol.nodes[-1:]])


def sample_linear(
    nodes: np.ndarray, node_twist: np.ndarray, h: float, times: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Poses (M, 3) at ``times`` [s] between nodes (N + 1, 3) whose body twist varies linearly from node to node
    (N + 1, 3), by midpoint steps of constant twist (8 per interval at most); the index of the active interval
    (M,) (-1 before 0 and after the end, where the start and the end are held)."""
    from omnisim.core.optimal.motion import advance as arc

    times = np.asarray(times, dtype=float)
    n = nodes.shape[0] - 1
    k = np.floor(times / h).astype(np.int64)
    inside = (times >= 0.0) & (k < n)
    kk = np.clip(k, 0, n - 1)
    tau = np.where(inside, times - kk * h, 0.0)
    q = nodes[kk].copy()
    sub = 8
    for j in range(sub):
        a, b = tau * j / sub, tau * (j + 1) / sub
        w = ((a + b) / 2.0 / h)[:, None]
        twist = (1.0 - w) * node_twist[kk] + w * node_twist[kk + 1]
        q = arc(q, twist, b - a)
    q = np.where((times < 0.0)[:, None], nodes[0], q)
    q = np.where((k >= n)[:, None] & (times >= 0.0)[:, None], nodes[-1], q)
    return q, np.where(inside, kk, -1)
