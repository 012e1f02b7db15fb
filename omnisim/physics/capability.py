"""What the physical platform can do at its torque limit: its rigid-body parameters, read from the compiled model,
and its rim accelerations, measured by a rim-speed step on the MuJoCo physics.

:func:`platform_dynamics` reads what :class:`~omnisim.core.dynamics.RigidDynamics` needs from a world's model, by
the textbook sums over the bodies (not from a simulation): the vehicle's mass, its yaw inertia about the vertical
through the platform centre (parallel axes), a wheel's spin inertia about its hinge axis (hub and rollers, plus the
joint's armature, the reflected rotor) and the torque limit (the actuator's ``forcerange`` times its gear), the
last two over the rolling radius (and its square).

:func:`measure_step` commands a rim-speed step from rest and fits the rim accelerations and the body twist's rate
by least squares over the window in which every commanded wheel is at its torque limit, which
:meth:`~omnisim.core.dynamics.RigidDynamics.step_response` predicts from the parameters alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omnisim.core.dynamics import RigidDynamics
from omnisim.errors import ModelError
from omnisim.physics.subtree import subtree_bodies
from omnisim.physics.world import World

#: A wheel counts as at its torque limit when its actuator force is within this fraction of the limit.
SATURATED = 1e-6
#: The first instants after the step are left out of the fit [s]: in the first step a wheel spins up ahead of its
#: contact (a slip of about 0.07 m/s that the soft contact takes some 20 ms to take up).
SKIP = 0.02
#: The fit ends this long after :data:`SKIP` at the latest [s]: the platform is still nearly at rest, as the
#: theory of :meth:`~omnisim.core.dynamics.RigidDynamics.step_response` assumes (no turning of the body axes yet).
FIT = 0.06


def torque_limit(world: World) -> float:
    """τ_max [N·m]: the smallest torque limit of the wheels' actuators (|forcerange| times |gear|).

    Raises:
        ModelError: a wheel actuator without a force limit.
    """
    m = world.model
    limits = []
    for a in world.wheel_actuators.tolist():
        if not m.actuator_forcelimited[a]:
            raise ModelError(f"{world.platform.paths.label}: actuator {m.actuator(a).name!r} has no forcerange")
        lo, hi = m.actuator_forcerange[a]
        limits.append(min(abs(lo), abs(hi)) * abs(float(m.actuator_gear[a, 0])))
    return float(min(limits))


def _inertia_about(world: World, bodies: list[int], point: np.ndarray, axis: np.ndarray) -> float:
    """Σ_b (aᵀ I_b a + m_b |r_b⊥|²) [kg·m²]: the bodies' inertia about the line through ``point`` along ``axis``."""
    m, d = world.model, world.data
    total = 0.0
    for b in bodies:
        rot = d.ximat[b].reshape(3, 3)
        own = float(axis @ (rot @ np.diag(m.body_inertia[b]) @ rot.T) @ axis)
        r = d.xipos[b] - point
        perp = r - (r @ axis) * axis
        total += own + float(m.body_mass[b]) * float(perp @ perp)
    return total


def platform_dynamics(world: World) -> RigidDynamics:
    """The platform's m, I, j = J / r² and F = τ_max / r, from ``world``'s compiled model at rest at its q0.

    Raises:
        ModelError: a wheel actuator without a force limit, or wheels of unequal spin inertia.
    """
    import mujoco

    m, d, e = world.model, world.data, world.platform.elements
    mujoco.mj_kinematics(m, d)
    chassis = subtree_bodies(m, e.chassis)
    centre = d.xpos[e.chassis].copy()
    yaw = _inertia_about(world, chassis, centre, d.xmat[e.chassis].reshape(3, 3)[:, 2].copy())
    spins = []
    for body, joint in zip(e.wheel_bodies, e.wheel_joints, strict=True):
        axis = d.xaxis[joint] / np.linalg.norm(d.xaxis[joint])
        own = _inertia_about(world, subtree_bodies(m, body), d.xanchor[joint].copy(), axis)
        spins.append(own + float(m.dof_armature[int(m.jnt_dofadr[joint])]))
    if max(spins) - min(spins) > 1e-9 * max(spins):
        raise ModelError(f"{world.platform.paths.label}: the wheels' spin inertias differ: {spins!r} kg·m²")
    r = world.geometry.wheel_radius
    mass = float(sum(float(m.body_mass[b]) for b in chassis))
    return RigidDynamics(mass, yaw, float(np.mean(spins)) / r**2, torque_limit(world) / r)


