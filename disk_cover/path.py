"""Open paths from the origin through the stop points (the UAV need not return, section 2).

``plan_path`` is the one entry point; the methods:

nearest  the paper's minimum path selection strategy: from the origin, always fly to the
         nearest unvisited stop (ties to the lower index). O(m^2) with numpy.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.errors import ParameterError
from disk_cover.status import Status
from disk_cover.verify import as_stops

__all__ = ["PathResult", "plan_path", "path_length"]


@dataclass(frozen=True)
class PathResult:
    """A path from the origin through every stop once.

    order: permutation of the stop indices in visiting order after the origin.
    length: metres, recomputed from the float coordinates (the tour back to the origin
        included when ``closed``).
    bound: a proven lower bound on the length for these stops, or None.
    status: OPTIMAL only when ``bound`` proves ``length`` optimal.
    runtime: seconds.
    method, closed: how it was made.
    """

    order: NDArray[np.int64]
    length: float
    bound: float | None
    status: Status
    runtime: float
    method: str
    closed: bool = False

    @property
    def gap(self) -> float | None:
        if self.bound is None:
            return None
        if self.length == 0:
            return 0.0
        return (self.length - self.bound) / self.length


def path_length(origin: ArrayLike, stops: ArrayLike, order: ArrayLike | None = None, *, closed: bool = False) -> float:
    """Length of the polyline origin -> stops[order[0]] -> ... (-> origin when closed)."""
    o = np.asarray(origin, dtype=np.float64).reshape(1, 2)
    s = as_stops(stops)
    if order is not None:
        s = s[np.asarray(order, dtype=np.int64)]
    pts = np.vstack([o, s, o]) if closed else np.vstack([o, s])
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


def _nearest_order(origin: NDArray[np.float64], stops: NDArray[np.float64]) -> NDArray[np.int64]:
    m = stops.shape[0]
    order = np.empty(m, dtype=np.int64)
    free = np.ones(m, dtype=bool)
    here = origin
    for k in range(m):
        d = np.linalg.norm(stops - here, axis=1)
        d[~free] = np.inf
        j = int(np.argmin(d))
        order[k] = j
        free[j] = False
        here = stops[j]
    return order


def plan_path(
    origin: ArrayLike,
    stops: ArrayLike,
    *,
    method: str = "ortools",
    closed: bool = False,
    time_limit: float | None = None,
) -> PathResult:
    """Plan the UAV's path from ``origin`` through every stop once."""
    if time_limit is not None and not (isinstance(time_limit, (int, float)) and np.isfinite(time_limit) and time_limit > 0):
        raise ParameterError("time_limit", time_limit, "must be a number > 0 (seconds)")
    o = np.asarray(origin, dtype=np.float64).reshape(-1)
    if o.shape != (2,) or not np.isfinite(o).all():
        raise ParameterError("origin", origin, "must be two finite numbers")
    s = as_stops(stops)
    t0 = time.perf_counter()
    if method == "nearest":
        order = _nearest_order(o, s)
        status, bound = Status.FEASIBLE, None
    else:
        raise ParameterError("method", method, "unknown path method (known: nearest)")
    if s.shape[0] <= 1:
        status, bound = Status.OPTIMAL, None
    length = path_length(o, s, order, closed=closed)
    if s.shape[0] <= 1:
        bound = length
    return PathResult(order, length, bound, status, time.perf_counter() - t0, method, closed)
