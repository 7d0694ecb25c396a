"""The PyVRP adapter: candidate stop groups and a mission model as a VRP, and back.

The VRP. A depot at the origin; one *optional* client per candidate point, with the
points of one stop forming one required, mutually exclusive client group (a route visits
exactly one of them); vehicles that start and end at the depot. Per arc (i, j), with
d_ij the distance and h_j the hover of j (0 at the depot):

    distance(i, j) = ceil(1000 (d_ij / V + h_j))       milliseconds of the mission's time
    duration(i, j) = ceil(1000 P(V) d_ij / V)          millijoules of flight
    service(j)     = ceil(1000 P(0) h_j)               millijoules of hover

and every vehicle's ``shift_duration`` is floor(1000 battery_j), so a route's PyVRP
duration is its energy (rounded up arc by arc: a route PyVRP deems feasible is feasible)
and its PyVRP distance its duration in ms. The objective is PyVRP's: ``fixed_cost`` per
vehicle used plus the total distance (time); with the fleet objective ``fixed_cost``
exceeds any total time, so fewer routes always win. For the makespan a ``max_distance``
caps every route's time.

The search: PyVRP's iterated local search, stopped after ``iterations`` iterations (so the
answer depends only on the inputs and the seed) or, when given, at ``time_limit`` seconds.
Nothing of PyVRP leaves this module: routes come back as lists of candidate indices.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from disk_cover.fleet.model import FleetModel
from disk_cover.fleet.stops import Candidates

__all__ = ["VrpAnswer", "solve_vrp"]

_UNIT = 1000.0  # ms and mJ


@dataclass(frozen=True)
class VrpAnswer:
    """routes: candidate indices per route (empty routes dropped); feasible: PyVRP's
    verdict on its best; iterations, runtime: its work; cut: a time limit stopped it."""

    routes: list[list[int]]
    feasible: bool
    iterations: int
    runtime: float
    cut: bool


def _arcs(origin: NDArray[np.float64], cand: Candidates, model: FleetModel
          ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    pts = np.vstack([origin, cand.points])
    d = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
    hover = np.full(pts.shape[0], model.hover_s)
    hover[0] = 0.0
    dist = np.ceil(_UNIT * (d / model.speed + hover[None, :])).astype(np.int64)
    dur = np.ceil(_UNIT * model.joules_per_metre * d).astype(np.int64)
    return dist, dur


def solve_vrp(origin: NDArray[np.float64], cand: Candidates, model: FleetModel, *,
              vehicles: int, fleet_cost: bool, max_time_s: float | None, iterations: int,
              time_limit: float | None, seed: int) -> VrpAnswer:
    """One PyVRP search on the VRP of the module docstring."""
    from pyvrp import Model
    from pyvrp.stop import MaxIterations, MaxRuntime, MultipleCriteria, StoppingCriterion

    dist, dur = _arcs(origin, cand, model)
    m = Model()
    locs = [m.add_location(float(x), float(y)) for x, y in np.vstack([origin, cand.points])]
    m.add_depot(locs[0])
    groups = [m.add_client_group(required=True) for _ in range(cand.n_groups)]
    service = int(math.ceil(_UNIT * model.stop_energy))
    for i, g in enumerate(cand.group):
        m.add_client(locs[i + 1], service_duration=service, required=False, group=groups[int(g)])
    fixed = int(dist[0, 1:].sum() + dist[1:, 0].sum()) + 1 if fleet_cost else 0
    cap = np.iinfo(np.int64).max if max_time_s is None else int(math.floor(_UNIT * max_time_s))
    m.add_vehicle_type(num_available=vehicles, fixed_cost=fixed,
                       shift_duration=int(math.floor(_UNIT * model.battery_j)), max_distance=cap)
    for i, a in enumerate(locs):
        for j, b in enumerate(locs):
            if i != j:
                m.add_edge(a, b, distance=int(dist[i, j]), duration=int(dur[i, j]))
    stops: list[StoppingCriterion] = [MaxIterations(iterations)]
    if time_limit is not None:
        stops.append(MaxRuntime(max(time_limit, 1e-3)))
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        # a cap no plan meets drives PyVRP's penalties to their maximum; its answer then
        # says infeasible, which is all the search needs to know
        warnings.simplefilter("ignore", category=UserWarning)
        res = m.solve(MultipleCriteria(stops) if len(stops) > 1 else stops[0], seed=seed,
                      display=False)
    elapsed = time.perf_counter() - t0
    routes = [[int(a.idx) for a in r.schedule() if a.is_client()] for r in res.best.routes()]
    return VrpAnswer(
        routes=[r for r in routes if r],
        feasible=bool(res.best.is_feasible()),
        iterations=int(res.num_iterations),
        runtime=elapsed,
        cut=time_limit is not None and res.num_iterations < iterations,
    )
