"""The spatial index in K-means' step 4 and the KD-tree nearest-next walk change no plan: the
same SPs, strategies, users and visiting order as the old algorithm, kept frozen in
``tests/heuristics/kmeans_reference.py``, on every instance of data/ in both modes, on the
paper's seeds and on random instances (hypothesis)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import heuristics.kmeans as kmeans
from disk_cover import Instance, verify
from disk_cover.geometry import nearest_order
from disk_cover.instance.generate import paper_setting
from disk_cover.instance.model import load_instance
from disk_cover.plan import Plan
from heuristics.added_stops import add_stop_points, new_stop_for, new_stops
from heuristics.placed_stops import PlacedStops
from tests.heuristics import kmeans_reference as reference


def _same_as_reference(inst: Instance, plan: Plan, **choices: Any) -> None:
    """Every K's plan of ``plan`` (its sweep, or itself) against the frozen step 4 and walk
    run again from that plan's initial SPs (K-means itself is unchanged code, and run once)."""
    opts = kmeans.KMeansOptions(d2d=plan.d2d, **choices)
    for p in plan.sweep or (plan,):
        iorder = reference.nearest_order(inst.origin, p.initial_stops)
        assert np.array_equal(p.initial_order, iorder)
        added, inserted = reference.add_stop_points(inst, p.initial_stops, iorder, **opts.step4())
        assert [(a.user, a.strategy) for a in p.added] == [(a.user, a.strategy) for a in added]
        assert np.array_equal(p.added_stops, np.array([a.point for a in added]).reshape(-1, 2))
        if opts.final_path == "nearest":
            everything = np.vstack([p.initial_stops, p.added_stops])
            assert np.array_equal(p.final_order, reference.nearest_order(inst.origin, everything))
        else:
            assert p.final_order.tolist() == inserted
    assert verify(inst, plan.stops, d2d=plan.d2d).all_served == plan.all_served


def _data_files() -> list[Path]:
    files = sorted((Path(__file__).resolve().parents[2] / "data").glob("*.json"))
    assert len(files) >= 12, "the committed data/ set is missing"
    return files


@pytest.mark.parametrize("d2d", [False, True], ids=["strict", "d2d"])
@pytest.mark.parametrize("path", _data_files(), ids=lambda p: p.stem)
def test_plans_on_data_are_those_of_the_old_step_4(path: Path, d2d: bool) -> None:
    inst = load_instance(path)
    plan = kmeans.kmeans_plan(inst, d2d=d2d)
    _same_as_reference(inst, plan)
    assert plan.all_served


@pytest.mark.parametrize("d2d", [False, True], ids=["strict", "d2d"])
def test_plans_on_the_papers_seeds_are_those_of_the_old_step_4(d2d: bool) -> None:
    for seed in range(10):
        inst = paper_setting(seed=seed)
        _same_as_reference(inst, kmeans.kmeans_plan(inst, d2d=d2d, seed=seed))


OPTIONS = st.fixed_dictionaries(
    {
        "segments": st.sampled_from(["initial", "current"]),
        "origin_leg": st.booleans(),
        "user_order": st.sampled_from(["distance", "index"]),
        "final_path": st.sampled_from(["nearest", "insert"]),
    }
)


@given(
    st.lists(
        st.tuples(st.floats(0, 2000), st.floats(0, 2000), st.sampled_from([150.0, 250.0, 400.0])),
        min_size=3,
        max_size=80,
    ),
    st.integers(1, 5),
    st.booleans(),
    st.booleans(),
    st.booleans(),
    OPTIONS,
)
@settings(max_examples=60, deadline=None)
def test_random_plans_are_those_of_the_old_step_4(
    points: list[tuple[float, float, float]],
    k: int,
    d2d: bool,
    per_user: bool,
    snap: bool,
    options: dict[str, Any],
) -> None:
    """Random users (snapped to a 100 m lattice when ``snap``, so that ties in distance and
    users on a segment's line are common), any K, per-user radii, every step 4 choice."""
    users = np.array([p[:2] for p in points])
    if snap:
        users = np.round(users / 100.0) * 100.0
    radii = np.array([p[2] for p in points])
    inst = Instance(
        users=users,
        radius=None if per_user else 300.0,
        user_radii=radii if per_user else None,
        region=np.array([0, 0, 2000, 2000], dtype=float),
        pairs=np.array([[i, i + 1] for i in range(0, len(points) - 1, 2)]).reshape(-1, 2),
    )
    k = min(k, len(np.unique(users, axis=0)))
    plan = kmeans.kmeans_plan(inst, k=k, d2d=d2d, **options)
    _same_as_reference(inst, plan, **options)
    assert plan.all_served


