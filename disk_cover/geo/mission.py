"""A field mission: cover, path and refinement with the no-fly zones, checked, ready for the
mission files (:func:`plan_mission` -> :class:`FieldMission`, :func:`to_waypoints`).

The steps, each result checked by code that did not compute it:

1. the users no allowed stop can serve are refused, by name and feature
   (:func:`disk_cover.geo.zones.unservable_units`);
2. ``solve_milp`` over the allowed plane (exact: its candidates are the allowed family of
   :func:`disk_cover.geo.zones.allowed_candidates`), as one MILP (``row_generation=False``);
3. the proven shortest visiting order for the zone-avoiding flight distances
   (``plan_path(method="exact", legs=...)``), and the flown route with its detours;
4. ``refine_path`` moves the stops within their disks in the order found (on the plane
   without zones); a stop it moved into a zone goes back where it was, and the stops are
   kept only when they serve every user and the flown route with detours is shorter;
5. the hover trajectory along that route: hover stops where the route meets each user's
   disk (:func:`disk_cover.path.hover.hover_stops`, on the route, so out of the zones),
   their order re-planned on the flight distances; kept when they serve every user and
   the flown route is shorter;
6. :func:`disk_cover.verify` (coverage, no stop inside a zone) and
   :func:`disk_cover.verify_zones.check_legs` (no leg crosses a zone) on the final route;
   a failure is an :class:`~disk_cover.errors.InternalError`;
7. hover times and energy: the rotary-wing model of :mod:`disk_cover.energy` on the flown
   length (detours included) and the service demand's hover times.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.milp import solve_milp
from disk_cover.cover.result import CoverResult
from disk_cover.energy.mission import mission as energy_mission
from disk_cover.errors import InstanceError, InternalError, ParameterError
from disk_cover.geo.geojson import GeoScenario
from disk_cover.geo.legs import Legs
from disk_cover.geo.writers import Waypoints
from disk_cover.geo.zones import unservable_units, zones_of
from disk_cover.path.hover import hover_stops
from disk_cover.path.plan import PathResult, plan_path
from disk_cover.path.targets import targets_of
from disk_cover.refine import refine_path
from disk_cover.verify import Coverage, verify
from disk_cover.verify_zones import LegCheck, check_legs

__all__ = ["FieldMission", "plan_mission", "to_waypoints"]

REFINE_ROUNDS = 10
"""refine_path's rounds (its default) before the one-round fallback of ``_refined``."""
DISK_VERTICES = 72
"""Vertices of each coverage disk drawn in plan.geojson."""


@dataclass(frozen=True, eq=False)
class FieldMission:
    """A checked mission over a :class:`~disk_cover.geo.geojson.GeoScenario`.

    cover: the ``solve_milp`` result (its status says whether the stop count is proven).
    path: the visiting order of the flown stops (exact for the zone-avoiding metric).
    stops: (m, 2) the flown stops in visiting order, metres.
    route: (k, 2) the flown polyline, the depot first (detours included; back to the depot
        when ``closed``); stop_of: (k,) the stop each vertex is, -1 for the depot and detours.
    length: metres of the route; energy_j, flight_s, hover_s: the mission's energy and times.
    hover_by_stop: (m,) seconds per stop.
    refined: whether the refined stops were kept; along_route: whether the hover stops
        along the route were (step 5 of the module docstring).
    coverage, legs: the independent checks (all served, no stop in a zone; no leg across).
    runtime: seconds.
    """

    scenario: GeoScenario
    cover: CoverResult
    path: PathResult
    stops: NDArray[np.float64]
    route: NDArray[np.float64]
    stop_of: NDArray[np.int64]
    length: float
    energy_j: float
    flight_s: float
    hover_s: float
    hover_by_stop: NDArray[np.float64]
    refined: bool
    along_route: bool
    closed: bool
    d2d: bool
    coverage: Coverage
    legs: LegCheck
    runtime: float


