"""Verdicts and figures computed from traces (the ``metrics.json`` contract of DESIGN.md, schema 1)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omnisim.trace import Trace

LYAPUNOV_TOLERANCE = 1e-6
"""A rise of V_c larger than this (relative to max(1, V_c(0))) between two samples breaks monotonicity."""


@dataclass(frozen=True)
class Tolerance:
    """What "at the goal" means: position error [m] and heading error [rad]."""

    position: float = 0.02
    heading: float = 0.02


def _last_exit(t: np.ndarray, err: np.ndarray, tol: float) -> float | None:
    """The first instant after which ``err <= tol`` holds to the end (linear interpolation between samples)."""
    bad = np.flatnonzero(err > tol)
    if bad.size == 0:
        return float(t[0])
    k = int(bad[-1])
    if k == err.shape[0] - 1:
        return None
    e0, e1 = float(err[k]), float(err[k + 1])
    frac = (e0 - tol) / (e0 - e1) if e0 != e1 else 1.0
    return float(t[k] + frac * (t[k + 1] - t[k]))


def time_to_goal(trace: Trace, tolerance: Tolerance) -> float | None:
    """The first instant [s] after which both errors stay within tolerance until the end; None if never."""
    e = trace.e
    tp = _last_exit(trace.t, np.hypot(e[:, 0], e[:, 1]), tolerance.position)
    th = _last_exit(trace.t, np.abs(e[:, 2]), tolerance.heading)
    if tp is None or th is None:
        return None
    return max(tp, th)


def lyapunov_monotone(v: np.ndarray, tol: float = LYAPUNOV_TOLERANCE) -> bool:
    """V_c never rose by more than ``tol·max(1, V_c(0))`` between two samples."""
    if v.shape[0] < 2:
        return True
    scale = max(1.0, abs(float(v[0])))
    return bool(np.max(np.diff(v)) <= tol * scale)


def sign_changes(x: np.ndarray, deadband: float = 0.0) -> int:
    """How often a signal changes sign, ignoring samples within ±deadband (for the oscillation of u1)."""
    sgn = np.sign(np.where(np.abs(x) > deadband, x, 0.0))
    sgn = sgn[sgn != 0]
    return int(np.count_nonzero(sgn[1:] != sgn[:-1]))


def run_metrics(trace: Trace, tolerance: Tolerance) -> dict[str, object]:
    """The per-mode block of metrics.json: goal, errors, control bound, clearance, constraints, V_c."""
    ttg = time_to_goal(trace, tolerance)
    final = trace.e[-1]
    has_obstacles = not np.all(np.isnan(trace.clearance))
    min_clear = float(np.nanmin(trace.clearance)) if has_obstacles else None
    ever_active = np.isfinite(trace.distance) & (trace.distance <= float(trace.info.get("epsilon", -math.inf)))
    return {
        "reached_goal": ttg is not None,
        "time_to_goal": ttg,
        "final_error": [float(x) for x in final],
        "max_abs_u": float(np.max(np.abs(trace.u))) if trace.u.size else 0.0,
        "u_max": float(trace.u_max),
        "min_clearance": min_clear,
        "collided": bool(np.any(trace.contact)),
        "max_active_constraints": int(np.max(trace.n_active)) if trace.n_samples else 0,
        "constraints_ever_active": int(np.count_nonzero(np.any(ever_active, axis=0))),
        "lyapunov_monotone": lyapunov_monotone(trace.V),
        "u1_sign_changes_after_1_1s": sign_changes(trace.u[trace.t > 1.1, 0], deadband=1e-3 * trace.u_max),
        "steps": int(trace.info.get("steps", trace.n_samples - 1)),
        "sim_time": float(trace.t[-1]),
    }
