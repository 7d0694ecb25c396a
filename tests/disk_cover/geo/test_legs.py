"""Zone-avoiding legs: the visibility-graph distances against an independent Dijkstra
(tests/disk_cover/geo/_brute.py), every flown route through verify_zones.check_legs, and
plan_path on the flight distances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from disk_cover import Instance, ParameterError, Status, plan_path
from disk_cover.geo import Legs, detour_route, zones_of
from disk_cover.verify_zones import check_legs
from tests.disk_cover.geo._brute import inside, shortest, star_polygon

SQUARE = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]])


def test_leg_around_a_square() -> None:
    inst = Instance(users=[[3.0, 3.0]], radius=1.0, origin=[-2.0, 0.0], no_fly=((SQUARE,),))
    legs = Legs(zones_of(inst), [[-2.0, 0.0], [2.0, 0.0], [-2.0, 1.0]])
    d = legs.matrix()
    assert math.isclose(d[0, 1], 2 * math.sqrt(2) + 2, rel_tol=1e-12)
    assert math.isclose(d[2, 1], 1 + 2 + math.sqrt(2), rel_tol=1e-12)  # along the top edge
    assert check_legs(inst, legs.leg(0, 1)).clear
    assert not check_legs(inst, [[-2.0, 0.0], [2.0, 0.0]]).clear


def _zones(seed: int) -> tuple[Instance, np.ndarray]:
    rng = np.random.default_rng(seed)
    a = star_polygon(rng, (0.0, 0.0), 40.0, 120.0, 6)
    b = star_polygon(rng, (260.0, 40.0), 40.0, 100.0, 5)
    pts = []
    while len(pts) < 6:
        p = rng.uniform(-150.0, 400.0, 2)
        if not any(inside(tuple(p), [z]) for z in (a, b)):
            pts.append(p)
    inst = Instance(users=pts, radius=10.0, origin=pts[0], no_fly=((a,), (b,)))
    return inst, np.asarray(pts)


@pytest.mark.parametrize("seed", range(5))
def test_legs_match_an_independent_dijkstra(seed: int) -> None:
    inst, pts = _zones(seed)
    legs = Legs(zones_of(inst), pts)
    want = shortest(pts, [list(z) for z in inst.no_fly])
    np.testing.assert_allclose(legs.matrix(), want, rtol=1e-9, atol=1e-9)
    for s in range(pts.shape[0]):
        for t in range(pts.shape[0]):
            line = legs.leg(s, t)
            assert check_legs(inst, line).clear
            assert math.isclose(float(np.hypot(*np.diff(line, axis=0).T).sum()), want[s, t], rel_tol=1e-9, abs_tol=1e-9)


def test_plan_path_on_flight_distances() -> None:
    inst, pts = _zones(1)
    legs = Legs(zones_of(inst), pts)
    res = plan_path(pts[0], pts[1:], method="exact", legs=legs)
    assert res.status is Status.OPTIMAL
    route = legs.route(res.order)
    assert check_legs(inst, route).clear
    assert math.isclose(float(np.hypot(*np.diff(route, axis=0).T).sum()), res.length, rel_tol=1e-9)
    straight = plan_path(pts[0], pts[1:], method="exact")
    assert res.length >= straight.length - 1e-9
    with pytest.raises(ParameterError, match="legs"):
        plan_path(pts[0], pts[2:], legs=legs)


def test_detour_route_for_a_stop_sequence() -> None:
    inst = Instance(users=[[3.0, 3.0]], radius=1.0, origin=[-2.0, 0.0], no_fly=((SQUARE,),))
    route = detour_route(inst, [[-2.0, 0.0], [2.0, 0.0], [2.0, 3.0]], closed=True)
    assert check_legs(inst, route).clear
    assert route[0].tolist() == [-2.0, 0.0] and route[-1].tolist() == [-2.0, 0.0]
    assert [2.0, 0.0] in route.tolist() and [2.0, 3.0] in route.tolist()
    with pytest.raises(ParameterError, match="inside a no-fly zone"):
        detour_route(inst, [[-2.0, 0.0], [0.0, 0.0]])