def com_offset(world: World) -> float:
    """Horizontal distance [m] from the platform centre to the vehicle's centre of mass (0 for the model above to
    hold: otherwise a translation would also turn it)."""
    import mujoco

    mujoco.mj_forward(world.model, world.data)
    chassis = world.platform.elements.chassis
    return float(np.hypot(*(world.data.subtree_com[chassis, :2] - world.data.xpos[chassis, :2])))


@dataclass(frozen=True)
class StepMeasurement:
    """A rim-speed step from rest, measured.

    Attributes:
        target: the commanded rim speeds (n,) [m/s].
        rim_acceleration: each wheel's rim acceleration (n,) [m/s²] over ``window``.
        body_acceleration: ξ̇ = (v̇_x, v̇_y, ω̇) (3,) [m/s², m/s², rad/s²] of the chassis over ``window``.
        window: (start, end) [s]: from :data:`SKIP` until a commanded wheel leaves its torque limit, or :data:`FIT`
            later.
        saturated_for: how long every commanded wheel stayed at its torque limit [s].
        rise_time: when every rim speed is first within 2 % of max|target| of its target [s] (nan: never).
    """

    target: np.ndarray
    rim_acceleration: np.ndarray
    body_acceleration: np.ndarray
    window: tuple[float, float]
    saturated_for: float
    rise_time: float


def measure_step(world: World, target: np.ndarray, duration: float = 1.0) -> StepMeasurement:
    """Reset ``world``, command the rim speeds ``target`` [m/s] at once and measure the response for ``duration`` [s].

    Raises:
        ModelError: when no commanded wheel reaches its torque limit (no window to fit over).
    """
    target = np.asarray(target, dtype=float)
    world.reset()
    world.set_rim_speeds(target)
    limit = torque_limit(world)
    commanded = np.flatnonzero(target != 0.0)
    r = world.geometry.wheel_radius
    times, rims, twists, saturated = [], [], [], []
    for _ in range(round(duration / world.model.opt.timestep)):
        world.step()
        q, qdot = world.pose_and_rate()
        c, s = math.cos(q[2]), math.sin(q[2])
        times.append(world.time)
        rims.append(world.wheel_rates() * r)
        twists.append((c * qdot[0] + s * qdot[1], -s * qdot[0] + c * qdot[1], qdot[2]))
        force = np.abs(world.data.actuator_force[world.wheel_actuators])
        saturated.append(bool(np.all(force[commanded] >= (1.0 - SATURATED) * limit)))
    t, u, xi = np.array(times), np.array(rims), np.array(twists)
    start = int(np.searchsorted(t, SKIP))
    end = start
    while end < len(t) and saturated[end]:
        end += 1
    if end - start < 3:
        raise ModelError(f"{world.platform.paths.label}: the step {target.tolist()!r} m/s never saturates a wheel")
    sl = slice(start, int(np.searchsorted(t[:end], SKIP + FIT, side="right")))
    rim_acc = np.polyfit(t[sl], u[sl], 1)[0]
    body_acc = np.polyfit(t[sl], xi[sl], 1)[0]
    close = np.max(np.abs(u - target), axis=1) <= 0.02 * float(np.max(np.abs(target)))
    rise = float(t[int(np.argmax(close))]) if np.any(close) else math.nan
    window = (float(t[sl][0]), float(t[sl][-1]))
    return StepMeasurement(target, rim_acc, body_acc, window, float(t[end - 1]), rise)


def full_speed_step(world: World, u_max: float, direction: float | None) -> np.ndarray:
    """The rim speeds [m/s] of a translation in body direction φ [rad] (None: a spin) with the fastest wheel at
    u_max [m/s]."""
    xi = np.array([0.0, 0.0, 1.0]) if direction is None else np.array([math.cos(direction), math.sin(direction), 0.0])
    u = world.geometry.wheel_matrix_body() @ xi
    u[np.abs(u) < 1e-9 * float(np.max(np.abs(u)))] = 0.0  # a wheel across the motion: exactly at rest
    return u * (u_max / float(np.max(np.abs(u))))
