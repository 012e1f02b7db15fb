"""The MuJoCo obstacle field: c^j from ``mj_geomDistance`` between each side geom and each obstacle cylinder.

Constraint j = k * n_sides + i pairs side i with obstacle k (the order of :mod:`omnisim.obstacles`). For each pair
near enough to matter, ``mj_geomDistance(side_i, obstacle_k, distmax)`` gives the signed distance between the
geoms and, in ``fromto``, the two witness points; pairs whose bounding circles are farther apart than the reach are
not queried at all, and MuJoCo caps the others at ``distmax`` (then they are inactive: ``+inf``).

The side geoms are capsules of radius h around the sides, so h is added back: c^j is the distance of the side
segment itself, as in the paper and in :class:`omnisim.obstacles.CircleField`, and the witness point on the side
is moved onto the segment. The gradient follows section 3.2: n = (p - o)/|p - o|, flipped when the geoms
interpenetrate (then the witness on the side lies inside the obstacle), r = p - (x, y), and
``∂c/∂q = (n_x, n_y, r_x n_y - r_y n_x)``.

Where the distances are measured: the field never writes to the world's ``mjData``. When q is the world's
simulated pose (within 1e-9), the simulated configuration is measured (the chassis as it is, with its small tilt
and bounce); for any other q, the chassis is placed at q, upright at its start height, in a scratch ``mjData``.
Either way one ``mj_kinematics`` runs on the scratch data first, because after ``mj_step`` the world's geom poses
lag its ``qpos`` by one step.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from omnisim.errors import GeometryError
from omnisim.obstacles import Constraints
from omnisim.world import World

_SAME_POSE = 1e-9  # [m], [rad]: q is the simulated pose


class MujocoObstacleField:
    """The ``ObstacleField`` of a :class:`World`, measured by MuJoCo.

    Args:
        world: the world; its side geoms and obstacle geoms are the pairs.
        reach: the query radius ``distmax`` [m] (the penalty's ε): farther pairs are ``+inf``. Must be finite.
    """

    def __init__(self, world: World, reach: float) -> None:
        if not (math.isfinite(reach) and reach > 0):
            raise GeometryError(f"obstacle field: reach must be a positive finite number [m], got {reach!r}")
        self.world = world
        self._reach = float(reach)
        m = world.model
        self._model = m
        self._scratch = mujoco.MjData(m)
        self._fromto = np.zeros(6)
        self._sides = [int(g) for g in world.side_geoms]
        self._obstacles = [int(g) for g in world.obstacle_geoms]
        self._h = np.asarray(world.side_radius, dtype=float)
        self._n_sides = len(self._sides)
        # bounding circles for the pre-filter: a side's half-length plus its radius, an obstacle's radius
        self._side_reach = np.array([m.geom_size[g, 1] + m.geom_size[g, 0] for g in self._sides])
        self._obs_xy = np.array([c.center for c in world.obstacles], dtype=float).reshape(-1, 2)
        self._obs_r = np.array([c.radius for c in world.obstacles], dtype=float)
        self._qadr = int(m.joint("root").qposadr[0])
        self._qpos = world.data.qpos  # views, valid for the life of the data
        self._sqpos = self._scratch.qpos
        self._gxpos = self._scratch.geom_xpos
        s0 = self._sides[0] if self._sides else 0
        self._side_slice = slice(s0, s0 + self._n_sides) if self._sides == list(range(s0, s0 + self._n_sides)) else None
        self._side_ids = np.asarray(self._sides, dtype=np.int64)
        # per obstacle: (x, y, radius), per side: its bounding radius, for the pure-Python pre-filter
        self._obs_list = [
            (float(x), float(y), float(r))
            for (x, y), r in zip(self._obs_xy.tolist(), self._obs_r.tolist(), strict=True)
        ]
        self._side_reach_list = self._side_reach.tolist()
        self._h_list = self._h.tolist()
        n = self.n_constraints
        self._inf = np.full(n, math.inf)
        self._nan2 = np.full((n, 2), math.nan)

    @property
    def n_constraints(self) -> int:
        """N = n_sides × n_obstacles."""
        return self._n_sides * len(self._obstacles)

    @property
    def reach(self) -> float:
        """The query radius [m]; distances beyond it are ``+inf``."""
        return self._reach

    def _place(self, q: list[float]) -> None:
        """Fill the scratch qpos: the simulated state if q is the simulated pose, else the chassis at q at rest."""
        x, y, _, w, qx, qy, qz = self._qpos[self._qadr : self._qadr + 7].tolist()
        yaw = math.atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        dth = (q[2] - yaw + math.pi) % (2.0 * math.pi) - math.pi
        if abs(q[0] - x) <= _SAME_POSE and abs(q[1] - y) <= _SAME_POSE and abs(dth) <= _SAME_POSE:
            self._sqpos[:] = self._qpos
        else:
            self._sqpos[:] = self.world.rest_qpos(q)
        mujoco.mj_kinematics(self._model, self._scratch)

    def evaluate(self, q: np.ndarray) -> Constraints:
        """The constraints at pose q = (x [m], y [m], θ [rad]); where they are measured: see the module docstring."""
        n = self.n_constraints
        if n == 0:
            return Constraints.empty()
        q = [float(v) for v in q]
        self._place(q)
        dist = self._inf.copy()
        grad = np.zeros((n, 3))
        pp = self._nan2.copy()
        oo = self._nan2.copy()
        m, d, ft = self._model, self._scratch, self._fromto
        if self._side_slice is not None:
            centres = self._gxpos[self._side_slice].tolist()
        else:
            centres = self._gxpos[self._side_ids].tolist()
        reach = self._reach
        n_sides = self._n_sides
        for k, (cx, cy, cr) in enumerate(self._obs_list):
            for i in range(n_sides):
                sx, sy, _ = centres[i]
                # a lower bound on the pair's distance from the bounding circles [m]: skip the query beyond reach
                if math.hypot(sx - cx, sy - cy) - self._side_reach_list[i] - cr > reach:
                    continue
                h = self._h_list[i]
                distmax = reach - h
                c = mujoco.mj_geomDistance(m, d, self._sides[i], self._obstacles[k], distmax, ft)
                if c >= distmax:
                    continue
                px, py, pz, ox, oy, oz = ft.tolist()
                vx, vy, vz = px - ox, py - oy, pz - oz
                norm = math.sqrt(vx * vx + vy * vy + vz * vz)
                if norm > 1e-12:
                    sgn = (1.0 if c >= 0.0 else -1.0) / norm
                    nx, ny = vx * sgn, vy * sgn
                else:  # touching: the witness points coincide, fall back on the direction from the obstacle's axis
                    rn = math.hypot(px - cx, py - cy) or 1.0
                    nx, ny = (px - cx) / rn, (py - cy) / rn
                # the point on the side segment: from the capsule's surface, h further from the obstacle
                wx, wy = px + h * nx, py + h * ny
                rx, ry = wx - q[0], wy - q[1]
                j = k * n_sides + i
                dist[j] = c + h
                grad[j] = (nx, ny, rx * ny - ry * nx)
                pp[j] = (wx, wy)
                oo[j] = (ox, oy)
        return Constraints(dist, grad, pp, oo)
