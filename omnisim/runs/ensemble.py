"""Ensembles: a run as a distribution, N perturbed copies of a scenario and what they agree on.

A contact-rich physics run is one sample: its last bits depend on the CPU, its transients on the MuJoCo release,
and near a bifurcation (a start on a safety zone's edge) those differences decide the outcome. An ensemble runs
the scenario N times: member 0 is the file as written (its run folder, recording and verdict are the ordinary
run's), members 1 .. N-1 start at q0 + δ with δ drawn uniformly from [-δx, δx] × [-δy, δy] × [-δθ, δθ]
(default 1 mm, 1 mm, 1 mrad) and a drawn ``seed`` (the sensor noise's, and every other random draw of the run).
The draws come from one generator seeded by the file's ``seed``, so an ensemble is the same on every machine.
A member whose drawn start the scenario refuses (inside a safety zone, overlapping an obstacle: paper 5 starts
0.5 mm from its zone) is drawn again; ``perturbation.redrawn`` counts those draws.

:func:`summarise` makes the ``ensemble`` block of ``metrics.json`` (docs/design.md, section 6): per mode the
success rate with its 95 % Wilson interval (:func:`omnisim.core.intervals.wilson`, the campaigns' interval), the
time to goal, the smallest clearance and (physics) the largest tracking error as {median, p05, p95, min, max}, and
``sensitive``: the verdict differs between members, or a figure's spread p95 - p05 exceeds
:data:`SENSITIVE_FRACTION` of its median (and :data:`SENSITIVE_FLOOR`).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from omnisim.core.intervals import wilson
from omnisim.errors import ScenarioError

#: A figure is sensitive when its spread p95 - p05 exceeds this fraction of |median| ...
SENSITIVE_FRACTION = 0.05
#: ... and this absolute spread ([s] for times, [m] for distances), so that a figure near zero is not flagged
#: for a spread of a few micrometres.
SENSITIVE_FLOOR = 1e-3
#: The default half-widths of the start perturbation: δx [m], δy [m], δθ [rad].
DEFAULT_START = (0.001, 0.001, 0.001)
#: Draws of a member's start before the ensemble gives up (every draw refused by the scenario).
MAX_DRAWS = 100
#: The figures of a mode block, by (block, key): where each comes from in a member's metrics.json.
FIGURES = {"time_to_goal": "mode", "min_clearance": "mode", "max_position_error": "tracking"}
#: The confidence level of ``success_ci``.
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Perturbation:
    """How an ensemble's members differ from the file: ``runs`` members (the unperturbed file included),
    ``start`` the half-widths δx [m], δy [m], δθ [rad] of the uniform start perturbation, ``seed`` the generator's
    seed (the file's ``seed``)."""

    runs: int
    start: tuple[float, float, float] = DEFAULT_START
    seed: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.runs, int) or self.runs < 1:
            raise ScenarioError(f"ensemble: runs must be a whole number >= 1, got {self.runs!r}")
        if len(self.start) != 3 or not all(np.isfinite(d) and d >= 0 for d in self.start):
            raise ScenarioError(f"ensemble: start must be three half-widths >= 0 [m, m, rad], got {self.start!r}")

    def document(self, redrawn: int) -> dict[str, Any]:
        """The ``perturbation`` object of the ensemble block."""
        return {
            "distribution": "uniform",
            "start": list(self.start),
            "seed": self.seed,
            "nominal": 0,
            "redrawn": redrawn,
        }


def perturbation_of(document: dict[str, Any], runs: int | None = None) -> Perturbation | None:
    """The perturbation a validated scenario document asks for: its ``ensemble`` block, ``runs`` (``--ensemble N``)
    replacing the block's count; None when neither asks for more than the one run."""
    block = document.get("ensemble") or {}
    count = runs if runs is not None else block.get("runs")
    if count is None:
        return None
    start = tuple(float(v) for v in block.get("start", DEFAULT_START))
    return Perturbation(int(count), start, int(document.get("seed", 0)))  # type: ignore[arg-type]


def member_name(name: str, k: int) -> str:
    """Member ``k``'s run name (``paper-5-one-obstacle.03``); member 0 is the scenario's own."""
    return name if k == 0 else f"{name}.{k:02d}"


