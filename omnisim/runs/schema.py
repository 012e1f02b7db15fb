"""The scenario schema (YAML, schema 1): one pydantic block per key, its limits, and :func:`parse_spec`.

:func:`parse_spec` checks a parsed document against the blocks below (unknown keys, wrong types, non-finite
numbers, non-positive gains or u_max are errors), the limits below, and that the control rate divides the physics
rate; every error is a :class:`~omnisim.errors.ScenarioError` whose one-line message names the file and, for every
problem of the document, the key and the value (:mod:`omnisim.runs.schema_errors`).

Limits (nonsense refused at once rather than run for hours or crashing MuJoCo): a run name that is a folder name
inside the output folder (:func:`run_name_problem`), at most :data:`MAX_OBSTACLES` obstacles, u_max at most
:data:`MAX_U_MAX`, sensor noise σ at most :data:`MAX_NOISE_POSITION` and :data:`MAX_NOISE_HEADING`, a timestep of
at least :data:`MIN_TIMESTEP`, a duration of at least one control period, at most :data:`MAX_SAMPLES` control
instants and :data:`MAX_PHYSICS_STEPS` physics steps.

The shared field types are in :mod:`omnisim.runs.schema_base`, the blocks of what surrounds the platform
(obstacles, their motion, perception) in :mod:`omnisim.runs.schema_world`.

Optional blocks beyond the first schema-1 contract (each with a default, so every schema-1 file stays valid):
``controller.law`` and ``controller.params`` (the controller: a built-in law or a user's class, see
:mod:`omnisim.runs.controllers`), ``controller.gains2`` (the acceleration law), ``controller.reference`` (what the
reference loop tracks: the twin, or the time-optimal plan, which needs ``loop: reference`` and the extra
``optimal``), ``controller.feedback_gains``,
``feedback_damping`` and ``braking`` (reference loop), ``simulation.twin_field`` / ``samples_per_side`` (the twin's
obstacle distances), ``noise`` (sensor noise on the measured pose), ``physics`` (integrator, friction, actuator
limits, payload), ``sensing`` (latency and rate of the measured pose), ``calibration`` (the geometry the controller
believes), ``perception`` (the constraints from the map or from a range scanner), ``obstacles[i].known``, ``seed``,
``ensemble`` (perturbed copies of the run, :mod:`omnisim.runs.ensemble`).
"""

from __future__ import annotations

import importlib.util
import math
from typing import Annotated, Any, Literal

from pydantic import (
    BeforeValidator,
    Field,
    Strict,
    ValidationError,
    field_validator,
    model_validator,
)

from omnisim.errors import ScenarioError
from omnisim.runs.messages import short_repr
from omnisim.runs.schema_base import (
    MAX_NOISE_HEADING,
    MAX_NOISE_POSITION,
    Number,
    Pose,
    PositiveNumber,
    Triple,
    _Block,
    _listed,
    run_name_problem,
)
from omnisim.runs.schema_errors import validation_message
from omnisim.runs.schema_fleet import check_fleet
from omnisim.runs.schema_world import MAX_RAYS, MotionSpec, ObstacleSpec, PerceptionSpec

__all__ = [
    "MAX_NOISE_HEADING",
    "MAX_NOISE_POSITION",
    "MAX_RAYS",
    "MotionSpec",
    "ObstacleSpec",
    "PerceptionSpec",
    "ScenarioSpec",
    "parse_spec",
    "run_name_problem",
]

SCHEMA_VERSION = 1

#: The most obstacles of a scenario (MuJoCo's default arena holds about 2,000 cylinders beside a platform).
MAX_OBSTACLES = 1000
#: The largest u_max [m/s].
MAX_U_MAX = 100.0
#: The shortest physics step [s].
MIN_TIMESTEP = 1e-5
#: The most control instants of a run, duration × rate + 1 (an hour at 100 Hz is 360,001).
MAX_SAMPLES = 1_000_000
#: The most physics steps of a run, duration / timestep (about 20 minutes of wall time for omni3).
MAX_PHYSICS_STEPS = 50_000_000


class PenaltySpec(_Block):
    """The exterior penalty (6) of law (11)."""

    c: PositiveNumber | Literal["auto"] = Field(
        description="penalty strength (> 0), or 'auto' for the bound (14) (the smallest integer above it)"
    )
    epsilon: PositiveNumber = Field(description="ε, width of the safety zone around each obstacle [m]")


