"""The open-loop fidelity check of a platform model: commanded versus measured body twist.

For each test motion, the wheels are commanded the constant rim speeds u = W(0) ξ of a body twist
ξ = (v_x [m/s], v_y [m/s], ω [rad/s]) (ω_i = u_i / r at the velocity actuators), the platform settles for
``settle`` seconds, and the body twist is then measured over ``duration`` seconds: the mean of the SE(2)
logarithms of the pose increments over intervals of ``sample_steps`` steps, each expressed in the body frame at the
start of its interval. The kinematic model predicts ξ = J(q) u in the body frame (the commanded twist itself).

Errors, relative to the motion's characteristic speed s = max(|v|, d |ω|) [m/s] of the command:

- speed error: ``| |v_meas| - |v_cmd| | / s`` (for the pure spin, the translation drift ``|v_meas| / s``);
- direction error: the angle between v_meas and v_cmd [rad] (motions that translate);
- spin error: ``d |ω_meas - ω_cmd| / s``.

A motion passes when each of its errors is within the tolerance (the direction error read in radians).

Each motion also reports, per wheel, the share of the measured samples in which none of the wheel's colliding geoms
touches the floor (``off_floor``): a rigid chassis on four or more wheels whose rolling radius ripples more than
its contacts sink stands on three of them, and a wheel in the air drives nothing. The table names the wheels off
the floor for more than :data:`OFF_FLOOR_NOTE` of a motion.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import mujoco
import numpy as np

from omnisim.core.params import finite, vector
from omnisim.core.vehicle import VehicleGeometry
from omnisim.errors import ParameterError, SimulationError
from omnisim.physics.world import World

DEFAULT_TOLERANCE = 0.03
DEFAULT_SETTLE = 1.0  # [s]
DEFAULT_DURATION = 2.0  # [s]
SAMPLE_STEPS = 10  # steps per measured pose increment
#: A wheel off the floor for more than this share of a motion's samples is named in the table [-].
OFF_FLOOR_NOTE = 0.01


@dataclass(frozen=True)
class Motion:
    """A test motion: a constant commanded body twist.

    Attributes:
        name: a label for the table.
        twist: (v_x [m/s], v_y [m/s], ω [rad/s]) in the body frame.
    """

    name: str
    twist: tuple[float, float, float]

    def __post_init__(self) -> None:
        tw = tuple(vector(f"check-model: motion {self.name!r}", "twist", self.twist, 3).tolist())
        if not any(tw):
            raise ParameterError(f"check-model: motion {self.name!r} needs a nonzero twist, got {self.twist!r}")
        object.__setattr__(self, "twist", tw)


@dataclass(frozen=True)
class MotionResult:
    """One motion's outcome. Twists are (v_x [m/s], v_y [m/s], ω [rad/s]) in the body frame."""

    name: str
    commanded: tuple[float, float, float]
    measured: tuple[float, float, float]
    rim_speeds: tuple[float, ...]
    speed_error: float
    direction_error: float | None
    spin_error: float
    passed: bool
    off_floor: tuple[float, ...] = ()


