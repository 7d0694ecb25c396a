"""The toolkit's one geometry kernel: distances to segments and polylines, the nearest
point of a segment or a disk, where a polyline meets disks, path lengths, nearest order.

Every part of the toolkit imports its segment, polyline and disk geometry from here (the
cover heuristics, the refinement, the CETSP search, the branch-and-bound, the hover stops,
the energy front). Only the independent checkers keep their own arithmetic, on purpose, so
that a bug here cannot hide in the check: :mod:`disk_cover.verify`,
:mod:`disk_cover.verify_trajectory` and the bound checkers of :mod:`disk_cover.path`
(``length_bounds._serves_all``, :mod:`disk_cover.path.length_check`),
:mod:`disk_cover.verify_zones`. ``tests/test_kernel.py`` fails when another module computes
a point-to-segment distance.

Conventions: points are (n, 2) float arrays in metres (a single point may be given as (2,));
an *order* is an int array of indices into the stops, the visiting order after the origin;
a distance *matrix* has node 0 as the start (the origin) and nodes 1..N-1 the stops, so
that order index k names node k + 1; a *polyline* is a (k, 2) array of its vertices.
"Row-wise" functions take arrays of equal length and pair row k with row k.

The nearest point of segment AB to P is A + t (B - A) with
    t = clip(<P - A, B - A> / ||B - A||^2, 0, 1)   (t = 0 when A = B),
and the one formula below (:func:`_parameter`) gives t to every function here, so the
matrix and the row-wise distances agree to the last bit. The distance is |P - (A + t (B - A))|
(K-means' arithmetic, on which the paper's figures depend: its nearest-segment ties at a
shared vertex are broken by this rounding); the CETSP search had |(P - A) - t (B - A)|,
which differs in the last bit and moved 10 of the 28 hover searches on data/ by -0.127 to
+0.048 % (docs/kernel.md).

Everything here is vectorised with numpy. ``shapely`` (GEOS) was considered for the
point-to-segment distances and not used: every caller needs the (points x segments) matrix
or the parameter t of the nearest point, which numpy gives in one broadcast, while shapely
would build one geometry object per segment on each call (step 4 of K-means calls it once
per added stop point) and rounds the distance differently, which moves ties in K-means'
nearest-segment choice and so the paper's figures.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from disk_cover.verify import as_stops

__all__ = [
    "segment_distances", "paired_segment_distances", "closest_points", "pair_distances", "project_disks",
    "polyline", "polyline_length", "route_length", "leg_intervals", "point_at", "turning_points",
    "step_inside", "polyline_distance", "path_length", "nearest_segments", "order_cost", "nearest_order", "nearest_order_matrix",
]  # fmt: skip

_CHUNK = 2_000_000
"""Most (point, segment) pairs held in memory at once by :func:`nearest_segments`."""


def _parameter(dot: NDArray[np.float64], ab2: NDArray[np.float64]) -> NDArray[np.float64]:
    """t = clip(dot / ab2, 0, 1), and 0 where ab2 = 0 (a segment of zero length)."""
    t = np.divide(dot, ab2, out=np.zeros(np.broadcast(dot, ab2).shape), where=ab2 > 0)
    return np.clip(t, 0.0, 1.0, out=t)


def segment_distances(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Distance from every point to every closed segment AB, and the parameter t in [0, 1]
    of the nearest point A + t (B - A) of each segment.

    points (p, 2), a and b (s, 2) the segments' ends; returns two (p, s) arrays. A segment
    of zero length (A = B) has t = 0. O(p s) time and memory. Computed per coordinate (the
    same operations, in the same order, as ``einsum`` and ``linalg.norm`` over the last
    axis, at a fraction of their overhead on small arrays).
    """
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]  # (s,)
    ab2 = abx * abx + aby * aby
    apx = points[:, 0:1] - a[None, :, 0]  # (p, s)
    apy = points[:, 1:2] - a[None, :, 1]
    t = _parameter(apx * abx + apy * aby, ab2)
    dx = points[:, 0:1] - (a[None, :, 0] + t * abx)
    dy = points[:, 1:2] - (a[None, :, 1] + t * aby)
    return np.sqrt(dx * dx + dy * dy), t


