"""Several vehicles on one floor: how each sees the others, and how far apart their outlines are.

Each vehicle's controller sees every other vehicle as a moving circular obstacle: the disc about the other's chassis
origin that holds its whole outline (:func:`outline_radius`), where it is at that control instant, with its velocity
(:func:`vehicle_discs`). Law (11)'s constraints are side-circle distances (the paper's c^j), so the disc is what the
law can avoid; it is conservative by the disc's gap to the outline (for the paper's triangle, up to r/2 at the middle
of a side). :func:`fleet_constraints` appends those discs' constraints to the obstacles' in the order
j = k·S + i of every field: obstacles first, then the other vehicles in their order.

What the metrics measure is exact: :func:`outline_distance` is the signed distance between two vehicles' outline
polygons at each sample (> 0 the gap, < 0 the deepest vertex of one inside the other), the oracle of
``min_vehicle_clearance``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from omnisim.core.obstacles import Circle, CircleField, Constraints, outline_world
from omnisim.core.vehicle import VehicleGeometry


def outline_radius(geometry: VehicleGeometry) -> float:
    """The radius [m] of the smallest disc about the chassis origin that holds the outline polygon."""
    o = np.asarray(geometry.outline, dtype=float)
    return float(np.max(np.hypot(o[:, 0], o[:, 1])))


def vehicle_discs(
    poses: Sequence[np.ndarray], rates: Sequence[np.ndarray], radii: Sequence[float], me: int
) -> tuple[Circle, ...]:
    """Every vehicle but ``me`` as a circle: centre its chassis position [m], its outline radius [m], velocity its
    pose rate's (ẋ, ẏ) [m/s]."""
    return tuple(
        Circle((float(q[0]), float(q[1])), float(r), (float(v[0]), float(v[1])))
        for i, (q, v, r) in enumerate(zip(poses, rates, radii, strict=True))
        if i != me
    )


def fleet_constraints(
    geometry: VehicleGeometry,
    q: np.ndarray,
    obstacles: Constraints | None,
    discs: Sequence[Circle],
    reach: float = math.inf,
    radius: float | None = None,
) -> Constraints | None:
    """The obstacles' constraints at pose q followed by those of the other vehicles' discs (exact distances,
    ``+inf`` beyond ``reach`` [m], as the obstacles' of a field of that reach). ``radius``: the outline's
    :func:`outline_radius` [m], when the caller holds it (a loop calls this at every control instant)."""
    if not discs:
        return obstacles
    mine = outline_radius(geometry) if radius is None else radius
    far = all(math.hypot(c.center[0] - q[0], c.center[1] - q[1]) - c.radius - mine > reach for c in discs)
    if far:  # every disc beyond reach of every side: the constraints a field of that reach reports, at no cost
        n = geometry.n_sides * len(discs)
        own = Constraints(np.full(n, math.inf), np.zeros((n, 3)), np.full((n, 2), math.nan), np.full((n, 2), math.nan))
    else:
        own = CircleField(geometry, discs, reach=reach).evaluate(q)
    if obstacles is None or not obstacles.n:
        return own
    return Constraints(
        np.concatenate([obstacles.distance, own.distance]),
        np.concatenate([obstacles.gradient, own.gradient]),
        np.concatenate([obstacles.platform_point, own.platform_point]),
        np.concatenate([obstacles.obstacle_point, own.obstacle_point]),
    )


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points p (T, P, 2) to segments a→b (T, E, 2): (T, P, E) [m]."""
    ab = (b - a)[:, None, :, :]
    ap = p[:, :, None, :] - a[:, None, :, :]
    t = np.clip(np.sum(ap * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-300), 0.0, 1.0)
    return np.hypot(*np.moveaxis(ap - t[..., None] * ab, -1, 0))


def _inside(p: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Whether points p (T, P, 2) lie inside the polygons poly (T, E, 2) (even-odd rule): (T, P)."""
    a = poly[:, None, :, :]
    b = np.roll(poly, -1, axis=1)[:, None, :, :]
    px, py = p[..., 0][..., None], p[..., 1][..., None]
    straddle = (a[..., 1] > py) != (b[..., 1] > py)
    dy = np.where(straddle, b[..., 1] - a[..., 1], 1.0)
    x_cross = a[..., 0] + (py - a[..., 1]) * (b[..., 0] - a[..., 0]) / dy
    return (np.sum(straddle & (px < x_cross), axis=-1) % 2) == 1


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def _edges_cross(pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """Whether some edge of polygon pa (T, S, 2) properly crosses some edge of pb (T, R, 2): (T,)."""
    a1, a2 = pa[:, :, None, :], np.roll(pa, -1, axis=1)[:, :, None, :]
    b1, b2 = pb[:, None, :, :], np.roll(pb, -1, axis=1)[:, None, :, :]
    d1, d2 = _cross(b1, b2, a1), _cross(b1, b2, a2)
    d3, d4 = _cross(a1, a2, b1), _cross(a1, a2, b2)
    return np.any((d1 * d2 < 0) & (d3 * d4 < 0), axis=(1, 2))


def outline_distance(
    outline_a: np.ndarray, qa: np.ndarray, outline_b: np.ndarray, qb: np.ndarray, chunk: int = 2048
) -> np.ndarray:
    """The signed distance [m] between two vehicles' outlines at poses qa, qb (T, 3) each: (T,).

    Apart: the smallest distance between the polygons (a vertex of one to a side of the other). Overlapping: minus
    the largest depth of a vertex of one inside the other (its distance to the other's sides); two outlines whose
    sides cross with no vertex inside give minus 0 (−1e-12), so that a contact is never a non-negative distance.
    A pose that is not finite gives NaN.
    """
    qa, qb = np.atleast_2d(np.asarray(qa, dtype=float)), np.atleast_2d(np.asarray(qb, dtype=float))
    oa, ob = np.asarray(outline_a, dtype=float), np.asarray(outline_b, dtype=float)
    out = np.empty(qa.shape[0])
    for i in range(0, qa.shape[0], chunk):
        rows = slice(i, i + chunk)
        pa, pb = outline_world(oa, qa[rows]), outline_world(ob, qb[rows])
        na, nb = np.roll(pa, -1, axis=1), np.roll(pb, -1, axis=1)
        da = _point_segment(pa, pb, nb)  # vertices of a to sides of b (T, S, R)
        db = _point_segment(pb, pa, na)
        apart = np.minimum(da.min(axis=(1, 2)), db.min(axis=(1, 2)))
        ina, inb = _inside(pa, pb), _inside(pb, pa)
        depth = np.maximum(
            np.max(np.where(ina, da.min(axis=2), 0.0), axis=1), np.max(np.where(inb, db.min(axis=2), 0.0), axis=1)
        )
        overlap = ina.any(axis=1) | inb.any(axis=1) | _edges_cross(pa, pb)
        out[rows] = np.where(overlap, -np.maximum(depth, 1e-12), apart)
    finite = np.isfinite(qa).all(axis=1) & np.isfinite(qb).all(axis=1)
    out[~finite] = math.nan
    return out
