"""Every path bench.compare tries for one SP set, and the shortest that still serves everyone.

From the origin (open path, no return): the method's own trajectory where it has one, the
nearest-SP rule, OR-Tools up to ORTOOLS_MAX_STOPS stops (its distance matrices are
O(m^2): K-means at 10^5 users can place over 10^4 SPs), the proven optimal path where the SP
set has at most EXACT_PATH_MAX stops, and convex refinement of the SP positions from the best
of those.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bench.harness.methods import Cover
from disk_cover.instance.model import Instance
from disk_cover.path.plan import path_length, plan_path
from disk_cover.status import Status
from disk_cover.verify import verify

__all__ = ["EXACT_PATH_MAX", "ORTOOLS_MAX_STOPS", "Pathed", "best_path", "own_path"]

ORTOOLS_MAX_STOPS = 2000
"""OR-Tools runs for SP sets up to this size (above, the nearest rule and the method's own
order only: a 2 000-stop float matrix is 32 MB; a bench.compare run at 10^5 users whose
K-means plan had 11 859 SPs peaked at 10.2 GB, which these matrices would explain: 1.1 GB
each, float and integer, before OR-Tools' own copies)."""

EXACT_PATH_MAX = 40
"""The proven-optimal path runs for SP sets up to this size."""


@dataclass(frozen=True)
class Pathed:
    """The reported path of one SP set.

    stops: the SPs in visiting order (after refinement when it won).
    length: its length from the origin, metres.
    method: which path it is: own, nearest, ortools, exact, refined.
    own_length: the method's own trajectory (the nearest rule for covers without one).
    path_opt: the proven optimal open path through the unrefined SPs, or None.
    runtime: seconds spent on paths.
    own_stops: the SPs in the method's own order (the nearest rule's for covers without one).
    """

    stops: NDArray[np.float64]
    length: float
    method: str
    own_length: float
    path_opt: float | None
    runtime: float
    own_stops: NDArray[np.float64]


Option = tuple[float, str, NDArray[np.int64]]


def _orders(instance: Instance, cover: Cover, path_time_limit: float | None) -> tuple[list[Option], float, float | None]:
    """Every (length, name, order) tried for the cover's SPs, its own length and the proven
    optimum (None unless the exact path proved it)."""
    origin, stops = instance.origin, cover.stops
    m = stops.shape[0]
    nearest = plan_path(origin, stops, method="nearest")
    if cover.own_order:
        own_length = path_length(origin, stops)
        options: list[Option] = [
            (own_length, "own", np.arange(m, dtype=np.int64)),
            (nearest.length, "nearest", nearest.order),
        ]
    else:
        own_length = nearest.length
        options = [(own_length, "nearest", nearest.order)]
    path_opt = None
    if 2 <= m <= ORTOOLS_MAX_STOPS:
        ort = plan_path(origin, stops, method="ortools", time_limit=path_time_limit)
        options.append((ort.length, "ortools", ort.order))
        if m <= EXACT_PATH_MAX:
            ex = plan_path(origin, stops, method="exact", time_limit=path_time_limit)
            options.append((ex.length, "exact", ex.order))
            if ex.status is Status.OPTIMAL:
                path_opt = ex.length
    return options, own_length, path_opt


def best_path(instance: Instance, d2d: bool, cover: Cover, path_time_limit: float | None) -> Pathed:
    """Every path for one SP set; the shortest whose SPs serve everyone (or the method's own
    when none does)."""
    from disk_cover.refine.socp import refine_path

    t0 = time.perf_counter()
    options, own_length, path_opt = _orders(instance, cover, path_time_limit)
    length, name, order = min(options, key=lambda o: o[0])
    chosen = cover.stops[order]
    if cover.stops.shape[0] >= 1 and verify(instance, chosen, d2d=d2d).all_served:
        ref = refine_path(instance, cover.stops, order, d2d=d2d)
        refined = np.asarray(ref.stops, dtype=np.float64)[np.asarray(ref.order, dtype=np.int64)]
        ref_len = path_length(instance.origin, refined)
        if ref_len < length - 1e-9 and verify(instance, refined, d2d=d2d).all_served:
            length, name, chosen = ref_len, "refined", refined
    own = options[0]
    return Pathed(chosen, length, name, own_length, path_opt, time.perf_counter() - t0,
                  cover.stops[own[2]])


def own_path(instance: Instance, cover: Cover) -> Pathed:
    """The method's own path only (its order, or the nearest rule's): what an unverified
    plan is flown along; nothing is refined or searched for it."""
    t0 = time.perf_counter()
    if cover.own_order or cover.stops.shape[0] == 0:
        stops, name = cover.stops, "own"
    else:
        stops, name = cover.stops[plan_path(instance.origin, cover.stops, method="nearest").order], "nearest"
    length = path_length(instance.origin, stops)
    return Pathed(stops, length, name, length, None, time.perf_counter() - t0, stops)
