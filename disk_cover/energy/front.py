"""The trade-off between the number of stop points and the trajectory length of an instance.

A plan is a point (M, L): M stop points (SPs) and the length L of the open path from the
origin through them. The Pareto front holds the plans no other plan beats in both: for each
M, the shortest trajectory found with at most M SPs. It runs from the proven minimum SP count
M* (the exact MILP's cover, :func:`disk_cover.solve_milp`) towards the shortest trajectory.

How the plans are made (:func:`build_front`):

1. the exact MILP's cover (M* SPs, OPTIMAL when proven), pathed and refined;
2. every plan of the given ``sources`` (callables ``(instance, d2d) -> stops in visiting
   order``, a Plan, or a list of Plans: the K-means sweep, the strip baseline, a shortest
   trajectory), pathed and refined;
3. *path-aware covers*: with the shortest trajectory found so far as the reference polyline
   P, for each k = M*, M* + 1, ..., the cover of exactly k SPs over the exact candidates C
   nearest to P,

       minimise    sum_{c in C} dist(c, P) x_c
       subject to  sum_{c in C(u)} x_c >= 1      for every row u (user, or D2D unit in d2d)
                   sum_{c in C} x_c = k
                   x_c in {0, 1}

   (C(u) the candidates that serve row u, as in :func:`disk_cover.solve_milp`), pathed and
   refined. At k = M* it picks, among the minimum covers, one lying along P; larger k let
   the SPs hug P closer, and refinement then slides them onto it. This is repeated with the
   new shortest trajectory as reference (``rounds``), while a pass finds a trajectory shorter
   than its reference (by more than :data:`LENGTH_RTOL`).

"Pathed and refined": the SPs are ordered with :func:`disk_cover.plan_path` (``exact`` up to
:data:`EXACT_PATH_MAX` SPs, else ``ortools``; a given order is kept as one more option), then
moved within their users' disks with :func:`disk_cover.refine_path`; the shorter of the two
is kept. Every plan is put through :func:`disk_cover.verify` (a plan that does not serve
every user in the mode is dropped, and counted), and :func:`pareto_filter` keeps the
non-dominated ones. A front point with fewer SPs than the MILP's proven bound would be a bug
(InternalError). Each point carries its default mission (:func:`disk_cover.energy.mission`).

The front is an inner approximation: every point is a verified plan, but a shorter trajectory
with the same SP count may exist (no bound on the length is proven), except that the first
point's SP count is the proven minimum when the MILP is OPTIMAL.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from disk_cover.cover.candidates import exact_candidates
from disk_cover.cover.coverage import coverage_matrix
from disk_cover.cover.lp import set_cover_highs
from disk_cover.cover.milp import solve_milp
from disk_cover.cover.units import unit_matrix, units
from disk_cover.energy.mission import DEFAULT_HOVER, Hover, Mission, as_visiting_order, mission
from disk_cover.energy.power import RotaryWing
from disk_cover.errors import InternalError, ParameterError
from disk_cover.geometry import polyline_distance
from disk_cover.highs import read
from disk_cover.instance.model import Instance
from disk_cover.path.plan import path_length, plan_path
from disk_cover.refine.socp import refine_path
from disk_cover.status import Status
from disk_cover.verify import as_stops, verify

__all__ = ["EXACT_PATH_MAX", "LENGTH_RTOL", "Front", "FrontPoint", "Source", "build_front", "pareto_filter"]

EXACT_PATH_MAX = 25
"""Proven-optimal ordering (plan_path 'exact') up to this many SPs, OR-Tools above."""
LENGTH_RTOL = 1e-4
"""Lengths within this fraction of each other are equal for dominance (0.3 m at 3 km)."""
_LENGTH_TOL = 1e-6  # metres: a refinement must gain this much to be taken

Source = Callable[[Instance, bool], Any] | tuple[str, Callable[[Instance, bool], Any]]


def pareto_filter(
    n_stops: ArrayLike, lengths: ArrayLike, *, rtol: float = LENGTH_RTOL
) -> NDArray[np.int64]:
    """Indices of the non-dominated points, by SP count ascending.

    Point i dominates j when n_i <= n_j and L_i <= L_j, one of them strictly; lengths within
    the fraction ``rtol`` of each other count as equal (a plan with more SPs must be shorter
    by more than ``rtol`` times the length it improves on to stay). Of points equal in both,
    the first (lowest index) is kept. Sort by (n, L, index), then keep a point when it is
    shorter than the last kept one by more than that margin: O(p log p).

    >>> pareto_filter([3, 4, 4, 5, 6], [900.0, 800.0, 850.0, 820.0, 700.0]).tolist()
    [0, 1, 4]
    """
    n = np.asarray(n_stops, dtype=np.int64).reshape(-1)
    length = np.asarray(lengths, dtype=np.float64).reshape(-1)
    if n.shape != length.shape:
        raise ParameterError("lengths", lengths, f"must hold one length per SP count ({n.shape[0]})")
    if not np.isfinite(length).all():
        raise ParameterError("lengths", lengths, "must be finite")
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not 0 <= rtol < 1:
        raise ParameterError("rtol", rtol, "must be a number in [0, 1)")
    order = np.lexsort((np.arange(n.shape[0]), length, n))
    kept: list[int] = []
    best = np.inf
    for i in order:
        if length[i] < best * (1.0 - rtol):
            kept.append(int(i))
            best = float(length[i])
    return np.array(kept, dtype=np.int64)


@dataclass(frozen=True, eq=False)
class FrontPoint:
    """One verified plan: ``stops`` in visiting order, its ``length`` (metres, origin ->
    stops), where it came from, and its default mission."""

    stops: NDArray[np.float64]
    length: float
    source: str
    mission: Mission

    @property
    def n_stops(self) -> int:
        return int(self.stops.shape[0])

    @property
    def energy_j(self) -> float:
        return self.mission.energy_j


@dataclass(frozen=True, eq=False)
class Front:
    """The non-dominated plans of one instance and mode, by SP count ascending.

    points: the front. min_stops, min_stops_status: the MILP's SP count and its status
    (OPTIMAL: proven minimum). stops_bound: the MILP's proven lower bound on the SP count.
    status: FEASIBLE (verified plans; the lengths are not proven optimal), or INCOMPLETE when
    no plan served every user. runtime: seconds. stats: plans tried, verified, dropped.
    """

    instance: str
    d2d: bool
    points: tuple[FrontPoint, ...]
    min_stops: int | None
    min_stops_status: Status
    stops_bound: int | None
    status: Status
    runtime: float
    stats: dict[str, int] = field(default_factory=dict)
    tried: tuple[tuple[int, float, str], ...] = ()
    """Every verified plan (SPs, length, source), the dominated ones included."""

    @property
    def mode(self) -> str:
        return "d2d" if self.d2d else "strict"

    @property
    def best_energy(self) -> FrontPoint:
        """The point of least mission energy (the first of equals)."""
        return min(self.points, key=lambda p: p.energy_j)


# --------------------------------------------------------------------------- pieces
def _path_aware_cover(
    points: NDArray[np.float64], rows: sp.csr_matrix, reference: NDArray[np.float64], k: int,
    time_limit: float,
) -> NDArray[np.float64] | None:
    """The MILP of the module docstring (step 3), built by the toolkit's one set-cover model
    (:func:`disk_cover.cover.lp.set_cover_highs`, costs and exactly k columns): k candidates
    covering every row, nearest to the reference polyline. None when HiGHS finds no cover in
    time (or k is too many)."""
    c = rows.shape[1]
    if k > c:
        return None
    weight = polyline_distance(points, reference) + 1e-6  # a hair per SP: ties go nearer the path
    h = set_cover_highs(rows.tocsc(), upper=1.0, integer=True, at_least=k, at_most=k,
                        cost=weight, time_limit=time_limit, mip_rel_gap=1e-4)  # fmt: skip
    h.run()
    answer = read(h, integer=True)
    if answer.x is None:
        return None
    chosen = np.flatnonzero(answer.x > 0.5)
    return points[chosen]


class _Pool:
    """Every plan tried: pathed, refined, verified; the driver's state."""

    def __init__(self, instance: Instance, d2d: bool, path_time_limit: float | None) -> None:
        self.instance, self.d2d, self.path_time_limit = instance, d2d, path_time_limit
        self.plans: list[tuple[NDArray[np.float64], float, str]] = []
        self.stats = {"tried": 0, "verified": 0, "not_serving": 0, "refined_shorter": 0}

    def add(self, stops: ArrayLike, source: str, *, ordered: bool) -> None:
        inst, d2d = self.instance, self.d2d
        s = as_stops(stops)
        self.stats["tried"] += 1
        if s.shape[0] == 0 or not verify(inst, s, d2d=d2d).all_served:
            self.stats["not_serving"] += 1
            return
        method = "exact" if s.shape[0] <= EXACT_PATH_MAX else "ortools"
        res = plan_path(inst.origin, s, method=method, time_limit=self.path_time_limit)
        order = res.order
        if ordered and path_length(inst.origin, s) <= res.length:
            order = np.arange(s.shape[0])
        best = s[order]
        ref = refine_path(inst, s, order, d2d=d2d, path_time_limit=self.path_time_limit)
        refined = np.asarray(ref.stops)[np.asarray(ref.order, dtype=np.int64)]
        if path_length(inst.origin, refined) < path_length(inst.origin, best) - _LENGTH_TOL:
            if verify(inst, refined, d2d=d2d).all_served:
                best = refined
                self.stats["refined_shorter"] += 1
        self.stats["verified"] += 1
        self.plans.append((best, path_length(inst.origin, best), source))

    def shortest(self) -> NDArray[np.float64] | None:
        if not self.plans:
            return None
        return min(self.plans, key=lambda p: p[1])[0]


