"""The platform a scenario's ``vehicle`` key names: a built-in model, or a vehicle file relative to the scenario."""

from __future__ import annotations

from pathlib import Path

from omnisim.errors import ModelError, ScenarioError
from omnisim.physics.model import BUILTIN_MODELS
from omnisim.physics.platform import Platform, load_platform
from omnisim.runs.messages import short_repr


def scenario_platform(vehicle: str, path: Path | None, where: str) -> Platform:
    """The scenario's platform: a built-in name, or a file path relative to the scenario's folder."""
    target = vehicle
    if vehicle not in BUILTIN_MODELS:
        p = Path(vehicle).expanduser()
        if not p.is_absolute() and path is not None:
            p = path.parent / p
        target = str(p.resolve())
        if p.exists() and not p.is_file() and not p.is_dir():  # a FIFO or a device: never opened
            raise ScenarioError(f"{where}: key 'vehicle': {short_repr(vehicle)} ({target}) is not a regular file")
    try:
        return load_platform(target)
    except ModelError as exc:
        raise ScenarioError(f"{where}: key 'vehicle': {exc}") from None
