"""The world a run happens in: one platform among cylindrical obstacles, built with ``MjSpec``.

``World`` compiles the platform (a :class:`~omnisim.physics.platform.Platform`, loaded once) inside the scene
template (floor, light) with the obstacles added as static cylinders ``obstacle{k}`` (k from 1) and, when a safety
distance ε is given, their visual safety zones ``obstacle{k}_zone`` (radius + ε, no collision): one compilation
per world. The start pose q0 = (x, y, θ) is the chassis body's pose in the spec, so ``reset()`` returns to it.

The world is the one place that knows MuJoCo addresses: the physics loop and the MuJoCo obstacle field read the
chassis state, the wheel rates and the geoms through it. The hot path (``set_rim_speeds``, ``step``, ``pose``)
reads and writes preallocated views of ``mjData`` and allocates only the returned pose.

Obstacle cylinders have half-height ``radius + 1`` m and are centred on the floor (half of each is below it): a
platform side penetrating one can never escape it vertically more cheaply than sideways, so the signed distance
MuJoCo reports for a penetration is the horizontal one the controller needs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from omnisim.core.motion import ConstantVelocity, ObstacleTrack
from omnisim.core.obstacles import Circle
from omnisim.core.params import finite, vector
from omnisim.core.rotation import roll_pitch, wrap_angle, yaw_of, yaw_quaternion_wxyz, yaw_rate
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ParameterError
from omnisim.physics.geometry import geometry_from_model
from omnisim.physics.model import BIT_OBSTACLE, compile_spec, load_spec
from omnisim.physics.overrides import PhysicsOverrides
from omnisim.physics.platform import Platform, load_platform

#: Roll or pitch beyond this [rad] counts as the chassis flipping: a run stops as diverged.
MAX_TILT = math.radians(30.0)
#: Geom group of the visual safety zones (no geom of the platform or the floor uses it).
ZONE_GROUP = 5
#: Added to an obstacle's radius for its cylinder's half-height [m] (see the module docstring).
OBSTACLE_EXTRA_HALF_HEIGHT = 1.0
OBSTACLE_RGBA = (0.55, 0.35, 0.25, 1.0)
ZONE_RGBA = (1.0, 0.25, 0.2, 0.18)
OBSTACLE_FRICTION = (0.5, 0.005, 0.0001)
#: Added to the platform's reach for the contact screen [m].
_CONTACT_MARGIN = 0.05
#: The obstacle cylinders (they collide with the platform) and their safety zones (visual only, massless).
_OBSTACLE_GEOM = {
    "type": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "contype": BIT_OBSTACLE,
    "conaffinity": 0,
    "friction": list(OBSTACLE_FRICTION),
    "rgba": list(OBSTACLE_RGBA),
    "group": 0,
}
_ZONE_GEOM = {
    "type": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "pos": [0.0, 0.0, 0.003],
    "contype": 0,
    "conaffinity": 0,
    "group": ZONE_GROUP,
    "rgba": list(ZONE_RGBA),
    "mass": 0.0,
}


@dataclass(frozen=True, slots=True)
class ObstacleContact:
    """Contacts between an obstacle and the platform at the last step.

    Attributes:
        contact: any MuJoCo contact involving an obstacle geom.
        depth: the deepest penetration among them [m] (>= 0; 0 without contact).
    """

    contact: bool
    depth: float

    def __bool__(self) -> bool:
        return self.contact


_NO_CONTACT = ObstacleContact(False, 0.0)


def _pose3(value: Sequence[float], name: str) -> tuple[float, float, float]:
    x, y, theta = vector("world", f"{name} (x [m], y [m], θ [rad])", value, 3).tolist()
    return x, y, theta


def _circles(obstacles: Sequence[Circle]) -> tuple[Circle, ...]:
    for k, c in enumerate(obstacles, start=1):
        if not isinstance(c, Circle):
            raise ParameterError(f"world: obstacle {k} must be a Circle, got {c!r}")
    return tuple(obstacles)


class World:
    """One platform among cylinders, ready to step.

    Args:
        platform: a loaded :class:`Platform`, or ``"omni3"``, ``"omni4"`` or a path to a vehicle MJCF file (loaded
            through the platform cache).
        obstacles: the cylinders (their ``Circle`` footprints).
        epsilon: the penalty's safety distance ε [m] for the zone visuals, or None for no zones.
        q0: start pose (x [m], y [m], θ [rad]); θ may be any real number (the unwrapped heading starts there).
        timestep: physics step [s].
        physics: changes to the model's physics (integrator, friction, actuators, payload), or None.
        motion: the obstacles' motions (an :class:`~omnisim.core.motion.ObstacleTrack` of these circles), or None:
            all static. A moving obstacle is a mocap body, moved to where its motion puts it after every
            ``mj_step`` (so each step starts with it at its place at ``data.time``); a world without one steps
            ``mj_step`` alone, as before.

    Attributes:
        platform: the platform.
        model, data: the compiled ``MjModel`` (platform and obstacles) and its ``MjData``.
        geometry: the platform's :class:`VehicleGeometry`, read from this compiled model (the chassis at q0). It
            equals ``platform.geometry`` up to rounding (1e-16), which the contact dynamics amplify: the physics
            loop's law and rim-speed conversion use this one, so that a run reproduces to the last bit.
        wheel_actuators: ids of the actuators ``wheel1..N``.
        side_geoms: ids of ``side1..M``; side_radius: their capsule radii [m].
        obstacle_geoms: ids of ``obstacle1..K``; zone_geoms: ids of ``obstacle{k}_zone`` (empty without ε).
        root_qpos: a view of the chassis' free joint in ``data.qpos``: x, y, z [m], then the (w, x, y, z) quaternion.

    Raises:
        ParameterError: a non-finite q0, a timestep or ε that is not a positive finite number, an obstacle that
            is not a Circle. ModelError: a platform that cannot be loaded.
    """

    def __init__(
        self,
        platform: Platform | str | Path = "omni3",
        obstacles: Sequence[Circle] = (),
        epsilon: float | None = None,
        q0: Sequence[float] = (0.0, 0.0, 0.0),
        timestep: float = 0.002,
        physics: PhysicsOverrides | None = None,
        motion: ObstacleTrack | None = None,
    ) -> None:
        self.obstacles: tuple[Circle, ...] = _circles(obstacles)
        if motion is not None and tuple(motion.circles) != self.obstacles:
            raise ParameterError("world: motion must be the ObstacleTrack of the world's obstacles")
        self.motion = motion if motion is not None and motion.moving else None
        self.q0 = _pose3(q0, "q0")
        timestep = finite("world", "timestep", timestep, positive=True, unit="s")
        self.epsilon = None if epsilon is None else finite("world", "epsilon", epsilon, positive=True, unit="m")
        self.platform = platform if isinstance(platform, Platform) else load_platform(platform)
        p = self.platform
        spec = load_spec(p.paths)
        spec.option.timestep = timestep
        # an unstable simulation must show as NaN, not be silently restarted from q0 (MuJoCo's auto-reset)
        spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
        if physics is not None:
            physics.apply(spec, p.geometry.n_wheels)
        chassis = spec.body("chassis")  # there: the platform is validated
        chassis.pos = [self.q0[0], self.q0[1], chassis.pos[2]]
        chassis.quat = yaw_quaternion_wxyz(self.q0[2])
        add_obstacles(spec, self.obstacles, self.epsilon, self.motion, p.adaptation.contact_bit)
        self.model: mujoco.MjModel = compile_spec(spec, p.paths)
        self.data = mujoco.MjData(self.model)
        self.geometry: VehicleGeometry = geometry_from_model(self.model, p.elements, p.name)
        self._bind()
        self.reset()

    @classmethod
    def view(
        cls,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        platform: Platform,
        obstacles: Sequence[Circle],
        epsilon: float | None,
        q0: Sequence[float],
        motion: ObstacleTrack | None,
    ) -> World:
        """A world over another's compiled ``model`` and its ``data``: one vehicle of several in one model
        (:mod:`omnisim.physics.fleet_world`), ``platform`` holding this model's ids of that vehicle. Its owner steps
        and resets the data; the view reads and commands its vehicle, and :meth:`restart_heading` after a reset."""
        v = cls.__new__(cls)
        v.obstacles, v.motion, v.q0, v.epsilon = _circles(obstacles), motion, _pose3(q0, "q0"), epsilon
        v.platform, v.model, v.data = platform, model, data
        v.geometry = geometry_from_model(model, platform.elements, platform.name)
        v._bind()
        v.restart_heading()
        return v

    # --- construction ---------------------------------------------------------------------------------------------
    def _bind(self) -> None:
        m, d, p = self.model, self.data, self.platform
        n = self.geometry.n_wheels
        self.wheel_actuators = np.array(p.elements.wheel_actuators, dtype=np.int32)
        self._wheel_dofs = np.array(p.wheel_dofs, dtype=np.intp)  # intp: int32 fancy indexing is 10x slower
        self.side_geoms = np.array(p.elements.side_geoms, dtype=np.int32)
        self.side_radius = np.array(p.side_radius)
        self.obstacle_geoms = np.array(
            [m.geom(f"obstacle{k}").id for k in range(1, len(self.obstacles) + 1)], dtype=np.int32
        )
        self.zone_geoms = np.array(
            [m.geom(f"obstacle{k}_zone").id for k in range(1, len(self.obstacles) + 1)] if self.epsilon else [],
            dtype=np.int32,
        )
        self._qadr = p.root_qposadr
        self.root_qpos = d.qpos[self._qadr : self._qadr + 7]  # views into mjData: no copies on the hot path
        self._qvel = d.qvel
        self._root_qvel = d.qvel[p.root_dofadr : p.root_dofadr + 6]
        a0 = int(self.wheel_actuators[0])
        if np.array_equal(self.wheel_actuators, np.arange(a0, a0 + n)):
            self._ctrl = d.ctrl[a0 : a0 + n]
        else:  # not contiguous: a fancy-index write on every call
            self._ctrl = None
        radii = self.geometry.wheel_radii
        # one radius: the scalar (the paper's platform, bit for bit as before); else one per wheel
        self._inv_r = 1.0 / self.geometry.wheel_radius if np.ptp(radii) == 0.0 else 1.0 / radii
        self._held = (
            (np.array([a for a, _ in p.held_ctrl], dtype=np.intp), np.array([c for _, c in p.held_ctrl]))
            if p.held_ctrl
            else None
        )
        self._obstacle_set = frozenset(self.obstacle_geoms.tolist())
        self._cos_tilt = math.cos(MAX_TILT)
        self._set_contact_screen()
        #: (obstacle index k from 0, its mocap id) of each moving obstacle
        self.movers: tuple[tuple[int, int], ...] = ()
        if self.motion is not None:
            self.movers = tuple((k, int(m.body_mocapid[m.body(f"obstacle{k + 1}").id])) for k in self.motion.moving)
            self._mover_k = np.array([k for k, _ in self.movers], dtype=np.intp)
            self._mover_ids = np.array([i for _, i in self.movers], dtype=np.intp)
            self.step = self._step_moving  # type: ignore[method-assign]  # static worlds keep the bare mj_step
            motions = [self.motion.motions[k] for k in self.motion.moving]
            self._linear: tuple[np.ndarray, np.ndarray] | None = None
            if all(isinstance(mo, ConstantVelocity) for mo in motions):
                vel = np.array([mo.velocity for mo in motions], dtype=float)  # type: ignore[union-attr]
                self._linear = (self.motion.centers(0.0)[self._mover_k], vel)

    def _set_contact_screen(self) -> None:
        far = self.platform.reach + _CONTACT_MARGIN
        self._contact_screen = [(c.center[0], c.center[1], c.radius + far) for c in self.obstacles]

    def obstacle_centers(self) -> np.ndarray:
        """Every obstacle's centre now (K, 2) [m]: the moving ones' mocap positions, the static ones' centres."""
        out = np.array([c.center for c in self.obstacles], dtype=float).reshape(-1, 2)
        if self.movers:
            out[self._mover_k] = self.data.mocap_pos[self._mover_ids, :2]
        return out

    def _step_moving(self, n: int = 1) -> None:
        """``n`` physics steps, the moving obstacles moved to their place at ``data.time`` after each."""
        m, d, track = self.model, self.data, self.motion
        pos, ids, ks = d.mocap_pos, self._mover_ids, self._mover_k
        linear = self._linear
        for _ in range(n):
            mujoco.mj_step(m, d)
            if linear is not None:  # constant velocities: p(t) = p(0) + v t, no call into the track
                pos[ids, :2] = linear[0] + linear[1] * d.time
            else:
                pos[ids, :2] = track.centers(d.time)[ks]

    def place(self, obstacles: Sequence[Circle], start: Sequence[float]) -> None:
        """Move the obstacles (as many as the world was built with) and the start pose q0, without recompiling.

        The obstacles' cylinders and safety zones get the new centres and radii, the contact screen follows, and the
        next :meth:`reset` starts at ``start`` (x [m], y [m], θ [rad]). Call :meth:`reset` before stepping.
        """
        obstacles = _circles(obstacles)
        if self.motion is not None:
            raise ParameterError("world: place() moves static obstacles; this world has moving ones")
        if len(obstacles) != len(self.obstacles):
            raise ParameterError(
                f"world: built with {len(self.obstacles)} obstacles, cannot place {len(obstacles)} (the count is fixed)"
            )
        q0 = _pose3(start, "start")
        m = self.model
        for k, c in enumerate(obstacles):
            g = int(self.obstacle_geoms[k])
            half = c.radius + OBSTACLE_EXTRA_HALF_HEIGHT
            m.body_pos[int(m.geom_bodyid[g])] = (c.center[0], c.center[1], 0.0)
            m.geom_size[g] = (c.radius, half, 0.0)
            m.geom_rbound[g] = math.hypot(c.radius, half)
            m.geom_aabb[g] = (0.0, 0.0, 0.0, c.radius, c.radius, half)
            if len(self.zone_geoms):
                z = int(self.zone_geoms[k])
                zr, zh = c.radius + float(self.epsilon), float(m.geom_size[z, 1])
                m.geom_size[z, 0] = zr
                m.geom_rbound[z] = math.hypot(zr, zh)
                m.geom_aabb[z] = (0.0, 0.0, 0.0, zr, zr, zh)
        m.qpos0[:] = self.rest_qpos(q0)
        self.obstacles = obstacles
        self.q0 = q0
        self._set_contact_screen()

    # --- hot path -------------------------------------------------------------------------------------------------
    def set_rim_speeds(self, u: np.ndarray | Sequence[float]) -> None:
        """Command the wheels' rim speeds u [m/s]: the velocity actuators get ω_i = u_i / r_i [rad/s].

        Commands beyond the actuators' ``ctrlrange`` are clamped by MuJoCo (±20 rad/s, i.e. ±2 m/s, for the
        built-in models).
        """
        if self._ctrl is not None:
            np.multiply(u, self._inv_r, out=self._ctrl)
        else:
            self.data.ctrl[self.wheel_actuators] = np.asarray(u, dtype=float) * self._inv_r

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` steps (``mj_step``)."""
        mujoco.mj_step(self.model, self.data, n)

    def pose(self) -> np.ndarray:
        """The pose (x [m], y [m], θ [rad]) of the chassis, θ unwrapped continuously since the last reset.

        The unwrap assumes the heading turns by less than π between two calls (at 100 Hz: below 314 rad/s).
        """
        x, y, _, w, qx, qy, qz = self.root_qpos.tolist()
        return np.array((x, y, self._unwrapped((w, qx, qy, qz))))

    def pose_rate(self) -> np.ndarray:
        """The world-frame pose rate (ẋ [m/s], ẏ [m/s], θ̇ [rad/s]) of the chassis (θ̇: world-z angular rate)."""
        return self._rate(self.root_qpos[3:7].tolist())

    def pose_and_rate(self) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`pose` and :meth:`pose_rate` of the same instant, the state read once (the physics loop's)."""
        x, y, _, w, qx, qy, qz = self.root_qpos.tolist()
        quat = (w, qx, qy, qz)
        return np.array((x, y, self._unwrapped(quat))), self._rate(quat)

    def _unwrapped(self, quat: tuple[float, float, float, float]) -> float:
        """The heading θ [rad] of the (w, x, y, z) orientation, unwrapped from the last call's."""
        yaw = yaw_of(quat)
        self._theta += wrap_angle(yaw - self._last_yaw)
        self._last_yaw = yaw
        return self._theta

    def _rate(self, quat: Sequence[float]) -> np.ndarray:
        """The world-frame pose rate at orientation ``quat`` (w, x, y, z) from the root's velocities."""
        vx, vy, _, wx, wy, wz = self._root_qvel.tolist()
        return np.array((vx, vy, yaw_rate(quat, (wx, wy, wz))))

    def wheel_rates(self) -> np.ndarray:
        """The wheels' measured angular rates ω_i [rad/s] (a new array)."""
        return self._qvel[self._wheel_dofs]

    # --- state ----------------------------------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the start pose q0 at rest, wheels commanded to 0, heading unwrap restarted at q0's θ."""
        mujoco.mj_resetData(self.model, self.data)
        if self._held is not None:  # actuators that are not wheels (a kicker, an arm) hold their initial targets
            self.data.ctrl[self._held[0]] = self._held[1]
        mujoco.mj_forward(self.model, self.data)
        self.restart_heading()

    def restart_heading(self) -> None:
        """Start the heading unwrap again at q0's θ (with the state back at q0)."""
        self._theta = self.q0[2]
        self._last_yaw = wrap_angle(self.q0[2])

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        return float(self.data.time)

    def height(self) -> float:
        """Height of the chassis origin (the axle plane) above the floor [m]."""
        return float(self.root_qpos[2])

    def tilt(self) -> tuple[float, float]:
        """Roll and pitch of the chassis [rad] (Z-Y-X Euler angles, the heading removed)."""
        return roll_pitch(self.root_qpos[3:7].tolist())

    def obstacle_contact(self) -> ObstacleContact:
        """Contacts of the last step involving an obstacle geom: whether any, and the deepest penetration [m]."""
        ncon = self.data.ncon
        if ncon == 0 or not self._contact_screen:
            return _NO_CONTACT
        x, y = self.root_qpos[:2].tolist()
        if not self.movers and all(math.hypot(x - cx, y - cy) > far for cx, cy, far in self._contact_screen):
            return _NO_CONTACT  # every obstacle out of the platform's reach: skip the contact list
        contacts = self.data.contact
        obstacle = self._obstacle_set  # a few contacts: Python beats numpy's small-array calls here
        hit = [i for i, (g1, g2) in enumerate(contacts.geom[:ncon].tolist()) if g1 in obstacle or g2 in obstacle]
        if not hit:
            return _NO_CONTACT
        dist = contacts.dist[:ncon].tolist()
        return ObstacleContact(True, max(0.0, -min(dist[i] for i in hit)))

    def diverged(self, q: np.ndarray) -> str | None:
        """Why the physics must stop now, or None: a non-finite pose ``q`` (the last :meth:`pose`), a MuJoCo
        warning, or the chassis tipped past :data:`MAX_TILT` (its z axis more than 30° off the vertical)."""
        if not (math.isfinite(q[0]) and math.isfinite(q[1]) and math.isfinite(q[2])):
            return "the pose is not finite"
        if any(self.data.warning.number.tolist()):
            return "MuJoCo warning " + ", ".join(n for n, c in self.warnings().items() if c)
        _, qx, qy, _ = self.root_qpos[3:7].tolist()
        if 1.0 - 2.0 * (qx * qx + qy * qy) < self._cos_tilt:  # the chassis z axis' vertical component
            roll, pitch = self.tilt()
            return f"the chassis tipped over (roll {math.degrees(roll):.1f}°, pitch {math.degrees(pitch):.1f}°)"
        return None

    def warnings(self) -> dict[str, int]:
        """MuJoCo's warning counters since the last reset, by name (``mjWARN_INERTIA`` ...), zeros included."""
        names = [n for n in mujoco.mjtWarning.__members__ if n != "mjNWARNING"]
        return {name: int(self.data.warning[i].number) for i, name in enumerate(names)}

    def rest_qpos(self, q: Sequence[float]) -> np.ndarray:
        """A full ``qpos`` with the chassis at pose q (upright, at its start height) and every other joint at rest."""
        qpos = self.model.qpos0.copy()
        qpos[self._qadr] = q[0]
        qpos[self._qadr + 1] = q[1]
        qpos[self._qadr + 3 : self._qadr + 7] = yaw_quaternion_wxyz(q[2])
        return qpos


def add_obstacles(
    spec: mujoco.MjSpec,
    obstacles: Sequence[Circle],
    epsilon: float | None,
    motion: ObstacleTrack | None,
    contact_bits: int,
) -> None:
    """Add the obstacles to a scene spec: ``obstacle{k}`` (k from 1) a static body, or a mocap body at its place at
    t = 0 when ``motion`` moves it, with its cylinder and, with ε [m], its visual zone ``obstacle{k}_zone``.

    ``contact_bits``: the floor's bits that the platforms' geoms have in their conaffinity
    (:mod:`omnisim.physics.adapter`), which the obstacles' contype gets too.
    """
    movers = set(motion.moving) if motion is not None else set()
    start = motion.centers(0.0) if motion is not None else None
    obstacle_geom = {**_OBSTACLE_GEOM, "contype": BIT_OBSTACLE | contact_bits}
    for k, c in enumerate(obstacles, start=1):  # a static cylinder per obstacle and, with ε, its zone
        if k - 1 in movers:  # a mocap body, at its place at t = 0
            x0, y0 = start[k - 1].tolist()  # type: ignore[index]
            body = spec.worldbody.add_body(name=f"obstacle{k}", pos=[x0, y0, 0.0], mocap=True)
        else:
            body = spec.worldbody.add_body(name=f"obstacle{k}", pos=[c.center[0], c.center[1], 0.0])
        half = c.radius + OBSTACLE_EXTRA_HALF_HEIGHT
        body.add_geom(name=f"obstacle{k}", size=[c.radius, half, 0.0], **obstacle_geom)
        if epsilon is not None:
            body.add_geom(name=f"obstacle{k}_zone", size=[c.radius + epsilon, 0.002, 0.0], **_ZONE_GEOM)