def _named(source: Source, i: int) -> tuple[str, Callable[[Instance, bool], Any]]:
    if isinstance(source, tuple):
        return str(source[0]), source[1]
    return getattr(source, "__name__", f"source{i}"), source


def _outputs(result: Any) -> list[Any]:
    """A source's answer as a list of plans (a list of Plans, or one plan or array)."""
    if isinstance(result, (list, tuple)) and result and (
        hasattr(result[0], "stops") or hasattr(result[0], "points")
    ):
        return list(result)
    return [result]


# --------------------------------------------------------------------------- driver
def build_front(
    instance: Instance,
    *,
    d2d: bool = True,
    sources: Sequence[Source] = (),
    time_limit: float = 60.0,
    cover_time_limit: float = 10.0,
    path_time_limit: float | None = None,
    extra_stops: int = 6,
    rounds: int = 2,
    speed: float | None = None,
    hover_s: Hover = DEFAULT_HOVER,
    model: RotaryWing | None = None,
) -> Front:
    """The SP-count / length Pareto front of ``instance`` in one mode (module docstring).

    Parameters
    ----------
    d2d: the coverage mode.
    sources: extra plan makers, each a callable ``(instance, d2d) -> stops in visiting
        order`` (or a Plan, or a list of Plans), optionally as a ``(name, callable)`` pair.
    time_limit: seconds of the exact MILP (:func:`disk_cover.solve_milp`).
    cover_time_limit: seconds of each path-aware cover MILP.
    path_time_limit: of each ordering and re-ordering (None: plan_path's defaults).
    extra_stops: path-aware covers for k = M* .. max(M* + extra_stops, SPs of the reference).
    rounds: path-aware passes, each with the then shortest trajectory as reference.
    speed, hover_s, model: the mission each point is priced with (defaults: the maximum-range
        speed, :data:`~disk_cover.energy.DEFAULT_HOVER`, ``RotaryWing()``).
    """
    t0 = time.perf_counter()
    if not isinstance(extra_stops, int) or extra_stops < 0:
        raise ParameterError("extra_stops", extra_stops, "must be an integer >= 0")
    if not isinstance(rounds, int) or rounds < 0:
        raise ParameterError("rounds", rounds, "must be an integer >= 0")
    pool = _Pool(instance, bool(d2d), path_time_limit)
    cover = solve_milp(instance, d2d=d2d, time_limit=time_limit)
    if cover.objective is not None:
        pool.add(cover.stops, "milp", ordered=False)
    for i, src in enumerate(sources):
        name, make = _named(src, i)
        plans = _outputs(make(instance, bool(d2d)))
        for j, plan in enumerate(plans):
            k = getattr(plan, "params", {}).get("K")
            label = name if len(plans) == 1 else f"{name} K={k}" if k else f"{name}[{j}]"
            pool.add(as_visiting_order(plan), label, ordered=True)
    _path_aware_rounds(pool, cover.objective, extra_stops, rounds, cover_time_limit)
    return _finish(pool, cover, t0, speed=speed, hover_s=hover_s, model=model)


