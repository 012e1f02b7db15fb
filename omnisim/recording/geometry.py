"""The numbers a recording draws, computed with numpy alone (no Rerun): wheel turns, outlines, active constraints,
trails, tracking errors and the extent of the scene."""

from __future__ import annotations

import math

import numpy as np

from omnisim.core.rotation import quat_mul_xyzw, rotate_xyzw
from omnisim.core.trace import Trace
from omnisim.physics.visual import Part
from omnisim.recording.data import MODES, RecordingData
from omnisim.recording.style import FLOOR_MARGIN, PATH_Z, TRAIL_ROWS


def wheel_angles(t: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Wheel angles φ (T, n) [rad] from wheel rates ω (T, n) [rad/s] held over each sample interval, φ(t_0) = 0."""
    dt = np.diff(np.asarray(t, dtype=float))[:, None]
    out = np.zeros_like(rates, dtype=float)
    np.cumsum(rates[:-1] * dt, axis=0, out=out[1:])
    return out


def wheel_transforms(part: Part, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A wheel part's frame in the chassis frame, turned by φ (T,) [rad] about its hinge: translations [m] and
    (x, y, z, w) quaternions."""
    axis = part.joint_axis if part.joint_axis is not None else np.array([1.0, 0.0, 0.0])
    pivot = part.joint_pos if part.joint_pos is not None else np.zeros(3)
    half = 0.5 * np.asarray(phi, dtype=float)[:, None]
    spin = np.concatenate([np.sin(half) * axis, np.cos(half)], axis=1)
    quat = quat_mul_xyzw(part.quaternion, spin)
    # a turn about the axis through `pivot`: x -> pivot + R_φ (x - pivot), then the part's rest pose
    shift = pivot - rotate_xyzw(spin, np.broadcast_to(pivot, (spin.shape[0], 3)))
    trans = part.translation + rotate_xyzw(np.broadcast_to(part.quaternion, spin.shape), shift)
    return trans, quat


def capsule_base(centers: np.ndarray, quaternions: np.ndarray, half_lengths: np.ndarray) -> np.ndarray:
    """Where a capsule starts (k, 3) [m]: MuJoCo's is centred on its centre, Rerun's runs from its translation
    along its +z axis (the (x, y, z, w) quaternions' z)."""
    half = np.column_stack([np.zeros((half_lengths.shape[0], 2)), half_lengths])
    return centers - rotate_xyzw(quaternions, half)


def outline_loop(outline: np.ndarray, z: float = 0.0) -> np.ndarray:
    """The closed outline polygon (M + 1, 3) at height z [m]."""
    pts = np.vstack([outline, outline[:1]])
    return np.column_stack([pts, np.full(pts.shape[0], z)])


def outlines_at(outline: np.ndarray, q: np.ndarray, z: float) -> np.ndarray:
    """The closed outline at each pose q (k, 3): (k, M + 1, 3) [m]."""
    loop = np.vstack([outline, outline[:1]])
    c, s = np.cos(q[:, 2])[:, None], np.sin(q[:, 2])[:, None]
    x = q[:, :1] + c * loop[:, 0] - s * loop[:, 1]
    y = q[:, 1:2] + s * loop[:, 0] + c * loop[:, 1]
    return np.stack([x, y, np.full_like(x, z)], axis=-1)


def reach(outline: np.ndarray) -> float:
    """The platform's reach [m]: the distance of its farthest outline vertex from the body origin."""
    return float(np.max(np.hypot(outline[:, 0], outline[:, 1])))


def active_segments(trace: Trace, epsilon: float | None, z: float) -> tuple[np.ndarray, np.ndarray]:
    """Nearest-point segments of the active constraints (c^j ≤ ε, both points known), row by row.

    Returns the segments (S, 2, 3) [m] in row order and the number in each row (T,).
    """
    if trace.distance.shape[1] == 0:
        return np.zeros((0, 2, 3)), np.zeros(trace.n_samples, dtype=np.int64)
    within = math.inf if epsilon is None else epsilon
    known = np.isfinite(trace.platform_point).all(axis=2) & np.isfinite(trace.obstacle_point).all(axis=2)
    active = known & (trace.distance <= within)
    rows, cols = np.nonzero(active)
    seg = np.empty((rows.shape[0], 2, 3))
    seg[:, 0, :2] = trace.platform_point[rows, cols]
    seg[:, 1, :2] = trace.obstacle_point[rows, cols]
    seg[:, :, 2] = z
    return seg, active.sum(axis=1)


def trail_rows(q: np.ndarray, rows: int = TRAIL_ROWS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A trail of about ``rows`` rows, the last sample included: at each, the path so far.

    Returns the sample indices of the rows (R,), the points of the rows' strips one after the other (P, 3) [m], and
    each strip's number of points (R,): strip j runs through the samples idx[0] .. idx[j] (the first one, a single
    point, is that point twice).
    """
    n = q.shape[0]
    stride = max(1, round(n / rows))
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    pts = np.column_stack([q[idx, :2], np.full(idx.shape[0], PATH_Z)])
    lengths = np.arange(1, idx.shape[0] + 1)
    lengths[0] = 2
    starts = np.cumsum(lengths) - lengths
    within = np.arange(int(lengths.sum())) - np.repeat(starts, lengths)
    within[1] = 0
    return idx, pts[within], lengths


def snapshot_stride(t: np.ndarray, period: float) -> int:
    """Every how many samples of times ``t`` [s] (evenly spaced) one falls about each ``period`` [s]; at least 1."""
    return max(1, round(period / float(np.median(np.diff(t))))) if t.shape[0] > 1 else 1


def tracking_errors(physics: Trace, twin: Trace) -> np.ndarray:
    """Physics against the twin at the same instants: position error [m] and |heading error| [rad] (T_phys, 2)."""
    n = min(physics.n_samples, twin.n_samples)
    dp = physics.q[:n, :2] - twin.q[:n, :2]
    return np.column_stack([np.hypot(dp[:, 0], dp[:, 1]), np.abs(physics.q[:n, 2] - twin.q[:n, 2])])


def scene_bounds(data: RecordingData) -> tuple[np.ndarray, np.ndarray]:
    """The (x, y) box around everything drawn [m]: lower and upper corners (2,), margin included."""
    r = reach(data.outline)
    pts = [data.start[None, :2] - r, data.start[None, :2] + r, data.goal[None, :2] - r]
    pts.append(data.goal[None, :2] + r)
    eps = data.epsilon or 0.0
    if data.obstacles.size:
        radius = data.obstacles[:, 2:3] + eps
        pts += [data.obstacles[:, :2] - radius, data.obstacles[:, :2] + radius]
        if data.motion_centers is not None:  # where the moving ones go
            swept = data.motion_centers[np.isfinite(data.motion_centers).all(axis=2).all(axis=1)]
            pts += [(swept - radius[None]).reshape(-1, 2), (swept + radius[None]).reshape(-1, 2)]
    for vehicle in data.vehicles or (data,):  # several vehicles: every one's start, goal and paths
        rv = reach(vehicle.outline)
        pts += [vehicle.start[None, :2] - rv, vehicle.start[None, :2] + rv]
        pts += [vehicle.goal[None, :2] - rv, vehicle.goal[None, :2] + rv]
        for mode in MODES:
            tr = vehicle.trace(mode)
            if tr is not None:
                q = tr.q[np.isfinite(tr.q).all(axis=1), :2]
                pts += [q - rv, q + rv]
    allp = np.vstack(pts)
    return allp.min(axis=0) - FLOOR_MARGIN, allp.max(axis=0) + FLOOR_MARGIN
