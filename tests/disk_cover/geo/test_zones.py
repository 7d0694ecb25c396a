"""solve_milp with no-fly zones against an independent brute force over the candidate
family of the exactness argument (tests/disk_cover/geo/_brute.py), on small random cases;
the unservable users; verify's zone check."""

from __future__ import annotations

import numpy as np
import pytest

from disk_cover import Instance, InstanceError, Status, solve_milp, verify
from disk_cover.geo import unservable_units, zones_of
from disk_cover.verify_zones import points_in_zones
from tests.disk_cover.geo._brute import family, fewest_stops, inside, star_polygon


def _case(seed: int, n: int, pairs: bool = False, around: bool = False) -> Instance:
    """n users uniform over the square, or (``around``) in a ring across the zone's edge,
    where the stops must sit on the edge."""
    rng = np.random.default_rng(seed)
    if around:
        ang, rad = rng.uniform(0, 2 * np.pi, n), rng.uniform(80.0, 260.0, n)
        users = np.column_stack([300 + rad * np.cos(ang), 300 + rad * np.sin(ang)])
        zone = star_polygon(rng, (300.0, 300.0), 100.0, 220.0, int(rng.integers(4, 9)))
        radius = float(rng.uniform(60.0, 150.0))
    else:
        users = rng.uniform(0.0, 600.0, (n, 2))
        zone = star_polygon(rng, (300.0, 300.0), 60.0, 220.0, int(rng.integers(4, 9)))
        radius = float(rng.uniform(110.0, 180.0))
    pair_list = [[0, 1], [2, 3]] if pairs else []
    return Instance(users=users, radius=radius, origin=[-50.0, -50.0],
                    region=[-50, -50, 650, 650], no_fly=((zone,),), pairs=pair_list)


@pytest.mark.parametrize("seed", range(28))
def test_milp_with_zones_matches_brute_force(seed: int) -> None:
    d2d = seed % 2 == 1
    inst = _case(seed, 6, pairs=d2d, around=seed >= 14)
    zones = [list(z) for z in inst.no_fly]
    users, radii = np.asarray(inst.users), np.asarray(inst.radii)
    if unservable_units(inst, zones_of(inst), d2d=d2d).size:
        pytest.skip("a user no allowed point serves (checked in its own test)")
    partner = np.asarray(inst.partner) if d2d else None
    best = fewest_stops(users, radii, zones, family(users, radii, zones), partner)
    res = solve_milp(inst, d2d=d2d)
    assert res.status is Status.OPTIMAL and res.objective == best == res.bound
    assert verify(inst, res.stops, d2d=d2d).all_served
    assert not any(inside(tuple(s), zones[0]) for s in res.stops)
    # a fine grid of allowed points never needs fewer stops (the family is exact)
    g = np.linspace(-50.0, 650.0, 36)
    grid = [(float(x), float(y)) for x in g for y in g]
    grid_best = fewest_stops(users, radii, zones, grid, partner)
    assert grid_best is None or grid_best >= best


def test_zone_changes_the_optimum() -> None:
    """Two users whose only common points lie in a zone need two stops, not one."""
    zone = np.array([[-30.0, -200.0], [30.0, -200.0], [30.0, 200.0], [-30.0, 200.0], [-30.0, -200.0]])
    users = [[-100.0, 0.0], [100.0, 0.0]]
    free = Instance(users=users, radius=110.0, origin=[-300.0, 0.0])
    zoned = free.replace(no_fly=((zone,),))
    assert solve_milp(free).objective == 1
    res = solve_milp(zoned)
    assert res.objective == 2 and res.status is Status.OPTIMAL
    assert (points_in_zones(zoned, res.stops) < 0).all()


def test_zone_inside_a_disk_needs_its_vertices() -> None:
    """A zone strictly inside a user's disk over its centre: only the zone's vertices (and
    no user location, no circle point) serve it from nearby."""
    zone = np.array([[-20.0, -20.0], [20.0, -20.0], [20.0, 20.0], [-20.0, 20.0], [-20.0, -20.0]])
    inst = Instance(users=[[0.0, 0.0]], radius=30.0, origin=[-100.0, 0.0], no_fly=((zone,),))
    res = solve_milp(inst)
    assert res.objective == 1 and verify(inst, res.stops).all_served
    assert np.isclose(np.abs(res.stops[0]), 20.0).all()  # a corner of the zone


def test_user_inside_a_large_zone_is_unservable() -> None:
    big = np.array([[-1000.0, -1000.0], [1000.0, -1000.0], [1000.0, 1000.0], [-1000.0, 1000.0], [-1000.0, -1000.0]])
    inst = Instance(users=[[0.0, 0.0], [0.0, 950.0], [3000.0, 0.0]], radius=100.0, origin=[2000.0, 0.0], no_fly=((big,),))
    assert unservable_units(inst, zones_of(inst), d2d=False).tolist() == [0]
    with pytest.raises(InstanceError, match=r"users\[0\].*unservable"):
        solve_milp(inst)
    # d2d: a pair with a servable member is served through it
    paired = inst.replace(pairs=[[0, 1]])
    assert unservable_units(paired, zones_of(paired), d2d=True).size == 0
    res = solve_milp(paired, d2d=True)
    assert res.objective == 2 and verify(paired, res.stops, d2d=True).all_served


def test_verify_drops_stops_inside_zones() -> None:
    zone = np.array([[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0], [-10.0, -10.0]])
    inst = Instance(users=[[0.0, 0.0], [50.0, 0.0]], radius=60.0, origin=[100.0, 0.0], no_fly=((zone,),))
    inner = verify(inst, [[0.0, 0.0]])
    assert inner.in_zone.tolist() == [0] and not inner.all_served and inner.n_unserved == 2
    edge = verify(inst, [[10.0, 0.0]])  # on the boundary: allowed
    assert edge.in_zone.size == 0 and edge.all_served
    both = verify(inst, [[0.0, 0.0], [40.0, 0.0]])
    assert both.n_unserved == 0 and both.in_zone.tolist() == [0] and not both.all_served
    assert both.nearest.tolist() == [1, 1]


def test_grid_candidates_with_zones_keep_out() -> None:
    inst = _case(3, 8)
    res = solve_milp(inst, candidates="grid", grid_spacing=20.0)
    assert res.status is Status.OPTIMAL
    assert (points_in_zones(inst, res.stops) < 0).all()
    assert res.objective >= solve_milp(inst).objective
