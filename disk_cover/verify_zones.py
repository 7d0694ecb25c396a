"""An independent check of no-fly zones: stops inside a zone, legs that cross one.

It shares no code with the planners (which use shapely, :mod:`disk_cover.geo.zones`): plain
numpy, on the rings of ``Instance.no_fly``. Its own kernel, on purpose.

A point p is *inside* a zone when the even-odd rule over the zone's rings puts it in the
zone and its distance to every ring edge is more than ``tol`` (default
:data:`~disk_cover.instance.validate.ZONE_TOL`, 1e-6 m): a zone's boundary is allowed.

A leg a -> b *crosses* a zone when some point of it lies inside the zone. The leg is cut at
every parameter where it meets a ring edge (proper crossings, touching points and the ends
of a collinear overlap); between two consecutive cuts the leg is either wholly inside or
wholly outside the zone's interior, so testing the midpoint of each piece (and the ends)
decides it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.instance.model import Instance
from disk_cover.instance.validate import ZONE_TOL

__all__ = ["LegCheck", "check_legs", "points_in_zones"]


def _edges(zone: tuple[NDArray[np.float64], ...]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    a = np.vstack([ring[:-1] for ring in zone])
    b = np.vstack([ring[1:] for ring in zone])
    return a, b


def _inside_one(points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64], tol: float) -> NDArray[np.bool_]:
    """(k,) even-odd inside and farther than tol from every edge (a_e, b_e)."""
    px, py = points[:, 0:1], points[:, 1:2]
    ax, ay, bx, by = a[None, :, 0], a[None, :, 1], b[None, :, 0], b[None, :, 1]
    # even-odd: edges straddling the horizontal line through p, crossing it right of p
    straddle = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = ax + (py - ay) * (bx - ax) / (by - ay)
    odd = (np.count_nonzero(straddle & (x_cross > px), axis=1) % 2) == 1
    # distance to the edges
    dx, dy = bx - ax, by - ay
    len2 = dx * dx + dy * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.where(len2 > 0, ((px - ax) * dx + (py - ay) * dy) / len2, 0.0), 0.0, 1.0)
    dist = np.hypot(ax + t * dx - px, ay + t * dy - py).min(axis=1)
    return odd & (dist > tol)


def points_in_zones(instance: Instance, points: ArrayLike, *, tol: float = ZONE_TOL) -> NDArray[np.int64]:
    """(k,) for each point the index of the zone it lies inside, -1 when it is in none."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    out = np.full(pts.shape[0], -1, dtype=np.int64)
    for k, zone in enumerate(instance.no_fly):
        if pts.shape[0] == 0:
            break
        a, b = _edges(zone)
        for s in range(0, pts.shape[0], 4096):
            block = slice(s, s + 4096)
            hit = _inside_one(pts[block], a, b, tol) & (out[block] < 0)
            out[block][hit] = k
    return out


def _leg_cuts(p: NDArray[np.float64], q: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Parameters in [0, 1] where the leg p -> q meets the edges (a_e, b_e), with 0 and 1."""
    d = q - p
    e = b - a
    denom = d[0] * e[:, 1] - d[1] * e[:, 0]
    w = a - p
    cuts = [np.array([0.0, 1.0])]
    par = np.abs(denom) > 1e-12 * (np.hypot(*d) * np.hypot(e[:, 0], e[:, 1]) + 1e-300)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / denom
        u = (w[:, 0] * d[1] - w[:, 1] * d[0]) / denom
    hit = par & (t >= 0) & (t <= 1) & (u >= -1e-12) & (u <= 1 + 1e-12)
    cuts.append(t[hit])
    # collinear (or parallel) edges: the projections of their ends onto the leg
    len2 = float(d @ d)
    if len2 > 0:
        for ends in (a[~par], b[~par]):
            cuts.append(np.clip(((ends - p) @ d) / len2, 0.0, 1.0))
    return np.unique(np.concatenate(cuts))


@dataclass(frozen=True)
class LegCheck:
    """Which legs of a polyline cross a no-fly zone.

    crossing: (k,) indices of the legs (vertex j -> j + 1) that cross a zone.
    zone: (k,) the zone each crosses (the first found).
    vertices_inside: (v,) indices of polyline vertices inside a zone.
    """

    crossing: NDArray[np.int64]
    zone: NDArray[np.int64]
    vertices_inside: NDArray[np.int64]

    @property
    def clear(self) -> bool:
        """True when no leg crosses a zone and no vertex lies inside one."""
        return self.crossing.size == 0 and self.vertices_inside.size == 0


def check_legs(instance: Instance, polyline: ArrayLike, *, tol: float = ZONE_TOL) -> LegCheck:
    """Check every leg of the flown polyline (vertices in flying order) against the zones.

    Loops over the legs and the zones (tens to hundreds), each step vectorised over the
    zone's edges."""
    verts = np.asarray(polyline, dtype=np.float64).reshape(-1, 2)
    inside = np.flatnonzero(points_in_zones(instance, verts, tol=tol) >= 0).astype(np.int64)
    legs: list[int] = []
    zones: list[int] = []
    edges = [_edges(zone) for zone in instance.no_fly]
    for j in range(verts.shape[0] - 1):
        p, q = verts[j], verts[j + 1]
        for k, (a, b) in enumerate(edges):
            lo, hi = np.minimum(a, b).min(axis=0), np.maximum(a, b).max(axis=0)
            if (np.maximum(p, q) < lo).any() or (np.minimum(p, q) > hi).any():
                continue  # the leg's box misses the zone's box
            cuts = _leg_cuts(p, q, a, b)
            mids = (cuts[:-1] + cuts[1:]) / 2.0
            probe = p + mids[:, None] * (q - p)
            if _inside_one(probe, a, b, tol).any():
                legs.append(j)
                zones.append(k)
                break
    return LegCheck(np.asarray(legs, dtype=np.int64), np.asarray(zones, dtype=np.int64), inside)
