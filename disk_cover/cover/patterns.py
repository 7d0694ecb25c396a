"""Covering patterns of the plane clipped to the users: starts for the plane searches.

Disks of radius R centred on a triangular lattice of spacing sqrt(3) R cover the whole plane
(Kershner 1939, Amer. J. Math.: the thinnest covering of the plane by equal disks), so the
lattice points within R of some user serve every user. :func:`hex_cover` tries several
offsets and rotations of the lattice and keeps the one with fewest such points. For a square
the best-known equal-circle coverings do better (Nurmela and Ostergard 2000: 13 disks of
radius about 0.194 x side cover a square, so 13 stops of R = 400 m serve any users of a 2 km
square); the plane searches of :mod:`disk_cover.cover.search` find such arrangements from
these starts.

:func:`column_layouts` are starts for a given number of stops k: k points in c columns of the
users' bounding box (c = 2 .. k - 1), the column counts differing by at most one, each column's
points spread evenly over the box's height (and the same turned by 90 degrees). Good coverings
of a square by few equal circles look like this (Nurmela and Ostergard 2000 draw them); the
11-stop optimum of a 10 296-user instance of bench.milp_scaling (seed 4, d2d) lies within 80 m
of the 4-3-4 layout, and ``squeeze`` reaches it from there where it fails from the
round covers of row generation (docs/notes/2026-12-15-d2d-rounds.md).
"""

from __future__ import annotations

import math
import time
from itertools import combinations, islice

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from disk_cover.limits import MAX_START_POINTS

__all__ = ["MAX_ORDERS", "column_layouts", "hex_cover", "hex_lattice", "lattice_points", "start_cover"]

MAX_ORDERS = 64
"""Orders of the column counts per number of columns at most (there are C(c, k mod c); for
k = 11 at most 56, so all; without a cap k = 12 took 8 s and k = 14 minutes)."""


def hex_lattice(
    lo: NDArray[np.float64], hi: NDArray[np.float64], radius: float, offset: tuple[float, float], angle: float
) -> NDArray[np.float64]:
    """The points of the triangular lattice of spacing sqrt(3) ``radius`` (shifted by
    ``offset`` x the lattice's cell, turned by ``angle`` about the box centre) whose disks
    of ``radius`` meet the box [lo, hi]."""
    a = math.sqrt(3.0) * radius
    h = 1.5 * radius
    centre = (lo + hi) / 2.0
    nx, ny = _lattice_size(lo, hi, radius)
    ii, jj = np.meshgrid(np.arange(-nx, nx + 1), np.arange(-ny, ny + 1))
    x = (ii + 0.5 * (jj % 2) + offset[0]) * a
    y = (jj + offset[1]) * h
    c, s = math.cos(angle), math.sin(angle)
    pts = np.column_stack([c * x.ravel() - s * y.ravel(), s * x.ravel() + c * y.ravel()]) + centre
    near = np.all((pts >= lo - radius) & (pts <= hi + radius), axis=1)
    return pts[near]


def _lattice_size(lo: NDArray[np.float64], hi: NDArray[np.float64], radius: float) -> tuple[int, int]:
    """(nx, ny): :func:`hex_lattice` builds (2 nx + 1)(2 ny + 1) points before clipping."""
    half = float(np.hypot(*(hi - lo))) / 2.0 + 2.0 * radius
    return int(half / (math.sqrt(3.0) * radius)) + 2, int(half / (1.5 * radius)) + 2


def lattice_points(lo: NDArray[np.float64], hi: NDArray[np.float64], radius: float) -> int:
    """How many points :func:`hex_lattice` builds for the box [lo, hi] before clipping."""
    nx, ny = _lattice_size(lo, hi, radius)
    return (2 * nx + 1) * (2 * ny + 1)


def hex_cover(
    users: NDArray[np.float64], radius: float, *, offsets: int = 4, angles: int = 6,
    deadline: float | None = None,
) -> NDArray[np.float64] | None:
    """Of ``offsets`` x ``offsets`` shifts and ``angles`` rotations (over 60 degrees) of the
    covering lattice, the lattice points within ``radius`` of some user for the arrangement
    with fewest of them (ties: the first tried). Every user is within ``radius`` of one.

    None when one lattice over the users' box would hold more than
    :data:`~disk_cover.limits.MAX_START_POINTS` points (R tiny against the box: 1 600 users
    of a 2 km square at R = 0.1 m asked for 8 GB, at R = 0.01 m for 229 GiB); the caller
    starts from another cover. Past ``deadline`` (``time.perf_counter()`` seconds) no
    further arrangement is tried after the first."""
    lo, hi = users.min(axis=0), users.max(axis=0)
    if lattice_points(lo, hi, radius) > MAX_START_POINTS:
        return None
    tree = cKDTree(users)
    best: NDArray[np.float64] | None = None
    for t in range(angles):
        angle = t * (math.pi / 3.0) / angles
        for u in range(offsets):
            for v in range(offsets):
                if best is not None and deadline is not None and time.perf_counter() >= deadline:
                    return best
                pts = hex_lattice(lo, hi, radius, (u / offsets, v / offsets), angle)
                dist, _ = tree.query(pts, k=1, distance_upper_bound=radius)
                kept = pts[np.isfinite(dist)]
                if best is None or kept.shape[0] < best.shape[0]:
                    best = kept
    assert best is not None
    return best


def start_cover(
    users: NDArray[np.float64], radius: float, *, deadline: float | None = None
) -> tuple[NDArray[np.float64], str]:
    """A starting cover and its name: :func:`hex_cover`, or, when its lattice is over the
    cap, the distinct users themselves ("users": a stop on every user serves everyone, and
    at such radii the optimum is near that anyway)."""
    hexa = hex_cover(users, radius, deadline=deadline)
    if hexa is not None:
        return hexa, "hex"
    return np.unique(np.asarray(users, dtype=np.float64), axis=0), "users"


def _count_orders(k: int, c: int) -> list[tuple[int, ...]]:
    """The distinct orders of c column counts summing to k and differing by at most one,
    sorted (lexicographic); when there are more than ``MAX_ORDERS``, the sorted first
    ``MAX_ORDERS`` of those whose larger columns' positions come first in
    ``itertools.combinations`` order."""
    q, big = divmod(k, c)
    picks = islice(combinations(range(c), big), MAX_ORDERS)
    return sorted(tuple(q + 1 if j in chosen else q for j in range(c)) for chosen in picks)


def column_layouts(users: NDArray[np.float64], k: int) -> list[NDArray[np.float64]]:
    """Layouts of ``k`` points in c columns (2 <= c <= k - 1) of the users' bounding box
    whose column counts differ by at most one (each order of the counts once, at most
    ``MAX_ORDERS`` orders per c), column j at the box's x = lo + (j + 1/2) / c x width and
    its m points at y = lo + (i + 1/2) / m x height; then the same layouts with x and y
    swapped. Ordered by c, then by the counts (lexicographic), the unswapped first: a fixed
    order for a deterministic search."""
    lo, hi = users.min(axis=0), users.max(axis=0)
    span = hi - lo
    out: list[NDArray[np.float64]] = []
    for swap in (False, True):
        for c in range(2, k):
            for counts in _count_orders(k, c):
                u = np.concatenate([np.full(m, (j + 0.5) / c) for j, m in enumerate(counts)])
                v = np.concatenate([(np.arange(m) + 0.5) / m for m in counts])
                a, b = (v, u) if swap else (u, v)
                out.append(lo + np.column_stack([a, b]) * span)
    return out
