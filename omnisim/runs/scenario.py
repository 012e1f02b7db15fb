"""A validated scenario: its spec, the file it came from and its platform, with what they imply.

A :class:`Scenario` is configuration: the controller, the obstacle fields and the world of a run are built from it
by :mod:`omnisim.runs.build`. It is made by :func:`omnisim.runs.loading.load_scenario` (or ``scenario_from_mapping``)
and checks at construction that its run name (the ``name`` key or the file's stem) can name a folder inside the
output folder, that neither the start nor the goal overlaps an obstacle (a side crossing it, or the outline
enclosing it) or, with a penalty, lies inside a safety zone (c^j < ε), and that the trace of a run fits
:data:`MAX_TRACE_VALUES`.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from omnisim.core.calibration import believed_geometry
from omnisim.core.control import auto_penalty
from omnisim.core.motion import ConstantVelocity, Motion, ObstacleTrack, WaypointPath
from omnisim.core.obstacles import Circle, CircleField
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import GeometryError, ScenarioError
from omnisim.runs.messages import file_label, short_repr
from omnisim.runs.schema import MotionSpec, ScenarioSpec, parse_spec, run_name_problem

if TYPE_CHECKING:
    from omnisim.physics.platform import Platform

#: The most constraint values of one trace, control instants × sides × obstacles (each takes 40 bytes).
MAX_TRACE_VALUES = 20_000_000


class Scenario:
    """A validated scenario.

    Attributes:
        spec: the validated :class:`ScenarioSpec`.
        path: the file it came from (None when built from a mapping).
        name: the run's name.
        platform: the platform model, loaded.

    Raises:
        ScenarioError: a file stem that cannot be a run name (without a ``name`` key), a start or a goal that
            overlaps an obstacle or lies inside a safety zone, a trace beyond :data:`MAX_TRACE_VALUES`.
    """

    def __init__(self, spec: ScenarioSpec, path: Path | None, platform: Platform) -> None:
        self.spec = spec
        self.path = path
        self.name = spec.name or (path.stem if path else "scenario")
        self.platform = platform
        if spec.name is None and (problem := run_name_problem(self.name)) is not None:
            raise ScenarioError(
                f"{self.where}: key 'name': absent, and the file's stem {short_repr(self.name)} cannot be the run "
                f"name: {problem}; give a name key"
            )
        self._check_size()
        self._check_poses()
        self._check_calibration()

    def __repr__(self) -> str:
        return f"Scenario({self.name!r}, vehicle={self.vehicle!r}, path={str(self.path) if self.path else None!r})"

    @property
    def where(self) -> str:
        """The scenario's file, or ``"scenario"``, for messages."""
        return file_label(self.path) if self.path else "scenario"

    @property
    def vehicle(self) -> str:
        """The platform as scenarios and metrics name it: built-in name or absolute path."""
        return self.platform.vehicle

    @property
    def geometry(self) -> VehicleGeometry:
        """The platform's geometry."""
        return self.platform.geometry

    def override(self, **blocks: dict[str, Any]) -> Scenario:
        """A copy with some keys of some blocks replaced, validated again, e.g. ``override(controller={"loop": ...})``.

        Raises:
            ScenarioError: when the result is not a valid scenario (names the key and the value).
        """
        data = self.spec.model_dump()
        for block, changes in blocks.items():
            if block not in data or not isinstance(data[block], dict):
                raise ScenarioError(f"{self.where}: key {block!r}: not a block that can be overridden")
            data[block] = data[block] | changes
        return Scenario(parse_spec(data, self.where), self.path, self.platform)

    def mapping(self, exclude_defaults: bool = False) -> dict[str, Any]:
        """The scenario as a document (JSON types), every default filled in or, ``exclude_defaults``, left out."""
        return self.spec.model_dump(mode="json", exclude_defaults=exclude_defaults)

    @property
    def start(self) -> np.ndarray:
        """q0 (3,) [m, m, rad]."""
        return np.array(self.spec.start, dtype=float)

    @property
    def goal(self) -> np.ndarray:
        """q_f (3,) [m, m, rad]."""
        return np.array(self.spec.goal, dtype=float)

    @cached_property
    def obstacles(self) -> tuple[Circle, ...]:
        """The obstacle circles."""
        return tuple(Circle(tuple(o.center), o.radius) for o in self.spec.obstacles)

    @cached_property
    def obstacle_track(self) -> ObstacleTrack:
        """The obstacles with their motions (None for a static one): where each is at any time."""
        return ObstacleTrack(self.obstacles, tuple(_motion(o.motion) for o in self.spec.obstacles))

    @property
    def moving(self) -> bool:
        """Whether some obstacle moves."""
        return bool(self.obstacle_track.moving)

    @cached_property
    def known_track(self) -> ObstacleTrack:
        """The obstacles on the map with their motions: what ``ControlInput.obstacles`` and the twin see."""
        track = self.obstacle_track
        return ObstacleTrack(tuple(track.circles[k] for k in self.known), tuple(track.motions[k] for k in self.known))

    @cached_property
    def known(self) -> tuple[int, ...]:
        """The indices of the obstacles on the map (``known: true``, the default)."""
        return tuple(k for k, o in enumerate(self.spec.obstacles) if o.known)

    @cached_property
    def known_obstacles(self) -> tuple[Circle, ...]:
        """The circles on the map: what planners get in ``ControlInput.obstacles``, and what the map's constraints
        (``perception.source: map``) and the twin measure. Every obstacle, known or not, is in the physics."""
        return tuple(self.obstacles[k] for k in self.known)

    @cached_property
    def hull_geometry(self) -> VehicleGeometry:
        """The platform's geometry with the convex hull of its colliding geoms as the outline
        (:func:`omnisim.physics.hull.hull_outline`): what ``min_clearance_hull`` measures."""
        from omnisim.physics.hull import hull_outline  # the physics layer, loaded only where a hull is needed

        return replace(self.geometry, outline=hull_outline(self.platform))

    @property
    def outline_geometry(self) -> VehicleGeometry:
        """The geometry whose outline the constraints measure (``controller.outline``): the sides or the hull."""
        return self.hull_geometry if self.spec.controller.outline == "hull" else self.geometry

    @property
    def rangefinder(self) -> bool:
        """Whether the physics loop's constraints come from a range scan (``perception.source: rangefinder``)."""
        return self.spec.perception.source == "rangefinder"

    @property
    def epsilon(self) -> float | None:
        """ε [m], or None without a penalty."""
        pen = self.spec.controller.penalty
        return None if pen is None else pen.epsilon

    @cached_property
    def penalty_c(self) -> float | None:
        """The penalty strength actually used: the given c, or for 'auto' the bound (14) at the start."""
        pen = self.spec.controller.penalty
        if pen is None:
            return None
        if pen.c != "auto":
            return float(pen.c)
        d0 = CircleField(self.geometry, self.obstacles).evaluate(self.start).distance if self.obstacles else ()
        return auto_penalty(self.spec.controller.yardstick_gains, self.start - self.goal, pen.epsilon, d0)

    @property
    def steps_per_control(self) -> int:
        """Physics steps between two control instants: 1 / (rate · timestep), a whole number by validation."""
        return round(1.0 / (self.spec.controller.rate * self.spec.simulation.timestep))

    def _check_calibration(self) -> None:
        try:
            believed_geometry(self.geometry, **self.spec.calibration.model_dump())
        except GeometryError as exc:
            raise ScenarioError(f"{self.where}: key 'calibration': {exc}") from None

    def _check_size(self) -> None:
        sim = self.spec.simulation
        samples = round(sim.duration * self.spec.controller.rate) + 1
        values = samples * self.geometry.n_sides * len(self.spec.obstacles)
        if values > MAX_TRACE_VALUES:
            raise ScenarioError(
                f"{self.where}: key 'obstacles': {len(self.spec.obstacles)} obstacles × {self.geometry.n_sides} sides "
                f"over {samples} control instants are {values:.3g} constraint values, more than "
                f"{MAX_TRACE_VALUES:.3g} ({40 * values / 2**30:.2g} GiB a trace): fewer obstacles or a shorter run"
            )

    def _check_poses(self) -> None:
        """The start against every obstacle where it is at t = 0, the goal against the static ones (a moving
        obstacle may pass over the goal: the run says what came of it)."""
        if not self.obstacles:
            return
        track = self.obstacle_track
        at_start = track.circles_at(0.0)
        static = [k for k, m in enumerate(track.motions) if m is None]
        eps = self.epsilon
        for key, q, index in (("start", self.start, list(range(len(at_start)))), ("goal", self.goal, static)):
            if not index:
                continue
            circles = [at_start[k] for k in index]
            dist = CircleField(self.geometry, circles).evaluate(q).distance
            for i in self.geometry.enclosed(q, [c.center for c in circles]):
                k = index[i]
                ob = at_start[k]
                raise ScenarioError(
                    f"{self.where}: key '{key}': the platform at {list(map(float, q))} overlaps obstacles[{k}] "
                    f"(center {list(ob.center)}, radius {ob.radius}): the center lies inside its outline"
                )
            j = int(np.argmin(dist))
            k = index[j // self.geometry.n_sides]
            ob = at_start[k]
            obstacle = f"obstacles[{k}] (center {list(ob.center)}, radius {ob.radius})"
            if dist[j] <= 0.0:
                raise ScenarioError(
                    f"{self.where}: key '{key}': the platform at {list(map(float, q))} overlaps {obstacle} "
                    f"(signed distance {dist[j]:.4g} m)"
                )
            if eps is not None and dist[j] < eps:
                raise ScenarioError(
                    f"{self.where}: key '{key}': the platform at {list(map(float, q))} lies inside the safety zone of "
                    f"{obstacle}: distance {dist[j]:.4g} m < epsilon {eps} m"
                )


def _motion(spec: MotionSpec | None) -> Motion | None:
    """The core motion of an obstacle's ``motion`` block (None: static)."""
    if spec is None:
        return None
    if spec.waypoints is not None:
        return WaypointPath(tuple(tuple(p) for p in spec.waypoints), float(spec.speed or 0.0), spec.loop)
    if spec.velocity is not None:
        return ConstantVelocity(tuple(spec.velocity), spec.at)
    speed, heading = float(spec.speed or 0.0), float(spec.heading or 0.0)
    return ConstantVelocity((speed * math.cos(heading), speed * math.sin(heading)), spec.at)
