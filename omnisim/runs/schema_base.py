"""The scenario schema's shared pieces: the frozen block every key's model derives from, the field types
(numbers strict and finite, poses and points as YAML sequences) and the sensor-noise limits.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, Strict

#: The largest σ of the position noise [m] and of the heading noise [rad].
MAX_NOISE_POSITION, MAX_NOISE_HEADING = 10.0, math.pi


def _listed(value: Any) -> Any:
    """A list field takes a YAML sequence (a list or a tuple), never a set, a mapping or a string."""
    if isinstance(value, list | tuple):
        return value
    raise ValueError("expects a list")


Number = Annotated[float, Strict()]
PositiveNumber = Annotated[float, Strict(), Field(gt=0)]
Pose = Annotated[tuple[Number, Number, Number], BeforeValidator(_listed)]
Triple = Annotated[tuple[PositiveNumber, PositiveNumber, PositiveNumber], BeforeValidator(_listed)]


class _Block(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


Point = Annotated[tuple[Number, Number], BeforeValidator(_listed)]


#: The longest run name [characters].
MAX_NAME_LENGTH = 128

_RUN_NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9._-]*")


def run_name_problem(name: object) -> str | None:
    """Why ``name`` cannot name a run's folder inside the output folder, or None if it can.

    A run name is letters, digits, ``.``, ``_`` and ``-``, not starting with ``.`` (so never ``.`` or ``..``, no
    path separator, no control character, no hidden folder), at most :data:`MAX_NAME_LENGTH` characters.
    """
    if not isinstance(name, str):
        return "a run name is a string"
    if len(name) > MAX_NAME_LENGTH:
        return f"a run name has at most {MAX_NAME_LENGTH} characters (this one {len(name)})"
    if not _RUN_NAME.fullmatch(name):
        return "a run name is letters, digits, '.', '_' and '-', not starting with '.' (it names a folder in --out)"
    return None
