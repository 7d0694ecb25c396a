"""OR-Tools routing on a distance matrix: a tour, or an open path with a fixed start.

Node 0 is the start (the UAV's origin), nodes 1..m the stops. For an open path (the UAV
need not return, section 2) a dummy end node m+1 is appended at zero cost from every node;
the one vehicle starts at 0 and ends at m+1, so the route's cost is the open path's.

Float distances are scaled to integers so that the longest arc is ``_MAX_ARC`` units
(~1e9): the rounding of one arc is at most 0.5 unit, 5e-10 of the longest arc, so the
order found is not hurt by rounding; the caller recomputes the length from the floats.

The search is OR-Tools' first solution (PATH_CHEAPEST_ARC, or a given seed order)
followed by guided local search until the time limit; it is a heuristic (no bound). The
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
    time_limit: seconds of guided local search.
    seed_order: an order (stop indices 0..N-2) to start the search from instead of the
        cheapest-arc first solution.
    """
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    n = dist.shape[0]
    m = n - 1
    if m <= 1:
        return np.arange(m, dtype=np.int64)
    arcs = _scaled(np.asarray(dist, dtype=np.float64))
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
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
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
    if solution is None:  # cannot happen for a complete graph; keep the identity
        return np.arange(m, dtype=np.int64)
    order = []
    index = routing.NextVar(routing.Start(0))
    index = solution.Value(index)
    while not routing.IsEnd(index):
        order.append(manager.IndexToNode(index) - 1)
        index = solution.Value(routing.NextVar(index))
    return np.asarray(order, dtype=np.int64)
