"""The torque-limited rigid-body model of an omniwheel platform whose wheels roll without slip.

The vehicle is one rigid body of mass m [kg] and yaw inertia I [kg·m²] about the vertical through the platform
centre (the wheels counted as parts of it), plus the wheels' spin: wheel i turns at u_i / r with inertia J about
its axle (rotor included), so its spin stores ½ j u_i² with the *rim mass* j = J / r² [kg]. With u = W ξ the
kinetic energy is ½ ξᵀ M ξ, ``M = diag(m, m, I) + j WᵀW`` (body twist ξ = (v_x, v_y, ω)). A wheel at its torque
limit τ_max pushes its rim with the *rim force* F = τ_max / r [N]; the rollers are free, so the rim forces f are
the only horizontal forces. For evenly spaced wheels WᵀW = diag(n/2, n/2, n d²): the translational inertia m' =
m + n j / 2 is the same in every direction and M is constant in the world frame, so the equations of motion are

    M q̈ = W(θ)ᵀ f,   |f_i| ≤ F,

or in the body frame ``ξ̇ = M⁻¹ Wᵀ f + (ω v_y, -ω v_x, 0)`` (the last term: the body axes turn under the motion).

Closed forms that follow (evenly spaced wheels, at distance d):

- a pure translation of three wheels needs f = (2/3) m' u̇ (u̇ the rim accelerations; with three wheels f is
  unique), so its fastest wheel accelerates at most at ``3 F / (2 m')`` [m/s²], whatever the direction; the chassis
  then at that over max_i |t_i·e|. Four wheels at right angles reach the same ``n F / (2 m')``; more wheels may do
  better with internal forces (the null space of Wᵀ), which the linear programs below find;
- a pure spin needs every f_i = I' ω̇ / (n d), I' = I + n d² j: ``|ω̇| ≤ n d F / I'`` and every rim at d ω̇;
- any motion: |p̈| ≤ max over the box |Σ f_i t_i| / m' (2F / m' for three wheels, 2√2 F / m' for four), which a
  translation alone does not reach (the extremal forces also turn the platform).

Units: masses [kg], inertia [kg·m²], forces [N], accelerations [m/s²] and [rad/s²].
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from omnisim.core.params import finite
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ParameterError

_WHERE = "rigid dynamics"
ISOTROPY_TOLERANCE = 1e-9
"""Relative asymmetry of the translational inertia below which M counts as isotropic (evenly spaced wheels)."""


@dataclass(frozen=True)
class RigidDynamics:
    """Mass, inertia and force limit of a platform (see the module docstring).

    Attributes:
        mass: the whole vehicle, m [kg], > 0.
        yaw_inertia: I about the vertical through the platform centre [kg·m²], > 0 (wheels included as bodies).
        rim_mass: j = J / r², a wheel's spin inertia J [kg·m²] over its rolling radius squared [kg], >= 0.
        rim_force: F = τ_max / r, the largest force a wheel's motor puts on its rim [N], > 0.
    """

    mass: float
    yaw_inertia: float
    rim_mass: float
    rim_force: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", finite(_WHERE, "mass", self.mass, positive=True, unit="kg"))
        object.__setattr__(
            self, "yaw_inertia", finite(_WHERE, "yaw_inertia", self.yaw_inertia, positive=True, unit="kg·m²")
        )
        object.__setattr__(self, "rim_mass", finite(_WHERE, "rim_mass", self.rim_mass, nonneg=True, unit="kg"))
        object.__setattr__(self, "rim_force", finite(_WHERE, "rim_force", self.rim_force, positive=True, unit="N"))

    def mass_matrix(self, geometry: VehicleGeometry) -> np.ndarray:
        """M = diag(m, m, I) + j WᵀW (3, 3) [kg, kg·m²] in the body frame."""
        w = geometry.wheel_matrix_body()
        return np.diag([self.mass, self.mass, self.yaw_inertia]) + self.rim_mass * (w.T @ w)

    def check_isotropic(self, geometry: VehicleGeometry) -> np.ndarray:
        """M, after checking that its translational part is isotropic and uncoupled from the spin (the equations
        of motion above hold only then: evenly spaced wheels).

        Raises:
            ParameterError: for a layout whose M is not.
        """
        m = self.mass_matrix(geometry)
        scale = float(m[0, 0])
        off = max(abs(m[0, 1]), abs(m[0, 2]), abs(m[1, 2]))
        if abs(m[0, 0] - m[1, 1]) > ISOTROPY_TOLERANCE * scale or off > ISOTROPY_TOLERANCE * scale:
            raise ParameterError(
                f"{_WHERE}: the platform {geometry.name!r} has a translational inertia that depends on the direction "
                f"(M = {np.round(m, 6).tolist()}); the model needs evenly spaced wheels"
            )
        return m

    def body_acceleration(self, geometry: VehicleGeometry, twist: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """ξ̇ (..., 3) [m/s², m/s², rad/s²] for body twists ξ (..., 3) and rim forces f (..., n) [N]."""
        m = self.mass_matrix(geometry)
        twist = np.asarray(twist, dtype=float)
        acc = np.asarray(forces, dtype=float) @ np.linalg.solve(m, geometry.wheel_matrix_body().T).T
        w = twist[..., 2]
        return acc + np.stack([w * twist[..., 1], -w * twist[..., 0], np.zeros_like(w)], axis=-1)

    def peak_accelerations(self, geometry: VehicleGeometry) -> tuple[float, float]:
        """(A [m/s²], α [rad/s²]): the largest |p̈| and |θ̈| any rim forces in the box give (a convex function of
        f peaks at a vertex of the box: all 2^n are tried)."""
        gain = np.linalg.solve(self.check_isotropic(geometry), geometry.wheel_matrix_body().T)  # ξ̇ per unit f
        n = geometry.n_wheels
        vertices = np.array(list(itertools.product((-1.0, 1.0), repeat=n))) * self.rim_force
        acc = vertices @ gain.T
        return float(np.max(np.hypot(acc[:, 0], acc[:, 1]))), float(np.sum(np.abs(gain[2])) * self.rim_force)

    def _largest(self, geometry: VehicleGeometry, direction: np.ndarray) -> float:
        """max s with Wᵀ f = s M e and |f_i| ≤ F (a linear program in f and s): the top acceleration along e."""
        from scipy.optimize import linprog

        n = geometry.n_wheels
        target = self.check_isotropic(geometry) @ direction
        a_eq = np.hstack([geometry.wheel_matrix_body().T, -target[:, None]])
        bounds = [(-self.rim_force, self.rim_force)] * n + [(0.0, None)]
        res = linprog(np.r_[np.zeros(n), -1.0], A_eq=a_eq, b_eq=np.zeros(3), bounds=bounds)
        if res.status != 0:  # pragma: no cover - the box always contains f = 0, s = 0
            raise ParameterError(f"{_WHERE}: linear program failed ({res.message})")
        return float(-res.fun)

    def translation_acceleration(self, geometry: VehicleGeometry, direction: float) -> float:
        """The largest chassis acceleration [m/s²] of a pure translation (ω̇ = 0) from rest in body direction φ
        [rad]."""
        return self._largest(geometry, np.array([math.cos(direction), math.sin(direction), 0.0]))

    def translation_rim_acceleration(self, geometry: VehicleGeometry, direction: float) -> float:
        """The fastest wheel's rim acceleration [m/s²] in that translation: a_φ max_i |t_i·e|."""
        e = np.array([math.cos(direction), math.sin(direction), 0.0])
        lever = float(np.max(np.abs(geometry.wheel_matrix_body() @ e)))
        return self.translation_acceleration(geometry, direction) * lever

    def spin_acceleration(self, geometry: VehicleGeometry) -> float:
        """The largest |ω̇| [rad/s²] of a pure spin about the platform centre."""
        return self._largest(geometry, np.array([0.0, 0.0, 1.0]))

    def step_response(self, geometry: VehicleGeometry, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The first accelerations of a rim-speed step from rest under torque-limited velocity servos: every wheel
        with a target u_i ≠ 0 pushes at ±F towards it, the others hold their rim at rest (u̇_i = 0) with whatever
        force that takes (at the limit if it takes more). Returns (u̇ (n,) [m/s²], ξ̇ (3,) [m/s², m/s², rad/s²])."""
        target = np.asarray(target, dtype=float)
        w = geometry.wheel_matrix_body()
        gain = np.linalg.solve(self.check_isotropic(geometry), w.T)  # ξ̇ = gain f
        g = w @ gain  # u̇ = g f
        f = np.sign(target) * self.rim_force
        held = [i for i in range(target.size) if target[i] == 0.0]
        while held:
            free = [i for i in range(target.size) if i not in held]
            rhs = -g[np.ix_(held, free)] @ f[free]
            f[held] = np.linalg.lstsq(g[np.ix_(held, held)], rhs, rcond=None)[0]
            over = [i for i in held if abs(f[i]) > self.rim_force]
            if not over:
                break
            for i in over:  # a wheel that cannot hold saturates
                f[i] = math.copysign(self.rim_force, f[i])
                held.remove(i)
        return g @ f, gain @ f
