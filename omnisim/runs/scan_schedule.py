"""When a physics loop's range scanner scans, and what it keeps of its scans (one vehicle's or each of a fleet's).

A scan is taken at the first control instant of each scan period (``perception.rate``), its points placed with the
pose the controller measured; it feeds the loop's :class:`~omnisim.core.scan_field.ScanField` (the constraints
from the scan) and the first :data:`MAX_LOGGED_SCANS` are kept for the recording (``info["scan_log"]``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from omnisim.core.scan import Scan
from omnisim.core.scan_field import ScanField

#: The most scans a physics trace keeps for the recording (at 20 Hz, 150 s; 360 beams: 2 MB each 1000).
MAX_LOGGED_SCANS = 3000


class ScanSchedule:
    """A range scanner scanning at ``rate`` [Hz] into ``field`` (its scan field, or any other field: not fed).

    Attributes:
        scan: the latest scan (None before the first). count: the scans taken. log: the scans kept.
    """

    def __init__(self, scanner: Any, field: Any, rate: float) -> None:
        self.scanner, self.rate = scanner, float(rate)
        self.field = field if isinstance(field, ScanField) else None
        self.last, self.count = -1, 0
        self.scan: Scan | None = None
        self.log: list[Scan] = []

    def due(self, t: float, q: np.ndarray) -> Scan:
        """The latest scan at control instant t [s]: a new one, from the measured pose q, when a period begins."""
        if (due := math.floor(t * self.rate + 1e-9)) != self.last:
            self.last, self.count = due, self.count + 1
            self.scan = self.scanner.scan(t, q)
            if len(self.log) < MAX_LOGGED_SCANS:
                self.log.append(self.scan)
            if self.field is not None:
                self.field.update(self.scan)
        return self.scan  # type: ignore[return-value]

    def info(self) -> dict[str, object]:
        """The trace's ``perception`` facts and its ``scan_log`` (t, origin, points of the scans kept)."""
        rays, log = self.scanner.rays, self.log
        return {
            "perception": {"source": "rangefinder", "scans": self.count, "rays": rays},
            "scan_log": {
                "t": np.array([sc.t for sc in log]),
                "origin": np.array([sc.origin for sc in log]).reshape(-1, 2),
                "points": np.array([sc.points for sc in log], dtype=np.float32).reshape(-1, rays, 2),
            },
        }
