"""What one run produced: its traces, its metrics and what the recording draws (numpy and MuJoCo objects only)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from omnisim.core.trace import Trace
from omnisim.physics.visual import PlatformVisual
from omnisim.runs.optimal_plan import OptimalPlans
from omnisim.runs.scenario import Scenario


@dataclass
class RunResult:
    """What one run produced.

    Attributes:
        scenario: the scenario run.
        mode: "physics", "kinematic" or "both".
        physics, kinematic: the traces (None for a mode that did not run).
        metrics: the ``metrics.json`` document (wall_time included).
        platform: the platform's look for the recording (numpy only), from the world the physics ran in, else from
            the vehicle's model.
        model: the compiled MuJoCo model of the physics run (platform and obstacles), None if it did not run.
        optimal: the time-optimal plans of the run (T* and, with ``reference: optimal``, the plan tracked), None
            when none was asked for.
        reference: the time-optimal plan as the physics loop tracked it (sampled at the control instants), None
            unless it tracked one.
        fleet: with several vehicles, each vehicle's result (its scenario, traces and its own metrics document), in
            order; ``physics`` and ``kinematic`` are then the first vehicle's (:mod:`omnisim.runs.fleet_run`).
    """

    scenario: Scenario
    mode: str
    physics: Trace | None
    kinematic: Trace | None
    metrics: dict[str, object]
    platform: PlatformVisual | None = None
    model: Any = None
    optimal: OptimalPlans | None = None
    reference: Trace | None = None
    fleet: list[RunResult] | None = None