def _path_aware_rounds(
    pool: _Pool, k_star: int | None, extra: int, rounds: int, time_limit: float
) -> None:
    """Step 3 of the module docstring, ``rounds`` times."""
    if k_star is None or rounds == 0:
        return
    inst, d2d = pool.instance, pool.d2d
    points = exact_candidates(inst)
    cover = coverage_matrix(inst, points)
    unit_of, n_units = units(inst, d2d)
    rows = (unit_matrix(cover, unit_of, n_units) if d2d else cover).tocsr()
    last = np.inf
    for r in range(rounds):
        reference = pool.shortest()
        if reference is None:
            return
        length = path_length(inst.origin, reference)
        if length >= last * (1.0 - LENGTH_RTOL):  # the last pass found nothing shorter
            return
        last = length
        k_hi = max(k_star + extra, reference.shape[0])
        for k in range(k_star, k_hi + 1):
            path = np.vstack([inst.origin, reference])
            stops = _path_aware_cover(points, rows, path, k, time_limit)
            if stops is not None:
                pool.add(stops, f"path-aware k={k} r={r}", ordered=False)


def _finish(
    pool: _Pool, cover: Any, t0: float, *, speed: float | None, hover_s: Hover,
    model: RotaryWing | None,
) -> Front:
    inst, d2d = pool.instance, pool.d2d
    if not pool.plans:
        return Front(inst.name, d2d, (), cover.objective, cover.status, cover.bound,
                     Status.INCOMPLETE, time.perf_counter() - t0, dict(pool.stats))
    counts = [p[0].shape[0] for p in pool.plans]
    lengths = [p[1] for p in pool.plans]
    points: list[FrontPoint] = []
    for i in pareto_filter(counts, lengths):
        stops, length, source = pool.plans[int(i)]
        if not verify(inst, stops, d2d=d2d).all_served:  # checked again, after the filter
            raise InternalError(f"front point from {source} does not serve every user")
        if cover.bound is not None and stops.shape[0] < cover.bound:
            raise InternalError(
                f"front point from {source} has {stops.shape[0]} SPs, below the proven "
                f"minimum {cover.bound}"
            )
        m = mission(inst, stops, speed=speed, hover_s=hover_s, d2d=d2d, model=model)
        points.append(FrontPoint(stops, length, source, m))
    stats = dict(pool.stats, candidates=len(pool.plans), front=len(points))
    tried = tuple((int(s.shape[0]), float(length), src) for s, length, src in pool.plans)
    return Front(inst.name, d2d, tuple(points), cover.objective, cover.status, cover.bound,
                 Status.FEASIBLE, time.perf_counter() - t0, stats, tried)