def member_documents(
    document: dict[str, Any], name: str, perturbation: Perturbation, accept: Callable[[dict[str, Any]], object]
) -> tuple[list[dict[str, Any]], int]:
    """The members' documents (member 0: the file's, without its ``ensemble`` block) and how many drawn starts
    were refused. ``accept(doc)`` validates a member (a :class:`ScenarioError` refuses its start: drawn again).

    Raises:
        ScenarioError: :data:`MAX_DRAWS` draws of one member in a row were all refused.
    """
    rng = np.random.default_rng(np.random.SeedSequence([perturbation.seed, 0x0E5E]))
    base = {k: v for k, v in document.items() if k != "ensemble"}
    # one start, or with several vehicles each vehicle's, every one moved by its own draw
    holders = base.get("vehicles") or [base]
    starts = [np.asarray(h["start"], dtype=float) for h in holders]
    q0 = starts[0]
    half = np.asarray(perturbation.start, dtype=float)
    members, redrawn = [base], 0
    for k in range(1, perturbation.runs):
        for _draw in range(MAX_DRAWS):
            doc = copy.deepcopy(base)
            for holder, start in zip(doc.get("vehicles") or [doc], starts, strict=True):
                holder["start"] = [float(v) for v in start + rng.uniform(-half, half)]
            doc["seed"] = int(rng.integers(0, 2**31 - 1))
            doc["name"] = member_name(name, k)
            try:
                accept(doc)
            except ScenarioError:
                redrawn += 1
                continue
            members.append(doc)
            break
        else:
            raise ScenarioError(
                f"{name}: key 'ensemble': {MAX_DRAWS} perturbed starts of member {k} in a row were refused "
                f"(start {list(q0)}, half-widths {list(half)}): a smaller ensemble.start"
            )
    return members, redrawn


def distribution(values: Sequence[float]) -> dict[str, float] | None:
    """{median, p05, p95, min, max} of ``values`` (numpy's linear percentiles), None without any value."""
    x = np.asarray([v for v in values if v is not None], dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return None
    p05, median, p95 = np.percentile(x, [5.0, 50.0, 95.0])
    return {"median": float(median), "p05": float(p05), "p95": float(p95), "min": float(x.min()), "max": float(x.max())}


def success_interval(successes: int, runs: int) -> list[float]:
    """The 95 % Wilson score interval of a success rate, [low, high] (:func:`omnisim.core.intervals.wilson`, the
    campaigns' interval)."""
    return list(wilson(successes, runs))


def spread_sensitive(figure: dict[str, float] | None) -> bool:
    """Whether a figure's spread p95 - p05 exceeds :data:`SENSITIVE_FRACTION` of |median| and
    :data:`SENSITIVE_FLOOR`."""
    if figure is None:
        return False
    spread = figure["p95"] - figure["p05"]
    return spread > max(SENSITIVE_FRACTION * abs(figure["median"]), SENSITIVE_FLOOR)


def _mode_met(metrics: dict[str, Any], mode: str) -> bool:
    """Whether a member's mode met the scenario's expectations (reach the goal, stay collision-free), no error."""
    block = metrics.get(mode)
    if not block or metrics.get("error"):
        return False
    expect = metrics["expectations"]
    reach = bool(block["reached_goal"]) == bool(expect["reach_goal"]["expected"])
    free = (not block["collided"]) == bool(expect["collision_free"]["expected"])
    return reach and free


def summarise(members: Sequence[dict[str, Any] | None], perturbation: Perturbation, redrawn: int = 0) -> dict[str, Any]:
    """The ``ensemble`` block from the members' metrics documents (None: a member that failed to run, which counts
    as a failure of every mode)."""
    runs = len(members)
    done = [m for m in members if m is not None]
    modes = [mode for mode in ("physics", "kinematic") if any(m.get(mode) for m in done)]
    block: dict[str, Any] = {
        "runs": runs,
        "perturbation": perturbation.document(redrawn),
        "sensitive_fraction": SENSITIVE_FRACTION,
        "members_passed": sum(bool(m["passed"]) for m in done),
    }
    sensitive_any = block["members_passed"] not in (0, runs)
    for mode in modes:
        successes = sum(_mode_met(m, mode) for m in done)
        entry: dict[str, Any] = {
            "success_rate": successes / runs,
            "success_ci": success_interval(successes, runs),
        }
        flagged = []
        for key, where in FIGURES.items():
            if where == "tracking" and mode != "physics":
                continue
            values = [
                (m.get(mode) or {}).get(key) if where == "mode" else (m.get("tracking") or {}).get(key) for m in done
            ]
            entry[key] = distribution(values)
            if spread_sensitive(entry[key]):
                flagged.append(key)
        if successes not in (0, runs):
            flagged.append("verdict")
        entry["sensitive"] = bool(flagged)
        entry["sensitive_figures"] = flagged
        sensitive_any = sensitive_any or bool(flagged)
        block[mode] = entry
    block["sensitive"] = bool(sensitive_any)
    return block
