"""The Python API of ensembles: what ``omnisim run SCENARIO --ensemble N`` does, from Python (exported at the top
level as ``omnisim.run_ensemble``, imported on first use).

    import omnisim

    ens = omnisim.run_ensemble("paper/5-one-obstacle", runs=16)
    ens.block["physics"]["time_to_goal"]      # {median, p05, p95, min, max} [s]
    ens.block["sensitive"]                    # True: the verdict or a figure moves with a 1 mm start
    ens.nominal.metrics["ensemble"]           # the same block, in member 0's metrics.json document
    ens.members[3]["physics"]["time_to_goal"] # each member's metrics document

The members run one after another in this process (``omnisim run -j N`` runs them in workers); see
:mod:`omnisim.runs.ensemble` for the members and docs/design.md, section 6, for the block.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omnisim.api import ScenarioResult, load_scenario, run_scenario
from omnisim.runs.scenario import Scenario


@dataclass(frozen=True)
class EnsembleResult:
    """An ensemble's outcome.

    Attributes:
        nominal: member 0's run (the file as written), its ``metrics`` carrying the ``ensemble`` block.
        members: every member's metrics document, member 0 first.
        block: the ``ensemble`` block (docs/design.md, section 6).
    """

    nominal: ScenarioResult
    members: tuple[dict[str, Any], ...]
    block: dict[str, Any]


def run_ensemble(
    scenario: Scenario | str | Path | Mapping[str, Any],
    runs: int | None = None,
    *,
    start: tuple[float, float, float] | None = None,
    mode: str | None = None,
    loop: str | None = None,
) -> EnsembleResult:
    """Run a scenario as an ensemble of perturbed members and summarise them; nothing is written.

    Args:
        scenario: a :class:`~omnisim.runs.scenario.Scenario`, or what :func:`omnisim.load_scenario` takes.
        runs: the members, member 0 included (None: the scenario's ``ensemble.runs``, else 16).
        start: the half-widths δx [m], δy [m], δθ [rad] of the start perturbation (None: the scenario's
            ``ensemble.start``, else 1 mm, 1 mm, 1 mrad).
        mode, loop: as for :func:`omnisim.run_scenario`.

    Raises:
        ScenarioError: a bad scenario, count or perturbation, or a member none of whose drawn starts is valid.
    """
    from omnisim.runs.ensemble import DEFAULT_START, Perturbation, member_documents, summarise
    from omnisim.runs.schema import parse_spec

    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    block = sc.spec.ensemble
    perturbation = Perturbation(
        runs if runs is not None else (block.runs if block is not None else 16),
        tuple(start) if start is not None else (block.start if block is not None else DEFAULT_START),  # type: ignore[arg-type]
        sc.spec.seed,
    )

    def member(doc: dict[str, Any]) -> Scenario:
        if doc.get("vehicles") is not None:  # several vehicles: each one's scenario (omnisim.runs.fleet_scenario)
            from omnisim.runs.fleet_scenario import fleet_from_mapping

            return fleet_from_mapping(doc, sc.path)
        return Scenario(parse_spec(doc, sc.where), sc.path, sc.platform)

    document = sc.mapping()
    docs, redrawn = member_documents(document, sc.name, perturbation, member)
    nominal = run_scenario(sc, mode, loop=loop)
    metrics = [nominal.metrics] + [run_scenario(member(doc), mode, loop=loop).metrics for doc in docs[1:]]
    summary = summarise(metrics, perturbation, redrawn)
    nominal.metrics["ensemble"] = summary
    return EnsembleResult(nominal, tuple(metrics), summary)


__all__ = ["EnsembleResult", "run_ensemble"]
