"""The toolkit's one geometry kernel: distances to segments and polylines, path lengths and
the nearest-neighbour order.

Conventions: points are (n, 2) float arrays in metres (a single point may be given as (2,));
an *order* is an int array of indices into the stops, the visiting order after the origin;
a distance *matrix* has node 0 as the start (the origin) and nodes 1..N-1 the stops, so
that order index k names node k + 1.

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
    "segment_distances",
    "paired_segment_distances",
    "polyline_distance",
    "path_length",
    "nearest_segments",
    "order_cost",
    "nearest_order",
    "nearest_order_matrix",
]

_CHUNK = 2_000_000
"""Most (point, segment) pairs held in memory at once by :func:`nearest_segments`."""


def segment_distances(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Distance from every point to every closed segment AB, and the parameter t in [0, 1]
    of the nearest point A + t (B - A) of each segment.

    points (p, 2), a and b (s, 2) the segments' ends; returns two (p, s) arrays. A segment
    of zero length (A = B) has t = 0. O(p s) time and memory.
    """
    ab = b - a  # (s, 2)
    ab2 = np.einsum("ij,ij->i", ab, ab)  # (s,)
    ap = points[:, None, :] - a[None, :, :]  # (p, s, 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.einsum("psk,sk->ps", ap, ab) / ab2
    t = np.where(ab2 > 0, np.clip(np.nan_to_num(t), 0.0, 1.0), 0.0)
    q = a[None, :, :] + t[:, :, None] * ab[None, :, :]
    d = np.linalg.norm(points[:, None, :] - q, axis=2)
    return d, t


def paired_segment_distances(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`segment_distances` of point i to segment i only: points, a and b (p, 2);
    returns two (p,) arrays, each entry computed by the same operations as the (i, i) entry
    of the matrix (so equal to it bit for bit). O(p)."""
    ab = b - a
    ab2 = np.einsum("ij,ij->i", ab, ab)
    ap = points - a
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.einsum("ik,ik->i", ap, ab) / ab2
    t = np.where(ab2 > 0, np.clip(np.nan_to_num(t), 0.0, 1.0), 0.0)
    q = a + t[:, None] * ab
    d = np.linalg.norm(points - q, axis=1)
    return d, t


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


def polyline_distance(points: NDArray[np.float64], path: NDArray[np.float64]) -> NDArray[np.float64]:
    """(p,) distance from each point to the polyline through ``path`` ((k, 2), k >= 1
    vertices; one vertex is a point), by :func:`nearest_segments`."""
    if path.shape[0] == 1:
        return np.linalg.norm(points - path[0], axis=1)
    return nearest_segments(points, path[:-1], path[1:])[0]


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
