"""The independent zone checks (numpy) against shapely on random points and segments; and
the cases on the boundary that both must allow."""

from __future__ import annotations

import numpy as np
import shapely

from disk_cover import Instance
from disk_cover.instance.validate import ZONE_TOL
from disk_cover.verify_zones import check_legs, points_in_zones
from tests.disk_cover.geo._brute import star_polygon


def _instance(seed: int) -> tuple[Instance, shapely.Geometry]:
    rng = np.random.default_rng(seed)
    ring = star_polygon(rng, (0.0, 0.0), 30.0, 100.0, 7)
    hole = star_polygon(rng, (0.0, 0.0), 8.0, 20.0, 5)[::-1]
    inst = Instance(users=[[0.0, 0.0]], radius=1.0, origin=[500.0, 500.0], no_fly=((ring, hole),))
    return inst, shapely.Polygon(ring, [hole]).buffer(-ZONE_TOL)


def test_points_and_legs_agree_with_shapely() -> None:
    for seed in range(4):
        inst, forbidden = _instance(seed)
        rng = np.random.default_rng(100 + seed)
        pts = rng.uniform(-120.0, 120.0, (400, 2))
        ours = points_in_zones(inst, pts) >= 0
        theirs = shapely.contains_xy(forbidden, pts[:, 0], pts[:, 1])
        assert (ours == theirs).all()
        a, b = rng.uniform(-150.0, 150.0, (150, 2)), rng.uniform(-150.0, 150.0, (150, 2))
        crossing = [not check_legs(inst, [p, q]).clear for p, q in zip(a, b, strict=True)]
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        assert crossing == shapely.intersects(lines, forbidden).tolist()


def test_boundary_is_allowed() -> None:
    sq = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]])
    inst = Instance(users=[[20.0, 20.0]], radius=1.0, origin=[20.0, 20.0], no_fly=((sq,),))
    assert (points_in_zones(inst, [[0.0, 5.0], [10.0, 10.0], [5.0, 5.0]]) == [-1, -1, 0]).all()
    assert check_legs(inst, [[-5.0, 0.0], [15.0, 0.0]]).clear  # along an edge
    assert check_legs(inst, [[0.0, 10.0], [-5.0, 15.0], [10.0, 10.0]]).clear  # touching corners
    bad = check_legs(inst, [[0.0, 0.0], [10.0, 10.0], [20.0, 10.0]])  # the diagonal
    assert bad.crossing.tolist() == [0] and bad.zone.tolist() == [0]
