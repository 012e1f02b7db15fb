"""A campaign's cases: every source (scenario file or drawn task) × controller × study × grid cell × sample.

Each case is a resolved scenario mapping: the source's scenario, then the ``set`` values, the sample's seed, the
grid cell's values and the sample's draws, validated as a scenario (an invalid value is an error naming the
campaign file, the case and the scenario key before anything runs).

Seeds: sample k of source s has the seed ``sha256([campaign seed, s, k])`` (31 bits), the same in every grid cell and
for every controller (common random numbers: cells differ by their grid values alone, so a comparison along an axis
is not blurred by different noise draws), and its distributions are drawn from a generator of its own
(``default_rng([seed, 1])``, independent of the run's noise generator ``default_rng(seed)``).

A case is named by :func:`case_hash` of its resolved content: the scenario as validated with the keys that equal
their defaults left out, the controller, and (for ``vary`` as a list of studies) the study's keys, so that the
nominal scenario of two studies is one case in each. It does not depend on where the files lie, on the order of
keys, or on the machine; a new optional scenario key whose default changes nothing leaves every name as it was.
(Drawn values come from NumPy's ``Generator``, whose streams NumPy keeps across platforms but may change between
its versions.)
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from omnisim.campaign.dotpath import get_path, set_path
from omnisim.campaign.schema import Axis, Campaign
from omnisim.errors import CampaignError, ScenarioError
from omnisim.runs.loading import load_scenario, scenario_from_mapping

#: The group of drawn tasks (a scenario file's group is its name).
TASKS_GROUP = "tasks"
#: The most cases a campaign may have: counted before any is built (each costs a validated scenario in memory).
MAX_CASES = 100_000


@dataclass(frozen=True)
class Source:
    """A scenario a campaign varies: a file's, or a drawn task's."""

    name: str
    group: str
    mapping: dict[str, Any]
    path: Path | None


@dataclass(frozen=True)
class Case:
    """One run of a campaign.

    Attributes:
        case: its name, :func:`case_hash` of the content. scenario: the source's name. group: the source's group
        (the scenario's name, or ``tasks``). controller: the controller spec. seed: the run's seed. sample: k.
        values: the resolved values of its study's keys, in ``vary`` order. mapping: the resolved scenario
        (defaults left out). path: the scenario file (relative model paths resolve from it), None for a drawn task.
    """

    case: str
    scenario: str
    group: str
    controller: str
    seed: int
    sample: int
    values: dict[str, Any]
    mapping: dict[str, Any]
    path: str | None


def canonical_json(doc: Any) -> str:
    """Sorted keys, no spaces, ASCII, floats as Python writes them (shortest round trip): the same bytes anywhere."""
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def case_hash(mapping: dict[str, Any], controller: str, study: list[str] | None = None) -> str:
    """The case's name: the first 16 hex digits of SHA-256 of its canonical content (``study``: its study's keys)."""
    content: dict[str, Any] = {"controller": controller, "scenario": mapping}
    if study is not None:
        content["study"] = sorted(study)
    text = canonical_json(content)
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:16]


def sample_seed(campaign_seed: int, source: str, sample: int) -> int:
    """The seed of sample ``sample`` of ``source`` (31 bits, for the scenario's ``seed`` key)."""
    digest = hashlib.sha256(canonical_json([campaign_seed, source, sample]).encode("ascii")).digest()
    return int.from_bytes(digest[:4], "big") & 0x7FFF_FFFF


def draw(axis: Axis, rng: np.random.Generator) -> Any:
    """One value of a distribution axis."""
    if axis.kind == "uniform":
        return float(rng.uniform(axis.params[0], axis.params[1]))
    if axis.kind == "normal":
        return float(rng.normal(axis.params[0], axis.params[1]))
    return axis.params[int(rng.integers(len(axis.params)))]


def sources(campaign: Campaign) -> list[Source]:
    """The scenario files' and drawn tasks' scenarios (names unique)."""
    out: list[Source] = []
    for path in campaign.scenario_paths:
        sc = load_scenario(path)
        mapping = sc.mapping()
        mapping["name"] = sc.name
        out.append(Source(sc.name, sc.name, mapping, path))
    if campaign.spec.tasks is not None:
        from omnisim.campaign.tasks import task_scenarios  # Gymnasium only when tasks are drawn

        for mapping in task_scenarios(campaign.spec.tasks, str(campaign.path)):
            out.append(Source(mapping["name"], TASKS_GROUP, mapping, None))
    seen: dict[str, Source] = {}
    for s in out:
        if s.name in seen or s.name == TASKS_GROUP:
            where = seen[s.name].path if s.name in seen else "the drawn tasks"
            raise CampaignError(f"{campaign.path}: key 'scenarios': run name {s.name!r} is also the name of {where}")
        seen[s.name] = s
    return out


def _describe(values: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in values.items()) or "no varied key"


def count_cases(campaign: Campaign) -> int:
    """How many cases :func:`expand` makes, counted from the file alone (nothing is drawn or built)."""
    n_sources = len(campaign.scenario_paths) + (campaign.spec.tasks.count if campaign.spec.tasks is not None else 0)
    cells = 0
    for study in campaign.studies:
        size = 1
        for axis in study:
            if axis.is_grid:
                size *= len(axis.values)
        cells += size
    return n_sources * len(campaign.spec.controllers) * cells * campaign.spec.samples


def check_size(campaign: Campaign, limit: int = MAX_CASES) -> int:
    """The campaign's case count; a CampaignError before anything is built when it passes ``limit``."""
    n = count_cases(campaign)
    if n > limit:
        raise CampaignError(
            f"{campaign.path}: {n:,} cases (sources x controllers x grid cells x samples); a campaign has at most "
            f"{limit:,}: split it into several campaigns"
        )
    return n


def expand(campaign: Campaign) -> list[Case]:
    """Every case of the campaign, in order (source, controller, grid cell, sample).

    Raises:
        CampaignError: more than :data:`MAX_CASES` cases (counted first), a case that is not a valid scenario
            (names the case's values and the scenario's message), or two cases that resolve to the same content.
    """
    check_size(campaign)
    cases: dict[str, Case] = {}
    for source in sources(campaign):
        base = copy.deepcopy(source.mapping)
        for key, parts, value in campaign.fixed:
            set_path(base, parts, copy.deepcopy(value), f"{campaign.path}: key 'set.{key}'")
        seeds = [sample_seed(campaign.spec.seed, source.name, k) for k in range(campaign.spec.samples)]
        for controller in campaign.spec.controllers:
            for study in campaign.studies:
                for case in _study_cases(campaign, source, base, seeds, controller, study):
                    if case.case in cases:
                        other = cases[case.case]
                        raise CampaignError(
                            f"{campaign.path}: the case of {source.name} with {_describe(case.values)} (sample "
                            f"{case.sample}) is the same scenario as the one of {other.scenario} with "
                            f"{_describe(other.values)}"
                        )
                    cases[case.case] = case
    return list(cases.values())


def _study_cases(
    campaign: Campaign, source: Source, base: dict[str, Any], seeds: list[int], controller: str, study: tuple[Axis, ...]
) -> list[Case]:
    where = str(campaign.path)
    grid = [a for a in study if a.is_grid]
    drawn = [a for a in study if not a.is_grid]
    draws = []
    for seed in seeds:
        rng = np.random.default_rng([seed, 1])
        draws.append([draw(a, rng) for a in drawn])
    keys = [a.key for a in study] if campaign.separate else None
    out = []
    for cell in itertools.product(*(a.values for a in grid)):
        for k, seed in enumerate(seeds):
            mapping = copy.deepcopy(base)
            mapping["seed"] = seed
            given = dict(zip((a.key for a in grid), cell, strict=True))
            given.update(zip((a.key for a in drawn), draws[k], strict=True))
            for axis in study:
                set_path(mapping, axis.parts, copy.deepcopy(given[axis.key]), f"{where}: key 'vary.{axis.key}'")
            try:
                scenario = scenario_from_mapping(mapping, source.path)
            except ScenarioError as exc:
                raise CampaignError(
                    f"{where}: the case of {source.name} with {_describe(given)} (sample {k}) is not a valid "
                    f"scenario: {exc}"
                ) from None
            full = scenario.mapping()
            resolved = scenario.mapping(exclude_defaults=True)
            out.append(
                Case(
                    case_hash(resolved, controller, keys),
                    source.name,
                    source.group,
                    controller,
                    int(full["seed"]),
                    k,
                    {a.key: get_path(full, a.parts) for a in study},
                    resolved,
                    str(source.path) if source.path else None,
                )
            )
    return out
