"""Several platforms on one floor: one ``MjModel`` holding every vehicle and the obstacles, one view per vehicle.

:class:`FleetWorld` compiles the first vehicle's scene (floor, light, its platform, as a
:class:`~omnisim.physics.world.World` would) with every other vehicle's chassis subtree attached to the world body
under the prefix ``<name>/`` (``MjSpec`` attach: its joints, actuators and sensors come with it), then the obstacles
(static cylinders, or mocap bodies moved at every step, exactly as in a single world). Each vehicle has a
:class:`~omnisim.physics.world.World` *view* (:attr:`FleetWorld.views`): the same model and data, its own ids (read by
:func:`~omnisim.physics.elements.validate_model` with its prefix), so its pose, pose rate, wheel rates and actuator
writes are those of a single world. The fleet steps once for all (:meth:`FleetWorld.step`).

Contact: each vehicle keeps its author's collision bits among its own geoms; the floor and the obstacles collide
with every vehicle (their contype gets every vehicle's free bit, as in a single world); and vehicles collide with
each other through one more free bit per vehicle (a vehicle's colliding geoms get its bit in contype and every other
vehicle's in conaffinity), so no new contact appears inside one vehicle. :meth:`FleetWorld.contacts` says, per
vehicle, whether it touched an obstacle or another vehicle at the last step, and how deep.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import mujoco
import numpy as np

from omnisim.core.motion import ObstacleTrack
from omnisim.core.obstacles import Circle
from omnisim.core.rotation import yaw_quaternion_wxyz
from omnisim.errors import ModelError, ParameterError
from omnisim.physics.elements import validate_model
from omnisim.physics.model import compile_spec, load_spec
from omnisim.physics.overrides import PhysicsOverrides
from omnisim.physics.platform import Platform, held_targets
from omnisim.physics.subtree import in_subtree
from omnisim.physics.world import World, add_obstacles

#: The most vehicles one model holds: one free contact bit each (bits 4..30, less the platforms' own).
MAX_FLEET = 16


def _colliding(geoms: Sequence[mujoco.MjsGeom]) -> list[mujoco.MjsGeom]:
    return [g for g in geoms if g.contype or g.conaffinity]


class FleetWorld:
    """Several platforms among cylinders, ready to step.

    Args:
        platforms: the vehicles' loaded platforms, in order.
        names: their names (unique; the prefix ``<name>/`` of each but the first in the model).
        starts: their start poses (x [m], y [m], θ [rad]).
        obstacles, epsilon, timestep, physics, motion: as for :class:`~omnisim.physics.world.World` (``physics``
            applies to every vehicle).

    Attributes:
        model, data: the compiled model (every vehicle, the obstacles) and its data.
        views: one :class:`World` per vehicle over ``model`` and ``data`` (never step or reset a view: the fleet does).
        obstacle_geoms: ids of ``obstacle1..K``.

    Raises:
        ParameterError: names not unique, lengths that differ, more than :data:`MAX_FLEET` vehicles.
        ModelError: no free contact bit left for a vehicle.
    """

    def __init__(
        self,
        platforms: Sequence[Platform],
        names: Sequence[str],
        starts: Sequence[Sequence[float]],
        obstacles: Sequence[Circle] = (),
        epsilon: float | None = None,
        timestep: float = 0.002,
        physics: PhysicsOverrides | None = None,
        motion: ObstacleTrack | None = None,
    ) -> None:
        if not (len(platforms) == len(names) == len(starts)) or not platforms:
            raise ParameterError("fleet: platforms, names and starts must be as many, at least one")
        if len(set(names)) != len(names):
            raise ParameterError(f"fleet: vehicle names must be unique, got {list(names)}")
        if len(platforms) > MAX_FLEET:
            raise ParameterError(f"fleet: at most {MAX_FLEET} vehicles, got {len(platforms)}")
        self.names = tuple(names)
        self.prefixes = tuple("" if i == 0 else f"{n}/" for i, n in enumerate(names))
        first = platforms[0]
        spec = load_spec(first.paths)
        spec.option.timestep = float(timestep)
        spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
        floor = spec.geom("floor")
        bits = 0
        chassis_bodies = []
        for i, (p, q0) in enumerate(zip(platforms, starts, strict=True)):
            if i == 0:
                if physics is not None:  # each vehicle's own spec, before the others are attached
                    physics.apply(spec, p.geometry.n_wheels)
                body = spec.body("chassis")
            else:
                child = load_spec(p.paths)
                if physics is not None:
                    physics.apply(child, p.geometry.n_wheels)
                frame = spec.worldbody.add_frame()
                body = frame.attach_body(child.body("chassis"), self.prefixes[i], "")
            body.pos = [float(q0[0]), float(q0[1]), body.pos[2]]
            body.quat = yaw_quaternion_wxyz(float(q0[2]))
            bits |= p.adaptation.contact_bit
            chassis_bodies.append(body)
        floor.contype = int(floor.contype) | bits
        self._vehicle_bits(chassis_bodies)
        self.obstacles = tuple(obstacles)
        self.motion = motion if motion is not None and motion.moving else None
        add_obstacles(spec, self.obstacles, epsilon, self.motion, bits)
        self.model = compile_spec(spec, first.paths)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.views = tuple(
            self._view(p, prefix, q0, epsilon) for p, prefix, q0 in zip(platforms, self.prefixes, starts, strict=True)
        )
        wheels = [a for v in self.views for a in v.platform.elements.wheel_actuators]
        held = held_targets(m, replace(self.views[0].platform.elements, wheel_actuators=tuple(wheels)))
        self._held = (np.array([a for a, _ in held], dtype=np.intp), np.array([c for _, c in held])) if held else None
        self.obstacle_geoms = self.views[0].obstacle_geoms
        self.step = self.views[0].step  # mj_step, the moving obstacles moved after each (the view's own method)
        # per vehicle: its colliding geoms, and the geoms it may touch (obstacles, every other vehicle's)
        self._mine: list[frozenset[int]] = []
        for v in self.views:
            root = v.platform.elements.chassis
            self._mine.append(
                frozenset(
                    g
                    for g in range(m.ngeom)
                    if (m.geom_contype[g] or m.geom_conaffinity[g]) and in_subtree(m, int(m.geom_bodyid[g]), root)
                )
            )
        self._owner = {g: i for i, mine in enumerate(self._mine) for g in mine}
        self._obstacle_set = frozenset(self.obstacle_geoms.tolist())
        self.reset()

    def _vehicle_bits(self, chassis_bodies: list[mujoco.MjsBody]) -> None:
        """One free contact bit per vehicle: in its own colliding geoms' contype, in every other's conaffinity."""
        geoms = [_colliding(b.find_all(mujoco.mjtObj.mjOBJ_GEOM)) for b in chassis_bodies]
        used = 0
        for gs in geoms:
            for g in gs:
                used |= int(g.contype) | int(g.conaffinity)
        free = [1 << k for k in range(4, 31) if not used & (1 << k)]
        if len(free) < len(geoms):
            raise ModelError(f"fleet: {len(geoms)} vehicles need as many free contact bits, {len(free)} are free")
        every = 0
        for b in free[: len(geoms)]:
            every |= b
        for gs, b in zip(geoms, free, strict=False):
            for g in gs:
                g.contype = int(g.contype) | b
                g.conaffinity = int(g.conaffinity) | (every & ~b)

    def _view(self, p: Platform, prefix: str, q0: Sequence[float], epsilon: float | None) -> World:
        """A :class:`World` over the fleet's model and data, with this vehicle's ids."""
        m = self.model
        e = validate_model(m, f"{p.paths.label} as {prefix or 'the first vehicle'}", prefix)
        mine = replace(
            p,
            model=m,
            elements=e,
            root_qposadr=int(m.jnt_qposadr[e.root]),
            root_dofadr=int(m.jnt_dofadr[e.root]),
            wheel_dofs=tuple(int(m.jnt_dofadr[j]) for j in e.wheel_joints),
            held_ctrl=(),
        )
        return World.view(m, self.data, mine, self.obstacles, epsilon, q0, self.motion)

    def reset(self) -> None:
        """Every vehicle back to its start at rest, wheels commanded to 0, the other actuators at their targets."""
        mujoco.mj_resetData(self.model, self.data)
        if self._held is not None:
            self.data.ctrl[self._held[0]] = self._held[1]
        mujoco.mj_forward(self.model, self.data)
        for v in self.views:
            v.restart_heading()

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        return float(self.data.time)

    def contacts(self) -> list[tuple[bool, float, bool]]:
        """Per vehicle, at the last step: (touched an obstacle or another vehicle, the deepest penetration [m],
        touched another vehicle)."""
        out = [(False, 0.0, False)] * len(self.views)
        ncon = self.data.ncon
        if ncon == 0:
            return out
        con = self.data.contact
        pairs = con.geom[:ncon].tolist()
        dist = con.dist[:ncon].tolist()
        owner, obstacle = self._owner, self._obstacle_set
        state = [[False, 0.0, False] for _ in self.views]
        for (g1, g2), dd in zip(pairs, dist, strict=True):
            a, b = owner.get(g1), owner.get(g2)
            hits: list[tuple[int, bool]] = []
            if a is not None and b is not None and a != b:
                hits = [(a, True), (b, True)]
            elif a is not None and g2 in obstacle:
                hits = [(a, False)]
            elif b is not None and g1 in obstacle:
                hits = [(b, False)]
            for i, vehicle in hits:
                s = state[i]
                s[0] = True
                s[1] = max(s[1], max(0.0, -dd))
                s[2] = s[2] or vehicle
        return [(bool(s[0]), float(s[1]), bool(s[2])) for s in state]
