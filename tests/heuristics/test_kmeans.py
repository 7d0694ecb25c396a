"""The paper's K-means trajectory planning: each strategy in isolation, then whole plans."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from disk_cover import Instance, ParameterError, Status, verify
from disk_cover.geometry import path_length, segment_distances
from disk_cover.instance.generate import paper_setting
from disk_cover.plan import Strategy
from disk_cover.verify import DEFAULT_TOL
from heuristics.kmeans import (
    KMeansOptions,
    add_stop_points,
    d_gamma,
    initial_centres,
    kmeans_plan,
    kmeans_sweep,
    new_stop_for,
)
from heuristics.strip import strip_plan

R = 400.0
A = np.array([0.0, 0.0])
B = np.array([1000.0, 0.0])


# ------------------------------------------------------------- new_stop_for
def test_strategy_2_user_within_r_of_ab_gets_the_foot_e() -> None:
    point, how = new_stop_for([500.0, 300.0], A, B, R, is_last=False)
    assert how is Strategy.E
    assert point.tolist() == [500.0, 0.0]


def test_strategy_2_on_the_last_segment_still_gets_e() -> None:
    point, how = new_stop_for([700.0, -399.0], A, B, R, is_last=True)
    assert how is Strategy.E and point.tolist() == [700.0, 0.0]


def test_strategy_3_picks_d_when_its_detour_is_shorter() -> None:
    user = np.array([500.0, 600.0])
    point, how = new_stop_for(user, A, B, R, is_last=False)
    c = user + R * (B - user) / np.linalg.norm(B - user)
    d = np.array([500.0, 200.0])
    detour = lambda x: np.linalg.norm(x - A) + np.linalg.norm(B - x)  # noqa: E731
    assert detour(d) < detour(c)
    assert how is Strategy.D
    assert point == pytest.approx(d)
    assert np.linalg.norm(point - user) == pytest.approx(R)


def test_strategy_3_picks_c_when_its_detour_is_shorter() -> None:
    user = np.array([1300.0, 500.0])  # the perpendicular's foot (1300, 0) lies beyond B
    point, how = new_stop_for(user, A, B, R, is_last=False)
    c = user + R * (B - user) / np.linalg.norm(B - user)
    d = np.array([1300.0, 100.0])
    detour = lambda x: np.linalg.norm(x - A) + np.linalg.norm(B - x)  # noqa: E731
    assert detour(c) < detour(d)
    assert how is Strategy.C
    assert point == pytest.approx(c)
    assert np.linalg.norm(point - user) == pytest.approx(R)


def test_strategy_3_last_sp_gets_f_on_the_line_to_b() -> None:
    user = np.array([500.0, 600.0])  # D would win here if B were not the last SP
    point, how = new_stop_for(user, A, B, R, is_last=True)
    assert how is Strategy.F
    assert point == pytest.approx(user + R * (B - user) / np.linalg.norm(B - user))
    assert np.linalg.norm(point - user) == pytest.approx(R)


# ---------------------------------------------------------- add_stop_points
def _instance(users: list[list[float]], pairs: list[list[int]] | None = None) -> Instance:
    return Instance(
        users=np.array(users),
        radius=R,
        region=np.array([-2000, -2000, 3000, 3000], dtype=float),
        pairs=np.array(pairs or [], dtype=np.int64).reshape(-1, 2),
    )


STOPS = np.array([[100.0, 0.0], [1000.0, 0.0]])  # A and B (the last SP); the origin is (0, 0)
STOPS3 = np.array([[100.0, 0.0], [1000.0, 0.0], [1900.0, 0.0]])  # A, B and a last SP after B
AT_STOPS3 = [[100.0, 10.0], [1000.0, 10.0], [1900.0, 10.0]]  # users that the SPs cover


def test_step4_e_keeps_the_trajectory_length() -> None:
    inst = _instance([[100.0, 10.0], [1000.0, 10.0], [550.0, 300.0]])
    added, traj = add_stop_points(inst, STOPS, [0, 1], d2d=False)
    assert [a.strategy for a in added] == [Strategy.E]
    assert added[0].point.tolist() == [550.0, 0.0] and added[0].user == 2
    assert traj == [0, 2, 1]
    everything = np.vstack([STOPS, added[0].point])
    assert path_length(inst.origin, everything[traj]) == pytest.approx(
        path_length(inst.origin, STOPS)
    )
    assert verify(inst, everything).all_served


def test_step4_farther_user_gets_d_at_distance_r() -> None:
    inst = _instance([*AT_STOPS3, [550.0, 700.0]])
    added, traj = add_stop_points(inst, STOPS3, [0, 1, 2], d2d=False)
    assert [a.strategy for a in added] == [Strategy.D]
    assert added[0].point == pytest.approx([550.0, 300.0])
    assert np.linalg.norm(added[0].point - inst.users[3]) == pytest.approx(R)
    assert traj == [0, 3, 1, 2]  # the detour A -> D -> B


def test_step4_user_past_the_last_sp_gets_f_after_b() -> None:
    inst = _instance([[100.0, 10.0], [1000.0, 10.0], [1600.0, 500.0]])
    added, traj = add_stop_points(inst, STOPS, [0, 1], d2d=False)
    assert [a.strategy for a in added] == [Strategy.F]
    u = inst.users[2]
    assert added[0].point == pytest.approx(u + R * (STOPS[1] - u) / np.linalg.norm(STOPS[1] - u))
    assert traj == [0, 1, 2]  # F appended after B


def test_step4_covered_partner_means_no_new_sp_in_d2d_mode() -> None:
    # user 2 (uncovered) is paired with user 0 (covered): strategy 1
    inst = _instance([[100.0, 10.0], [1000.0, 10.0], [550.0, 300.0]], pairs=[[0, 2]])
    added, traj = add_stop_points(inst, STOPS, [0, 1], d2d=True)
    assert added == [] and traj == [0, 1]
    added_strict, _ = add_stop_points(inst, STOPS, [0, 1], d2d=False)
    assert len(added_strict) == 1


def test_step4_a_new_sp_that_covers_others_adds_nothing_for_them() -> None:
    inst = _instance(
        [[100.0, 10.0], [1000.0, 10.0], [550.0, 300.0], [560.0, 320.0], [540.0, -390.0]]
    )
    added, _ = add_stop_points(inst, STOPS, [0, 1], d2d=False)
    assert len(added) == 1  # E = (550, 0) covers all three
    assert verify(inst, np.vstack([STOPS, added[0].point])).all_served


def test_step4_handles_the_user_nearest_the_trajectory_first() -> None:
    inst = _instance([[100.0, 10.0], [1000.0, 10.0], [550.0, 1200.0], [550.0, 300.0]])
    added, _ = add_stop_points(inst, STOPS, [0, 1], d2d=False)
    assert [a.user for a in added] == [3, 2]
    by_index, _ = add_stop_points(inst, STOPS, [0, 1], d2d=False, user_order="index")
    assert [a.user for a in by_index] == [2, 3]


def test_step4_current_segments_follow_the_updated_trajectory() -> None:
    # User 3 (handled first, by index) gets D = (550, 300); user 4 is 380 m from the new
    # segment A -> D but more than R from A, D and the initial segment AB.
    mid, normal = np.array([325.0, 150.0]), np.array([-300.0, 450.0]) / np.hypot(300.0, 450.0)
    inst = _instance([*AT_STOPS3, [550.0, 700.0], (mid + 380.0 * normal).tolist()])
    kw = {"d2d": False, "user_order": "index"}
    initial, _ = add_stop_points(inst, STOPS3, [0, 1, 2], segments="initial", **kw)  # type: ignore[arg-type]
    current, _ = add_stop_points(inst, STOPS3, [0, 1, 2], segments="current", **kw)  # type: ignore[arg-type]
    assert initial[0].strategy is Strategy.D and initial[0].point == pytest.approx([550.0, 300.0])
    assert initial[1].strategy in (Strategy.C, Strategy.D)
    assert [a.strategy for a in current] == [Strategy.D, Strategy.E]
    assert current[1].point == pytest.approx(mid)


def test_step4_origin_leg_is_a_segment_unless_told_otherwise() -> None:
    stops = np.array([[1000.0, 0.0], [1900.0, 0.0], [1900.0, 900.0]])
    inst = _instance([[1000.0, 10.0], [1900.0, 10.0], [1900.0, 890.0], [500.0, 300.0]])
    with_leg, traj = add_stop_points(inst, stops, [0, 1, 2], d2d=False)
    assert with_leg[0].strategy is Strategy.E and with_leg[0].point.tolist() == [500.0, 0.0]
    assert with_leg[0].a.tolist() == [0.0, 0.0] and traj == [3, 0, 1, 2]
    without, _ = add_stop_points(inst, stops, [0, 1, 2], d2d=False, origin_leg=False)
    assert without[0].strategy in (Strategy.C, Strategy.D)
    assert without[0].a.tolist() == [1000.0, 0.0]


def test_step4_uses_each_users_own_radius() -> None:
    users = np.array([*AT_STOPS3, [550.0, 300.0]])
    inst = Instance(
        users=users,
        user_radii=np.array([400.0, 400.0, 400.0, 250.0]),
        region=np.array([0, 0, 2000, 2000], dtype=float),
    )
    added, _ = add_stop_points(inst, STOPS3, [0, 1, 2], d2d=False)
    assert added[0].strategy is Strategy.D
    assert added[0].point == pytest.approx([550.0, 50.0])


# ------------------------------------------------------------ initial centres
def test_initial_centres_meet_d_gamma_when_they_can() -> None:
    inst = paper_setting(seed=3)
    for k in (3, 4, 5):
        dg = d_gamma(inst.area, k)
        centres, met = initial_centres(inst.users, k, dg, seed=7)
        gaps = np.linalg.norm(centres[:, None] - centres[None], axis=2)[np.triu_indices(k, 1)]
        assert gaps.min() >= met - 1e-9 and met <= dg
    assert d_gamma(4e6, 4) == pytest.approx(1000.0)


def test_initial_centres_relax_d_gamma_when_the_rule_cannot_be_met() -> None:
    users = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0]])
    centres, met = initial_centres(users, 4, 1000.0, seed=0)
    assert met < 1000.0 and len({tuple(c) for c in centres}) == 4


# ----------------------------------------------------------------- plans
def test_same_seed_same_plan_and_params_recorded() -> None:
    inst = paper_setting(seed=1)
    p1, p2 = kmeans_plan(inst, k=4, seed=5), kmeans_plan(inst, k=4, seed=5)
    assert np.array_equal(p1.stops, p2.stops)
    assert p1.params["K"] == 4 and p1.params["d_gamma"] == pytest.approx(1000.0)


@pytest.mark.parametrize("d2d", [True, False])
def test_every_plan_passes_verify_in_its_mode(d2d: bool) -> None:
    for seed in range(6):
        for distribution in ("hppp", "clustered"):
            inst = paper_setting(seed=seed, distribution=distribution)
            plan = kmeans_plan(inst, d2d=d2d, seed=seed)
            assert plan.status is Status.FEASIBLE
            assert verify(inst, plan.stops, d2d=d2d).all_served
            for p in plan.sweep:
                assert verify(inst, p.stops, d2d=d2d).all_served
                assert p.n_stops == p.initial_stops.shape[0] + len(p.added)


def test_sweep_starts_at_3_stops_at_full_initial_coverage_and_returns_the_best() -> None:
    inst = paper_setting(seed=2)
    plan = kmeans_plan(inst, d2d=True)
    ks = [p.params["K"] for p in plan.sweep]
    assert ks == list(range(3, 3 + len(ks)))
    assert plan.sweep[-1].initial_coverage.all_served
    assert not any(p.initial_coverage.all_served for p in plan.sweep[:-1])
    best = min(plan.sweep, key=lambda p: (p.n_stops, p.length))
    assert (plan.n_stops, plan.length) == (best.n_stops, best.length)
    capped = kmeans_sweep(inst, k_max=3, d2d=True)
    assert len(capped) == 1


def test_final_path_insert_keeps_l_i_when_only_e_is_added() -> None:
    # three tight clusters (K = 3 puts one SP on each) and one lone user 30 m off the leg
    # between the two lower clusters: it is within R of that leg, far from every SP, so
    # strategy E (and only E) adds its foot on the leg, and inserting it leaves L_i as it is
    rng = np.random.default_rng(0)
    clusters = [np.array(c) + rng.uniform(-10, 10, size=(20, 2))
                for c in ([500, 500], [1500, 500], [1500, 1500])]
    users = np.vstack([*clusters, [[1000.0, 530.0]]])
    inst = Instance(users=users, radius=100.0, region=[0, 0, 2000, 2000])
    for seed in range(3):
        plan = kmeans_plan(inst, k=3, seed=seed, final_path="insert", d2d=True)
        assert [a.strategy for a in plan.added] == [Strategy.E]  # the branch under test ran
        assert plan.added[0].user == 60
        assert plan.L_f == pytest.approx(plan.L_i, rel=1e-12)
        assert verify(inst, plan.stops, d2d=True).all_served
    for seed in range(2):  # and on the paper's setting, inserting never shortens the path
        plan = kmeans_plan(paper_setting(seed=seed), k=4, seed=seed, final_path="insert", d2d=True)
        assert plan.L_f >= plan.L_i - 1e-6


@given(
    st.lists(
        st.tuples(st.floats(0, 2000), st.floats(0, 2000), st.floats(100, 500)),
        min_size=3,
        max_size=30,
    ),
    st.integers(1, 6),
    st.booleans(),
    st.booleans(),
)
@settings(max_examples=40, deadline=None)
def test_any_instance_any_k_serves_everyone(
    points: list[tuple[float, float, float]], k: int, d2d: bool, per_user: bool
) -> None:
    users = np.array([p[:2] for p in points])
    radii = np.array([p[2] for p in points]) if per_user else np.full(len(points), 300.0)
    pairs = [[i, i + 1] for i in range(0, len(points) - 1, 2)]
    inst = Instance(
        users=users,
        radius=None if per_user else 300.0,
        user_radii=radii if per_user else None,
        region=np.array([0, 0, 2000, 2000], dtype=float),
        pairs=np.array(pairs, dtype=np.int64).reshape(-1, 2),
    )
    if k > len(np.unique(users, axis=0)):
        with pytest.raises(ParameterError):
            kmeans_plan(inst, k=k, d2d=d2d)
        return
    plan = kmeans_plan(inst, k=k, d2d=d2d)
    assert plan.all_served and verify(inst, plan.stops, d2d=d2d).all_served
    for a in plan.added:  # every added SP covers the user it was placed for, with its radius
        assert np.linalg.norm(a.point - inst.users[a.user]) <= radii[a.user] + 1e-6


def test_ten_thousand_users() -> None:
    rng = np.random.default_rng(0)
    inst = Instance(
        users=rng.uniform(0, 2000, (10_000, 2)),
        radius=R,
        region=np.array([0, 0, 2000, 2000], dtype=float),
    )
    plan = kmeans_plan(inst, k=12, d2d=False)
    assert plan.all_served


def test_kmeans_beats_strip_on_average_on_the_paper_setting() -> None:
    """The paper (section 4.2): fewer SPs and a shorter trajectory than the strip baseline."""
    km, sb = [], []
    for seed in range(10):
        inst = paper_setting(seed=seed)
        k, s = kmeans_plan(inst, seed=seed, d2d=True), strip_plan(inst)
        km.append((k.n_stops, k.length))
        sb.append((s.n_stops, s.length))
    km_mean, sb_mean = np.mean(km, axis=0), np.mean(sb, axis=0)
    assert km_mean[0] < sb_mean[0]
    assert km_mean[1] < sb_mean[1]


def test_bad_parameters() -> None:
    inst = paper_setting(seed=0)
    with pytest.raises(ParameterError, match="'k'"):
        kmeans_plan(inst, k=0)
    with pytest.raises(ParameterError, match="segments"):
        kmeans_plan(inst, segments="all")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="k_max"):
        kmeans_plan(inst, k_max=0)
    with pytest.raises(ParameterError, match="'k'"):
        kmeans_plan(inst, k=1000)
    with pytest.raises(ParameterError, match="time_limit"):
        kmeans_plan(inst, time_limit=-1.0)


def test_a_plan_cut_by_its_time_limit_says_it_is_incomplete() -> None:
    """A limit that has passed before step 4 starts: no SP is added, the sweep stops at K = 3,
    and the plan reports the users it leaves (verify's count), never full coverage."""
    rng = np.random.default_rng(1)
    inst = Instance(
        users=rng.uniform(0, 2000, (3_000, 2)), radius=R, region=np.array([0, 0, 2000, 2000.0])
    )
    plan = kmeans_plan(inst, time_limit=1e-9)
    assert plan.params["cut_by_time"] and plan.params["K"] == 3 and len(plan.sweep) == 1
    assert plan.added == () or len(plan.added) == 0
    assert plan.status is Status.INCOMPLETE and not plan.all_served
    assert not verify(inst, plan.stops).all_served
    full = kmeans_plan(inst, k=3)
    assert full.all_served and not full.params["cut_by_time"] and len(full.added) > 0


def _step4_reference(
    inst: Instance, stops: np.ndarray, order: list[int], d2d: bool
) -> list[tuple[int, tuple[float, float]]]:
    """Step 4 with fixed (initial) segments written the plain way: every SP recomputes the
    unserved users and their distances to every segment (O(n s) per SP)."""
    pts = [inst.origin, *stops[order]]
    a, b = np.array(pts[:-1]), np.array(pts[1:])
    covered = np.array(verify(inst, stops).covered)
    out = []
    while True:
        served = covered | (d2d & (inst.partner >= 0) & covered[np.maximum(inst.partner, 0)])
        pending = np.flatnonzero(~served)
        if not pending.size:
            return out
        d, _ = segment_distances(inst.users[pending], a, b)
        seg = np.argmin(d, axis=1)
        j = int(np.argmin(d[np.arange(pending.size), seg]))
        u, s_ = int(pending[j]), int(seg[j])
        point, _ = new_stop_for(
            inst.users[u], a[s_], b[s_], float(inst.radii[u]), is_last=s_ == len(order) - 1
        )
        out.append((u, (float(point[0]), float(point[1]))))
        covered |= np.linalg.norm(inst.users - point, axis=1) <= inst.radii + DEFAULT_TOL
        covered[u] = True


@pytest.mark.parametrize("d2d", [False, True])
def test_step4_queue_matches_the_plain_loop(d2d: bool) -> None:
    """add_stop_points walks one sorted queue and updates coverage by KD-tree queries; the
    plain loop above must add the same SPs for the same users in the same order."""
    for seed in range(3):
        inst = paper_setting(seed=seed, n_pairs=60)
        rng = np.random.default_rng(seed)
        stops = rng.uniform(0, 2000, (3, 2))
        order = [2, 0, 1]
        added, _ = add_stop_points(inst, stops, order, d2d=d2d)
        got = [(a.user, (float(a.point[0]), float(a.point[1]))) for a in added]
        assert got == _step4_reference(inst, stops, order, d2d) and len(got) > 3


@pytest.mark.parametrize("d2d", [True, False])
def test_never_fewer_sps_than_the_milp_bound_in_the_same_mode(d2d: bool) -> None:
    import disk_cover.cover.milp as milp

    for seed in range(4):
        for distribution in ("hppp", "clustered"):
            inst = paper_setting(seed=seed, distribution=distribution, n_pairs=15)
            plan = kmeans_plan(inst, d2d=d2d, seed=seed)
            exact = milp.solve_milp(inst, d2d=d2d, time_limit=60.0)
            assert exact.bound is not None and exact.bound_scope == "P1"
            assert plan.n_stops >= exact.bound


def test_options_are_validated_once_and_give_the_same_plan_as_keywords() -> None:
    inst = paper_setting(seed=4)
    opts = KMeansOptions(k=4, d2d=True, seed=2, final_path="insert")
    by_options = kmeans_plan(inst, options=opts)
    by_keywords = kmeans_plan(inst, k=4, d2d=True, seed=2, final_path="insert")
    assert np.array_equal(by_options.stops, by_keywords.stops)
    assert by_options.d2d and by_options.params["final_path"] == "insert"
    assert kmeans_plan(inst, k=4).d2d is False  # strict by default, as everywhere
    swept = kmeans_sweep(inst, opts, k_max=3)
    assert [p.params["K"] for p in swept] == [3]
    with pytest.raises(ParameterError, match="init_relax"):
        KMeansOptions(init_relax=1.5)
    with pytest.raises(ParameterError, match="user_order"):
        KMeansOptions(user_order="random")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        KMeansOptions(4)  # type: ignore[misc]  # keyword-only


def test_plan_stats_count_what_verify_and_step_4_found() -> None:
    inst = paper_setting(seed=1)
    plan = kmeans_plan(inst, k=5, d2d=True, seed=1)
    stats = plan.stats
    assert stats["stops"] == plan.n_stops == stats["initial_stops"] + stats["added_stops"]
    assert stats["via_partner"] == verify(inst, plan.stops, d2d=True).n_via_partner
    assert sum(stats[f"strategy_{s.value}"] for s in Strategy) == len(plan.added)
    assert plan.objective == plan.n_stops and plan.bound is None and plan.gap is None
