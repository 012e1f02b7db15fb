"""Pieces of one-line error messages: a value shown in bounded work, and the "did you mean" of a misspelt key."""

from __future__ import annotations

import difflib
import reprlib
from collections.abc import Iterable
from typing import Any

#: The longest value shown in a message [characters].
VALUE_CHARS = 80

_repr = reprlib.Repr()
_repr.maxlevel = 3
_repr.maxlist = _repr.maxtuple = _repr.maxset = _repr.maxfrozenset = _repr.maxdeque = 8
_repr.maxdict = 6
_repr.maxstring = _repr.maxother = _repr.maxlong = VALUE_CHARS


def short_repr(value: Any) -> str:
    """A value for a message: its repr, at most three levels and a few items deep, cut to 80 characters.

    The work is bounded whatever the value holds (a list of 10⁹ items, shared or recursive structures): only
    what is shown is visited.
    """
    text = _repr.repr(value)
    return text if len(text) <= VALUE_CHARS else text[: VALUE_CHARS - 3] + "..."


def did_you_mean(key: Any, known: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the known key closest to ``key`` (difflib's ratio ≥ 0.6), else ``""``."""
    if not isinstance(key, str):
        return ""
    close = difflib.get_close_matches(key, list(known), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def printable(value: object) -> str:
    """A name for a message (a file, a key): as it is, or quoted with escapes when it holds a control character
    (a newline in a name must not split the message's one line)."""
    text = str(value)
    return text if text.isprintable() else ascii(text)


def file_label(path: object) -> str:
    """A file name for a message (:func:`printable`)."""
    return printable(path)
