"""The physics loop of a scenario: its world, its controller and its MuJoCo field, stepped into a Trace.

``controller.loop: direct``, at each control instant t_k = k / rate: the command of the last instant is applied and
held for 1 / (rate · timestep) ``mj_step``s, then the pose is read from the chassis state (heading unwrapped), the
constraints from MuJoCo's distances (``perception.source: map``) or from the latest scan of the range scanner
(``rangefinder``: a scan at the first control instant of each scan period, :mod:`omnisim.physics.rangefinder`, its
constraints :mod:`omnisim.core.scan_field`), and the controller (:class:`~omnisim.core.driver.ControllerDriver`: any
controller of the interface, its command checked and clipped to ±u_max) gives u (ω = u / r to the velocity
actuators).
``controller.loop: reference`` is the paper's architecture: the twin, planned with (1 - headroom)·u_max, is the
reference (with ``controller.reference: optimal`` the time-optimal plan under that bound,
:func:`~omnisim.runs.optimal_plan.plan_reference`), tracked by :class:`~omnisim.core.tracking.ReferenceTracker`
(feedforward of its rate at the measured heading plus a bounded pose feedback, every |u_i| ≤ u_max).

A run that goes unstable (NaN, a MuJoCo warning, the chassis tipping past 30°) or whose controller fails (it raised,
or returned a wrong shape or a non-finite command) stops at once; its trace carries ``info["error"]``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from omnisim.core.calibration import believed_geometry, rim_speed_scale
from omnisim.core.controller import ControllerFailure
from omnisim.core.driver import ControllerDriver
from omnisim.core.kinematics import pose_rates
from omnisim.core.sensing import PoseSensor
from omnisim.core.trace import Trace, TraceBuilder, sample_times
from omnisim.core.tracking import ReferenceTracker
from omnisim.physics.world import World
from omnisim.runs import build
from omnisim.runs.scan_schedule import ScanSchedule
from omnisim.runs.scenario import Scenario

Progress = Callable[[float], None]
"""Called with the fraction of the run done, in [0, 1]."""


def run_physics(
    scenario: Scenario,
    reference: Trace | None = None,
    progress: Progress | None = None,
    timings: dict[str, float] | None = None,
) -> tuple[Trace, World]:
    """The physics loop of a scenario; with ``reference`` (the trace it tracks: the twin, or the time-optimal plan)
    the reference loop, else direct.

    Returns the trace and the :class:`~omnisim.physics.world.World` it ran in. ``timings``, if given, receives the wall
    times [s] of the ``setup`` (world, field, buffers), the ``loop`` and the ``post``-processing (for benchmarks).
    """
    started = time.perf_counter()
    spec = scenario.spec
    world = build.physics_world(scenario)
    geometry = world.geometry
    believed = believed_geometry(geometry, **spec.calibration.model_dump())  # geometry itself without errors
    rim_scale = rim_speed_scale(spec.calibration.wheel_radius)
    yardstick = build.yardstick(scenario, believed)
    field = build.physics_field(scenario, world)
    scanner = build.rangefinder(scenario, world)
    scans = None if scanner is None else ScanSchedule(scanner, field, spec.perception.rate)
    scan = None
    times = sample_times(spec.simulation.duration, spec.controller.rate)
    rows = TraceBuilder(
        times,
        geometry.n_wheels,
        field.n_constraints if field is not None else 0,
        extra={"wheel_speed": (geometry.n_wheels,), "penetration": ()},
    )
    n_samples = times.shape[0]
    k_steps = scenario.steps_per_control
    rng = np.random.default_rng(spec.seed)
    noise = np.array([spec.noise.position, spec.noise.position, spec.noise.heading])
    sensor = PoseSensor(times, spec.sensing.latency, spec.sensing.rate, noise, rng)
    u_max = spec.controller.u_max
    driver = tracker = None
    if reference is None:
        driver = ControllerDriver(
            build.controller(scenario, believed),
            spec.controller.law,
            geometry.n_wheels,
            u_max,
            times,
            scenario.known_track,
            yardstick,
        )
    else:
        ctl = spec.controller
        tracker = ReferenceTracker(
            believed, reference.q, reference.qdot, u_max, ctl.feedback_gains, ctl.feedback_damping, ctl.braking
        )
    wheel_log, depth_log = rows.extra["wheel_speed"], rows.extra["penetration"]
    error: str | None = None
    last = n_samples - 1
    report_every = max(1, n_samples // 100)
    u = np.zeros(geometry.n_wheels)
    loop_started = time.perf_counter()
    for k in range(n_samples):
        if k:  # the command of t[k-1], held over [t[k-1], t[k])
            world.set_rim_speeds(u if rim_scale == 1.0 else u * rim_scale)
            world.step(k_steps)
            if progress is not None and (k - 1) % report_every == 0:
                progress((k - 1) / last)
        # measure: pose (heading unwrapped), wheel rates, contacts, divergence, pose rate
        q, qdot = world.pose_and_rate()
        rows.q[k] = q
        wheel_log[k] = world.wheel_rates()
        contact = world.obstacle_contact()
        if contact.contact:
            rows.contact[k] = True
            depth_log[k] = contact.depth
        why = None
        if not (math.isfinite(q[0]) and math.isfinite(q[1]) and math.isfinite(q[2])) or k % 10 == 0 or k == last:
            why = world.diverged(q)  # NaN at once (no auto-reset), warnings and tilt every 0.1 s at 100 Hz
        rows.qdot[k] = qdot
        # decide: the controller on the measured pose (latency, rate and noise of the sensor), or the reference
        # loop's command
        q_meas = sensor(rows.q, k)
        if scans is not None:  # a scan at the first control instant of each scan period
            scan = scans.due(float(times[k]), q_meas)
        con = field.evaluate(q_meas) if field is not None else None
        if driver is None:
            out = yardstick(q_meas, float(times[k]), con)
            u = tracker(k, q_meas, qdot)
        elif why is None or driver.trusted:
            try:
                u, out = driver.command(k, q_meas, qdot, con, scan)
            except ControllerFailure as exc:  # the row is kept, with the command still held
                rows.record(k, yardstick(q_meas, float(times[k]), con), con, u)
                error = f"{exc} (physics)"
                break
        else:  # a diverged state is not handed to a user's controller
            out = yardstick(q_meas, float(times[k]), con)
        rows.record(k, out, con, u)
        if why is not None:  # the row is kept: it shows how the run ended
            error = f"diverged at t = {world.time:.3f} s: {why}"
            break
    n = k + 1
    loop_ended = time.perf_counter()
    radii = geometry.wheel_radii
    wheel_log *= geometry.wheel_radius if np.ptp(radii) == 0.0 else radii  # measured rim speeds ω_i r_i [m/s]
    info: dict[str, object] = {
        "steps": k * k_steps,
        "epsilon": scenario.epsilon,
        "penalty_c": scenario.penalty_c,
        "loop": "reference" if reference is not None else "direct",
    }
    extra = {"velocity_error": rows.qdot[:n] - pose_rates(geometry, rows.q[:n, 2], rows.u[:n])}
    if driver is not None:
        info.update(driver.info())
        extra.update(driver.columns(n))
    else:
        info.update(controller=spec.controller.law, clipped_commands=0)
    if scans is not None:
        info.update(scans.info())
    if error is not None:
        info["error"] = error
    trace = rows.build(
        "physics",
        scenario.goal,
        u_max,
        build.clearance_field(scenario, geometry),  # the clearance column's
        n=n,
        extra=extra,
        info=info,
    )
    if progress is not None:
        progress(1.0)
    if timings is not None:
        ended = time.perf_counter()
        timings.update(setup=loop_started - started, loop=loop_ended - loop_started, post=ended - loop_ended)
    return trace, world