@dataclass(frozen=True)
class CheckReport:
    """The outcome of :func:`check_model`."""

    model: str
    vehicle: str
    n_wheels: int
    d: float
    wheel_radius: float
    assumed_wheel_radius: float
    tolerance: float
    settle: float
    duration: float
    timestep: float
    results: tuple[MotionResult, ...]
    speed_scale: float = 1.0
    findings: tuple[str, ...] = ()
    problems: tuple[str, ...] = ()
    wheel_names: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        """Every motion within the tolerance and no problem found on loading (rollers held, ...)."""
        return all(r.passed for r in self.results) and not self.problems

    def worst(self) -> dict[str, float]:
        """The largest error of each kind over the motions."""
        return {
            "speed_error": max(r.speed_error for r in self.results),
            "direction_error": max((r.direction_error or 0.0) for r in self.results),
            "spin_error": max(r.spin_error for r in self.results),
        }

    def to_dict(self) -> dict:
        """A JSON-ready dictionary (``schema`` 1)."""
        out = {"schema": 1, **asdict(self), "passed": self.passed, "worst": self.worst()}
        out["results"] = [asdict(r) for r in self.results]
        return out

    def table(self) -> str:
        """The report as a fixed-width text table."""
        lines = [
            f"check-model {self.model} ({self.vehicle}): {self.n_wheels} wheels, d = {self.d:.4f} m, "
            f"r = {self.wheel_radius:.5f} m"
            + (
                f" (commands assume r = {self.assumed_wheel_radius:.5f} m)"
                if self.assumed_wheel_radius != self.wheel_radius
                else ""
            ),
            f"settle {self.settle:g} s, measure {self.duration:g} s, timestep {self.timestep:g} s; tolerance "
            f"{100 * self.tolerance:.1f}% (direction {self.tolerance:.3f} rad = {math.degrees(self.tolerance):.2f}°)"
            + (f"; speeds scaled by {self.speed_scale:.3g} to the actuators' reach" if self.speed_scale != 1.0 else ""),
            *self.findings,
            "",
            f"{'motion':<16} {'commanded vx vy ω':>24} {'measured vx vy ω':>24} "
            f"{'speed':>7} {'dir°':>6} {'spin':>7}  ok",
        ]
        for r in self.results:
            c = " ".join(f"{v:7.3f}" for v in r.commanded)
            m = " ".join(f"{v:7.3f}" for v in r.measured)
            dirs = "     -" if r.direction_error is None else f"{math.degrees(r.direction_error):6.2f}"
            lines.append(
                f"{r.name:<16} {c:>24} {m:>24} {100 * r.speed_error:6.2f}% {dirs} {100 * r.spin_error:6.2f}%  "
                f"{'yes' if r.passed else 'NO'}"
            )
        for r in self.results:
            off = [(i, share) for i, share in enumerate(r.off_floor) if share > OFF_FLOOR_NOTE]
            if off:
                named = ", ".join(
                    f"{self.wheel_names[i] if i < len(self.wheel_names) else f'wheel{i + 1}'} {100 * share:.0f}%"
                    for i, share in off
                )
                lines.append(f"  {r.name}: wheels off the floor (share of the samples): {named}")
        w = self.worst()
        lines += [
            "",
            f"worst: speed {100 * w['speed_error']:.2f}%, direction {math.degrees(w['direction_error']):.2f}° "
            f"({w['direction_error']:.4f} rad), spin {100 * w['spin_error']:.2f}%: "
            + ("PASS" if self.passed else "FAIL")
            + (
                f" ({len(self.problems)} problem{'s' if len(self.problems) > 1 else ''} found on loading)"
                if self.problems
                else ""
            ),
        ]
        return "\n".join(lines)


def standard_motions(geometry: VehicleGeometry, scale: float = 1.0) -> tuple[Motion, ...]:
    """Translations in 8 directions at 0.5 and 1.0 m/s, a pure spin of 1 m/s at the wheels, two combined twists;
    every speed times ``scale`` [-] (:func:`reach_scale`)."""
    motions = []
    for speed in (0.5, 1.0):
        for k in range(8):
            a = k * math.pi / 4
            v = scale * speed
            shown = f"{v:.1f}" if scale == 1.0 else f"{v:.3g}"
            motions.append(Motion(f"trans {shown}@{45 * k:3d}°", (v * math.cos(a), v * math.sin(a), 0.0)))
    d = geometry.d
    motions += [
        Motion("spin", (0.0, 0.0, scale / d)),
        Motion("arc left", (0.6 * scale, 0.2 * scale, 0.5 * scale / d)),
        Motion("arc right", (-0.3 * scale, 0.5 * scale, -0.6 * scale / d)),
    ]
    return tuple(motions)


#: The standard motions' centripetal acceleration is kept at or below this share of the wheels' force reach [-].
CENTRIPETAL_SHARE = 0.1