def _refuse_unservable(scenario: GeoScenario, d2d: bool) -> None:
    inst = scenario.instance
    zones = zones_of(inst)
    if zones is None:
        return
    bad = unservable_units(inst, zones, d2d=d2d)
    if bad.size:
        k = int(bad[0])
        names = ", ".join(repr(scenario.names[int(i)]) for i in bad[:5]) + (" ..." if bad.size > 5 else "")
        raise InstanceError(
            inst.source, f"features[{scenario.features[k]}].geometry.coordinates",
            scenario.names[k],
            f"unservable: no allowed stop can serve {bad.size} user(s) ({names}); their disks lie inside a no-fly zone",
        )


def _order_route(scenario: GeoScenario, stops: NDArray[np.float64], closed: bool, time_limit: float | None) -> tuple[PathResult, Legs]:
    inst = scenario.instance
    legs = Legs(zones_of(inst), np.vstack([inst.origin, stops]))
    path = plan_path(inst.origin, stops, method="exact", closed=closed, legs=legs, time_limit=time_limit)
    return path, legs


def _planned(
    scenario: GeoScenario, stops: NDArray[np.float64] | None, closed: bool, time_limit: float | None
) -> tuple[PathResult, Legs, NDArray[np.float64]] | None:
    """The order and legs of other stops, None when there are none or a zone cuts one off
    (a stop a rounding error inside a zone, or in a hole of one)."""
    if stops is None:
        return None
    try:
        return (*_order_route(scenario, stops, closed, time_limit), stops)
    except ParameterError:
        return None


def plan_mission(
    scenario: GeoScenario,
    *,
    d2d: bool = False,
    closed: bool = True,
    refine: bool = True,
    time_limit: float | None = None,
) -> FieldMission:
    """Plan, check and price the mission of ``scenario`` (module docstring).

    closed: come back over the depot at the end (the mission files then end with RTL).
    time_limit: seconds for the cover and for the path each (None: no limit).
    Raises InstanceError for users that no allowed stop can serve (their names and feature
    indices) and InternalError when a check fails."""
    t0 = time.perf_counter()
    inst = scenario.instance
    _refuse_unservable(scenario, d2d)
    # one MILP over the pool of allowed candidates: measured 2-3.5 times faster than row
    # generation on the worked example (docs/geo.md); both are exact
    cover = solve_milp(inst, d2d=d2d, time_limit=time_limit, row_generation=False)
    path, legs = _order_route(scenario, cover.stops, closed, time_limit)
    stops = np.asarray(cover.stops)
    refined = along = False
    if refine and stops.shape[0] > 1:
        tried = _planned(scenario, _refined(scenario, stops, path, d2d, closed), closed, time_limit)
        if tried is not None and tried[0].length < path.length:
            path, legs, stops, refined = *tried, True
    if refine:
        hover = _along_route(scenario, legs.route(path.order, closed=closed), d2d)
        tried = _planned(scenario, hover, closed, time_limit)
        if tried is not None and tried[0].length < path.length:
            path, legs, stops, along = *tried, True
    route = legs.route(path.order, closed=closed)
    flown = stops[path.order]
    stop_of = _stop_of(route, flown)
    coverage = verify(inst, flown, d2d=d2d)
    leg_check = check_legs(inst, route)
    if not coverage.all_served:
        raise InternalError(f"mission: {coverage.n_unserved} users unserved, {coverage.in_zone.size} stops inside a zone")
    if not leg_check.clear:
        raise InternalError(f"mission: legs {leg_check.crossing.tolist()} cross a no-fly zone")
    length = float(np.hypot(*np.diff(route, axis=0).T).sum())
    if not np.isclose(length, path.length, rtol=1e-9, atol=1e-6):
        raise InternalError(f"mission: the route's length {length} m != the path's {path.length} m")
    em = energy_mission(inst, flown, closed=closed, d2d=d2d)
    flight_s = length / em.speed
    energy = em.flight_power * flight_s + em.hover_energy_j
    return FieldMission(
        scenario, cover, path, flown, route, stop_of, length, float(energy), float(flight_s),
        float(em.hover_s), np.asarray(em.stop_hover_s), refined, along, closed, d2d, coverage, leg_check,
        time.perf_counter() - t0,
    )


