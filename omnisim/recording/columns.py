"""Columns for Rerun: the ``sim_time`` index, line strips as one Arrow array, and named time series.

Shared by the logging of a run (:mod:`omnisim.recording.log`) and of its time-optimal plan
(:mod:`omnisim.recording.optimal`). Rerun and pyarrow are imported when a column is built, never at import.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from omnisim.recording.data import TIMELINE


def time_index(t: np.ndarray) -> list[Any]:
    """The ``sim_time`` index of rows at times t [s] (a duration)."""
    import rerun as rr

    return [rr.TimeColumn(TIMELINE, duration=np.asarray(t, dtype=float))]


def strip_array(points: np.ndarray, lengths: np.ndarray) -> Any:
    """Line strips as one Arrow array, built from flat arrays (no per-strip Python conversion)."""
    import pyarrow as pa
    import rerun as rr

    kind = rr.components.LineStrip3DBatch([]).as_arrow_array().type
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
    flat = pa.array(np.asarray(points, dtype=np.float32).ravel())
    values = pa.FixedSizeListArray.from_arrays(flat, type=kind.value_type)
    return pa.ListArray.from_arrays(pa.array(offsets), values, type=kind)


def send_series(
    rec: Any, path: str, t: np.ndarray, values: np.ndarray, names: Sequence[str], colors: Sequence[Any], widths=1.5
) -> None:
    """A time series entity: static styles, then every sample in one ``send_columns`` (t [s], values (T, k))."""
    import rerun as rr

    values = np.asarray(values, dtype=float).reshape(len(t), -1)
    k = values.shape[1]
    rec.log(
        path,
        rr.SeriesLines(names=list(names)[:k], colors=list(colors)[:k], widths=[widths] * k),
        static=True,
    )
    rec.send_columns(path, indexes=time_index(t), columns=rr.Scalars.columns(scalars=values))


def series_name(symbol: str, mode: str | None, unit: str | None) -> str:
    """A plotted line's name in the legend: the symbol, the mode it comes from, its unit (``u2 twin [m/s]``)."""
    return " ".join(x for x in (symbol, mode, f"[{unit}]" if unit else None) if x)
