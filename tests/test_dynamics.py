"""The torque-limited rigid-body model (omnisim.core.dynamics) against closed forms and the world-frame equations.

Oracles: for evenly spaced wheels WᵀW = diag(n/2, n/2, n d²), so M = diag(m', m', I') with m' = m + n j / 2 and
I' = I + n d² j; a translation needs f = (2/n) m' u̇ and a spin f_i = I' ω̇ / (n d) (both by hand below); the
body-frame rate the model returns must satisfy the world-frame law M q̈ = W(θ)ᵀ f, with q̈ = R(θ)(ξ̇ + ω × v).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from omnisim.core.dynamics import RigidDynamics
from omnisim.core.kinematics import wheel_matrix
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ParameterError

DYN = RigidDynamics(mass=28.3, yaw_inertia=9.5, rim_mass=1.4, rim_force=50.0)
GEOMETRIES = [VehicleGeometry.regular(3), VehicleGeometry.regular(4), VehicleGeometry.regular(5, d=0.6, phase=0.3)]
IDS = ["omni3", "omni4", "five-wheels"]


def primed(geometry: VehicleGeometry) -> tuple[float, float]:
    """m' and I' by hand."""
    n = geometry.n_wheels
    return DYN.mass + n * DYN.rim_mass / 2.0, DYN.yaw_inertia + n * geometry.d**2 * DYN.rim_mass


@pytest.mark.parametrize("geometry", GEOMETRIES, ids=IDS)
def test_mass_matrix_is_isotropic(geometry: VehicleGeometry) -> None:
    m_t, i_t = primed(geometry)
    assert np.allclose(DYN.check_isotropic(geometry), np.diag([m_t, m_t, i_t]), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("geometry", GEOMETRIES, ids=IDS)
def test_translation_and_spin_limits_closed_forms(geometry: VehicleGeometry) -> None:
    """The linear programs give n F / (2 m') for the fastest rim of any translation of three or four wheels (by
    hand: f = (2/3) m' u̇ is unique for three; for four the internal force c (1, -1, 1, -1) is best at c = 0), at
    least that for five (f = (2/n) m' u̇ is one feasible choice), and n d F / I' for a spin (equal forces)."""
    m_t, i_t = primed(geometry)
    n, f = geometry.n_wheels, DYN.rim_force
    for phi in np.linspace(0.0, 2.0 * math.pi, 7):
        top = DYN.translation_rim_acceleration(geometry, float(phi))
        if n <= 4:
            assert top == pytest.approx(n * f / (2 * m_t), rel=1e-7)
        else:
            assert top >= n * f / (2 * m_t) * (1 - 1e-7)
    assert DYN.spin_acceleration(geometry) == pytest.approx(n * geometry.d * f / i_t, rel=1e-7)
    assert DYN.peak_accelerations(geometry)[1] == pytest.approx(n * geometry.d * f / i_t, rel=1e-12)


def test_peak_accelerations_closed_forms() -> None:
    """|Σ f_i t_i| over the box: 2F for three wheels (t_i 120° apart), 2√2 F for four (two opposite pairs)."""
    for geometry, force in ((GEOMETRIES[0], 2.0), (GEOMETRIES[1], 2.0 * math.sqrt(2.0))):
        m_t, _ = primed(geometry)
        peak, _ = DYN.peak_accelerations(geometry)
        assert peak == pytest.approx(force * DYN.rim_force / m_t, rel=1e-12)
        assert peak > DYN.translation_acceleration(geometry, 0.0) * (1 + 1e-3)  # a translation alone does not


@pytest.mark.parametrize("geometry", GEOMETRIES, ids=IDS)
def test_body_rate_satisfies_world_law(geometry: VehicleGeometry) -> None:
    """M q̈ = W(θ)ᵀ f in the world frame, q̈ = R(θ)(v̇ + ω × v, ω̇), for random states and forces."""
    rng = np.random.default_rng(3)
    m = DYN.mass_matrix(geometry)
    for _ in range(5):
        theta = float(rng.uniform(-3, 3))
        xi = rng.normal(size=3)
        f = rng.uniform(-DYN.rim_force, DYN.rim_force, geometry.n_wheels)
        rate = DYN.body_acceleration(geometry, xi, f)
        c, s = math.cos(theta), math.sin(theta)
        ax, ay = rate[0] - xi[2] * xi[1], rate[1] + xi[2] * xi[0]  # v̇ + ω × v, ω × v = (-ω v_y, ω v_x)
        qdd = np.array([c * ax - s * ay, s * ax + c * ay, rate[2]])
        assert np.allclose(m @ qdd, wheel_matrix(geometry, theta).T @ f, rtol=1e-12, atol=1e-9)


def test_step_response_holds_and_saturates() -> None:
    """A step along wheel 1's axle: wheel 1 holds (u̇_1 = 0, no force by symmetry), the others push at ±F and the
    platform translates at n F / (2 m') on their rims; a spin step gives every rim n d² F / I'."""
    g = GEOMETRIES[0]
    m_t, i_t = primed(g)
    target = g.wheel_matrix_body() @ np.array([1.0, 0.0, 0.0])
    target[0] = 0.0
    rims, rate = DYN.step_response(g, target)
    assert abs(rims[0]) < 1e-12 and abs(rate[1]) < 1e-12 and abs(rate[2]) < 1e-12
    assert np.allclose(np.abs(rims[1:]), 3 * DYN.rim_force / (2 * m_t), rtol=1e-12)
    spin, _ = DYN.step_response(g, np.ones(3))
    assert np.allclose(spin, 3 * g.d**2 * DYN.rim_force / i_t, rtol=1e-12)


def test_rejects_bad_values_and_uneven_wheels() -> None:
    with pytest.raises(ParameterError, match="mass"):
        RigidDynamics(-1.0, 9.5, 1.4, 50.0)
    with pytest.raises(ParameterError, match="rim_force"):
        RigidDynamics(28.3, 9.5, 1.4, float("nan"))
    uneven = VehicleGeometry((0.0, 1.0, 2.5), 1.0, 0.1, ((1, 0), (0, 1), (-1, -1)))
    with pytest.raises(ParameterError, match="evenly spaced"):
        DYN.check_isotropic(uneven)
