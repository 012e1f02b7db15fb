"""One run of a scenario with several vehicles: the twin and the physics of the fleet, then its metrics.

``metrics.json`` of a fleet keeps the single run's keys, over all vehicles (``passed``: every vehicle met the
expectations; ``physics`` / ``kinematic``: goal reached by all, the last time to goal, the smallest clearance to an
obstacle, a collision of any; ``tracking``: the largest of each error), and adds
``vehicles: {<name>: {vehicle, controller, passed, physics, kinematic, tracking}}`` (each vehicle's blocks, as a
single run's) and ``min_vehicle_clearance: {physics, kinematic}``: the smallest signed distance between two
vehicles' outlines over the run [m] (:func:`omnisim.core.fleet.outline_distance`; negative: they overlapped). Two
outlines that overlap, or touch on the physics, mark both vehicles ``collided``.

A vehicle that stalls (:mod:`omnisim.runs.stall`) beside another gets the cause ``deadlock`` (another vehicle's
disc within ε of it at the end) or ``vehicle on the goal`` (another vehicle's outline within ε of its outline at
its goal), naming the other.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from omnisim.core.fleet import outline_distance, outline_radius
from omnisim.core.obstacles import Circle, CircleField
from omnisim.core.trace import Trace
from omnisim.physics.visual import platform_visual
from omnisim.provenance import provenance
from omnisim.runs.fleet_loop import run_fleet_physics, run_fleet_twin
from omnisim.runs.fleet_scenario import FleetScenario
from omnisim.runs.result import RunResult
from omnisim.runs.verdict import build_metrics

#: The keys of a mode block aggregated over the vehicles, and how.
_ALL, _ANY, _MAX, _MIN, _SUM = "all", "any", "max", "min", "sum"
_AGGREGATE = {
    "reached_goal": _ALL,
    "time_to_goal": _MAX,
    "max_abs_u": _MAX,
    "u_max": _MAX,
    "min_clearance": _MIN,
    "min_clearance_hull": _MIN,
    "collided": _ANY,
    "max_active_constraints": _MAX,
    "steps": _MAX,
    "sim_time": _MAX,
    "clipped_commands": _SUM,
}


def _aligned(tr: Trace, t: np.ndarray) -> np.ndarray:
    """The trace's poses at instants t [s] (linear between its samples; its last pose after it ends)."""
    if tr.t.shape == t.shape and np.array_equal(tr.t, t):
        return tr.q
    return np.column_stack([np.interp(t, tr.t, tr.q[:, c]) for c in range(3)])


def pair_distances(fleet: FleetScenario, traces: list[Trace]) -> list[np.ndarray]:
    """Per vehicle, at each of its samples, the signed distance [m] from its outline to the nearest other
    vehicle's outline (+inf alone)."""
    out = []
    for i, (a, ta) in enumerate(zip(fleet.members, traces, strict=True)):
        near = np.full(ta.n_samples, math.inf)
        for j, (b, tb) in enumerate(zip(fleet.members, traces, strict=True)):
            if j != i:
                d = outline_distance(a.geometry.outline, ta.q, b.geometry.outline, _aligned(tb, ta.t))
                near = np.fmin(near, d)
        out.append(near)
    return out


def _aggregate(blocks: list[dict[str, Any] | None]) -> dict[str, Any] | None:
    ran = [b for b in blocks if b is not None]
    if not ran:
        return None
    out: dict[str, Any] = {}
    for key, how in _AGGREGATE.items():
        values = [b.get(key) for b in ran]
        if how == _ALL:
            out[key] = all(bool(v) for v in values)
        elif how == _ANY:
            out[key] = any(bool(v) for v in values)
        elif how == _SUM:
            out[key] = sum(int(v or 0) for v in values)
        elif key == "time_to_goal":
            out[key] = None if any(v is None for v in values) else max(values)
        else:
            known = [v for v in values if v is not None]
            out[key] = (max if how == _MAX else min)(known) if known else None
    return out


def _tracking(blocks: list[dict[str, Any] | None]) -> dict[str, Any] | None:
    ran = [b for b in blocks if b]
    return {k: max(b[k] for b in ran) for k in ran[0]} if ran else None