class SoftStartSpec(_Block):
    """The terminal-attractor soft start of law (10)."""

    c1: PositiveNumber = Field(description="gain of the attractor [1/s]")
    alpha: Annotated[tuple[Annotated[int, Strict()], Annotated[int, Strict()]], BeforeValidator(_listed)] = Field(
        (1, 3), description="α = n'/n'' as [n', n''], odd natural numbers with n' < n''"
    )

    @field_validator("alpha")
    @classmethod
    def _odd(cls, v: tuple[int, int]) -> tuple[int, int]:
        n1, n2 = v
        if n1 < 1 or n2 < 1 or n1 % 2 == 0 or n2 % 2 == 0 or n1 >= n2:
            raise ValueError(f"must be two odd natural numbers n' < n'', got {list(v)}")
        return v


_BUILTIN_LAWS = ("lyapunov", "acceleration", "global-local")


def _finite_params(value: Any, key: str = "params") -> None:
    """Refuse non-finite numbers anywhere in ``controller.params`` (as everywhere else in a scenario)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{key}: non-finite numbers are refused, got {value!r}")
    if isinstance(value, dict):
        for k, v in value.items():
            if not isinstance(k, str):
                raise ValueError(f"{key}: keys must be strings, got {k!r}")
            _finite_params(v, f"{key}.{k}")
    elif isinstance(value, list | tuple):
        for i, v in enumerate(value):
            _finite_params(v, f"{key}[{i}]")


#: λ of the yardstick law (11) whose V_c, U and N' every run logs, when ``controller.gains`` is absent (a class
#: of one's own): the identity, said in metrics.json (``yardstick_gains``).
YARDSTICK_GAINS = (1.0, 1.0, 1.0)


class ControllerSpec(_Block):
    """Which controller drives the platform (the paper's laws or a user's class), and how the loop closes."""

    law: Annotated[str, Strict(), Field(min_length=1)] = Field(
        "lyapunov",
        description="lyapunov: laws (7)/(8)/(10)/(11) to q_f; acceleration: the acceleration law of section 3.1; "
        "global-local: law (11) between a planned path's sub-goals; or a class of the controller interface, "
        "'path/to/file.py:ClassName' (relative to the scenario) or 'package.module:ClassName'",
    )
    params: dict[str, Any] = Field(
        default_factory=dict,
        description="keyword arguments of the controller's constructor (global-local: its switching and planning "
        "parameters; a class: whatever it takes)",
    )
    u_max: Annotated[float, Strict(), Field(gt=0, le=MAX_U_MAX)] = Field(
        1.5, description=f"bound on each wheel's rim speed [m/s] (the paper's u_max), at most {MAX_U_MAX:g} m/s"
    )
    gains: Triple | None = Field(
        None,
        description="λ = diag(λ1, λ2, λ3), each > 0: required by the paper's laws (lyapunov, acceleration, "
        "global-local); optional for a class of one's own, whose run then logs V_c with λ = (1, 1, 1)",
    )
    gains2: tuple[PositiveNumber, PositiveNumber, PositiveNumber] | None = Field(
        None, description="acceleration law: λ2 of section 3.1 (λ1 is gains); absent: [1.5, 1.5, 1.5]"
    )
    penalty: PenaltySpec | None = Field(None, description="exterior penalty; absent: the constraint-free law")
    soft_start: SoftStartSpec | None = Field(None, description="soft start (10); absent: ν ≡ 1")
    rate: PositiveNumber = Field(100.0, description="control rate of the physics loop [Hz]")
    loop: Literal["direct", "reference"] = Field(
        "direct", description="direct: the law acts on the measured pose; reference: track the twin's trajectory"
    )
    reference: Literal["twin", "optimal"] = Field(
        "twin",
        description="reference loop: what it tracks, the twin's trajectory or the time-optimal plan (extra optimal), "
        "each planned with (1 - headroom)·u_max",
    )
    headroom: Annotated[float, Strict(), Field(ge=0, lt=1)] = Field(
        0.1, description="reference loop: the twin plans with (1 - headroom)·u_max, the feedback has the rest [-]"
    )
    feedback_gains: Triple = Field(
        (10.0, 10.0, 10.0), description="reference loop: K_p of the pose feedback [1/s] (x, y, θ)"
    )
    feedback_damping: Annotated[float, Strict(), Field(ge=0)] = Field(
        0.2, description="reference loop: K_d, the feedback on the velocity error q̇ - q̇_ref [-]"
    )
    braking: PositiveNumber = Field(
        1.0, description="reference loop: the feedback's deceleration a: |v_fb,i| ≤ √(2a|e_i|) [m/s², rad/s²]"
    )
    outline: Literal["sides", "hull"] = Field(
        "sides",
        description="what the constraints measure: sides, the paper's platform polygon; hull, the convex hull of "
        "every colliding geom of the platform (wheels and rollers included), in the physics and the twin",
    )

    @property
    def yardstick_gains(self) -> tuple[float, float, float]:
        """λ of the logged V_c: ``gains``, or :data:`YARDSTICK_GAINS` without them."""
        return tuple(self.gains) if self.gains is not None else YARDSTICK_GAINS

    @field_validator("law")
    @classmethod
    def _law(cls, v: str) -> str:
        if v in _BUILTIN_LAWS:
            return v
        target, sep, name = v.rpartition(":")
        if not sep or not target.strip() or not name.isidentifier():
            raise ValueError(
                "must be lyapunov, acceleration, global-local, 'path/to/file.py:ClassName' or "
                "'package.module:ClassName'"
            )
        return v

    @field_validator("params")
    @classmethod
    def _params(cls, v: dict[str, Any]) -> dict[str, Any]:
        _finite_params(v)
        return v


class SimulationSpec(_Block):
    """Which simulations run, for how long, at what step."""

    mode: Literal["physics", "kinematic", "both"] = Field("both", description="which simulations to run")
    duration: PositiveNumber = Field(30.0, description="simulated time [s]")
    timestep: Annotated[float, Strict(), Field(ge=MIN_TIMESTEP)] = Field(
        0.002, description=f"physics step [s], at least {MIN_TIMESTEP:g} s"
    )
    twin_field: Literal["exact", "sampled"] = Field(
        "exact", description="the twin's distances: exact segment-circle, or the paper's sampled sides"
    )
    samples_per_side: Annotated[int, Strict(), Field(ge=2, le=1000)] = Field(
        20, description="points per side for twin_field: sampled (the paper uses 20), at most 1000"
    )

    @model_validator(mode="after")
    def _step_fits(self) -> SimulationSpec:
        if self.timestep > self.duration:
            raise ValueError(f"timestep {self.timestep} s is longer than duration {self.duration} s")
        return self


class ToleranceSpec(_Block):
    """What "at the goal" means."""

    position: PositiveNumber = Field(0.02, description="position error [m]")
    heading: PositiveNumber = Field(0.02, description="heading error [rad]")


class ExpectSpec(_Block):
    """The verdict a run must reach to pass."""

    reach_goal: Annotated[bool, Strict()] = Field(True, description="the goal is reached within tolerance")
    collision_free: Annotated[bool, Strict()] = Field(True, description="no contact or penetration")


class PhysicsSpec(_Block):
    """Changes to the platform model's physics for robustness studies; absent keys keep the model's values."""

    integrator: Literal["implicitfast", "implicit", "euler", "rk4"] | None = Field(
        None, description="MuJoCo integrator (the models use implicitfast)"
    )
    friction: PositiveNumber | None = Field(None, description="roller-floor sliding friction μ [-]")
    wheel_torque: PositiveNumber | None = Field(None, description="wheel actuator torque limit [N·m]")
    wheel_gain: PositiveNumber | None = Field(None, description="velocity actuator gain kv [N·m·s/rad]")
    payload: Annotated[float, Strict(), Field(ge=0)] | None = Field(
        None, description="extra mass on the deck at the centre [kg]"
    )


class NoiseSpec(_Block):
    """Gaussian noise on the pose the physics loop's controller measures (standard deviations)."""

    position: Annotated[float, Strict(), Field(ge=0, le=MAX_NOISE_POSITION)] = Field(
        0.0, description=f"σ of x and y [m], at most {MAX_NOISE_POSITION:g} m"
    )
    heading: Annotated[float, Strict(), Field(ge=0, le=MAX_NOISE_HEADING)] = Field(
        0.0, description="σ of θ [rad], at most π rad"
    )


