"""Visiting orders from LKH-3 (Helsgaun's Lin-Kernighan heuristic, bundled by ``elkai``).

The order search of the CETSP solver asks for a short tour (or open path) through points:
first the disk centres, later the current visit points (the tour through the points is a
TSP whose length is the current route's, so a better order is a shorter route before the
points move again).

closed  a TSP tour through the origin and the points, EUC_2D on coordinates scaled so that
        LKH's integer rounding is about 1e-6 of the instance's span per edge.
open    a Hamiltonian path from the origin with a free end: the tour through a dummy node
        that an optimal tour puts next to the origin, the rest being the path. (The dummy costs 0 to the origin and C = max d + 1 to every other node: a tour
        with the dummy off the origin pays 2C, one with it next to the origin C plus an
        open path from the origin, which is at most max d longer than any open path.)
        Weights are scaled to at most 1e5 (LKH multiplies them by its PRECISION, 100, in
        32-bit integers). The explicit matrix has (m + 2)^2 entries; above
        ``OPEN_MATRIX_LIMIT`` points the closed tour is cut at the origin instead (its
        longer origin edge removed).

``period`` sets LKH's INITIAL_PERIOD (the length of the first period of the subgradient
ascent that computes the candidate edges; LKH's default is max(n / 2, 100)): on the search's
routes (bubbles9, ~250 points) the ascent is most of a call, and a period of 20 costs a
third of the time for the same tours (47 calls of a kick sequence: mean length -0.003 %).

LKH is called through the toolkit's one adapter, :func:`disk_cover.lkh.lkh_tour` (elkai's
private entry point, checked there). Closed tours use LKH's Delaunay candidate set (1.3 s instead of 2.9 s on 1000 random
points, the same tour length at 100 trials). LKH is run with a fixed SEED, so the same points give the same order.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.distance import cdist

from disk_cover.lkh import lkh_tour

__all__ = ["lkh_order", "OPEN_MATRIX_LIMIT"]

OPEN_MATRIX_LIMIT = 700
_SCALE_TARGET = 2e6
_MATRIX_TARGET = 1e5
_DELAUNAY = "CANDIDATE_SET_TYPE = DELAUNAY\n"
_MERGE = 1e-6


def _rotate(tour: list[int], start: int) -> NDArray[np.int64]:
    t = np.asarray(tour, dtype=np.int64)
    k = int(np.nonzero(t == start)[0][0])
    return np.roll(t, -k)


def _closed(
    nodes: NDArray[np.float64], runs: int, seed: int, trials: int, extra: str = ""
) -> NDArray[np.int64]:
    """A tour over ``nodes`` (row 0 the origin) starting at 0."""
    span = float(np.ptp(nodes, axis=0).max()) or 1.0
    xy = (nodes - nodes.min(axis=0)) * (_SCALE_TARGET / span)
    lines = "\n".join(f"{i + 1} {x:.3f} {y:.3f}" for i, (x, y) in enumerate(xy))
    problem = (
        f"TYPE : TSP\nDIMENSION : {len(nodes)}\nEDGE_WEIGHT_TYPE : EUC_2D\n"
        f"NODE_COORD_SECTION\n{lines}\nEOF\n"
    )
    tour = lkh_tour(problem, len(nodes), runs=runs, seed=seed, trials=trials, extra=_DELAUNAY + extra)
    return _rotate(tour, 0)


def _open(
    nodes: NDArray[np.float64], runs: int, seed: int, trials: int, extra: str = ""
) -> NDArray[np.int64]:
    """A path over ``nodes`` from row 0 with a free end, by the dummy-node tour."""
    n = len(nodes)
    d = cdist(nodes, nodes)
    scale = _MATRIX_TARGET / max(float(d.max()), 1e-300)
    w = np.zeros((n + 1, n + 1), dtype=np.int64)
    w[:n, :n] = np.rint(d * scale).astype(np.int64)
    w[n, 1:n] = w[1:n, n] = int(w.max()) + 1
    rows = "\n".join(" ".join(map(str, row)) for row in w)
    problem = (
        f"TYPE : TSP\nDIMENSION : {n + 1}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
        f"EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n{rows}\nEOF\n"
    )
    tour = _rotate(lkh_tour(problem, n + 1, runs=runs, seed=seed, trials=trials, extra=extra), 0)
    if tour[1] == n:  # origin, dummy, ...: walk the other way
        tour = np.concatenate([[0], tour[1:][::-1]])
    return tour[tour != n]


def _cut(nodes: NDArray[np.float64], tour: NDArray[np.int64]) -> NDArray[np.int64]:
    """The closed tour (from 0) as an open path: drop the longer of the two origin edges."""
    first = np.linalg.norm(nodes[tour[1]] - nodes[0])
    last = np.linalg.norm(nodes[tour[-1]] - nodes[0])
    return tour if last >= first else np.concatenate([[0], tour[1:][::-1]])


def _merge_coincident(points: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(rep, inv): one representative per cell of a grid of 1e-6 of the span, and each
    point's cell. Route points often coincide (several disks met at one corner); LKH is
    ten times slower on such ties (0.58 s against 0.05 s on 30 points with 20 twins)."""
    span = float(np.ptp(points, axis=0).max()) or 1.0
    key = np.floor(points / (span * _MERGE)).astype(np.int64)
    _, rep, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return rep.astype(np.int64), inv.astype(np.int64).reshape(-1)


def _expand(order_u: NDArray[np.int64], inv: NDArray[np.int64]) -> NDArray[np.int64]:
    """The visiting order of all points from that of the cells: a cell's points together."""
    rank = np.empty(order_u.size, dtype=np.int64)
    rank[order_u] = np.arange(order_u.size)
    return np.argsort(rank[inv], kind="stable").astype(np.int64)


def lkh_order(
    origin: NDArray[np.float64],
    points: NDArray[np.float64],
    *,
    closed: bool,
    seed: int = 0,
    runs: int = 1,
    trials: int | None = None,
    period: int | None = None,
) -> NDArray[np.int64]:
    """A short visiting order of ``points`` (indices) from the origin; points closer than
    1e-6 of the span are merged into one node and visited together. ``period``: LKH's
    INITIAL_PERIOD (None: LKH's default)."""
    extra = "" if period is None else f"INITIAL_PERIOD = {int(period)}\n"
    rep, inv = _merge_coincident(points)
    if rep.size < points.shape[0]:
        return _expand(_order(origin, points[rep], closed, seed, runs, trials, extra), inv)
    return _order(origin, points, closed, seed, runs, trials, extra)


def _order(
    origin: NDArray[np.float64],
    points: NDArray[np.float64],
    closed: bool,
    seed: int,
    runs: int,
    trials: int | None,
    extra: str = "",
) -> NDArray[np.int64]:
    m = points.shape[0]
    if m <= 2:
        if m == 2 and not closed:
            d = np.linalg.norm(points - origin, axis=1)
            return np.argsort(d, kind="stable").astype(np.int64)
        return np.arange(m, dtype=np.int64)
    nodes = np.vstack([origin[None, :], points])
    trials = m if trials is None else trials
    if closed:
        tour = _closed(nodes, runs, seed, trials, extra)
    elif m + 1 <= OPEN_MATRIX_LIMIT:
        tour = _open(nodes, runs, seed, trials, extra)
    else:
        tour = _cut(nodes, _closed(nodes, runs, seed, trials, extra))
    return tour[1:] - 1