def _deadlock(fleet: FleetScenario, i: int, traces: list[Trace], stall: dict[str, Any]) -> dict[str, Any]:
    """The stall of vehicle i, its cause ``deadlock`` or ``vehicle on the goal`` when another vehicle holds it."""
    a = fleet.members[i]
    if stall["cause"] == "obstacle on the goal":
        return stall
    eps = a.epsilon or 0.0
    q_end = traces[i].q[-1]
    best = None
    for j, b in enumerate(fleet.members):
        if j == i:
            continue
        qb = traces[j].q[-1]
        disc = Circle((float(qb[0]), float(qb[1])), outline_radius(b.geometry))
        near = float(np.min(CircleField(a.geometry, [disc]).evaluate(q_end).distance))
        at_goal = float(outline_distance(a.geometry.outline, a.goal[None], b.geometry.outline, qb[None])[0])
        if at_goal < eps:
            return {
                **stall,
                "cause": "vehicle on the goal",
                "detail": f"vehicle {b.name!r} is {at_goal:.3g} m from the outline at the goal",
            }
        if near < eps and (best is None or near < best[0]):
            best = (near, b.name)
    if best is None:
        return stall
    return {**stall, "cause": "deadlock", "detail": f"held by vehicle {best[1]!r}: {best[0]:.3g} m from its disc"}


def run_fleet(fleet: FleetScenario, mode: str | None = None) -> RunResult:
    """Run every vehicle of a fleet in its mode (or ``mode``); the metrics of all and of each."""
    started = time.perf_counter()
    mode = mode or fleet.spec.simulation.mode
    kin = run_fleet_twin(fleet) if mode in ("kinematic", "both") else None
    phys, world = run_fleet_physics(fleet) if mode in ("physics", "both") else (None, None)
    clearance: dict[str, float | None] = {"physics": None, "kinematic": None}
    for name, traces in (("physics", phys), ("kinematic", kin)):
        if traces is None:
            continue
        near = pair_distances(fleet, traces)
        for tr, d in zip(traces, near, strict=True):
            tr.contact |= d < 0.0  # two outlines overlapping: both collided
            tr.extra["vehicle_clearance"] = d
        clearance[name] = float(np.nanmin(np.concatenate(near)))
    vehicles: dict[str, Any] = {}
    members, docs = [], []
    for i, m in enumerate(fleet.members):
        p_tr, k_tr = (phys[i] if phys else None), (kin[i] if kin else None)
        doc = build_metrics(m, p_tr, k_tr)
        docs.append(doc)
        for name, traces in (("physics", phys), ("kinematic", kin)):
            block = doc[name]
            if traces is not None and isinstance(block, dict) and "stalled" in block:
                block["stalled"] = _deadlock(fleet, i, traces, block["stalled"])
        vehicles[m.name] = {
            "vehicle": m.vehicle,
            "controller": m.spec.controller.law,
            "passed": doc["passed"],
            **{k: doc[k] for k in ("physics", "kinematic", "tracking")},
            **({"error": doc["error"]} if "error" in doc else {}),
        }
        members.append(RunResult(m, mode, p_tr, k_tr, doc, platform_visual(m.platform.model), None))
    blocks = list(vehicles.values())
    errors = [b["error"] for b in blocks if "error" in b]
    spec = fleet.spec
    met = {k: all(d["expectations"][k]["met"] for d in docs) for k in ("reach_goal", "collision_free")}  # every one's
    metrics: dict[str, Any] = {
        "schema": 1,
        "scenario": fleet.name,
        "passed": bool(all(b["passed"] for b in blocks) and not errors),
        "wall_time": None,
        "expectations": {
            "reach_goal": {"expected": spec.expect.reach_goal, "met": met["reach_goal"]},
            "collision_free": {"expected": spec.expect.collision_free, "met": met["collision_free"]},
        },
        "physics": _aggregate([b["physics"] for b in blocks]),
        "kinematic": _aggregate([b["kinematic"] for b in blocks]),
        "tracking": _tracking([b["tracking"] for b in blocks]),
        "vehicle": ", ".join(f"{m.name}: {m.vehicle}" for m in fleet.members),
        "loop": "direct",
        "penalty_c": fleet.penalty_c,
        "controller": ", ".join(f"{m.name}: {m.spec.controller.law}" for m in fleet.members),
        "vehicles": vehicles,
        "min_vehicle_clearance": clearance,
    }
    if errors:
        metrics["error"] = "; ".join(errors)
    metrics["provenance"] = dict(provenance())
    metrics["wall_time"] = round(time.perf_counter() - started, 3)
    first = members[0]
    result = RunResult(
        fleet, mode, first.physics, first.kinematic, metrics, first.platform, world.model if world else None
    )
    result.fleet = members
    return result
