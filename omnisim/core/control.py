"""The paper's control laws, with the errata of ``docs/paper.md`` fixed.

Velocity level (the wheels' rim speeds u [m/s] are the controls):

- (7)/(8), constraint-free:   ``u = -u_max f(Jᵀ λ e)``, e = q - q_f, λ = diag(λ1, λ2, λ3) > 0;
- (10), soft start:           ``u = -ν u_max f(Jᵀ λ e)``, ``ν̇ = -c1 (ν - 1)^α``, ν(0) = 0, α = n'/n'' (odd n' < n'');
- (11), collision-free:       ``u = -u_max f(Jᵀ (λ e + ∂U/∂q))`` with the exterior penalty (6)
  ``U = c Σ_j E(c^j)``, ``E(c) = (c - ε)²`` for c ≤ ε, else 0.

One :class:`LyapunovController` implements all three (the penalty and the soft start are optional parts); the
acceleration-level law of section 3.1 is :mod:`omnisim.core.acceleration`. The law sees a pose (and for (11) the
constraints of an obstacle field), nothing of the simulator, so the same object drives the kinematic twin,
the physics loop and the Gymnasium baseline policy.

Units: λ [1/s] makes ``λ e`` a speed-like quantity, but only the products matter; V_c and U are in the units of
``λ e²``; c in those units per m²; ε [m]; c1 [1/s].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from omnisim.core.obstacles import Constraints
from omnisim.core.saturation import TANH, Saturation, as_saturation
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ControllerError

# --------------------------------------------------------------------------------------------------------------
# Parameters

_ZERO3 = np.zeros(3)
_ZERO3.setflags(write=False)


def _positive(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ControllerError(f"controller: {name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise ControllerError(f"controller: {name} must be a positive finite number, got {value!r}")
    return v


def vector3(name: str, value: Sequence[float]) -> np.ndarray:
    """``value`` as three finite floats (a new array); ControllerError naming the parameter otherwise."""
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ControllerError(f"controller: {name} must be three finite numbers, got {value!r}")
    return arr


@dataclass(frozen=True)
class Penalty:
    """The exterior penalty (6): ``U = c Σ_j E(c^j)``, ``E(c) = (c - ε)²`` for c ≤ ε, else 0.

    Attributes:
        c: penalty strength (> 0), in the units of V per m².
        epsilon: ε [m], the width of the safety zone; constraint j is active when c^j ≤ ε.
    """

    c: float
    epsilon: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "c", _positive("penalty.c", self.c))
        object.__setattr__(self, "epsilon", _positive("penalty.epsilon", self.epsilon))

    def energy(self, distance: np.ndarray) -> float:
        """U [units of V] for constraint values c^j [m]."""
        gap = np.minimum(np.asarray(distance, dtype=float) - self.epsilon, 0.0)
        return self.c * float(np.sum(gap * gap))

    def gradient(self, constraints: Constraints) -> tuple[np.ndarray, float, int]:
        """(∂U/∂q (3,), U, N' the number of active constraints) at the given constraints.

        ``∂U/∂q = 2c Σ_{c^j ≤ ε} (c^j - ε) ∂c^j/∂q``. Written with Python floats: N is small and the physics loop
        calls this at every control instant.
        """
        eps = self.epsilon
        pen = b0 = b1 = b2 = 0.0
        n_active = 0
        grads = constraints.gradient
        for j, dj in enumerate(constraints.distance.tolist()):
            if dj <= eps:
                gap = dj - eps
                pen += gap * gap
                n_active += 1
                gx, gy, gt = grads[j].tolist()
                b0 += gap * gx
                b1 += gap * gy
                b2 += gap * gt
        if n_active == 0:
            return _ZERO3, 0.0, 0
        two_c = 2.0 * self.c
        return np.array((two_c * b0, two_c * b1, two_c * b2)), self.c * pen, n_active


def penalty_bound(
    gains: Sequence[float], e0: Sequence[float], epsilon: float, distances0: Sequence[float] = ()
) -> float:
    """The bound (14) on c: ``V_c(0) / E(ε/10)`` [units of V per m²].

    With the start outside every safety zone this is ``½⟨λe(0), e(0)⟩ / (0.81 ε²)``. If the start already lies
    inside a zone, V_c(0) includes c·ΣE(c^j(0)) and the condition ``c E(ε/10) > V(0) + c ΣE(c^j(0))`` gives
    ``c > V(0) / (E(ε/10) - ΣE(c^j(0)))``, which exists only while the start is farther than ε/10 in penalty.

    Raises:
        ControllerError: when no c can satisfy (14) for this start.
    """
    lam = vector3("gains", gains)
    e = vector3("e0", e0)
    eps = _positive("epsilon", epsilon)
    v0 = 0.5 * float(lam @ (e * e))
    e_tenth = (0.1 * eps - eps) ** 2
    gap = np.minimum(np.asarray(distances0, dtype=float) - eps, 0.0)
    room = e_tenth - float(np.sum(gap * gap))
    if room <= 0:
        raise ControllerError(
            f"penalty c=auto: the start is already as deep in the safety zones as ε/10 (ε={eps}); (14) has no solution"
        )
    return v0 / room


def auto_penalty(
    gains: Sequence[float], e0: Sequence[float], epsilon: float, distances0: Sequence[float] = ()
) -> float:
    """The smallest integer c strictly above the bound (14) (the paper's c = 312 for simulation 5)."""
    return float(math.floor(penalty_bound(gains, e0, epsilon, distances0)) + 1)


def odd_power(x: np.ndarray | float, numerator: int, denominator: int) -> np.ndarray:
    """The real power x^(n'/n'') for odd n', n'': sign(x)·|x|^(n'/n'') (the real odd root for x < 0)."""
    x = np.asarray(x, dtype=float)
    return np.sign(x) * np.abs(x) ** (numerator / denominator)


@dataclass(frozen=True)
class SoftStart:
    """The soft start of law (10): a terminal attractor ``ν̇ = -c1 (ν - 1)^α`` from ν(0) = 0.

    With ω = ν - 1 < 0 the equation reads ``d|ω|/dt = -c1 |ω|^α``, whose solution
    ``|ω|^(1-α) = 1 - (1 - α) c1 t`` reaches 0 at the finite time ``t* = 1 / (c1 (1 - α))`` (α < 1), after which
    ν = 1 for ever.

    Attributes:
        c1: gain [1/s], > 0.
        alpha: (n', n''), odd natural numbers with n' < n''.
    """

    c1: float
    alpha: tuple[int, int] = (1, 3)

    def __post_init__(self) -> None:
        object.__setattr__(self, "c1", _positive("soft_start.c1", self.c1))
        try:
            num, den = (int(a) for a in self.alpha)
            ok = [num, den] == list(self.alpha)
        except (TypeError, ValueError):
            ok = False
        if not ok or num < 1 or den < 1 or num % 2 == 0 or den % 2 == 0 or num >= den:
            raise ControllerError(
                f"controller: soft_start.alpha must be two odd natural numbers n' < n'', got {self.alpha!r}"
            )
        object.__setattr__(self, "alpha", (num, den))

    @property
    def exponent(self) -> float:
        """α = n'/n''."""
        return self.alpha[0] / self.alpha[1]

    @property
    def settle_time(self) -> float:
        """t* = 1 / (c1 (1 - α)) [s], when ν reaches 1."""
        return 1.0 / (self.c1 * (1.0 - self.exponent))

    def nu(self, t: float) -> float:
        """ν(t), the closed-form solution of the terminal attractor (t [s])."""
        if t <= 0.0:
            return 0.0
        base = 1.0 - (1.0 - self.exponent) * self.c1 * t
        if base <= 0.0:
            return 1.0
        return 1.0 - base ** (1.0 / (1.0 - self.exponent))

    def rate(self, nu: float) -> float:
        """ν̇ = -c1 (ν - 1)^α at ν (the right-hand side the closed form solves)."""
        return float(-self.c1 * odd_power(nu - 1.0, *self.alpha))


# --------------------------------------------------------------------------------------------------------------
# The velocity-level laws (7), (8), (10), (11)


@dataclass(slots=True)
class ControlOutput:
    """What a law returns at one instant.

    Attributes:
        u: rim speeds [m/s], shape (n_wheels,), within ±u_max.
        s: the argument of f, ``Jᵀ(λe + ∂U/∂q)``, shape (n_wheels,).
        e: the pose error q - q_f, shape (3,) [m, m, rad].
        V: V_c = ½⟨λe, e⟩ + U, the Lyapunov function (13) (V of Theorem 1 without obstacles).
        U: the penalty (6) (0 without a penalty).
        n_active: N', the number of active constraints (c^j ≤ ε).
        nu: ν, the soft-start factor (1 without a soft start).
        grad_U: ∂U/∂q, shape (3,).
    """

    u: np.ndarray
    s: np.ndarray
    e: np.ndarray
    V: float
    U: float
    n_active: int
    nu: float
    grad_U: np.ndarray


@dataclass(frozen=True)
class LyapunovController:
    """Laws (7)/(8), (10) and (11) for a platform of any number of wheels (J is K for four or more).

    Attributes:
        geometry: the platform (its mounting angles and d; the rolling radius plays no part in rim speeds).
        goal: q_f = (x [m], y [m], θ [rad]).
        u_max: the bound on every rim speed [m/s] (the paper's u_max, 1.5).
        gains: (λ1, λ2, λ3) > 0.
        penalty: the exterior penalty of (11); None gives (7)/(8).
        soft_start: the terminal attractor of (10); None gives ν ≡ 1.
        saturation: f; any callable meeting the paper's conditions (checked), default tanh(x/2).
    """

    geometry: VehicleGeometry
    goal: Sequence[float]
    u_max: float
    gains: Sequence[float]
    penalty: Penalty | None = None
    soft_start: SoftStart | None = None
    saturation: Callable[[np.ndarray], np.ndarray] | None = None
    _goal: np.ndarray = field(init=False, repr=False, compare=False)
    _lam: np.ndarray = field(init=False, repr=False, compare=False)
    _f: Saturation = field(init=False, repr=False, compare=False)
    _j0t_t: tuple[tuple[float, float, float], ...] = field(init=False, repr=False, compare=False)
    _goal_t: tuple[float, float, float] = field(init=False, repr=False, compare=False)
    _lam_t: tuple[float, float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "u_max", _positive("u_max", self.u_max))
        lam = vector3("gains", self.gains)
        if np.any(lam <= 0):
            raise ControllerError(f"controller: gains must all be > 0, got {list(self.gains)!r}")
        object.__setattr__(self, "_lam", lam)
        object.__setattr__(self, "_goal", vector3("goal", self.goal))
        object.__setattr__(self, "_f", as_saturation(self.saturation))
        object.__setattr__(self, "_j0t_t", tuple(tuple(row) for row in self.geometry.body_jacobian.T.tolist()))
        object.__setattr__(self, "_goal_t", tuple(self._goal.tolist()))
        object.__setattr__(self, "_lam_t", tuple(lam.tolist()))

    @property
    def f(self) -> Saturation:
        """The saturation in use."""
        return self._f

    def error(self, q: np.ndarray) -> np.ndarray:
        """e = q - q_f, with the heading as a real number (no wrapping, as in the paper)."""
        return np.asarray(q, dtype=float) - self._goal

    def nu(self, t: float) -> float:
        """The soft-start factor ν(t) (1 without a soft start)."""
        return 1.0 if self.soft_start is None else self.soft_start.nu(t)

    def __call__(self, q: np.ndarray, t: float = 0.0, constraints: Constraints | None = None) -> ControlOutput:
        """The control at pose q (x [m], y [m], θ [rad]) and time t [s] given the constraints at q.

        Written with Python floats: for three or four wheels and a few constraints this is several times faster
        than small numpy arrays, and the physics loop calls it at every control instant.
        """
        x, y, theta = q.tolist() if type(q) is np.ndarray else (float(v) for v in q)
        g0, g1, g2 = self._goal_t
        l0, l1, l2 = self._lam_t
        e0, e1, e2 = x - g0, y - g1, theta - g2
        a0, a1, a2 = l0 * e0, l1 * e1, l2 * e2
        v = 0.5 * (a0 * e0 + a1 * e1 + a2 * e2)
        pen, n_active, grad_u = 0.0, 0, _ZERO3
        if self.penalty is not None and constraints is not None and constraints.n:
            grad_u, pen, n_active = self.penalty.gradient(constraints)
            if n_active:
                b0, b1, b2 = grad_u.tolist()
                a0, a1, a2 = a0 + b0, a1 + b1, a2 + b2
        # s = J(θ)ᵀ a with J(θ) = R(θ) J(0): rotate a into the body frame, then J(0)ᵀ
        c, sn = math.cos(theta), math.sin(theta)
        w0, w1 = c * a0 + sn * a1, c * a1 - sn * a0
        s = [r0 * w0 + r1 * w1 + r2 * a2 for r0, r1, r2 in self._j0t_t]
        nu = 1.0 if self.soft_start is None else self.soft_start.nu(t)
        scale = -nu * self.u_max
        if self._f is TANH:
            u = np.array([scale * math.tanh(0.5 * si) for si in s])
            s_arr = np.array(s)
        else:
            s_arr = np.array(s)
            u = scale * self._f(s_arr)
        return ControlOutput(u, s_arr, np.array((e0, e1, e2)), v + pen, pen, n_active, nu, grad_u)

    def lyapunov(self, q: np.ndarray, constraints: Constraints | None = None) -> tuple[float, float]:
        """(V_c, U) at pose q, (13)."""
        e = self.error(q)
        pen = self.penalty.energy(constraints.distance) if self.penalty and constraints and constraints.n else 0.0
        return 0.5 * float((self._lam * e) @ e) + pen, pen