class SensingSpec(_Block):
    """When the pose the physics loop's controller sees was measured (see :mod:`omnisim.core.sensing`)."""

    latency: Annotated[float, Strict(), Field(ge=0)] = Field(0.0, description="age of the pose it sees [s]")
    rate: PositiveNumber | None = Field(None, description="measurement rate [Hz]; absent: every control instant")


class CalibrationSpec(_Block):
    """Errors of the geometry the physics loop's controller believes (see :mod:`omnisim.core.calibration`)."""

    wheel_radius: Annotated[float, Strict(), Field(gt=-1)] = Field(0.0, description="relative error of r [-]")
    d: Annotated[float, Strict(), Field(gt=-1)] = Field(0.0, description="relative error of d [-]")
    wheel_angles: Number | tuple[Number, ...] = Field(0.0, description="error of each mounting angle [rad]")


_NonNegative = Annotated[float, Strict(), Field(ge=0)]
#: The most members of an ensemble (``ensemble.runs``, ``omnisim run --ensemble N``).
MAX_ENSEMBLE_RUNS = 10_000


class EnsembleSpec(_Block):
    """An ensemble of perturbed copies of the scenario (:mod:`omnisim.runs.ensemble`): member 0 is the file as
    written, members 1 .. runs-1 start at q0 + δ, δ drawn uniformly from [-start, start], with a drawn seed."""

    runs: Annotated[int, Strict(), Field(ge=1, le=MAX_ENSEMBLE_RUNS)] = Field(
        16, description=f"members, the unperturbed file included (at most {MAX_ENSEMBLE_RUNS})"
    )
    start: Annotated[tuple[_NonNegative, _NonNegative, _NonNegative], BeforeValidator(_listed)] = Field(
        (0.001, 0.001, 0.001), description="half-widths of the uniform start perturbation: δx [m], δy [m], δθ [rad]"
    )


