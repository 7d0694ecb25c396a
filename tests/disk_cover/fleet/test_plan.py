"""plan_fleet on tiny instances with known answers, its statuses, errors and determinism."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from disk_cover import Instance, ParameterError, Status
from disk_cover.energy.power import RotaryWing
from disk_cover.fleet import UnreachableUserError, check_fleet, plan_fleet
from disk_cover.instance.generate import paper_setting

V, H, R = 10.0, 30.0, 400.0
UAV = RotaryWing()
PER_M, STOP_J = UAV.power(V) / V, UAV.hover_power * H


def sortie_j(metres: float, stops: int = 1) -> float:
    return PER_M * metres + STOP_J * stops


def two_far() -> Instance:
    """Two users 2000 m east and west of the depot: one sortie each is 2 x 1600 m."""
    return Instance(users=np.array([[2000.0, 0.0], [-2000.0, 0.0]]), radius=R,
                    region=np.array([-2100.0, -100.0, 2100.0, 100.0]))


def test_two_far_users_need_two_routes_and_the_bound_proves_it() -> None:
    inst = two_far()
    battery = 1.5 * sortie_j(3200.0)  # one user per charge, not both (6400 m + 2 hovers)
    res = plan_fleet(inst, battery_j=battery, speed=V, hover_s=H)
    assert res.n_routes == 2 and res.bounds.fleet == 2 and res.status is Status.OPTIMAL
    assert check_fleet(inst, res).ok
    assert all(e <= battery for e in res.energies_j)


def test_a_big_battery_flies_both_in_one_route() -> None:
    inst = two_far()
    res = plan_fleet(inst, battery_j=1.01 * sortie_j(6400.0, 2), speed=V, hover_s=H)
    assert res.n_routes == 1 and res.status is Status.OPTIMAL
    assert res.lengths_m[0] == pytest.approx(6400.0, rel=1e-6)


def test_a_far_stop_moves_towards_the_depot() -> None:
    # a stop on the user (2 x 2000 m) is too far; the nearest point of its disk (1600 m) is not
    inst = Instance(users=np.array([[2000.0, 0.0]]), radius=R)
    battery = sortie_j(3300.0)
    assert battery < sortie_j(4000.0)
    res = plan_fleet(inst, battery_j=battery, speed=V, hover_s=H)
    assert res.n_routes == 1 and check_fleet(inst, res).ok
    assert np.linalg.norm(res.routes[0][0]) <= 1650.0


def test_makespan_of_two_uavs_on_two_far_users_is_one_round_trip() -> None:
    inst = two_far()
    res = plan_fleet(inst, battery_j=2 * sortie_j(6400.0, 2), speed=V, hover_s=H, uavs=2,
                     objective="makespan")
    assert res.n_routes == 2
    assert res.makespan_s == pytest.approx(3200.0 / V + H, rel=1e-6)
    assert res.bound == pytest.approx(3200.0 / V + H, rel=1e-6)
    assert res.status is Status.OPTIMAL and check_fleet(inst, res).ok


def test_an_unreachable_user_is_named_with_its_distance_and_energy() -> None:
    inst = Instance(users=np.array([[100.0, 0.0], [2500.0, 0.0]]), radius=R)
    with pytest.raises(UnreachableUserError, match=r"user 1 is 2500.0 m .* needs 5[0-9.]+ kJ") as exc:
        plan_fleet(inst, battery_j=sortie_j(3000.0), speed=V, hover_s=H)
    assert isinstance(exc.value, ParameterError) and exc.value.user == 1
    assert exc.value.needed_j == pytest.approx(sortie_j(4200.0))


def test_d2d_reaches_a_far_user_through_its_near_partner() -> None:
    inst = Instance(users=np.array([[500.0, 0.0], [2500.0, 0.0]]), radius=R, pairs=[[0, 1]])
    battery = sortie_j(1000.0)
    with pytest.raises(UnreachableUserError):
        plan_fleet(inst, battery_j=battery, speed=V, hover_s=H)
    res = plan_fleet(inst, battery_j=battery, speed=V, hover_s=H, d2d=True)
    assert res.n_routes == 1 and check_fleet(inst, res).ok


@pytest.mark.parametrize("kw, name", [
    ({"battery_j": -1.0}, "battery_j"), ({"battery_j": 1e5, "hover_s": -1.0}, "hover_s"),
    ({"battery_j": 1e5, "objective": "fastest"}, "objective"),
    ({"battery_j": 1e5, "objective": "makespan"}, "uavs"),
    ({"battery_j": 1e5, "speed": 500.0}, "speed"), ({"battery_j": 1e5, "uavs": 0}, "uavs"),
])
def test_bad_parameters_are_named(kw: dict[str, object], name: str) -> None:
    with pytest.raises(ParameterError, match=f"'{name}'"):
        plan_fleet(two_far(), **kw)  # type: ignore[arg-type]


def test_fewer_uavs_than_the_proven_bound_is_refused() -> None:
    with pytest.raises(ParameterError, match="below the proven fleet bound 2"):
        plan_fleet(two_far(), battery_j=1.5 * sortie_j(3200.0), speed=V, hover_s=H, uavs=1)


def test_a_time_limit_that_cuts_the_search_is_never_optimal() -> None:
    inst = two_far()
    res = plan_fleet(inst, battery_j=1.5 * sortie_j(3200.0), speed=V, hover_s=H, time_limit=1e-6)
    assert res.status is Status.TIME_LIMIT and res.n_routes == 2 and check_fleet(inst, res).ok


def test_same_seed_same_routes_and_the_plan_checks_on_the_paper_setting() -> None:
    inst = paper_setting(seed=1, distribution="hppp")
    far = np.linalg.norm(inst.users, axis=1).max()
    battery = 1.2 * sortie_j(2.0 * far)
    a = plan_fleet(inst, battery_j=battery, speed=V, hover_s=H, d2d=True, seed=3)
    b = plan_fleet(inst, battery_j=battery, speed=V, hover_s=H, d2d=True, seed=3)
    assert [r.tolist() for r in a.routes] == [r.tolist() for r in b.routes]
    chk = check_fleet(inst, a)
    assert chk.ok and a.n_routes >= chk.fleet_bound >= a.bounds.fleet


def test_check_fleet_catches_a_tampered_plan() -> None:
    inst = paper_setting(seed=0, distribution="clustered")
    res = plan_fleet(inst, battery_j=2e5, speed=V, hover_s=H)
    assert check_fleet(inst, res).ok
    moved = dataclasses.replace(res, routes=tuple(r + 300.0 for r in res.routes))
    problems = " ".join(check_fleet(inst, moved).problems)
    assert "unserved" in problems and "lengths_m differ" in problems
    cheap = dataclasses.replace(res, energies_j=res.energies_j * 0.5)
    assert "energies_j differ" in " ".join(check_fleet(inst, cheap).problems)
    bounds = dataclasses.replace(res.bounds, fleet=res.bounds.fleet + 1)
    claimed = object.__new__(type(res))
    for f in dataclasses.fields(res):
        object.__setattr__(claimed, f.name, getattr(res, f.name))
    object.__setattr__(claimed, "bounds", bounds)
    assert any("fleet bound" in p for p in check_fleet(inst, claimed).problems)
