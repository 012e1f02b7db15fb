"""The checks of a scenario with several vehicles (``vehicles:``) that its schema cannot state.

``vehicles`` replaces the top-level ``vehicle``, ``start``, ``goal`` and ``controller``: a document with both is
refused, naming the key. The vehicles' names are unique. What each vehicle's own keys must satisfy (its gains, its
rate dividing the physics rate, its start clear of the obstacles) is checked on the scenario of that vehicle alone
(:mod:`omnisim.runs.fleet_scenario`). What a fleet does not support yet is refused here, in one line: the reference
loop (see docs/design.md, "Several vehicles").
"""

from __future__ import annotations

from typing import Any

from omnisim.errors import ScenarioError

#: The top-level keys that ``vehicles`` replaces.
REPLACED = ("vehicle", "start", "goal", "controller")


def check_fleet(spec: Any, where: str) -> Any:
    """``spec`` (a ScenarioSpec with ``vehicles``) when its fleet is acceptable.

    Raises:
        ScenarioError: a replaced key given beside ``vehicles``, two vehicles of one name, or a fleet option that is
            not supported (the reference loop).
    """
    given = [k for k in REPLACED if k in spec.model_fields_set]
    if given:
        raise ScenarioError(
            f"{where}: key {given[0]!r}: with vehicles, each vehicle has its own {', '.join(REPLACED)} "
            "(remove the top-level one)"
        )
    seen: dict[str, int] = {}
    for i, entry in enumerate(spec.vehicles):
        if entry.name in seen:
            raise ScenarioError(
                f"{where}: key 'vehicles[{i}].name': {entry.name!r} is also the name of vehicles[{seen[entry.name]}]"
            )
        seen[entry.name] = i
        if entry.controller.loop != "direct":
            raise ScenarioError(
                f"{where}: key 'vehicles[{i}].controller.loop': {entry.controller.loop!r}: several vehicles run "
                "the direct loop only"
            )
    return spec
