"""A scenario with several vehicles (``vehicles:``): one :class:`~omnisim.runs.scenario.Scenario` per vehicle.

Each vehicle's scenario is the document with ``vehicles`` replaced by that vehicle's ``vehicle``, ``start``,
``goal`` and ``controller`` (its name its ``name``), validated as a single-vehicle file is: its gains, its rate, its
start against the obstacles. The :class:`FleetScenario` is the first vehicle's scenario under the run's name, with
:attr:`FleetScenario.members` (every vehicle's, in order), so that what reads a scenario's shared blocks
(``simulation``, ``obstacles``, ``tolerance``, ``seed`` ...) reads them unchanged. Its starts must keep every
vehicle out of every other's disc (:func:`omnisim.core.fleet.outline_radius`), and out of its safety zone with a
penalty: the same rule as an obstacle's.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from omnisim.core.fleet import outline_radius
from omnisim.core.obstacles import Circle, CircleField
from omnisim.errors import ScenarioError
from omnisim.runs.build import check_controller
from omnisim.runs.messages import file_label
from omnisim.runs.scenario import Scenario
from omnisim.runs.schema import ScenarioSpec, parse_spec
from omnisim.runs.vehicle_file import scenario_platform


class FleetScenario(Scenario):
    """The scenario of several vehicles: the first one's, named as the run, with every vehicle's.

    Attributes:
        members: each vehicle's :class:`Scenario` (named as the vehicle), in the file's order.
        document: the document as read (``vehicles`` included, ``schema`` removed), for :meth:`override`.
    """

    def __init__(self, spec: ScenarioSpec, path: Path | None, members: tuple[Scenario, ...], document: Any) -> None:
        first = members[0]
        super().__init__(first.spec.model_copy(update={"name": spec.name}), path, first.platform)
        self.members = members
        self.document = document
        self.fleet_spec = spec
        _check_starts(self)

    def __repr__(self) -> str:
        return f"FleetScenario({self.name!r}, vehicles={[m.name for m in self.members]!r})"

    @property
    def vehicle_names(self) -> tuple[str, ...]:
        """The vehicles' names, in order."""
        return tuple(m.name for m in self.members)

    def mapping(self, exclude_defaults: bool = False) -> dict[str, Any]:
        """The fleet as a document: its ``vehicles``, without the top-level keys they replace."""
        from omnisim.runs.schema_fleet import REPLACED

        return self.fleet_spec.model_dump(mode="json", exclude=set(REPLACED), exclude_defaults=exclude_defaults)

    def override(self, **blocks: dict[str, Any]) -> Scenario:
        """A copy with the blocks changed for every vehicle: ``controller`` in each vehicle's entry, any other
        block at the top level (e.g. ``override(simulation={"mode": "physics"})``)."""
        import copy

        doc = copy.deepcopy(self.document)
        for block, changes in blocks.items():
            if block == "controller":
                for entry in doc["vehicles"]:
                    entry["controller"] = {**entry.get("controller", {}), **changes}
            else:
                doc[block] = {**doc.get(block, {}), **changes}
        return fleet_from_mapping(doc, self.path)


def fleet_from_mapping(data: dict[str, Any], path: Path | None) -> FleetScenario:
    """The :class:`FleetScenario` of a document with ``vehicles`` (``schema`` already checked).

    Raises:
        ScenarioError: naming the file, the vehicle (``vehicles[i]``) and the key.
    """
    where = file_label(path) if path else "scenario"
    doc = {k: v for k, v in data.items() if k != "schema"}
    spec = parse_spec(doc, where)
    name = spec.name or (path.stem if path else "scenario")
    shared = {k: v for k, v in doc.items() if k not in ("vehicles", "name")}
    members = []
    for i, entry in enumerate(spec.vehicles or ()):
        raw = doc["vehicles"][i]
        member_doc = {**shared, **{k: raw[k] for k in ("vehicle", "start", "goal", "controller") if k in raw}}
        member_doc["name"] = entry.name
        at = f"{where}: vehicles[{i}] ({entry.name})"
        member_spec = parse_spec(member_doc, at)
        member = Scenario(member_spec, path, scenario_platform(member_spec.vehicle, path, at))
        check_controller(member)
        members.append(member)
    return FleetScenario(spec.model_copy(update={"name": name}), path, tuple(members), doc)


def _check_starts(fleet: FleetScenario) -> None:
    """Every vehicle's start out of every other's disc (and its safety zone, with a penalty); the key named is the
    later vehicle's start."""
    ms = fleet.members
    for i, a in enumerate(ms):
        for j, b in enumerate(ms):
            if j == i:
                continue
            disc = Circle((float(b.start[0]), float(b.start[1])), outline_radius(b.geometry))
            dist = float(np.min(CircleField(a.geometry, [disc]).evaluate(a.start).distance))
            inside = a.geometry.enclosed(a.start, [disc.center])
            eps = a.epsilon
            if inside or dist <= 0.0 or (eps is not None and dist < eps):
                what = "overlaps" if inside or dist <= 0.0 else f"lies inside the safety zone (epsilon {eps} m) of"
                key = f"vehicles[{max(i, j)}].start"
                raise ScenarioError(
                    f"{fleet.where}: key '{key}': vehicle {a.name!r} at {a.start.tolist()} {what} "
                    f"vehicle {b.name!r}'s disc (center {list(disc.center)}, radius {disc.radius:.3g} m; distance "
                    f"{dist:.3g} m): each vehicle sees the others as discs holding their outlines"
                )