def reach_scale(world: World) -> float:
    """The share [-] (at most 1) of the standard motions' speeds the actuators reach with room.

    Speed: the fastest wheel of a 1 m/s translation gets at most half its rim-speed reach ``ctrlrange × r_i``.
    Force: when every wheel has a torque limit τ_i, the combined twists' centripetal acceleration |v| |ω| stays
    within :data:`CENTRIPETAL_SHARE` of ``Σ τ_i / r_i`` over the vehicle's mass (the speeds scale it
    quadratically). 1 for the built-in models (2 m/s of reach against 1 m/s; 0.35 m/s² against 5.3 and 5.8 m/s²).
    """
    m, g = world.model, world.geometry
    w = g.wheel_matrix_body()
    need = np.zeros(g.n_wheels)
    for k in range(8):
        a = k * math.pi / 4
        need = np.maximum(need, np.abs(w @ np.array([math.cos(a), math.sin(a), 0.0])))
    scale = 1.0
    actuators = world.wheel_actuators.tolist()
    for i, a in enumerate(actuators):
        if m.actuator_ctrllimited[a] and need[i] > 0:
            reach = float(min(abs(m.actuator_ctrlrange[a, 0]), abs(m.actuator_ctrlrange[a, 1]))) * g.wheel_radii[i]
            scale = min(scale, 0.5 * reach / need[i])
    if all(m.actuator_forcelimited[a] for a in actuators):
        force = sum(
            float(min(abs(m.actuator_forcerange[a, 0]), abs(m.actuator_forcerange[a, 1]))) / g.wheel_radii[i]
            for i, a in enumerate(actuators)
        )
        accel = force / float(mujoco.mj_getTotalmass(m))
        turn = max(math.hypot(*mo.twist[:2]) * abs(mo.twist[2]) for mo in standard_motions(g))
        if turn > 0:
            scale = min(scale, math.sqrt(CENTRIPETAL_SHARE * accel / turn))
    return scale


def _se2_log_increments(poses: np.ndarray, dt: float) -> np.ndarray:
    """Mean body twist from poses (K+1, 3) sampled every dt [s]: the mean of the SE(2) logs of the increments."""
    dth = np.diff(poses[:, 2])
    dp = np.diff(poses[:, :2], axis=0)
    c, s = np.cos(poses[:-1, 2]), np.sin(poses[:-1, 2])
    bx = c * dp[:, 0] + s * dp[:, 1]
    by = -s * dp[:, 0] + c * dp[:, 1]
    small = np.abs(dth) < 1e-9
    safe = np.where(small, 1.0, dth)
    a = np.where(small, 1.0, np.sin(safe) / safe)  # V = [[a, -b], [b, a]]
    b = np.where(small, 0.0, (1.0 - np.cos(safe)) / safe)
    det = a * a + b * b
    vx = (a * bx + b * by) / det
    vy = (-b * bx + a * by) / det
    return np.array([np.mean(vx), np.mean(vy), np.mean(dth)]) / dt


def _evaluate(
    motion: Motion, measured: np.ndarray, u: np.ndarray, d: float, tolerance: float, off_floor: tuple[float, ...] = ()
) -> MotionResult:
    cmd = np.asarray(motion.twist)
    v_cmd, v_meas = cmd[:2], measured[:2]
    s = max(float(np.hypot(*v_cmd)), d * abs(cmd[2]))
    speed_c, speed_m = float(np.hypot(*v_cmd)), float(np.hypot(*v_meas))
    speed_error = abs(speed_m - speed_c) / s
    if speed_c > 1e-9:
        cross = v_cmd[0] * v_meas[1] - v_cmd[1] * v_meas[0]
        direction_error: float | None = abs(math.atan2(cross, float(v_cmd @ v_meas)))
    else:
        direction_error = None
    spin_error = d * abs(measured[2] - cmd[2]) / s
    passed = speed_error <= tolerance and spin_error <= tolerance and (direction_error or 0.0) <= tolerance
    return MotionResult(
        motion.name,
        tuple(float(v) for v in cmd),
        tuple(float(v) for v in measured),
        tuple(float(v) for v in u),
        float(speed_error),
        None if direction_error is None else float(direction_error),
        float(spin_error),
        bool(passed),
        off_floor,
    )


