"""The time-optimal control problem of the bounded-rim-speed vehicle, as a frozen, validated parameter set.

Minimise the final time T subject to ``q̇ = R(θ) ξ`` (ξ = (v_x [m/s], v_y [m/s], ω [rad/s]) the body twist),
rim speeds ``|u_i| ≤ u_max`` for every wheel i, ``q(0) = q0``, ``q(T) = q_f``, and, for every obstacle, the platform
outline clear of the circle: every side-circle distance ``c^j ≥ clearance``. Two models of the wheels, equal for
three wheels:

- ``rigid`` (default): the wheels roll without slip, ``u = W(0) ξ`` exactly, so ``|W(0) ξ|_i ≤ u_max``;
- ``paper``: the paper's (3) for more wheels, ``ξ = K(0) u`` (least squares) with ``|u_i| ≤ u_max``, which is what
  the kinematic twin integrates. Its twists form a larger set: the rigid motion ``K u`` has rim speeds ``W K u``
  up to 1.5 u_max on the square four-wheel platform (the wheels would slip), so T* is smaller.

Both start and end at rest but move at once: the rim speeds may jump at any instant (no inertia). Two optional
limits make the velocity a state that starts and ends at rest, u(0) = u(T) = 0 (see
:mod:`~omnisim.core.optimal.inertial`):

- ``accel_max`` = a_max [m/s²]: every rim acceleration ``|du_i/dt| ≤ a_max`` (the rim speeds piecewise linear);
- ``dynamics`` (a :class:`~omnisim.core.dynamics.RigidDynamics`): the torque-limited rigid body instead,
  ``M q̈ = W(θ)ᵀ f`` with rim forces ``|f_i| ≤ F`` (its rim accelerations depend on the direction, and on the
  spin: what the physical platform can do at its torque limit, from its mass, inertia and torque limit).

With ``dynamics``, ``goal_tolerance`` = (ρ [m], ρ_θ [rad]) replaces "at rest at the goal" by what the time to the
goal measures (the first instant after which the errors stay within the tolerance): at T the errors are within it
and the velocity is one from which the platform can still stop inside it, ``|ṗ| ≤ 2√(A ρ)``, ``|ω| ≤ 2√(α ρ_θ)``
(A, α its largest accelerations: ahead of it the tolerance leaves at most 2ρ). That is a relaxation: its T is a
lower bound on any time to the goal the platform can reach.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from omnisim.core.dynamics import RigidDynamics
from omnisim.core.obstacles import Circle
from omnisim.core.params import finite, vector
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ParameterError

_WHERE = "time-optimal problem"
MODELS = ("rigid", "paper")


@dataclass(frozen=True)
class OptimalProblem:
    """One time-optimal task.

    Attributes:
        geometry: the platform (its wheel matrix bounds the twist, its outline meets the obstacles).
        start: q0 = (x [m], y [m], θ [rad]).
        goal: q_f = (x [m], y [m], θ [rad]); the heading is reached as given (not modulo 2π), as the
            controller's error ``q - q_f`` does.
        u_max: bound on every wheel's rim speed [m/s], > 0.
        obstacles: vertical circles the outline must stay clear of.
        clearance: the smallest allowed side-circle distance c^j [m], >= 0 (0: the paper's c^j ≥ 0).
        model: ``rigid`` or ``paper`` (see the module docstring).
        accel_max: bound on every rim acceleration |du_i/dt| [m/s²], > 0; None (default): no bound, the problem
            and its results exactly as without the field. The built-in omni3's rims reach 2.467 m/s² in a pure
            translation by its torque limit (2.44 measured, ``omnisim.physics.capability``), more when it also
            spins: a model of the platform, which ``dynamics`` is exactly. Paper simulation 1 at 2.44 m/s²:
            T*_a = 1.423 s against T* = 0.807 s.
        dynamics: the torque-limited rigid-body model (``rigid`` wheels only; not with ``accel_max``); None: none.
        goal_tolerance: (position [m], heading [rad]), both > 0: end within them at a speed that can still stop
            inside (needs ``dynamics``); None: at rest exactly at the goal.
    """

    geometry: VehicleGeometry
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    u_max: float
    obstacles: tuple[Circle, ...] = ()
    clearance: float = 0.0
    model: str = "rigid"
    accel_max: float | None = None
    dynamics: RigidDynamics | None = None
    goal_tolerance: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.geometry, VehicleGeometry):
            raise ParameterError(f"{_WHERE}: geometry must be a VehicleGeometry, got {self.geometry!r}")
        object.__setattr__(self, "start", tuple(vector(_WHERE, "start", self.start, 3).tolist()))
        object.__setattr__(self, "goal", tuple(vector(_WHERE, "goal", self.goal, 3).tolist()))
        object.__setattr__(self, "u_max", finite(_WHERE, "u_max", self.u_max, positive=True, unit="m/s"))
        object.__setattr__(self, "clearance", finite(_WHERE, "clearance", self.clearance, nonneg=True, unit="m"))
        obstacles = tuple(self.obstacles)
        if not all(isinstance(o, Circle) for o in obstacles):
            raise ParameterError(f"{_WHERE}: obstacles must be Circle objects, got {obstacles!r}")
        object.__setattr__(self, "obstacles", obstacles)
        if self.model not in MODELS:
            raise ParameterError(f"{_WHERE}: model must be one of {', '.join(MODELS)}, got {self.model!r}")
        self._check_inertia()
        if np.allclose(self.start, self.goal, rtol=0.0, atol=1e-12):
            raise ParameterError(f"{_WHERE}: start and goal coincide ({self.start!r}); T* = 0, nothing to solve")

    def _check_inertia(self) -> None:
        if self.accel_max is not None:
            a = finite(_WHERE, "accel_max", self.accel_max, positive=True, unit="m/s²")
            object.__setattr__(self, "accel_max", a)
        if self.dynamics is not None:
            if not isinstance(self.dynamics, RigidDynamics):
                raise ParameterError(f"{_WHERE}: dynamics must be a RigidDynamics, got {self.dynamics!r}")
            if self.accel_max is not None:
                raise ParameterError(f"{_WHERE}: accel_max and dynamics exclude each other (give one)")
            if self.model != "rigid":
                raise ParameterError(f"{_WHERE}: dynamics needs the rigid model, got model {self.model!r}")
            self.dynamics.check_isotropic(self.geometry)
        if self.goal_tolerance is not None:
            if self.dynamics is None:
                raise ParameterError(f"{_WHERE}: goal_tolerance needs dynamics (its stopping distances)")
            try:
                rho, rho_theta = self.goal_tolerance
            except (TypeError, ValueError):
                raise ParameterError(
                    f"{_WHERE}: goal_tolerance must be (position [m], heading [rad]), got {self.goal_tolerance!r}"
                ) from None
            tol = (
                finite(_WHERE, "goal_tolerance position", rho, positive=True, unit="m"),
                finite(_WHERE, "goal_tolerance heading", rho_theta, positive=True, unit="rad"),
            )
            object.__setattr__(self, "goal_tolerance", tol)

    @property
    def inertial(self) -> bool:
        """Whether the velocity is a state (``accel_max`` or ``dynamics`` given): start and end at rest."""
        return self.accel_max is not None or self.dynamics is not None

    def terminal_speeds(self) -> tuple[float, float]:
        """With ``goal_tolerance``: (|ṗ| [m/s], |ω| [rad/s]) the largest from which the platform can still stop
        within it, 2√(A ρ) and 2√(α ρ_θ); (0, 0) without."""
        if self.goal_tolerance is None or self.dynamics is None:
            return 0.0, 0.0
        peak, spin = self.dynamics.peak_accelerations(self.geometry)
        rho, rho_theta = self.goal_tolerance
        return 2.0 * math.sqrt(peak * rho), 2.0 * math.sqrt(spin * rho_theta)

    @classmethod
    def of(
        cls,
        geometry: VehicleGeometry,
        start: Sequence[float],
        goal: Sequence[float],
        u_max: float,
        obstacles: Sequence[Circle] = (),
        clearance: float = 0.0,
        model: str = "rigid",
        accel_max: float | None = None,
        dynamics: RigidDynamics | None = None,
        goal_tolerance: Sequence[float] | None = None,
    ) -> OptimalProblem:
        """Build from sequences (numpy arrays included)."""
        tol = None if goal_tolerance is None else tuple(goal_tolerance)
        return cls(
            geometry,
            tuple(start),  # type: ignore[arg-type]
            tuple(goal),  # type: ignore[arg-type]
            u_max,
            tuple(obstacles),
            clearance,
            model,
            accel_max,
            dynamics,
            tol,  # type: ignore[arg-type]
        )

    @property
    def q0(self) -> np.ndarray:
        """q0 as an array (3,)."""
        return np.array(self.start)

    @property
    def qf(self) -> np.ndarray:
        """q_f as an array (3,)."""
        return np.array(self.goal)

    @property
    def distance(self) -> float:
        """Straight-line distance from start to goal [m]."""
        return math.hypot(self.goal[0] - self.start[0], self.goal[1] - self.start[1])

    def wheel_speeds(self, twist: np.ndarray) -> np.ndarray:
        """Rim speeds u = W(0) ξ [m/s] of body twists ξ (..., 3) (in the paper model: the ones giving ξ = K u
        with the least norm)."""
        return np.asarray(twist, dtype=float) @ self.geometry.wheel_matrix_body().T

    def feasible_twist(self, twist: np.ndarray) -> np.ndarray:
        """Body twists (..., 3) scaled down, each just enough that every rim speed is within u_max."""
        twist = np.asarray(twist, dtype=float)
        peak = np.max(np.abs(self.wheel_speeds(twist)), axis=-1, keepdims=True) / self.u_max
        return twist / np.maximum(peak, 1.0)
