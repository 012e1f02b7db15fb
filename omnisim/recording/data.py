"""What a recording is made of: :class:`RecordingData`, plain arrays built from a run's result.

It pickles cheaply (it crosses to the writer process, :mod:`omnisim.recording.writer`) and holds everything the
logging (:mod:`omnisim.recording.log`) and the layout (:mod:`omnisim.recording.blueprint`) draw: the traces, the
scene and the platform's look (:class:`~omnisim.physics.visual.PlatformVisual`, built by the runner from the world
the run ran in, so that a recording neither imports MuJoCo nor compiles a model).
"""

from __future__ import annotations

import dataclasses
import uuid
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from omnisim.core.trace import Trace
from omnisim.physics.visual import PlatformVisual

if TYPE_CHECKING:
    from omnisim.runs.runner import RunResult

#: The recordings' application id.
APPLICATION_ID = "omnisim"
#: The one timeline of a recording: the trace's t, as a duration.
TIMELINE = "sim_time"
#: The modes a recording draws: the physics run and the kinematic twin.
MODES = ("physics", "twin")


@dataclass(frozen=True)
class PlanData:
    """The time-optimal plan of a run: T* [s], the mesh node times t (N + 1,) [s], the poses q (N + 1, 3)
    [m, m, rad] at the nodes and the rim speeds u (N + 1, n) [m/s] (u[k] held on [t_k, t_k+1), 0 at the end)."""

    time: float
    t: np.ndarray
    q: np.ndarray
    u: np.ndarray

    @classmethod
    def of(cls, doc: dict) -> PlanData:
        """From a solve's object (:func:`omnisim.runs.optimal_plan.solve_scenario`)."""
        traj = doc["trajectory"]
        t, q, u = (np.asarray(traj[k], dtype=float) for k in ("t", "q", "u"))
        return cls(float(doc["time"]), t, q.reshape(-1, 3), u.reshape(t.shape[0], -1))


@dataclass(frozen=True)
class RecordingData:
    """Everything a recording is made of, as plain arrays (it pickles cheaply to the writer process).

    Attributes:
        name: the run's name.
        recording_id: the recording's id (a UUID, fresh per recording).
        physics, twin: the traces (None for a mode that did not run).
        obstacles: (K, 3): centre x, y and radius [m].
        epsilon: ε [m], or None without a penalty.
        start, goal: q0 and q_f (3,) [m, m, rad].
        outline: the platform polygon in the body frame (M, 2) [m], counter-clockwise.
        wheel_radius: r [m], to turn rim speeds into wheel rates.
        platform: the platform's geoms (see :mod:`omnisim.physics.visual`).
        mode: the run's mode, ``physics``, ``kinematic`` or ``both``.
        optimal: the time-optimal plan (T* at u_max), None when none was solved or its solve failed.
        reference: the time-optimal plan as the physics loop tracked it, None unless it tracked one.
        provenance: what produced the run (:func:`omnisim.provenance.provenance`), the recording's ``provenance``
            property; None: none is sent.
        motion_t, motion_centers: with moving obstacles, the instants (T,) [s] and every obstacle's centre then
            (T, K, 2) [m] (the longer trace's instants); None when every obstacle is static.
        vehicles: with several vehicles, each vehicle's data (named as the vehicle), drawn under
            ``world/<name>/...`` and ``plots/<kind>/<name>/...``; None for one vehicle.
    """

    name: str
    recording_id: str
    physics: Trace | None
    twin: Trace | None
    obstacles: np.ndarray
    epsilon: float | None
    start: np.ndarray
    goal: np.ndarray
    outline: np.ndarray
    wheel_radius: float
    platform: PlatformVisual
    mode: str = "both"
    optimal: PlanData | None = None
    reference: Trace | None = None
    provenance: dict[str, str | None] | None = None
    motion_t: np.ndarray | None = None
    motion_centers: np.ndarray | None = None
    vehicles: tuple[RecordingData, ...] | None = None

    @property
    def recording_name(self) -> str:
        """The name the viewer lists the recording by: the run's name and its mode (``paper-4-cluttered (both)``)."""
        return f"{self.name} ({self.mode})"

    def trace(self, mode: str) -> Trace | None:
        """The trace of ``physics`` or ``twin``."""
        return self.physics if mode == "physics" else self.twin

    @property
    def tracked(self) -> Trace | None:
        """What the physics is measured against in the tracking plot: the plan it tracked, else the twin."""
        return self.reference if self.reference is not None else self.twin

    @property
    def body_mode(self) -> str:
        """The mode the full platform is drawn on: physics when it ran, else the twin."""
        return "physics" if self.physics is not None else "twin"


def recording_data(result: RunResult, recording_id: str | None = None) -> RecordingData:
    """The data of a run's recording (a fresh recording id unless one is given); the platform's look from the run."""
    data = _recording_data(result, recording_id)
    if result.fleet:
        members = tuple(_recording_data(m, data.recording_id, result) for m in result.fleet)
        data = dataclasses.replace(data, vehicles=members)
    return data


def _recording_data(result: RunResult, recording_id: str | None, run: RunResult | None = None) -> RecordingData:
    """One vehicle's data (``run``: the fleet's result, whose provenance and motion it shares)."""
    run = run or result
    scenario = result.scenario
    obstacles = np.array([(c.center[0], c.center[1], c.radius) for c in scenario.obstacles], dtype=float).reshape(-1, 3)
    geometry = scenario.geometry
    plans = result.optimal
    optimal = PlanData.of(plans.bound) if plans is not None and plans.bound["success"] else None
    return RecordingData(
        name=scenario.name,
        recording_id=recording_id or str(uuid.uuid4()),
        physics=result.physics,
        twin=result.kinematic,
        obstacles=obstacles,
        epsilon=scenario.epsilon,
        start=np.asarray(scenario.start, dtype=float),
        goal=np.asarray(scenario.goal, dtype=float),
        outline=np.asarray(geometry.outline, dtype=float),
        wheel_radius=float(geometry.wheel_radius),
        platform=result.platform,
        mode=result.mode,
        optimal=optimal,
        reference=result.reference,
        provenance=run.metrics.get("provenance"),  # type: ignore[arg-type]
        **_motion(result),
    )


def _motion(result: RunResult) -> dict[str, np.ndarray]:
    """The moving obstacles' centres at the instants of the longer trace (empty when nothing moves)."""
    scenario = result.scenario
    traces = [tr for tr in (result.kinematic, result.physics) if tr is not None]
    if not scenario.moving or not traces:
        return {}
    t = max(traces, key=lambda tr: tr.n_samples).t
    return {"motion_t": t, "motion_centers": scenario.obstacle_track.centers_many(t)}
