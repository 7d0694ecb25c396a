"""shortest_trajectory: tiny instances with known optimal lengths, both service models,
d2d, reproducibility, and the independent check."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from disk_cover import (
    Instance,
    InternalError,
    ParameterError,
    Status,
    check_trajectory,
    read_cetsp,
    shortest_trajectory,
)
from disk_cover.path.cetsp.search import Route

DATA = Path(__file__).resolve().parents[2] / "data" / "cetsp"


def _line(closed: bool) -> Instance:
    return Instance(users=[[10.0, 0.0], [20.0, 0.0], [30.0, 0.0]], radius=1.0)


@pytest.mark.parametrize("service", ["hover", "flyby"])
def test_disks_on_a_line(service: str) -> None:
    # open: reach the last disk's near edge, 29; closed: there and back, 2 * 29
    open_ = shortest_trajectory(_line(False), service=service, closed=False, kicks=3)
    closed = shortest_trajectory(_line(True), service=service, closed=True, kicks=3)
    assert open_.length == pytest.approx(29.0, abs=1e-6)
    assert closed.length == pytest.approx(58.0, abs=1e-6)
    for res, opt in ((open_, 29.0), (closed, 58.0)):  # the branch-and-bound proves both
        assert res.status is Status.OPTIMAL and res.bound == pytest.approx(opt, abs=1e-6)
        assert res.gap == pytest.approx(0.0, abs=1e-6) and res.bound_method == "branch-and-bound"
    unproven = shortest_trajectory(_line(False), service=service, kicks=3, bound_nodes=0)
    assert unproven.status is Status.FEASIBLE and unproven.bound is None and unproven.gap is None


def test_two_disks_off_axis() -> None:
    # disks at (0, 10) and (10, 10), radius 2: the closed tour o -> (0, 8) ... is a triangle
    # o -> near point of disk 1 -> near point of disk 2 -> o; check against a fine search
    inst = Instance(users=[[0.0, 10.0], [10.0, 10.0]], radius=2.0)
    res = shortest_trajectory(inst, service="flyby", closed=True, kicks=3)
    th = np.linspace(0, 2 * np.pi, 721)
    circ = 2.0 * np.stack([np.cos(th), np.sin(th)], axis=1)
    p, q = circ + [0.0, 10.0], circ + [10.0, 10.0]
    dpq = np.linalg.norm(p[:, None] - q[None], axis=2)
    brute = (np.linalg.norm(p, axis=1)[:, None] + dpq + np.linalg.norm(q, axis=1)[None]).min()
    assert res.length <= brute + 1e-9
    assert res.length >= brute - 0.01


def test_best_known_concentric_circles() -> None:
    # 53.158, the best-known length (Lei & Hao 2024), reached to the published 3 decimals
    inst = read_cetsp(DATA / "concentricCircles1.txt")
    res = shortest_trajectory(inst, service="flyby", closed=True, kicks=10)
    assert res.length == pytest.approx(53.158, abs=1e-3)


def test_hover_length_equals_flyby_length() -> None:
    inst = read_cetsp(DATA / "rotatingDiamonds1.txt")
    fly = shortest_trajectory(inst, service="flyby", closed=True, kicks=10)
    hov = shortest_trajectory(inst, service="hover", closed=True, kicks=10)
    assert hov.length == pytest.approx(fly.length, rel=1e-9)
    assert check_trajectory(inst, hov.points, service="hover", closed=True).ok
    assert check_trajectory(inst, fly.points, service="flyby", closed=True).ok


def test_same_seed_same_answer() -> None:
    inst = read_cetsp(DATA / "rotatingDiamonds1.txt")
    a = shortest_trajectory(inst, service="flyby", closed=True, seed=3, kicks=6)
    b = shortest_trajectory(inst, service="flyby", closed=True, seed=3, kicks=6)
    assert np.array_equal(a.points, b.points) and a.length == b.length


def test_d2d_serves_through_partners() -> None:
    # user 1 is far, but paired with user 0 next to the origin
    users = [[5.0, 0.0], [100.0, 0.0], [0.0, 8.0]]
    inst = Instance(users=users, radius=1.0, pairs=[[0, 1]])
    strict = shortest_trajectory(inst, service="hover", d2d=False, kicks=3)
    d2d = shortest_trajectory(inst, service="hover", d2d=True, kicks=3)
    assert d2d.length < strict.length / 5
    assert check_trajectory(inst, d2d.points, service="hover", d2d=True).ok
    assert not check_trajectory(inst, d2d.points, service="hover", d2d=False).ok


def test_checker_rejects_a_tour_that_misses_a_disk() -> None:
    inst = _line(True)
    good = [[29.0, 0.0]]
    assert check_trajectory(inst, good, service="flyby", closed=True).ok
    bad = check_trajectory(inst, [[28.9, 0.0]], service="flyby", closed=True)
    assert not bad.ok and bad.unserved.tolist() == [2]
    off = check_trajectory(inst, [[29.0, 3.0]], service="flyby", closed=False)
    assert off.unserved.tolist() == [0, 1, 2]
    assert not check_trajectory(inst, [[29.0, 0.0]], service="hover").ok


def test_time_limit_and_parameters() -> None:
    inst = read_cetsp(DATA / "rat195rdmRad.txt")
    res = shortest_trajectory(inst, service="flyby", closed=True, time_limit=1e-3)
    # the time cut the search; the late bound (20 best-first nodes) may still prove the
    # route it returned optimal (rat195rdmRad has 2 essential targets), else TIME_LIMIT
    assert res.stats.get("stopped_by_time")
    proven = res.bound is not None and res.bound >= res.length * (1 - 1e-9)
    assert res.status is (Status.OPTIMAL if proven else Status.TIME_LIMIT)
    assert check_trajectory(inst, res.points, service="flyby", closed=True).ok
    with pytest.raises(ParameterError):
        shortest_trajectory(inst, service="walk")
    with pytest.raises(ParameterError):
        shortest_trajectory(inst, time_limit=-1)
    for name, bad in (("seed", -1), ("kicks", 1.5), ("bound_nodes", -3)):
        with pytest.raises(ParameterError, match=f"'{name}'"):
            shortest_trajectory(inst, **{name: bad})  # type: ignore[arg-type]


def test_a_broken_route_is_caught(monkeypatch: pytest.MonkeyPatch) -> None:
    import disk_cover.path.trajectory as tr

    def broken(t, **_: object) -> Route:  # type: ignore[no-untyped-def]
        return Route(np.array([0]), np.array([[10.0, 0.0]]), 20.0)

    monkeypatch.setattr(tr, "search_route", broken)
    with pytest.raises(InternalError):
        tr.shortest_trajectory(_line(True), service="flyby", closed=True)


def test_turning_points_keep_a_corner_with_a_twin() -> None:
    from disk_cover.geometry import turning_points

    o = np.zeros(2)
    pts = np.array([[5.0, 0.0], [10.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    out = turning_points(o, pts, closed=True)
    # (5, 0) is on the way to the corner (10, 0), the twin corner is dropped once, not twice
    assert out.tolist() == [[10.0, 0.0], [10.0, 10.0]]


def test_a_time_limit_used_up_by_the_search_still_gives_a_proven_bound() -> None:
    inst = Instance(users=[[10.0, 0.0], [20.0, 5.0], [30.0, 0.0], [15.0, 20.0]], radius=2.0)
    res = shortest_trajectory(inst, service="hover", time_limit=1e-6, kicks=3)
    assert res.bound is not None and 0.0 < res.bound <= res.length * (1 + 1e-9)
    assert res.status in (Status.TIME_LIMIT, Status.OPTIMAL)
    assert (res.status is Status.OPTIMAL) == (res.bound >= res.length * (1 - 1e-9))


def test_the_papers_instance_comes_back_proven_optimal() -> None:
    # the README's claim: 3102 m, proven, d2d (20 pairs, 40 users; ~1 s)
    from disk_cover import load_instance

    root = __import__("pathlib").Path(__file__).resolve().parents[3]
    inst = load_instance(root / "data" / "paper-hppp-pairs-s2-n40.json")
    res = shortest_trajectory(inst, d2d=True)
    assert res.status is Status.OPTIMAL and res.length == pytest.approx(3102.0, abs=0.5)
    assert res.bound is not None and res.bound >= res.length * (1 - 1e-6)