@pytest.mark.parametrize("d2d", [False, True], ids=["strict", "d2d"])
def test_step_4_at_a_few_thousand_users_is_the_old_step_4(d2d: bool) -> None:
    """Denser than data/ (3 000 users, three initial SPs: hundreds of SPs, chains of ~100)."""
    rng = np.random.default_rng(5)
    inst = Instance(
        users=rng.uniform(0, 2000, (3_000, 2)),
        radius=400.0,
        region=np.array([0, 0, 2000, 2000], dtype=float),
        pairs=np.arange(3_000).reshape(-1, 2),
    )
    stops = rng.uniform(0, 2000, (3, 2))
    order = [1, 2, 0]
    added, traj = add_stop_points(inst, stops, order, d2d=d2d)
    old_added, old_traj = reference.add_stop_points(inst, stops, order, d2d=d2d)
    assert len(added) > 200 and traj == old_traj
    assert [(a.user, a.strategy) for a in added] == [(a.user, a.strategy) for a in old_added]
    assert np.array_equal(
        np.array([a.point for a in added]), np.array([a.point for a in old_added])
    )


def test_new_stops_row_by_row_is_the_one_user_rule() -> None:
    """The vectorised rule against the frozen one-user rule, on every strategy and on users
    that lie on a segment's line."""
    rng = np.random.default_rng(2)
    p = 4_000
    users = np.round(rng.uniform(-500, 2500, (p, 2)), 0)
    a = np.round(rng.uniform(0, 2000, (p, 2)), -2)
    b = np.where(rng.random((p, 1)) < 0.05, a, np.round(rng.uniform(0, 2000, (p, 2)), -2))
    users[:200] = a[:200] + (b[:200] - a[:200]) * 3.0  # on the line AB, beyond B
    radii = rng.choice([100.0, 400.0], p)
    last = rng.random(p) < 0.3
    point, code = new_stops(users, a, b, radii, last)
    seen = set()
    for i in range(p):
        x, how = reference.new_stop_for(
            users[i], a[i], b[i], float(radii[i]), is_last=bool(last[i])
        )
        y, how_now = new_stop_for(users[i], a[i], b[i], float(radii[i]), is_last=bool(last[i]))
        assert np.array_equal(point[i], x) and np.array_equal(y, x)
        assert how_now is how and int(code[i]) == "ECDF".index(how.value)
        seen.add(how)
    assert len(seen) == 4


def test_placed_stops_cover_whom_the_exact_test_says() -> None:
    """PlacedStops.covers (KD-tree, band, latest SPs) against the formula over every SP, with
    users put exactly on the limit of some SP so that the band is exercised."""
    rng = np.random.default_rng(3)
    placed = PlacedStops(3_000, rebuild=100)
    sps = np.zeros((0, 2))
    for _ in range(12):
        new = np.round(rng.uniform(0, 2000, (rng.integers(1, 250), 2)))
        placed.add(new)
        sps = np.vstack([sps, new])
        xy = np.round(rng.uniform(0, 2000, (500, 2)))
        limit = rng.choice([50.0, 100.0], 500)
        pick = rng.integers(0, sps.shape[0], 100)
        xy[:100] = sps[pick] + [[30.0, 40.0]]  # at exactly 50 m from an SP
        limit[:100] = 50.0
        truth = (np.linalg.norm(xy[:, None, :] - sps[None], axis=2) <= limit[:, None]).any(axis=1)
        assert np.array_equal(placed.covers(xy, limit), truth) and len(placed) == sps.shape[0]
        assert truth[:100].all()


def test_nearest_order_is_the_plain_walk() -> None:
    """The KD-tree walk against the O(m^2) one, with duplicate stops and exact ties."""
    rng = np.random.default_rng(0)
    for trial in range(200):
        m = int(rng.integers(0, 70))
        s = rng.uniform(0, 100, (m, 2))
        o = rng.uniform(0, 100, 2)
        if trial % 2:
            s, o = np.round(s / 20) * 20, np.round(o / 20) * 20  # many equal distances
        assert np.array_equal(nearest_order(o, s), reference.nearest_order(o, s))
    s = rng.uniform(0, 2000, (3_000, 2))
    assert np.array_equal(nearest_order([0, 0], s), reference.nearest_order([0, 0], s))
