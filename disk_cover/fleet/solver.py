"""``plan_fleet``: the fewest routes on one charge each, or the shortest makespan of k UAVs.

The driver, step by step (:class:`_Search` holds the state):

1. Check the parameters (:class:`~disk_cover.fleet.model.FleetModel`) and that every user
   can be served on one charge (:func:`~disk_cover.fleet.model.check_reachable`).
2. The proven bounds (:mod:`disk_cover.fleet.bounds`).
3. A cover: ``solve_milp`` (the fewest stops, exact) up to ``EXACT_USERS`` users, else
   ``fast_cover``; its stops become groups of alternative points, nearer the depot or the
   neighbouring stops, and far stops are split (:mod:`disk_cover.fleet.stops`). So the
   stops are chosen with the routes: PyVRP picks one point of every group.
4. The routes, by the objective's search (:data:`OBJECTIVES`), on PyVRP
   (:mod:`disk_cover.fleet.vrp`):

   ``fleet``     one search with a fixed cost per vehicle above any total time (fewest
                 routes, then least time, hence least energy: the hover is the same for
                 every choice of points); then, while it used more routes than the bound,
                 searches with exactly k = bound, bound + 1, ... vehicles, the first feasible
                 one kept.
   ``makespan``  one search for the least total time with ``uavs`` vehicles, then a
                 bisection on a cap on every route's time between the proven bound and the
                 best makespan found (``PROBES`` searches at most, stopping within
                 ``PROBE_RTOL``); a cap PyVRP cannot meet only moves the bisection, it
                 proves nothing.

5. The result, checked by :func:`disk_cover.fleet.check.check_fleet` (its own energy
   formula, ``verify`` for the coverage, the bounds' own checkers) before it is returned.

Every search runs ``ITERATIONS`` PyVRP iterations with ``seed``: the same inputs and seed
give the same routes. ``time_limit`` caps the whole call (the answer then depends on the
machine's speed, and the status is TIME_LIMIT when it cut a search short).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.fast import fast_cover
from disk_cover.cover.milp import solve_milp
from disk_cover.energy.power import RotaryWing
from disk_cover.errors import InternalError, ParameterError
from disk_cover.fleet.bounds import FleetBounds, fleet_bounds
from disk_cover.fleet.model import DEFAULT_HOVER_S, FleetModel, check_reachable
from disk_cover.fleet.refine import refine_route
from disk_cover.fleet.result import FleetResult
from disk_cover.fleet.stops import Candidates, candidate_stops
from disk_cover.fleet.vrp import VrpAnswer, solve_vrp
from disk_cover.instance.model import Instance
from disk_cover.params import check_time_limit
from disk_cover.result import BOUND_RTOL, readonly
from disk_cover.status import Status

__all__ = ["plan_fleet", "OBJECTIVES", "ITERATIONS", "EXACT_USERS", "PROBES", "PROBE_RTOL"]

ITERATIONS = 1500
"""PyVRP iterations per search."""
EXACT_USERS = 2000
"""Up to this many users the cover is ``solve_milp``'s (exact); beyond, ``fast_cover``'s."""
PROBES = 10
"""Bisection searches of the makespan at most."""
PROBE_RTOL = 0.005
"""The bisection stops when the best makespan is within this of the lower end."""


@dataclass
class _Search:
    """The state of one call: inputs, candidates, bounds, work counts, the deadline."""

    instance: Instance
    model: FleetModel
    cand: Candidates
    bounds: FleetBounds
    uavs: int | None
    seed: int
    deadline: float | None
    runs: int = 0
    iterations: int = 0
    cut: bool = False
    log: list[str] = field(default_factory=list)

    def run(self, *, vehicles: int, fleet_cost: bool, max_time_s: float | None = None
            ) -> VrpAnswer | None:
        """One PyVRP search (None when the deadline has passed)."""
        left = None if self.deadline is None else self.deadline - time.perf_counter()
        if left is not None and left <= 0:
            self.cut = True
            return None
        a = solve_vrp(self.instance.origin, self.cand, self.model, vehicles=vehicles,
                      fleet_cost=fleet_cost, max_time_s=max_time_s, iterations=ITERATIONS,
                      time_limit=left, seed=self.seed)
        self.runs += 1
        self.iterations += a.iterations
        self.cut |= a.cut
        return a

    def points(self, route: list[int]) -> NDArray[np.float64]:
        return self.cand.points[np.asarray(route, dtype=np.int64)].reshape(-1, 2)

    def durations(self, routes: list[list[int]]) -> list[float]:
        o = self.instance.origin
        return [self.model.route_duration(self.model.route_length(o, self.points(r)), len(r))
                for r in routes]

    def alone(self) -> list[list[int]]:
        """Every group alone, at its point nearest the depot (feasible by construction)."""
        d = np.linalg.norm(self.cand.points - self.instance.origin, axis=1)
        return [[int(i[np.argmin(d[i])])] for i in
                (np.flatnonzero(self.cand.group == g) for g in range(self.cand.n_groups))]


def _fewest_routes(s: _Search) -> list[list[int]] | None:
    """The fleet objective's search (module docstring)."""
    limit = s.cand.n_groups if s.uavs is None else min(s.uavs, s.cand.n_groups)
    first = s.run(vehicles=limit, fleet_cost=True)
    best = first.routes if first is not None and first.feasible else None
    if best is None and s.cand.n_groups <= limit:
        best = s.alone()
    if best is None:
        return None
    for k in range(s.bounds.fleet, len(best)):
        a = s.run(vehicles=k, fleet_cost=True)
        if a is None:
            break
        if a.feasible:
            best = a.routes
            break
    return best