def check_model(
    model: str | Path = "omni3",
    tolerance: float = DEFAULT_TOLERANCE,
    settle: float = DEFAULT_SETTLE,
    duration: float = DEFAULT_DURATION,
    timestep: float = 0.002,
    motions: tuple[Motion, ...] | None = None,
    wheel_radius: float | None = None,
) -> CheckReport:
    """Run the open-loop fidelity check of a platform model.

    Args:
        model: ``"omni3"``, ``"omni4"`` or a path to a vehicle MJCF file.
        tolerance: the largest acceptable error (relative, and radians for the direction).
        settle: time to let the transient die out before measuring [s].
        duration: measurement window [s].
        timestep: physics step [s].
        motions: the test motions (default :func:`standard_motions`).
        wheel_radius: the rolling radius the commands assume [m] (ω = u / r); default the model's own. A wrong
            value makes the check fail: that is how the check itself is tested.

    Raises:
        ModelError: a missing or broken model. SimulationError: NaN or MuJoCo warnings during a motion.
    """
    for name, value, unit in (("tolerance", tolerance, ""), ("duration", duration, "s"), ("timestep", timestep, "s")):
        finite("check-model", name, value, positive=True, unit=unit)
    finite("check-model", "settle", settle, nonneg=True, unit="s")
    world = World(model, timestep=timestep)
    geometry = world.geometry
    r_true = geometry.wheel_radius
    r_cmd = (
        r_true if wheel_radius is None else finite("check-model", "wheel_radius", wheel_radius, positive=True, unit="m")
    )
    scale = reach_scale(world) if motions is None else 1.0
    motions = standard_motions(geometry, scale) if motions is None else tuple(motions)
    w_body = geometry.wheel_matrix_body()
    n_settle = max(0, round(settle / timestep))
    n_samples = max(1, round(duration / (timestep * SAMPLE_STEPS)))
    floor = int(world.model.geom("floor").id)
    wheel_of = {g: i for i, geoms in enumerate(world.platform.elements.rollers) for g in geoms}
    results = []
    for motion in motions:
        world.reset()
        u = w_body @ np.asarray(motion.twist)
        world.set_rim_speeds(u * (r_true / r_cmd))  # ω_i = u_i / r_cmd,i (r_cmd,i = r_i r_cmd / r)
        world.step(n_settle)
        poses = np.empty((n_samples + 1, 3))
        poses[0] = world.pose()
        off = np.zeros(geometry.n_wheels)
        for k in range(1, n_samples + 1):
            world.step(SAMPLE_STEPS)
            poses[k] = world.pose()
            off += _wheels_off_floor(world, wheel_of, floor)
        warnings = {k: v for k, v in world.warnings().items() if v}
        if warnings or not np.all(np.isfinite(world.data.qpos)):
            raise SimulationError(
                f"model {world.platform.paths.label}: unstable during motion {motion.name!r}: "
                f"MuJoCo warnings {warnings or 'none'}, finite state: {bool(np.all(np.isfinite(world.data.qpos)))}"
            )
        measured = _se2_log_increments(poses, timestep * SAMPLE_STEPS)
        results.append(_evaluate(motion, measured, u, geometry.d, tolerance, tuple((off / n_samples).tolist())))
    return CheckReport(
        model=world.platform.name,
        vehicle=str(world.platform.paths.vehicle),
        n_wheels=geometry.n_wheels,
        d=geometry.d,
        wheel_radius=r_true,
        assumed_wheel_radius=r_cmd,
        tolerance=float(tolerance),
        settle=float(settle),
        duration=float(duration),
        timestep=float(timestep),
        results=tuple(results),
        speed_scale=scale,
        findings=tuple(str(f) for f in world.platform.findings),
        problems=tuple(f.message for f in world.platform.findings if f.severity == "error"),
        wheel_names=tuple(
            world.platform.adaptation.author_name("joint", f"wheel{i}") for i in range(1, geometry.n_wheels + 1)
        ),
    )


def _wheels_off_floor(world: World, wheel_of: dict[int, int], floor: int) -> np.ndarray:
    """1 for each wheel none of whose colliding geoms touches the floor now, else 0."""
    off = np.ones(world.geometry.n_wheels)
    ncon = world.data.ncon
    if ncon:
        for g1, g2 in world.data.contact.geom[:ncon].tolist():
            other = g2 if g1 == floor else g1 if g2 == floor else -1
            if other in wheel_of:
                off[wheel_of[other]] = 0.0
    return off