#: The most vehicles of one scenario (each sees every other: the constraints grow as the square).
MAX_VEHICLES = 16


class VehicleEntrySpec(_Block):
    """One vehicle of a scenario with several (``vehicles:``): what the top-level keys say of a single one."""

    name: Annotated[str, Strict()] = Field(description="the vehicle's name in metrics.json and the recording")
    vehicle: Annotated[str, Strict(), Field(min_length=1)] = Field(description="as the top-level vehicle key")
    start: Pose = Field(description="q0: x [m], y [m], heading [rad]")
    goal: Pose = Field((0.0, 0.0, 0.0), description="q_f: x [m], y [m], heading [rad]")
    controller: ControllerSpec = Field(description="its own controller, at its own controller.rate [Hz]")

    @field_validator("name")
    @classmethod
    def _vehicle_name(cls, v: str) -> str:
        if (problem := run_name_problem(v)) is not None:
            raise ValueError(problem.replace("run name", "vehicle name"))
        return v


class ScenarioSpec(_Block):
    """Schema 1 of a scenario file: one vehicle (``vehicle``, ``start``, ``goal``, ``controller``), or several
    (``vehicles``, which replaces those four keys)."""

    name: Annotated[str, Strict()] | None = Field(
        None, description="run name (letters, digits, . _ -, not starting with .); defaults to the file's stem"
    )
    vehicle: Annotated[str, Strict(), Field(min_length=1)] | None = Field(
        None,
        description="omni3 | omni4 | robot_soccer_kit | mecanum4 | summit_xls | path to an MJCF file (relative to the "
        "scenario); required without vehicles",
    )
    start: Pose | None = Field(None, description="q0: x [m], y [m], heading [rad]; required without vehicles")
    goal: Pose = Field((0.0, 0.0, 0.0), description="q_f: x [m], y [m], heading [rad]")
    controller: ControllerSpec | None = Field(None, description="the controller; required without vehicles")
    vehicles: Annotated[tuple[VehicleEntrySpec, ...], BeforeValidator(_listed)] | None = Field(
        None,
        min_length=1,
        max_length=MAX_VEHICLES,
        description="several vehicles on one floor, each with its own controller (replaces vehicle, start, goal "
        "and controller); each sees the others as moving obstacles",
    )
    obstacles: Annotated[tuple[ObstacleSpec, ...], BeforeValidator(_listed)] = Field(
        (), max_length=MAX_OBSTACLES, description=f"vertical cylinders, at most {MAX_OBSTACLES}"
    )
    simulation: SimulationSpec = SimulationSpec()
    tolerance: ToleranceSpec = ToleranceSpec()
    expect: ExpectSpec = ExpectSpec()
    noise: NoiseSpec = NoiseSpec()
    physics: PhysicsSpec = PhysicsSpec()
    sensing: SensingSpec = SensingSpec()
    calibration: CalibrationSpec = CalibrationSpec()
    perception: PerceptionSpec = PerceptionSpec()
    seed: Annotated[int, Strict(), Field(ge=0)] = Field(0, description="seed of every random draw of the run")
    ensemble: EnsembleSpec | None = Field(None, description="run as an ensemble of perturbed copies (omnisim run)")

    @field_validator("name")
    @classmethod
    def _folder_name(cls, v: str | None) -> str | None:
        problem = None if v is None else run_name_problem(v)
        if problem is not None:
            raise ValueError(problem)
        return v