def _least_makespan(s: _Search) -> list[list[int]] | None:
    """The makespan objective's search (module docstring)."""
    assert s.uavs is not None
    k = s.uavs
    best: list[list[int]] | None = None
    for fleet_cost in (False, True):
        a = s.run(vehicles=k, fleet_cost=fleet_cost)
        if a is not None and a.feasible:
            best = a.routes
            break
    if best is None:
        if s.cand.n_groups > k:
            return None
        best = s.alone()
    lo, hi = s.bounds.makespan(k), max(s.durations(best))
    for _ in range(PROBES):
        if hi <= lo * (1.0 + PROBE_RTOL):
            break
        mid = 0.5 * (lo + hi)
        a = s.run(vehicles=k, fleet_cost=False, max_time_s=mid)
        if a is None:
            break
        span = max(s.durations(a.routes)) if a.feasible and a.routes else None
        if span is not None and span < hi:
            best, hi = a.routes, span
        else:
            lo = mid
    return best


OBJECTIVES: dict[str, Callable[[_Search], list[list[int]] | None]] = {
    "fleet": _fewest_routes,
    "makespan": _least_makespan,
}
"""Objective name -> its search; a new objective joins here."""


def _cover(instance: Instance, d2d: bool, seed: int, time_limit: float | None
           ) -> tuple[NDArray[np.float64], str]:
    if instance.n <= EXACT_USERS:
        return np.asarray(solve_milp(instance, d2d=d2d, time_limit=time_limit).stops), "solve_milp"
    return np.asarray(fast_cover(instance, d2d=d2d, seed=seed, time_limit=time_limit).stops), "fast_cover"


def _check_args(objective: Any, uavs: Any, seed: Any) -> None:
    if not isinstance(objective, str) or objective not in OBJECTIVES:
        raise ParameterError("objective", objective, f"must be one of {', '.join(OBJECTIVES)}")
    if uavs is not None and (isinstance(uavs, bool) or not isinstance(uavs, (int, np.integer))
                             or uavs < 1):
        raise ParameterError("uavs", uavs, "must be an integer >= 1, or None")
    if objective == "makespan" and uavs is None:
        raise ParameterError("uavs", uavs, "the makespan objective needs the number of UAVs")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ParameterError("seed", seed, "must be an integer")


