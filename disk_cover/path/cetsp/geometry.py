"""Plane geometry of the solver: polylines, point-to-segment distances, disk points.

The solver's own helpers; the independent check (:mod:`disk_cover.verify_trajectory`) has
its own and shares none of these.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "polyline",
    "legs_length",
    "route_length",
    "segment_distance",
    "pair_distance",
    "closest_on_segment",
    "project_disk",
]

FloatArray = NDArray[np.float64]


def polyline(origin: FloatArray, points: FloatArray, closed: bool) -> FloatArray:
    """The vertices origin -> points (-> origin) as an (m + 1 [+ 1], 2) array."""
    parts = [origin[None, :], points]
    if closed:
        parts.append(origin[None, :])
    return np.vstack(parts)


def legs_length(vertices: FloatArray) -> float:
    """The length of the polyline through ``vertices``."""
    if vertices.shape[0] < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(vertices, axis=0), axis=1).sum())


def route_length(origin: FloatArray, points: FloatArray, closed: bool) -> float:
    """The length of origin -> points (-> origin)."""
    return legs_length(polyline(origin, points, closed))


def closest_on_segment(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """Row-wise: the point of segment a[k]b[k] nearest c[k] (all (k, 2))."""
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    t = np.einsum("ij,ij->i", c - a, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)
    return a + t[:, None] * ab


def segment_distance(centres: FloatArray, starts: FloatArray, ends: FloatArray) -> FloatArray:
    """(k, l) distances of k points to l segments (starts[j], ends[j])."""
    ab = ends - starts  # (l, 2)
    den = np.einsum("ij,ij->i", ab, ab)
    rel = centres[:, None, :] - starts[None, :, :]  # (k, l, 2)
    t = np.einsum("klj,lj->kl", rel, ab) / np.where(den > 0, den, 1.0)[None, :]
    t = np.clip(np.where(den[None, :] > 0, t, 0.0), 0.0, 1.0)
    diff = rel - t[:, :, None] * ab[None, :, :]
    return np.sqrt(np.einsum("klj,klj->kl", diff, diff))


def pair_distance(c: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise: the distance of c[k] to the segment a[k]b[k] (the arithmetic of
    :func:`segment_distance`, one pair per row)."""
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    rel = c - a
    t = np.einsum("ij,ij->i", rel, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)
    diff = rel - t[:, None] * ab
    return np.sqrt(np.einsum("ij,ij->i", diff, diff))


def project_disk(p: FloatArray, c: FloatArray, r: FloatArray) -> FloatArray:
    """Row-wise: the point of disk (c[k], r[k]) nearest p[k]."""
    d = p - c
    n = np.linalg.norm(d, axis=1)
    scale = np.where(n > r, r / np.where(n > 0, n, 1.0), 1.0)
    return c + d * scale[:, None]
