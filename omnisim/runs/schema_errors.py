"""The one-line message of a document that fails the schema: every problem, each with its key and value.

Problems are joined with ``"; "`` on one line, unknown keys first (each with the closest known key of its block, if
one is close: "did you mean"), then the others in the schema's order; at most :data:`MAX_PROBLEMS` are written,
the rest counted. Values are shown by :func:`~omnisim.runs.messages.short_repr` (bounded work, 80 characters).
"""

from __future__ import annotations

import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel, ValidationError

from omnisim.runs.messages import did_you_mean, printable, short_repr

#: The most problems one message lists.
MAX_PROBLEMS = 20


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The pydantic block inside an annotation (``X``, ``X | None``, ``tuple[X, ...]``, ``Annotated[X, ...]``)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


def _walk(root: type[BaseModel], loc: Sequence[Any], unknown_last: bool) -> tuple[list[Any], type[BaseModel] | None]:
    """The document path of an error location (pydantic's union-member tags dropped), and the block holding its
    last key."""
    path: list[Any] = []
    block: type[BaseModel] | None = root
    holder: type[BaseModel] | None = root
    for i, part in enumerate(loc):
        if isinstance(part, int):
            path.append(part)
            continue
        if block is not None and part in block.model_fields:
            path.append(part)
            holder = block
            block = _model_in(block.model_fields[part].annotation)
        elif unknown_last and i == len(loc) - 1:
            path.append(part)
            holder = block
        # else: a tag of a union member ("constrained-float", "literal['auto']"): not a key of the document
    return path, holder


def _key(path: Sequence[Any]) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else ("." if out else "") + printable(part)
    return out or "(top level)"


def _lookup(data: Any, path: Sequence[Any]) -> Any:
    for part in path:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _problem(err: Any, path: list[Any], holder: type[BaseModel] | None, data: Any, extra_keys: Sequence[str]) -> str:
    kind, msg = err["type"], err["msg"].removeprefix("Value error, ")
    if kind == "extra_forbidden":
        known = list(holder.model_fields) if holder is not None else []
        if len(path) == 1:
            known += list(extra_keys)
        hint = did_you_mean(path[-1], known) if path else ""
        return f"key '{_key(path)}': unknown key (value {short_repr(err['input'])}){hint}"
    if kind == "missing" and path and isinstance(path[-1], int):
        return f"key '{_key(path[:-1])}': expects more items, got {short_repr(_lookup(data, path[:-1]))}"
    if kind == "missing":
        return f"key '{_key(path)}': required key is missing"
    return f"key '{_key(path)}': {msg}, got {short_repr(err['input'])}"


def validation_message(exc: ValidationError, data: Any, root: type[BaseModel], extra_keys: Sequence[str] = ()) -> str:
    """Every problem of ``exc`` (raised validating ``data`` against ``root``), in one line (no file name).

    ``extra_keys`` are further keys the top level knows (for "did you mean").
    """
    grouped: dict[tuple[Any, ...], tuple[Any, list[Any], type[BaseModel] | None, list[str]]] = {}
    for err in sorted(exc.errors(), key=lambda e: e["type"] != "extra_forbidden"):
        path, holder = _walk(root, err["loc"], err["type"] == "extra_forbidden")
        key = (err["type"] == "extra_forbidden", *path)
        if key in grouped:  # another member of a union at the same key: one problem, its alternatives joined
            grouped[key][3].append(err["msg"].removeprefix("Input should be "))
        else:
            grouped[key] = (err, path, holder, [])
    problems = []
    for err, path, holder, alternatives in grouped.values():
        text = _problem(err, path, holder, data, extra_keys)
        if alternatives:
            value = f", got {short_repr(err['input'])}"
            text = text.removesuffix(value) + "".join(f" or {a}" for a in alternatives) + value
        problems.append(text)
    shown = problems[:MAX_PROBLEMS]
    more = f"; and {len(problems) - MAX_PROBLEMS} more problems" if len(problems) > MAX_PROBLEMS else ""
    return "; ".join(shown) + more