def plan_fleet(
    instance: Instance,
    *,
    battery_j: float,
    d2d: bool = False,
    speed: float | None = None,
    hover_s: float = DEFAULT_HOVER_S,
    uavs: int | None = None,
    objective: str = "fleet",
    time_limit: float | None = None,
    seed: int = 0,
    uav: RotaryWing | None = None,
) -> FleetResult:
    """Closed routes from the depot, each on one charge, that together serve every user.

    Parameters
    ----------
    instance: the users, their radii, pairs and the depot (``instance.origin``).
    battery_j: usable energy of one charge, joules.
    d2d: the coverage mode (a user is served through a covered D2D partner).
    speed: cruise speed V, m/s; None: the maximum-range speed of ``uav``.
    hover_s: seconds of hover at every stop point (default 30).
    uavs: the number of UAVs: required by ``"makespan"``; with ``"fleet"`` an upper limit
        on the routes (None: no limit).
    objective: ``"fleet"`` (fewest routes, then least total energy) or ``"makespan"``
        (``uavs`` UAVs in parallel, the least time until the last one lands).
    time_limit: seconds for the whole call; None: no cap (the fixed budget of
        ``ITERATIONS`` per PyVRP search applies).
    seed: PyVRP's seed and the bounds' tie-breaks.
    uav: the power model; None: ``RotaryWing()`` (Zeng et al. 2019).

    Raises
    ------
    UnreachableUserError (a ParameterError) when some user cannot be served on one charge,
    naming the user, its distance and the energy it needs; ParameterError for a bad value,
    or ``uavs`` below the proven fleet bound.

    Notes
    -----
    The model, the algorithm and the bounds: the docstrings of :mod:`disk_cover.fleet`,
    this module and :mod:`disk_cover.fleet.bounds`. Each route is a closed sortie; the plan
    is checked by :func:`disk_cover.fleet.check.check_fleet` before it is returned.
    """
    from disk_cover.fleet.check import check_fleet

    t0 = time.perf_counter()
    model = FleetModel.make(battery_j=battery_j, speed=speed, hover_s=hover_s, d2d=d2d, uav=uav)
    _check_args(objective, uavs, seed)
    limit = check_time_limit("time_limit", time_limit)
    deadline = None if limit is None else t0 + limit
    check_reachable(instance, model)
    bounds = fleet_bounds(instance, model, uavs=None if uavs is None else int(uavs),
                          time_limit=None if limit is None else 0.25 * limit, seed=int(seed))
    if uavs is not None and bounds.fleet > uavs:
        raise ParameterError("uavs", uavs, f"is below the proven fleet bound {bounds.fleet} "
                             f"({model.describe()})")
    left = None if deadline is None else max(deadline - time.perf_counter(), 1e-3)
    stops, cover_by = _cover(instance, model.d2d, int(seed), left)
    cand = candidate_stops(instance, stops, model)
    s = _Search(instance, model, cand, bounds, None if uavs is None else int(uavs), int(seed),
                deadline)
    found = OBJECTIVES[objective](s)
    routes = [] if found is None else found
    pts = tuple(readonly(refine_route(instance, cand, r)) for r in routes)
    lengths = np.array([model.route_length(instance.origin, p) for p in pts])
    n_stops = np.array([p.shape[0] for p in pts])
    uav_count = int(uavs) if uavs is not None else max(len(pts), 1)
    bounds = bounds.with_pigeon(instance, model, uav_count)
    result_kind = str(objective)
    objective_value = (float(len(pts)) if result_kind == "fleet"
                       else float(max((model.route_duration(float(a), int(b))
                                       for a, b in zip(lengths, n_stops, strict=True)), default=0.0)))
    bound = float(bounds.fleet) if result_kind == "fleet" else bounds.makespan(uav_count)
    if not pts:
        status = Status.INCOMPLETE
    elif s.cut:
        status = Status.TIME_LIMIT
    elif objective_value <= bound * (1.0 + BOUND_RTOL):
        status = Status.OPTIMAL
    else:
        status = Status.FEASIBLE
    result = FleetResult(
        routes=pts,
        lengths_m=readonly(lengths),
        durations_s=readonly([model.route_duration(float(a), int(b))
                              for a, b in zip(lengths, n_stops, strict=True)]),
        energies_j=readonly([model.route_energy(float(a), int(b))
                             for a, b in zip(lengths, n_stops, strict=True)]),
        kind=result_kind,
        uavs=uav_count,
        bounds=bounds,
        status=status,
        model=model,
        runtime=time.perf_counter() - t0,
        stats={"cover": cover_by, "cover_stops": int(stops.shape[0]), "groups": cand.n_groups,
               "candidates": int(cand.points.shape[0]), "split_stops": cand.n_split,
               "pyvrp_runs": s.runs, "pyvrp_iterations": s.iterations,
               "bound_stops": bounds.stops, "bound_length_m": bounds.length.value,
               "bound_length_method": bounds.length.method},
    )
    if pts:
        check = check_fleet(instance, result)
        if not check.ok:
            raise InternalError(f"plan_fleet: the plan fails its check: {'; '.join(check.problems)}")
    return result