def closest_points(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Row-wise: the point q[k] of segment a[k]b[k] nearest points[k], and its parameter
    t[k] in [0, 1] (all (k, 2); t (k,)); the arithmetic of :func:`segment_distances`."""
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    t = _parameter((points[:, 0] - a[:, 0]) * abx + (points[:, 1] - a[:, 1]) * aby,
                   abx * abx + aby * aby)  # fmt: skip
    return np.stack([a[:, 0] + t * abx, a[:, 1] + t * aby], axis=1), t


def pair_distances(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Row-wise: the distance of points[k] to the segment a[k]b[k] ((k,); the value
    :func:`segment_distances` gives for that pair)."""
    return paired_segment_distances(points, a, b)[0]


def project_disks(
    points: NDArray[np.float64], centres: NDArray[np.float64], radii: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Row-wise: the point of disk (centres[k], radii[k]) nearest points[k] (itself when
    inside; the radial projection onto the circle otherwise)."""
    d = points - centres
    n = np.linalg.norm(d, axis=1)
    scale = np.where(n > radii, radii / np.where(n > 0, n, 1.0), 1.0)
    return centres + d * scale[:, None]


def polyline(origin: NDArray[np.float64], points: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    """The vertices origin -> points (-> origin when ``closed``): (m + 1 [+ 1], 2)."""
    o = origin.reshape(1, 2)
    return np.vstack([o, points, o] if closed else [o, points])


def polyline_length(vertices: NDArray[np.float64]) -> float:
    """The length of the polyline through ``vertices`` (0 for fewer than two)."""
    if vertices.shape[0] < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(vertices, axis=0), axis=1).sum())


def route_length(origin: NDArray[np.float64], points: NDArray[np.float64], closed: bool) -> float:
    """The length of origin -> points (-> origin when ``closed``); trusted arrays (the
    checked public form is :func:`path_length`)."""
    return polyline_length(polyline(origin, points, closed))


def leg_intervals(
    centres: NDArray[np.float64], radii: NDArray[np.float64], vertices: NDArray[np.float64],
    *, block: int = 2048,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """(lo, hi, disk): the arc-length intervals [lo, hi] where the polyline ``vertices``
    lies in each disk (centres (n, 2), radii (n,)), one per (disk, leg) that meet.

    With s the arc length, leg j from a_j with unit direction e_j and length L_j is inside
    disk n for u in [0, L_j] with ||a_j + u e_j - w_n|| <= r_n, i.e.
        u = <e_j, w_n - a_j> +- sqrt(<e_j, w_n - a_j>^2 - ||w_n - a_j||^2 + r_n^2),
    clipped to the leg. Disks are taken ``block`` at a time (memory O(block x legs))."""
    a, b = vertices[:-1], vertices[1:]
    lens = np.linalg.norm(b - a, axis=1)
    e = (b - a) / np.where(lens > 0, lens, 1.0)[:, None]
    start = np.concatenate([[0.0], np.cumsum(lens)[:-1]])
    lo_all, hi_all, d_all = [], [], []
    for s in range(0, centres.shape[0], block):
        w = centres[s : s + block]
        r = radii[s : s + block, None]
        rel = w[:, None, :] - a[None, :, :]
        proj = np.einsum("klj,lj->kl", rel, e)
        disc = proj**2 - np.einsum("klj,klj->kl", rel, rel) + r**2
        root = np.sqrt(np.maximum(disc, 0.0))
        lo = np.maximum(proj - root, 0.0)
        hi = np.minimum(proj + root, lens[None, :])
        k, j = np.nonzero((disc >= 0) & (lo <= hi))
        lo_all.append(start[j] + lo[k, j])
        hi_all.append(start[j] + hi[k, j])
        d_all.append((s + k).astype(np.int64))
    return np.concatenate(lo_all), np.concatenate(hi_all), np.concatenate(d_all)


def point_at(vertices: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
    """The points at arc lengths ``s`` ((k,), clipped to the polyline) along ``vertices``."""
    lens = np.linalg.norm(np.diff(vertices, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(lens)])
    j = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, lens.size - 1)
    u = np.where(lens[j] > 0, (s - cum[j]) / np.where(lens[j] > 0, lens[j], 1.0), 0.0)
    return vertices[j] + np.clip(u, 0.0, 1.0)[:, None] * (vertices[j + 1] - vertices[j])


def paired_segment_distances(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`segment_distances` of point i to segment i only: points, a and b (p, 2);
    returns two (p,) arrays, each entry computed by the same operations as the (i, i) entry
    of the matrix (so equal to it bit for bit). O(p)."""
    q, t = closest_points(points, a, b)
    dx, dy = points[:, 0] - q[:, 0], points[:, 1] - q[:, 1]
    return np.asarray(np.sqrt(dx * dx + dy * dy)), t


def nearest_segments(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """(p,) distance of each point to its nearest closed segment AB ((s, 2) ends, s >= 1),
    and that segment's index (ties to the first). Memory is bounded by working in chunks of
    points (at most ``_CHUNK`` point-segment pairs at once)."""
    dist = np.empty(points.shape[0])
    seg = np.empty(points.shape[0], dtype=np.int64)
    step = max(1, _CHUNK // a.shape[0])
    for i in range(0, points.shape[0], step):
        d, _ = segment_distances(points[i : i + step], a, b)
        seg[i : i + step] = np.argmin(d, axis=1)
        dist[i : i + step] = d[np.arange(d.shape[0]), seg[i : i + step]]
    return dist, seg


def turning_points(
    origin: NDArray[np.float64], pts: NDArray[np.float64], closed: bool
) -> NDArray[np.float64]:
    """``pts`` without the points that lie on the segment from the last kept vertex to the
    next point (so the polyline origin -> pts (-> origin), as a set of points, is unchanged:
    its turning points). Walked in order: two coincident points must not both be dropped
    as lying "between" each other. A Python loop over the points (hundreds), not users."""
    m = pts.shape[0]
    if m == 0:
        return pts
    scale = 1e-12 * max(1.0, float(np.abs(pts).max()), float(np.abs(origin).max()))
    ends = np.vstack([pts[1:], origin[None, :]]) if closed else pts[1:]
    keep = np.ones(m, dtype=bool)
    last = origin
    for k in range(ends.shape[0]):
        p, b = pts[k], ends[k]
        detour = np.linalg.norm(p - last) + np.linalg.norm(b - p) - np.linalg.norm(b - last)
        if detour <= scale:
            keep[k] = False
        else:
            last = p
    return pts[keep]


def polyline_distance(points: NDArray[np.float64], path: NDArray[np.float64]) -> NDArray[np.float64]:
    """(p,) distance from each point to the polyline through ``path`` ((k, 2), k >= 1
    vertices; one vertex is a point): the least of :func:`segment_distances`, in chunks of
    at most ``_CHUNK`` point-segment pairs."""
    if path.shape[0] == 1:
        return np.asarray(np.linalg.norm(points - path[0], axis=1))
    a, b = path[:-1], path[1:]
    step = max(1, _CHUNK // a.shape[0])
    if points.shape[0] <= step:
        return segment_distances(points, a, b)[0].min(axis=1)
    return np.concatenate([segment_distances(points[i : i + step], a, b)[0].min(axis=1)
                           for i in range(0, points.shape[0], step)])  # fmt: skip


def path_length(
    origin: ArrayLike, stops: ArrayLike, order: ArrayLike | None = None, *, closed: bool = False
) -> float:
    """Length of the polyline origin -> stops[order[0]] -> ... (-> origin when ``closed``).

    origin (2,), stops (m, 2), order a permutation of 0..m-1 (default the given order).
    """
    o = np.asarray(origin, dtype=np.float64).reshape(1, 2)
    s = as_stops(stops)
    if order is not None:
        s = s[np.asarray(order, dtype=np.int64)]
    pts = np.vstack([o, s, o]) if closed else np.vstack([o, s])
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


def order_cost(dist: NDArray[np.float64], order: NDArray[np.int64], *, closed: bool) -> float:
    """Cost in the matrix ``dist`` ((N, N), node 0 the start) of the walk 0 -> order[0] + 1
    -> ... (-> 0 when ``closed``); ``order`` holds indices 0..N-2 of nodes 1..N-1."""
    nodes = np.concatenate([[0], order + 1, [0]] if closed else [[0], order + 1])
    return float(dist[nodes[:-1], nodes[1:]].sum())


def _greedy_walk(m: int, distances_from: Callable[[int], NDArray[np.float64]]) -> NDArray[np.int64]:
    """The nearest-neighbour rule over m items: ``distances_from(j)`` gives the (m,)
    distances from item j (j = -1 for the start); always go to the nearest unvisited item,
    ties to the lower index. O(m^2) time, O(m) memory."""
    order = np.empty(m, dtype=np.int64)
    free = np.ones(m, dtype=bool)
    here = -1
    for k in range(m):
        d = np.where(free, distances_from(here), np.inf)
        here = int(np.argmin(d))
        order[k] = here
        free[here] = False
    return order


def nearest_order(origin: ArrayLike, stops: ArrayLike) -> NDArray[np.int64]:
    """The paper's minimum path selection strategy: from ``origin`` ((2,)) always fly to the
    nearest unvisited stop of ``stops`` ((m, 2)), ties to the lower index. Returns the
    (m,) visiting order.

    Distances are ``np.linalg.norm(stops - here, axis=1)``, exactly as the plain O(m^2) walk
    computes them (the tests keep that walk and compare): a KD-tree over the unvisited stops
    (rebuilt once half of its points are visited) proposes the nearest ones, and every stop
    whose tree distance is within a relative 1e-9 of the nearest unvisited one is measured
    by that formula, the least (then the lowest index) chosen. Each stop's 17 nearest are
    looked up in one batch first; the live tree is asked only when they are all visited.
    About O(m log m) on spread stops (3 10^4 uniform stops: 2.2 s at a load average of 22
    on the 2-core machine; the plain walk is O(m^2)), O(m) memory.
    """
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    s = as_stops(stops)
    m = s.shape[0]
    if m == 0:
        return np.zeros(0, dtype=np.int64)
    xs, ys = s[:, 0].tolist(), s[:, 1].tolist()
    free = [True] * m
    tree = cKDTree(s)
    k0 = min(_WALK_NEIGHBOURS, m)
    nn_d, nn_i = (a.reshape(m, k0).tolist() for a in tree.query(s, k=k0))
    live = _LiveTree(s)
    order: list[int] = []
    hx, hy, here = float(o[0]), float(o[1]), -1
    for _ in range(m):
        near = None
        if here >= 0:  # first the stop's precomputed neighbours
            near = _within_reach(nn_d[here], nn_i[here], free, k0 == m)
        if near is None:
            near = live.nearest_free(hx, hy, free)
        # the formula of np.linalg.norm(stops - here, axis=1), in Python floats (the same
        # IEEE operations), over every free stop the tree puts within reach
        best, best_d = -1, math.inf
        for i in near:
            dx, dy = xs[i] - hx, ys[i] - hy
            exact = math.sqrt(dx * dx + dy * dy)
            if exact < best_d or (exact == best_d and i < best):
                best, best_d = i, exact
        order.append(best)
        free[best] = False
        live.dead += 1
        hx, hy, here = xs[best], ys[best], best
    return np.array(order, dtype=np.int64)


_WALK_NEIGHBOURS = 17
"""How many nearest stops :func:`nearest_order` looks up for every stop in one batch."""


def _within_reach(
    dist: list[float], near: list[int], free: list[bool], complete: bool
) -> list[int] | None:
    """The free stops among ``near`` (nearest first, at tree distances ``dist``) whose
    distance is within a relative 1e-9 of the nearest free one's, or None when ``near``
    cannot tell (no free stop in it, or it may end before that reach and is not
    ``complete``)."""
    for j, i in enumerate(near):
        if free[i]:
            reach = dist[j] * (1.0 + 1e-9) + 1e-12
            if not complete and dist[-1] <= reach:
                return None
            return [near[t] for t in range(j, len(near)) if dist[t] <= reach and free[near[t]]]
    return None


class _LiveTree:
    """A KD-tree over the stops not yet visited when it was built, rebuilt once half of its
    stops are visited (``dead`` counts them); :meth:`nearest_free` asks it for ever more
    neighbours until :func:`_within_reach` can answer."""

    def __init__(self, s: NDArray[np.float64]) -> None:
        self.s = s
        self.ids = list(range(s.shape[0]))
        self.tree = cKDTree(s)
        self.dead = 0

    def nearest_free(self, hx: float, hy: float, free: list[bool]) -> list[int]:
        if self.dead > 32 and 2 * self.dead > len(self.ids):
            self.ids = [i for i in self.ids if free[i]]
            self.tree, self.dead = cKDTree(self.s[self.ids]), 0
        k = min(8, len(self.ids))
        while True:
            dd, ii = self.tree.query((hx, hy), k=[*range(1, k + 1)])
            ids = self.ids
            got = _within_reach(dd.tolist(), [ids[i] for i in ii.tolist()], free, k == len(ids))
            if got is not None:
                return got
            k = min(4 * k, len(ids))


def nearest_order_matrix(dist: NDArray[np.float64]) -> NDArray[np.int64]:
    """:func:`nearest_order` on a distance matrix ((N, N), node 0 the start): the order of
    nodes 1..N-1 as indices 0..N-2."""
    return _greedy_walk(dist.shape[0] - 1, lambda j: dist[j + 1, 1:])


def step_inside(q: NDArray[np.float64], target: NDArray[np.float64], centres: NDArray[np.float64],
                radii: NDArray[np.float64], inside: float = 1.0 - 1e-9) -> NDArray[np.float64]:
    """q + t (target - q) for the largest t in [0, 1] inside every disk (q inside all), times
    ``inside``: where the segment q -> target leaves the first disk (cf. :func:`leg_intervals`)."""
    d = target - q
    a = float(d @ d)
    if a == 0.0 or centres.shape[0] == 0:
        return target.copy() if centres.shape[0] == 0 else q.copy()
    w = q - centres
    b, c = w @ d, np.einsum("ij,ij->i", w, w) - radii * radii
    t_hi = (-b + np.sqrt(np.maximum(b * b - a * c, 0.0))) / a
    t = float(np.clip(t_hi.min(), 0.0, 1.0)) * inside
    return q + t * d
