"""OR-Tools routing on a distance matrix: a tour, or an open path with a fixed start.

Node 0 is the start (the UAV's origin), nodes 1..m the stops. For an open path (the UAV
need not return, section 2) a dummy end node m+1 is appended at zero cost from every node;
the one vehicle starts at 0 and ends at m+1, so the route's cost is the open path's.

Float distances are scaled to integers so that the longest arc is ``_MAX_ARC`` units
(~1e9): the rounding of one arc is at most 0.5 unit, 5e-10 of the longest arc, so the
order found is not hurt by rounding; the caller recomputes the length from the floats.

The search is two guided local searches of half the time each, one from OR-Tools'
Christofides first solution and one from a seed order (the nearest-neighbour path by
default), the shorter of the two kept; it is a heuristic (no bound). On 200 random stops
a single search from the nearest path stalled at 4 % above the optimum whether given 4 s
or 8 s, and one from Christofides at 1 to 3 %, hence the two starts. The
GLS penalty coefficient lambda is 0.5 instead of OR-Tools' 0.1: over the committed TSPLIB
instances at 3 s it gave a mean gap of about 0.6 % against about 1.3 % (a small, noisy
tuning run on a loaded 2-core machine; see ``bench/path_quality.py`` for the measurement).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["solve_ortools", "default_time_limit", "_MAX_ARC"]

_MAX_ARC = 1_000_000_000
"""Integer length of the longest arc after scaling (int64 routes of 10^9 arcs fit)."""
_GLS_LAMBDA = 0.5


def default_time_limit(m: int) -> float:
    """Default OR-Tools time limit in seconds for ``m`` stops: 0.2 s + 40 ms per stop,
    at most 30 s (0.6 s at 10 stops, 2.2 s at 50, 4.2 s at 100, 8.2 s at 200)."""
    return min(30.0, 0.2 + 0.04 * m)


def _scaled(dist: NDArray[np.float64]) -> NDArray[np.int64]:
    top = float(dist.max()) if dist.size else 0.0
    if top <= 0:
        return np.zeros(dist.shape, dtype=np.int64)
    return np.rint(dist * (_MAX_ARC / top)).astype(np.int64)


def _nearest_neighbour(dist: NDArray[np.float64]) -> NDArray[np.int64]:
    """The paper's rule on a matrix: from node 0 always to the nearest unvisited node."""
    n = dist.shape[0]
    free = np.ones(n, dtype=bool)
    free[0] = False
    here, order = 0, []
    for _ in range(n - 1):
        row = np.where(free, dist[here], np.inf)
        here = int(np.argmin(row))
        free[here] = False
        order.append(here - 1)
    return np.asarray(order, dtype=np.int64)


def _cost(dist: NDArray[np.float64], order: NDArray[np.int64], closed: bool) -> float:
    nodes = np.concatenate([[0], order + 1, [0]] if closed else [[0], order + 1])
    return float(dist[nodes[:-1], nodes[1:]].sum())


def solve_ortools(
    dist: NDArray[np.float64],
    *,
    closed: bool,
    time_limit: float,
    seed_order: NDArray[np.int64] | None = None,
) -> NDArray[np.int64]:
    """Visiting order of nodes 1..N-1 (as indices 0..N-2) for the matrix ``dist``.

    dist: (N, N) non-negative distances, node 0 the start.
    closed: return to node 0 (a tour) or end anywhere (an open path).
    time_limit: seconds in all.
    seed_order: an order (indices 0..N-2) to start one of the two searches from; default
        the nearest-neighbour order from node 0.

    Two guided local searches of half the time each, one from OR-Tools' Christofides
    first solution and one from ``seed_order``; the shorter result wins (GLS stagnates
    early here, so two starts beat one long run). Never longer than ``seed_order``.
    """
    dist = np.asarray(dist, dtype=np.float64)
    m = dist.shape[0] - 1
    if m <= 1:
        return np.arange(m, dtype=np.int64)
    seed = _nearest_neighbour(dist) if seed_order is None else np.asarray(seed_order, np.int64)
    arcs = _scaled(dist)
    best = seed
    for start in (None, seed):
        order = _search(arcs, closed=closed, time_limit=time_limit / 2, seed_order=start)
        if order is not None and _cost(dist, order, closed) < _cost(dist, best, closed):
            best = order
    return best


def _search(
    arcs: NDArray[np.int64], *, closed: bool, time_limit: float,
    seed_order: NDArray[np.int64] | None,
) -> NDArray[np.int64] | None:
    """One OR-Tools routing search on integer arcs; None if it found nothing."""
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    n = arcs.shape[0]
    if closed:
        manager = pywrapcp.RoutingIndexManager(n, 1, 0)
        matrix = arcs
    else:
        matrix = np.zeros((n + 1, n + 1), dtype=np.int64)
        matrix[:n, :n] = arcs  # every arc into the dummy end node n costs 0
        manager = pywrapcp.RoutingIndexManager(n + 1, 1, [0], [n])
    routing = pywrapcp.RoutingModel(manager)
    transit = routing.RegisterTransitMatrix(matrix.tolist())
    routing.SetArcCostEvaluatorOfAllVehicles(transit)
    routing.SetFixedCostOfAllVehicles(0)
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.CHRISTOFIDES
    params.local_search_metaheuristic = (
        routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    )
    params.guided_local_search_lambda_coefficient = _GLS_LAMBDA
    params.time_limit.FromMilliseconds(max(1, int(round(time_limit * 1000))))
    if seed_order is not None:
        routing.CloseModelWithParameters(params)
        start = routing.ReadAssignmentFromRoutes([[int(i) + 1 for i in seed_order]], True)
        solution = routing.SolveFromAssignmentWithParameters(start, params)
    else:
        solution = routing.SolveWithParameters(params)
    if solution is None:
        return None
    order = []
    index = solution.Value(routing.NextVar(routing.Start(0)))
    while not routing.IsEnd(index):
        order.append(manager.IndexToNode(index) - 1)
        index = solution.Value(routing.NextVar(index))
    return np.asarray(order, dtype=np.int64)