def _check_optimal_reference(loop: str, where: str) -> None:
    """``controller.reference: optimal`` is tracked by the reference loop only, and needs the solver's extra."""
    if loop != "reference":
        raise ScenarioError(
            f"{where}: key 'controller.reference': 'optimal' is tracked only by the reference loop, but "
            f"controller.loop is {loop!r} (set controller.loop: reference)"
        )
    if importlib.util.find_spec("casadi") is None:
        raise ScenarioError(
            f"{where}: key 'controller.reference': 'optimal' needs the time-optimal solver, and casadi is not "
            "installed (pip install 'omnisim-testbed[optimal]')"
        )


def parse_spec(data: Any, where: str) -> ScenarioSpec:
    """Validate a document (a mapping, the ``schema`` key removed) into a :class:`ScenarioSpec`.

    ``where`` names the document in messages (its file). Besides the schema, the control period must be a whole
    number of physics steps (1 / (rate · timestep)), ``controller.params`` is only for a law that takes them, and
    ``controller.reference: optimal`` needs ``controller.loop: reference`` and casadi (the extra ``optimal``).

    Raises:
        ScenarioError: in one line naming ``where`` and, for every problem found, the key and the value.
    """
    try:
        spec = ScenarioSpec.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(f"{where}: {validation_message(exc, data, ScenarioSpec, extra_keys=('schema',))}") from None
    if spec.vehicles is not None:
        return check_fleet(spec, where)
    for key in ("vehicle", "start", "controller"):
        if getattr(spec, key) is None:
            raise ScenarioError(f"{where}: key {key!r}: required key is missing (or a vehicles list for several)")
    ctl = spec.controller
    if ctl.gains is None and ctl.law in _BUILTIN_LAWS:
        raise ScenarioError(
            f"{where}: key 'controller.gains': required by law {ctl.law} (λ = [λ1, λ2, λ3], each > 0); only a "
            "controller class of one's own may leave it out"
        )
    if ctl.params and ctl.law in ("lyapunov", "acceleration"):
        raise ScenarioError(
            f"{where}: key 'controller.params': law {ctl.law} takes no params (its parameters are the keys gains, "
            f"gains2, penalty, soft_start), got {short_repr(ctl.params)}"
        )
    if ctl.reference == "optimal":
        _check_optimal_reference(ctl.loop, where)
    rate, sim = spec.controller.rate, spec.simulation
    steps = 1.0 / (rate * sim.timestep)
    if round(steps) < 1 or abs(steps - round(steps)) > 1e-6 * steps:
        raise ScenarioError(
            f"{where}: key 'controller.rate': {rate:g} Hz must divide 1/simulation.timestep "
            f"({1.0 / sim.timestep:g} Hz) into a whole number of physics steps"
        )
    per = spec.perception
    if per.source == "rangefinder" and per.rate > rate * (1 + 1e-9):
        raise ScenarioError(
            f"{where}: key 'perception.rate': {per.rate:g} Hz is faster than controller.rate {rate:g} Hz (a scan is "
            "taken at a control instant)"
        )
    if sim.duration * rate < 1.0:
        raise ScenarioError(
            f"{where}: key 'simulation.duration': {sim.duration:g} s is shorter than one control period "
            f"(1/controller.rate = {1.0 / rate:g} s): the run would have no step"
        )
    samples = math.floor(sim.duration * rate + 1e-9) + 1
    if samples > MAX_SAMPLES:
        raise ScenarioError(
            f"{where}: key 'simulation.duration': {sim.duration:g} s at controller.rate {rate:g} Hz is {samples} "
            f"control instants, more than {MAX_SAMPLES} (shorten the run or lower the rate)"
        )
    physics_steps = sim.duration / sim.timestep
    if physics_steps > MAX_PHYSICS_STEPS:
        raise ScenarioError(
            f"{where}: key 'simulation.timestep': {sim.timestep:g} s over simulation.duration {sim.duration:g} s is "
            f"{physics_steps:.3g} physics steps, more than {MAX_PHYSICS_STEPS:.3g} (about 20 minutes of wall time)"
        )
    return spec
