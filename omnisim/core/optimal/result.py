"""The result of a time-optimal solve: T*, the plan, its structure and the homotopy classes tried."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from omnisim.core.optimal.motion import sample
from omnisim.core.optimal.structure import Segment


@dataclass(frozen=True)
class ClassResult:
    """The best local optimum found in one homotopy class (one side per obstacle).

    Attributes:
        sides: per obstacle, "left" or "right" (see :func:`~omnisim.core.optimal.warmstart.obstacle_sides`).
        time: T on the finest mesh solved [s].
        n_intervals: that mesh's N.
        converged: whether the last refinement moved T by less than the tolerance.
        refined: whether the class was refined at all (classes far slower than the best keep the coarse mesh).
        status: IPOPT's status on the finest mesh.
        start: the warm start it came from.
        refinement: (N, T [s]) for every mesh solved.
    """

    sides: tuple[str, ...]
    time: float
    n_intervals: int
    converged: bool
    refined: bool
    status: str
    start: str
    refinement: tuple[tuple[int, float], ...]

    def to_dict(self) -> dict[str, object]:
        """JSON-ready."""
        return {
            "sides": list(self.sides),
            "time": self.time,
            "n_intervals": self.n_intervals,
            "converged": self.converged,
            "refined": self.refined,
            "status": self.status,
            "start": self.start,
            "refinement": [list(r) for r in self.refinement],
        }


@dataclass(frozen=True)
class OptimalResult:
    """The time-optimal plan, a LOCAL optimum of the collocation problem: the best over the warm starts and
    homotopy classes tried (``classes``); with obstacles other classes may be faster than those tried.

    Attributes:
        time: T* [s] of the plan: the best class on its finest mesh, solved again with the clearance raised by
            ``clearance_margin`` where its sides cut into a circle between the constrained poses, and smoothed
            within T (1 + 10⁻⁸).
        t: mesh node times (N + 1,) [s].
        q: poses at the nodes (N + 1, 3) [m, m, rad], from replaying the controls exactly from the start.
        u: rim speeds (N + 1, n) [m/s]; u[k] is held on [t[k], t[k+1]); u[N] = 0 (at rest at the goal).
        twist: body twists (N, 3) [m/s, m/s, rad/s], one per interval.
        segments: the structure (spin / arc / axle-translation / translation / other).
        switches: sign changes of the saturated rim speeds, all wheels together.
        sign_changes: the same per wheel.
        balkcom: three wheels: whether the structure is within Balkcom et al.'s (only spins, arcs, axle
            translations; at most 18 switches between segments); None for other platforms.
        sides: per obstacle, the side of the optimal path it lies on ("left"/"right", seen travelling).
        classes: every homotopy class reached, fastest first.
        status: IPOPT's status for the best class; ``success`` when it is a (local) optimum.
        converged: whether the mesh refinement met the tolerance for the best class.
        tolerance: the refinement tolerance (relative change of T between two meshes).
        replay_error: (position [m], heading [rad]) between the replayed end pose and the goal.
        min_clearance: the smallest exact side-circle distance along the replayed plan [m] (None: no obstacles).
        clearance_margin: what was added to the problem's clearance to keep the sides out between poses [m].
        starts: how many warm starts were solved; ``failed_starts`` how many of them IPOPT did not solve.
        wall_time: seconds spent [s].
        node_twist: plans with inertia (``accel_max`` or ``dynamics``) only, else None: the body twist at the
            nodes (N + 1, 3); then ``u[k]`` is the rim speed *at* node k (linear in between with ``accel_max``, the
            plan starting and ending at rest) and ``twist`` the one at each interval's midpoint.
        accelerations: with inertia, the rim accelerations (N, n) [m/s²], each interval's mean (its constant
            value with ``accel_max``); else None.
        forces: with ``dynamics``, the rim forces (N, n) [N] held on each interval; else None.
    """

    time: float
    t: np.ndarray
    q: np.ndarray
    u: np.ndarray
    twist: np.ndarray
    segments: tuple[Segment, ...]
    switches: int
    sign_changes: tuple[int, ...]
    balkcom: bool | None
    sides: tuple[str, ...]
    classes: tuple[ClassResult, ...]
    status: str
    success: bool
    converged: bool
    tolerance: float
    replay_error: tuple[float, float]
    min_clearance: float | None
    clearance_margin: float
    starts: int
    failed_starts: int
    wall_time: float
    node_twist: np.ndarray | None = None
    accelerations: np.ndarray | None = None
    forces: np.ndarray | None = None

    def __post_init__(self) -> None:
        for name in ("t", "q", "u", "twist", "node_twist", "accelerations", "forces"):
            if getattr(self, name) is None:
                continue
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def n_intervals(self) -> int:
        """N, the finest mesh."""
        return int(self.twist.shape[0])

    @property
    def local(self) -> bool:
        """Always True: the collocation problem is not convex (obstacles, and the heading even in free space),
        so IPOPT finds local optima; the result is the best of those reached."""
        return True

    def sample(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Poses (M, 3) [m, m, rad] and rim speeds (M, n) [m/s] of the plan at ``times`` [s]: the start held
        before 0, the goal (at rest) after T*. This is what a tracking loop needs as its reference. With inertia the
        rim speeds are interpolated linearly between the nodes, the twist too for the poses."""
        h = self.time / self.n_intervals
        if self.node_twist is not None:
            from omnisim.core.optimal.inertial_plan import sample_linear

            times = np.asarray(times, dtype=float)
            q, k = sample_linear(self.q, self.node_twist, h, times)
            w = np.clip(times / h - np.maximum(k, 0), 0.0, 1.0)[:, None]
            kk = np.maximum(k, 0)
            u = np.where((k >= 0)[:, None], (1.0 - w) * self.u[kk] + w * self.u[kk + 1], 0.0)
            return q, u
        q, k = sample(self.q, self.twist, h, np.asarray(times, dtype=float))
        u = np.where((k >= 0)[:, None], self.u[np.maximum(k, 0)], 0.0)
        return q, u

    def to_dict(self, trajectory: bool = False) -> dict[str, object]:
        """JSON-ready; ``trajectory`` adds the columns t, q, u, twist."""
        out: dict[str, object] = {
            "time": self.time,
            "local_optimum": self.local,
            "success": self.success,
            "status": self.status,
            "converged": self.converged,
            "tolerance": self.tolerance,
            "n_intervals": self.n_intervals,
            "switches": self.switches,
            "sign_changes": list(self.sign_changes),
            "segments": [s.to_dict() for s in self.segments],
            "balkcom": self.balkcom,
            "sides": list(self.sides),
            "classes": [c.to_dict() for c in self.classes],
            "replay_error": {"position": self.replay_error[0], "heading": self.replay_error[1]},
            "min_clearance": self.min_clearance,
            "clearance_margin": self.clearance_margin,
            "starts": self.starts,
            "failed_starts": self.failed_starts,
            "wall_time": self.wall_time,
        }
        if trajectory:
            out.update(t=self.t.tolist(), q=self.q.tolist(), u=self.u.tolist(), twist=self.twist.tolist())
            for name in ("node_twist", "accelerations", "forces"):
                if getattr(self, name) is not None:
                    out[name] = getattr(self, name).tolist()
        return out