def _refined(scenario: GeoScenario, stops: NDArray[np.float64], path: PathResult, d2d: bool, closed: bool) -> NDArray[np.float64] | None:
    """``refine_path``'s stops (on the plane without zones, in the order found), each one
    that moved into a zone put back where it was; None unless they serve every user.

    After one refinement round a stop put back still covers the users that round assigned
    to it (it covered them before); later rounds assign users by the moved stops, so their
    stops put back may not. So: the full refinement, and if its mix leaves a user unserved,
    one round; :func:`disk_cover.verify` decides each."""
    inst = scenario.instance
    free = inst.replace(no_fly=())
    zones = zones_of(inst)
    for rounds in (REFINE_ROUNDS, 1):
        ref = refine_path(free, stops, path.order, d2d=d2d, closed=closed, reorder=None, max_rounds=rounds)
        moved = np.asarray(ref.stops, dtype=np.float64).copy()
        if zones is not None:
            back = zones.inside(moved)
            moved[back] = stops[back]
        if verify(inst, moved, d2d=d2d).all_served:
            return moved
    return None


def _along_route(scenario: GeoScenario, route: NDArray[np.float64], d2d: bool) -> NDArray[np.float64] | None:
    """Hover stops along the flown route (:func:`disk_cover.path.hover.hover_stops`: where
    the route meets each user's disk, merged greedily), None unless they serve every user.
    They lie on the route, which keeps out of the zones; flying them in the route's order
    is never longer than the route."""
    inst = scenario.instance
    pts = hover_stops(targets_of(inst, d2d), route)
    return pts if pts.shape[0] and verify(inst, pts, d2d=d2d).all_served else None


def _stop_of(route: NDArray[np.float64], flown: NDArray[np.float64]) -> NDArray[np.int64]:
    """Per route vertex, the stop (in visiting order) it is, -1 for the depot and detours:
    the stops appear in the route in order, each as one vertex."""
    out = np.full(route.shape[0], -1, dtype=np.int64)
    j = 0
    for v in range(1, route.shape[0]):
        if j < flown.shape[0] and np.array_equal(route[v], flown[j]):
            out[v] = j
            j += 1
    if j != flown.shape[0]:
        raise InternalError(f"mission: {flown.shape[0] - j} stops missing from the route")
    return out


def to_waypoints(m: FieldMission, *, altitude: float | None = None) -> Waypoints:
    """The mission in longitude/latitude for :mod:`disk_cover.geo.writers`; ``altitude``
    (metres above home) defaults to the instance's H."""
    sc, inst = m.scenario, m.scenario.instance
    proj = sc.projection
    ll = proj.inverse(m.route)
    r = float(inst.radius) if inst.radius is not None else float(inst.max_radius)
    angle = np.linspace(0.0, 2.0 * np.pi, DISK_VERTICES + 1)
    angle[-1] = 0.0  # closed ring: the last point is the first
    circle = np.column_stack([np.cos(angle), np.sin(angle)]) * r
    disks = tuple(proj.inverse(s + circle) for s in m.stops)
    users: list[tuple[str, ...]] = []
    for k in range(m.stops.shape[0]):
        served = np.flatnonzero(m.coverage.covered & (m.coverage.nearest == k))
        users.append(tuple(sc.names[int(i)] for i in served))
    zones = tuple(tuple(proj.inverse(ring) for ring in zone) for zone in inst.no_fly)
    return Waypoints(
        home=ll[0], route=ll[1:], stop_of=m.stop_of[1:], hold_s=m.hover_by_stop,
        altitude=float(inst.altitude if altitude is None else altitude), returns=m.closed,
        stop_users=tuple(users), disks=disks, zones=zones, zone_names=sc.zone_names,
    )
