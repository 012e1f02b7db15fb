"""The loops of several vehicles: the physics (one MuJoCo model, every vehicle in it) and the twin (every ideal
vehicle integrated together), each vehicle at its own control rate, into one Trace per vehicle.

Time runs in physics steps (``simulation.timestep``): vehicle i acts every 1 / (rate_i · timestep) steps, at its own
control instants k / rate_i. At an instant, the vehicles due measure first, then decide: each gets the constraints of
the obstacles (the MuJoCo field of its own sides on the physics, as a single vehicle's; the twin's analytic field on
the twin) followed by those of every other vehicle's disc where that vehicle is now, with its velocity
(:mod:`omnisim.core.fleet`; on the physics its measured pose and rate, on the twin its ideal ones), within the
penalty's reach ε, and ``ControlInput.obstacles`` lists those discs after the obstacles. Without a penalty a vehicle
sees neither (law (7) avoids nothing). With ``perception.source: rangefinder`` each vehicle's own range scanner
(:mod:`omnisim.physics.rangefinder`) sees the other vehicles' geoms as it sees obstacles, and the physics adds no
discs. Its command is held until its next instant.

The physics loop is the direct loop of :mod:`omnisim.runs.physics_loop` for each vehicle (sensor noise, latency and
rate per vehicle, seeded by the scenario's seed and the vehicle's index), its contact flag set by a contact with an
obstacle *or another vehicle* (:meth:`~omnisim.physics.fleet_world.FleetWorld.contacts`). The twin is the
sampled-and-held twin of :mod:`omnisim.core.held_twin` for every vehicle, including the built-in laws (whose single
twin is integrated continuously): the vehicles interact only at control instants. A run that diverges or whose
controller fails stops every vehicle there; the traces carry ``info["error"]`` naming the vehicle.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from omnisim.core.calibration import believed_geometry, rim_speed_scale
from omnisim.core.controller import ControllerFailure
from omnisim.core.driver import ControllerDriver
from omnisim.core.fleet import fleet_constraints, outline_radius, vehicle_discs
from omnisim.core.held_twin import held_step
from omnisim.core.kinematics import jacobian, pose_rates
from omnisim.core.moving_field import constraints_at
from omnisim.core.sensing import PoseSensor
from omnisim.core.trace import Trace, TraceBuilder, sample_times
from omnisim.core.vehicle import VehicleGeometry
from omnisim.physics.fleet_world import FleetWorld
from omnisim.physics.overrides import PhysicsOverrides
from omnisim.runs import build
from omnisim.runs.fleet_scenario import FleetScenario
from omnisim.runs.scan_schedule import ScanSchedule
from omnisim.runs.scenario import Scenario

#: Added to the scenario's seed, times the vehicle's index, for each vehicle's pose-sensor generator.
VEHICLE_SEED_STREAM = 7919


@dataclass
class _Agent:
    """One vehicle in a loop: its scenario, geometry, controller driver, rows and schedule."""

    scenario: Scenario
    geometry: VehicleGeometry
    outline: VehicleGeometry  # the sides the other vehicles' discs are measured from (the hull with outline: hull)
    outline_reach: float  # the outline's radius about the chassis origin [m]
    driver: ControllerDriver
    rows: TraceBuilder
    times: np.ndarray
    every: int  # physics steps per control period
    radius: float  # its disc's radius [m]
    reach: float  # how far it sees the other vehicles' discs [m] (ε; 0 without a penalty: not at all)
    k: int = 0
    u: np.ndarray | None = None

    @property
    def done(self) -> bool:
        return self.k >= self.times.shape[0]

    @property
    def next_step(self) -> int:
        return self.k * self.every


def _agent(
    sc: Scenario,
    geometry: VehicleGeometry,
    believed: VehicleGeometry,
    n_obs: int,
    others: int,
    discs: bool = True,
    physics: bool = False,
) -> _Agent:
    """One vehicle's loop state; ``discs``: it sees the others as discs (not with a range scanner: it scans them);
    ``physics``: its trace gets the measured wheel speeds."""
    spec = sc.spec
    times = sample_times(spec.simulation.duration, spec.controller.rate)
    reach = (sc.epsilon or 0.0) if discs else 0.0
    outline = sc.hull_geometry if spec.controller.outline == "hull" else geometry  # as the obstacles' field's
    n_con = n_obs + (outline.n_sides * others if reach > 0 else 0)
    driver = ControllerDriver(
        build.controller(sc, believed),
        spec.controller.law,
        geometry.n_wheels,
        spec.controller.u_max,
        times,
        sc.known_track,
        build.yardstick(sc, believed),
    )
    extra = {"wheel_speed": (geometry.n_wheels,)} if physics else None
    rows = TraceBuilder(times, geometry.n_wheels, n_con, extra=extra)
    radius = outline_radius(sc.outline_geometry)  # the disc the others see: the hull's with controller.outline: hull
    return _Agent(
        sc, geometry, outline, outline_radius(outline), driver, rows, times, sc.steps_per_control, radius, reach
    )


def _discs(agents: list[_Agent], me: int, poses: list[np.ndarray], rates: list[np.ndarray]) -> tuple:
    a = agents[me]
    if a.reach <= 0.0:
        return ()
    return vehicle_discs(poses, rates, [b.radius for b in agents], me)


def _finish(a: _Agent, mode: str, info: dict[str, object], error: str | None, extra: dict | None = None) -> Trace:
    sc = a.scenario
    n = max(a.k, 1)
    info = {**info, **a.driver.info(), "epsilon": sc.epsilon, "penalty_c": sc.penalty_c, "loop": "direct"}
    if error is not None:
        info["error"] = error
    cols = {**a.driver.columns(n), **(extra or {})}
    qdot = None if mode == "physics" else pose_rates(a.geometry, a.rows.q[:n, 2], a.rows.u[:n])
    return a.rows.build(
        mode,  # type: ignore[arg-type]
        sc.goal,
        sc.spec.controller.u_max,
        build.clearance_field(sc, a.geometry),
        n=n,
        qdot=qdot,
        extra=cols,
        info=info,
    )


def run_fleet_physics(fleet: FleetScenario, timings: dict[str, float] | None = None) -> tuple[list[Trace], FleetWorld]:
    """The physics of every vehicle in one MuJoCo model; one trace per vehicle and the world they ran in.

    ``timings``, if given, receives the wall times [s] of the ``setup`` (model, fields, buffers) and the ``loop``.
    """
    started = time.perf_counter()
    spec = fleet.spec
    members = fleet.members
    eps = next((m.epsilon for m in members if m.epsilon is not None), None)
    world = FleetWorld(
        [m.platform for m in members],
        fleet.vehicle_names,
        [m.start for m in members],
        fleet.obstacles,
        eps,
        spec.simulation.timestep,
        PhysicsOverrides(**spec.physics.model_dump()),
        fleet.obstacle_track if fleet.moving else None,
    )
    agents, fields, sensors, scales, scanners = [], [], [], [], []
    noise = np.array([spec.noise.position, spec.noise.position, spec.noise.heading])
    for i, (m, view) in enumerate(zip(members, world.views, strict=True)):
        believed = believed_geometry(view.geometry, **spec.calibration.model_dump())
        field = build.physics_field(m, view)
        fields.append(field)
        scanner = build.rangefinder(m, view)
        scanners.append(None if scanner is None else ScanSchedule(scanner, field, spec.perception.rate))
        n_obs = field.n_constraints if field else 0
        others = len(members) - 1
        agents.append(_agent(m, view.geometry, believed, n_obs, others, discs=not m.rangefinder, physics=True))
        rng = np.random.default_rng(spec.seed + VEHICLE_SEED_STREAM * i)
        sensors.append(PoseSensor(agents[-1].times, spec.sensing.latency, spec.sensing.rate, noise, rng))
        scales.append(rim_speed_scale(spec.calibration.wheel_radius))
    for a in agents:
        a.u = np.zeros(a.geometry.n_wheels)
    step, error = 0, None
    loop_started = time.perf_counter()
    poses = [v.pose_and_rate() for v in world.views]
    while error is None and not all(a.done for a in agents):
        target = min(a.next_step for a in agents if not a.done)
        if target > step:
            world.step(target - step)
            step = target
            poses = [v.pose_and_rate() for v in world.views]
        contacts = world.contacts()
        due = [i for i, a in enumerate(agents) if not a.done and a.next_step == step]
        for i in due:  # measure
            a, (q, qdot) = agents[i], poses[i]
            a.rows.q[a.k], a.rows.qdot[a.k] = q, qdot
            a.rows.extra["wheel_speed"][a.k] = world.views[i].wheel_rates()
            if contacts[i][0]:
                a.rows.contact[a.k] = True
            last = a.k == a.times.shape[0] - 1
            why = None
            if not (math.isfinite(q[0]) and math.isfinite(q[1]) and math.isfinite(q[2])) or a.k % 10 == 0 or last:
                why = world.views[i].diverged(q)  # NaN at once, warnings and tilt every 10 instants (as one vehicle's)
            if why is not None:
                error = f"diverged at t = {world.time:.3f} s: {why} (vehicle {fleet.vehicle_names[i]!r}, physics)"
        qs = [p[0] for p in poses]
        rates = [p[1] for p in poses]
        for i in due:  # decide
            a = agents[i]
            t = float(a.times[a.k])
            q_meas = sensors[i](a.rows.q, a.k)
            scan = None if scanners[i] is None else scanners[i].due(t, q_meas)  # the other vehicles in its scans
            obs = fields[i].evaluate(q_meas) if fields[i] is not None else None
            discs = _discs(agents, i, qs, rates)
            con = fleet_constraints(a.outline, q_meas, obs, discs, a.reach, a.outline_reach)
            if error is None:
                try:
                    a.u, out = a.driver.command(a.k, q_meas, a.rows.qdot[a.k], con, scan, discs)
                except ControllerFailure as exc:
                    error = f"{exc} (vehicle {fleet.vehicle_names[i]!r}, physics)"
                    out = a.driver.yardstick(q_meas, t, con)
            else:
                out = a.driver.yardstick(q_meas, t, con)
            a.rows.record(a.k, out, con, a.u)
            world.views[i].set_rim_speeds(a.u if scales[i] == 1.0 else a.u * scales[i])
            a.k += 1
    if timings is not None:
        timings.update(setup=loop_started - started, loop=time.perf_counter() - loop_started)
    traces = []
    for a, scanner in zip(agents, scanners, strict=True):
        wheel = a.rows.extra["wheel_speed"]
        radii = a.geometry.wheel_radii
        wheel *= a.geometry.wheel_radius if np.ptp(radii) == 0.0 else radii
        n = max(a.k, 1)
        extra = {"velocity_error": a.rows.qdot[:n] - pose_rates(a.geometry, a.rows.q[:n, 2], a.rows.u[:n])}
        info = {"steps": step, **({} if scanner is None else scanner.info())}
        traces.append(_finish(a, "physics", info, error, extra))
    return traces, world


def run_fleet_twin(fleet: FleetScenario) -> list[Trace]:
    """Every ideal vehicle integrated together (each command held over its control period, the step exact)."""
    members = fleet.members
    agents, fields = [], []
    for m in members:
        field = build.twin_field(m, held=True)
        fields.append(field)
        agents.append(_agent(m, m.geometry, m.geometry, field.n_constraints if field else 0, len(members) - 1))
    dt = fleet.spec.simulation.timestep
    qs = [np.array(m.start, dtype=float) for m in members]
    for a in agents:
        a.u = np.zeros(a.geometry.n_wheels)
    step, error = 0, None
    while error is None and not all(a.done for a in agents):
        target = min(a.next_step for a in agents if not a.done)
        if target > step:
            qs = [
                held_step(q, a.geometry.body_jacobian @ a.u, (target - step) * dt)
                for q, a in zip(qs, agents, strict=True)
            ]
            step = target
        rates = [jacobian(a.geometry, float(q[2])) @ a.u for q, a in zip(qs, agents, strict=True)]
        due = [i for i, a in enumerate(agents) if not a.done and a.next_step == step]
        for i in due:
            a = agents[i]
            t = float(a.times[a.k])
            q = qs[i].copy()
            a.rows.q[a.k] = q
            discs = _discs(agents, i, qs, rates)
            con = fleet_constraints(a.outline, q, constraints_at(fields[i], q, t), discs, a.reach, a.outline_reach)
            try:
                a.u, out = a.driver.command(a.k, q.copy(), rates[i], con, None, discs)
            except ControllerFailure as exc:
                error = f"{exc} (vehicle {fleet.vehicle_names[i]!r}, twin)"
                out = a.driver.yardstick(q, t, con)
            a.rows.record(a.k, out, con, a.u)
            a.k += 1
    return [_finish(a, "kinematic", {"integrator": "zero-order hold, exact"}, error) for a in agents]
