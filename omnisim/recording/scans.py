"""A range scanner's scans in the recording: the beams and their hits at each scan, and the circles fitted to them.

====================================== =============== ======= ================================================
entity path                            archetype       rows    what
====================================== =============== ======= ================================================
``world/physics/scan/rays``            LineStrips3D    scans   each returning beam, sensor origin → hit point,
                                                               at the scan's time (held until the next)
``world/physics/scan/hits``            Points3D        scans   the hit points (world frame, measured pose)
``world/physics/seen``                 LineStrips3D    circles the circles a controller fitted to its scans
                                                               (the global-local law), all those seen so far
====================================== =============== ======= ================================================

Read from the physics trace's ``info["scan_log"]`` (the first scans of a run, see
:data:`omnisim.runs.scan_schedule.MAX_LOGGED_SCANS`) and ``info["seen_circles"]``; absent without a range scanner.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from omnisim.core.trace import Trace
from omnisim.recording.columns import strip_array, time_index

RAY_COLOR = (80, 200, 255, 60)
HIT_COLOR = (255, 230, 60, 255)
SEEN_COLOR = (255, 120, 200, 255)
RAY_RADIUS, HIT_RADIUS, SEEN_RADIUS = 0.004, 0.025, 0.02
_CIRCLE_POINTS = 48


def log_scans(rec: Any, base: str, tr: Trace, z: float) -> None:
    """The scans and the fitted circles of one physics trace under ``base`` (``world/physics``), at height z [m]."""
    import rerun as rr

    log = tr.info.get("scan_log")
    if isinstance(log, dict) and len(log["t"]):
        t, origin, points = np.asarray(log["t"]), np.asarray(log["origin"]), np.asarray(log["points"], dtype=float)
        hit = np.isfinite(points).all(axis=-1)  # (S, B)
        counts = hit.sum(axis=1)
        hits = np.column_stack([points[hit], np.full(int(counts.sum()), z)])
        starts = np.repeat(np.column_stack([origin, np.full(origin.shape[0], z)]), counts, axis=0)
        rays = np.stack([starts, hits], axis=1).reshape(-1, 3)
        rec.log(f"{base}/scan/rays", rr.LineStrips3D.from_fields(colors=[RAY_COLOR], radii=RAY_RADIUS), static=True)
        strips = strip_array(rays, np.full(hits.shape[0], 2))
        rec.send_columns(
            f"{base}/scan/rays",
            indexes=time_index(t),
            columns=rr.LineStrips3D.columns(strips=strips).partition(counts.tolist()),
        )
        rec.log(f"{base}/scan/hits", rr.Points3D.from_fields(colors=[HIT_COLOR], radii=HIT_RADIUS), static=True)
        rec.send_columns(
            f"{base}/scan/hits",
            indexes=time_index(t),
            columns=rr.Points3D.columns(positions=hits).partition(counts.tolist()),
        )
    seen = tr.info.get("seen_circles") or []
    if seen:
        phi = np.linspace(0.0, 2 * math.pi, _CIRCLE_POINTS + 1)
        loops = [
            np.column_stack(
                [
                    c["center"][0] + c["radius"] * np.cos(phi),
                    c["center"][1] + c["radius"] * np.sin(phi),
                    np.full(phi.shape[0], z),
                ]
            )
            for c in seen  # type: ignore[index]
        ]
        times = sorted({float(c["t"]) for c in seen})  # type: ignore[index]
        rows = [[lp for lp, c in zip(loops, seen, strict=True) if float(c["t"]) <= when] for when in times]  # type: ignore[index]
        rec.log(f"{base}/seen", rr.LineStrips3D.from_fields(colors=[SEEN_COLOR], radii=SEEN_RADIUS), static=True)
        flat = [lp for row in rows for lp in row]
        strips = strip_array(np.concatenate(flat), np.array([lp.shape[0] for lp in flat]))
        rec.send_columns(
            f"{base}/seen",
            indexes=time_index(np.array(times)),
            columns=rr.LineStrips3D.columns(strips=strips).partition([len(r) for r in rows]),
        )
