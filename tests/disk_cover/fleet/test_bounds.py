"""The fleet and makespan bounds: valid on instances with known optima, re-derived by the
checker, and no plan below them."""

from __future__ import annotations

import numpy as np
import pytest

from disk_cover import Instance
from disk_cover.energy.power import RotaryWing
from disk_cover.fleet import FleetModel, check_fleet, fleet_bounds, plan_fleet
from disk_cover.fleet.bounds import pigeon_bound

UAV = RotaryWing()
V, H, R = 10.0, 30.0, 400.0


def three_around() -> Instance:
    """Three users 2000 m from a central depot, 120 degrees apart."""
    a = np.deg2rad([90.0, 210.0, 330.0])
    return Instance(users=2000.0 * np.c_[np.cos(a), np.sin(a)], radius=R)


def test_the_pigeonhole_bound_is_two_users_in_one_route() -> None:
    inst = three_around()
    model = FleetModel.make(battery_j=1e6, speed=V, hover_s=H)
    value, users = pigeon_bound(inst, model, 2)
    # two of the three share one of two routes: o -> disk -> disk -> o, at least
    # 1600 + (2000 sqrt(3) - 800) + 1600 metres and two hovers
    assert sorted(users) == [0, 1, 2]
    assert value == pytest.approx((3200.0 + 2000.0 * np.sqrt(3) - 800.0) / V + 2 * H)
    b = fleet_bounds(inst, model, uavs=2)
    assert b.makespan(2) == pytest.approx(value) and value > b.far_s
    res = plan_fleet(inst, battery_j=1e6, speed=V, hover_s=H, uavs=2, objective="makespan")
    assert res.makespan_s >= res.bound and check_fleet(inst, res).ok


def test_the_fleet_bound_meets_the_optimum_of_three_far_users() -> None:
    inst = three_around()
    one = UAV.power(V) / V * 3200.0 + UAV.hover_power * H
    res = plan_fleet(inst, battery_j=1.2 * one, speed=V, hover_s=H)
    assert res.n_routes == res.bounds.fleet == 3
    chk = check_fleet(inst, res)
    assert chk.ok and chk.fleet_bound == 3


def test_the_closed_walk_bound_is_below_the_tour() -> None:
    inst = three_around()
    b = fleet_bounds(inst, FleetModel.make(battery_j=1e6, speed=V, hover_s=H))
    # a closed walk through the three disks' points nearest the depot: out 1600 m, two sides
    # of the triangle of those points, back 1600 m; and any walk is at least out, two gaps
    # between disks (2000 sqrt(3) - 800 m each) and back
    assert b.length.value <= 3200.0 + 2 * 1600.0 * np.sqrt(3) + 1e-6
    assert b.length.value >= 3200.0 + 2 * (2000.0 * np.sqrt(3) - 2 * R) - 1e-6
    assert b.stops == 3
