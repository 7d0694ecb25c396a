"""Paths from the origin through the stop points (the UAV need not return, section 2).

``plan_path`` is the one entry point; it returns a :class:`PathResult` (the toolkit's
result protocol: status, objective = length, bound, gap, runtime, stats). The methods:

nearest  the paper's minimum path selection strategy: from the origin, always fly to the
         nearest unvisited stop (ties to the lower index). O(m^2) with numpy. No bound.
ortools  OR-Tools routing, one vehicle with a fixed start at the origin and a free end (a
         dummy end node at zero cost from every stop): greedy descents from Christofides and
         from the nearest path, then an iterated 2-opt / Or-opt search on the float
         distances, each with a deterministic budget that scales with the stop count.
         Never longer than ``nearest``. No bound. See :mod:`disk_cover.path.ortools`.
exact    a proven optimal path: a MILP on HiGHS (edge variables of the complete graph,
         degree constraints, subtour elimination constraints added as they are
         violated), seeded with the OR-Tools path; the open path is the tour through a
         dummy node fixed next to the origin at zero cost to every stop. Status OPTIMAL
         only when proven; TIME_LIMIT with the best path and the best bound when a time
         limit ends it. See :mod:`disk_cover.path.exact`.

``closed=True`` asks for a tour back to the origin instead.

``legs=`` (a :class:`disk_cover.geo.legs.Legs` over the origin and the stops) replaces the
straight-line distances by the flight distances around no-fly zones; every method then
works on that matrix (exact: the proven shortest order for the zone-avoiding metric) and
the length is the flown length with the detours, whose polyline ``legs.route(order)`` gives.

``time_limit=None`` (the default) means no time limit, as everywhere in the toolkit: the
answer then depends only on the inputs (nearest and ortools run their fixed budgets, exact
runs until the proof). A number of seconds is an extra cap; when it binds, the answer
depends on the machine's speed and the status is TIME_LIMIT.

Examples
--------
>>> r = plan_path([0, 0], [[0, 2], [0, 1], [0, 3]], method="exact")
>>> r.order.tolist(), r.length, r.status.name
([1, 0, 2], 3.0, 'OPTIMAL')
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.distance import cdist

from disk_cover.errors import ParameterError
from disk_cover.geometry import nearest_order, nearest_order_matrix, order_cost, path_length
from disk_cover.params import check_time_limit
from disk_cover.path.exact import solve_exact
from disk_cover.path.ortools import solve_ortools
from disk_cover.result import LengthResult
from disk_cover.status import Status
from disk_cover.verify import as_stops

if TYPE_CHECKING:
    from disk_cover.geo.legs import Legs

__all__ = ["PathResult", "plan_path", "path_length", "METHODS"]

METHODS = ("ortools", "exact", "nearest")
_SEED_SHARE = 0.1
"""Share of a time limit given to the OR-Tools incumbent of ``method="exact"``."""


@dataclass(frozen=True)
class PathResult(LengthResult):
    """A path from the origin through every stop once.

    order: permutation of the stop indices in visiting order after the origin.
    length: metres, recomputed from the float coordinates (the tour back to the origin
        included when ``closed``); also ``objective``.
    bound: a proven lower bound on the length for these stops, or None.
    status: OPTIMAL only when ``bound`` proves ``length`` optimal; TIME_LIMIT when a time
        limit cut the search short; else FEASIBLE.
    runtime: seconds.
    method, closed: how it was made.
    stats: counts that explain the work (ortools: descent solutions, kicks, moves; exact:
        MILP and LP solves, subtour cuts).
    """

    order: NDArray[np.int64]
    length: float
    bound: float | None
    status: Status
    runtime: float
    method: str
    closed: bool = False
    stats: Mapping[str, int] = field(default_factory=dict)


def _search(
    dist: NDArray[np.float64], method: str, closed: bool, limit: float | None,
    seed: NDArray[np.int64],
) -> tuple[NDArray[np.int64], Status, float | None, Mapping[str, int]]:
    """(order, status, bound, stats) of the ortools or exact method from the order ``seed``."""
    t0 = time.perf_counter()
    quick = None if limit is None else _SEED_SHARE * limit
    tour = solve_ortools(dist, closed=closed, time_limit=limit if method == "ortools" else quick,
                         seed_order=seed)
    if method == "ortools":
        return tour.order, tour.status, None, tour.stats
    left = None if limit is None else max(limit - (time.perf_counter() - t0), 1e-3)
    exact = solve_exact(dist, closed=closed, time_limit=left, seed_order=tour.order)
    return exact.order, exact.status, exact.bound, exact.stats


def plan_path(
    origin: ArrayLike,
    stops: ArrayLike,
    *,
    method: str = "ortools",
    closed: bool = False,
    time_limit: float | None = None,
    legs: Legs | None = None,
) -> PathResult:
    """Plan the UAV's path from ``origin`` through every stop once.

    Parameters
    ----------
    origin: (2,) the UAV's start.
    stops: (m, 2) stop points w_U[m]; duplicates and stops at the origin are legal.
    method: "ortools" (default), "exact" or "nearest" (see the module docstring).
    closed: return to the origin (a tour) instead of ending at the last stop.
    time_limit: None (default): no time limit, the answer depends only on the inputs
        (see the module docstring). Seconds: an extra cap that makes the answer
        timing-dependent when it binds (status TIME_LIMIT); ignored by nearest.
    legs: flight distances around no-fly zones (:class:`disk_cover.geo.legs.Legs` built on
        the origin followed by the stops); None: straight legs.

    Returns a :class:`PathResult`; no stops give order [] and length 0.
    Raises ParameterError for an unknown method, a time limit <= 0 or non-finite
    coordinates.
    """
    limit = check_time_limit("time_limit", time_limit)
    if method not in METHODS:
        raise ParameterError("method", method, f"unknown path method (known: {', '.join(METHODS)})")
    o = np.asarray(origin, dtype=np.float64).reshape(-1)
    if o.shape != (2,) or not np.isfinite(o).all():
        raise ParameterError("origin", origin, "must be two finite numbers")
    s = as_stops(stops)
    closed = bool(closed)
    m = s.shape[0]
    t0 = time.perf_counter()
    pts = np.vstack([o, s])
    if legs is not None and not (legs.points.shape == pts.shape and np.array_equal(legs.points, pts)):
        raise ParameterError("legs", legs.points.shape, "must be built on the origin followed by the stops")
    dist = None if legs is None else legs.matrix()
    order = nearest_order(o, s) if dist is None else nearest_order_matrix(dist)
    status, bound = Status.FEASIBLE, None
    stats: Mapping[str, int] = {}
    trivial = m <= 1 or (closed and m == 2)  # every order has the same length
    if method != "nearest" and not trivial:
        order, status, bound, stats = _search(cdist(pts, pts) if dist is None else dist, method, closed, limit, order)
    if dist is None:
        length = path_length(o, s, order, closed=closed)
    else:
        length = order_cost(dist, order, closed=closed)
    if trivial:
        status, bound = Status.OPTIMAL, length
    elif bound is not None:
        bound = min(bound, length)
    return PathResult(order, length, bound, status, time.perf_counter() - t0, method, closed,
                      stats)
