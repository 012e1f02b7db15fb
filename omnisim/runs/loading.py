"""Scenario files in: read once, YAML parsed as plain data, checked against the schema, the platform loaded.

:func:`read_document` reads a file once (so a pipe or a process substitution works, and what runs is what was
validated) with :func:`omnisim.runs.yaml_reader.parse_yaml`: plain data only (no tag that builds an object, a
duplicate key is an error), YAML 1.2 numbers, and bounded work (document size, nesting, aliases).
:func:`scenario_from_mapping` checks the document against :mod:`omnisim.runs.schema`, loads its vehicle (the model
must exist and compile; a relative path is relative to the scenario file), and the
:class:`~omnisim.runs.scenario.Scenario` checks its name and poses, and its controller is loaded and built once
(:func:`~omnisim.runs.build.check_controller`). Every error is a
:class:`~omnisim.errors.ScenarioError` whose one-line message names the file, the key and the value.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from omnisim.errors import ScenarioError
from omnisim.runs.build import check_controller
from omnisim.runs.messages import file_label, short_repr
from omnisim.runs.scenario import Scenario
from omnisim.runs.schema import SCHEMA_VERSION, parse_spec
from omnisim.runs.vehicle_file import scenario_platform
from omnisim.runs.yaml_reader import MAX_DOCUMENT_BYTES, LimitError, parse_yaml

__all__ = ["load_scenario", "read_document", "scenario_from_mapping", "short_repr"]


def read_document(path: str | Path) -> Any:
    """The parsed YAML document of a scenario file, read once (at most ``MAX_DOCUMENT_BYTES`` + 1 bytes).

    Raises:
        ScenarioError: no such file, not readable, not UTF-8, too long, or not acceptable YAML.
    """
    path = Path(path)
    where = file_label(path)
    try:
        with open(path, "rb") as f:
            raw = f.read(MAX_DOCUMENT_BYTES + 1)
    except FileNotFoundError:
        raise ScenarioError(f"{where}: no such scenario file") from None
    except IsADirectoryError:
        raise ScenarioError(f"{where}: is a directory, not a scenario file") from None
    except OSError as exc:
        raise ScenarioError(f"{where}: cannot be read: {exc.strerror or exc}") from None
    if len(raw) > MAX_DOCUMENT_BYTES:
        raise ScenarioError(f"{where}: refused: longer than {MAX_DOCUMENT_BYTES} bytes (a scenario is a few kB)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"{where}: cannot be read: not UTF-8 text (byte {exc.start})") from None
    try:
        return parse_yaml(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        at = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        what = "refused" if isinstance(exc, LimitError) else "not valid YAML"
        raise ScenarioError(f"{where}: {what}{at}: {problem}") from None


def load_scenario(path: str | Path) -> Scenario:
    """Read, validate and resolve a scenario file.

    Raises:
        ScenarioError: anything wrong with the file, its keys, its values, its model or its poses.
    """
    path = Path(path)
    return scenario_from_mapping(read_document(path), path)


def scenario_from_mapping(data: Any, path: Path | None = None) -> Scenario:
    """Validate an already parsed document (``path`` is used for messages and relative model paths)."""
    where = file_label(path) if path else "scenario"
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: a scenario must be a mapping of keys, got {short_repr(data)}")
    schema = data.get("schema", SCHEMA_VERSION)
    if type(schema) is not int or schema != SCHEMA_VERSION:  # neither true nor 1.0
        raise ScenarioError(f"{where}: key 'schema': only schema {SCHEMA_VERSION} is known, got {short_repr(schema)}")
    if data.get("vehicles") is not None:  # several vehicles: one scenario each (omnisim.runs.fleet_scenario)
        from omnisim.runs.fleet_scenario import fleet_from_mapping

        return fleet_from_mapping(data, path)
    spec = parse_spec({k: v for k, v in data.items() if k != "schema"}, where)
    scenario = Scenario(spec, path, scenario_platform(spec.vehicle, path, where))
    check_controller(scenario)
    return scenario
