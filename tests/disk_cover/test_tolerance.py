"""The one tolerance policy (disk_cover.tolerance): verify's band, certificates that verify
cannot contradict, and OPTIMAL thresholds that agree between the trajectory solvers and
result.py (the issue's 5-target repro raised InternalError before)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bench.trajectory_tolerance import run_all
from disk_cover import Instance, verify
from disk_cover.cover.bounds import check_lp_dual, check_packing, lp_bound, packing_bound
from disk_cover.cover.fast import fast_cover
from disk_cover.errors import InternalError
from disk_cover.path.length_bounds import exact_trajectory
from disk_cover.result import check_result
from disk_cover.status import Status
from disk_cover.tolerance import CHECK_TOL, COVER_TOL, LENGTH_RTOL

# offsets beyond tangency: on it, inside verify's band, at its edge, inside the
# certificates' band only, and beyond both
BAND = [0.0, 1e-9, 1e-7, 5e-7, 9.9e-7, 1e-6, 1.5e-6, 2e-6, 2.1e-6, 3e-6, 4e-6, 4.1e-6, 1e-5, 1e-3]


def test_the_issues_trajectory_is_optimal_within_the_one_tolerance() -> None:
    res = exact_trajectory([0, 0], [[10, 30], [20, 10], [30, 10], [30, 20], [40, 40]], [2] * 5,
                           closed=False)
    assert res.status is Status.OPTIMAL and res.length is not None
    assert res.lower.value >= res.length * (1 - LENGTH_RTOL)
    assert res.lower.value < res.length  # inside the band: 1e-9 would have refused it


def test_check_result_compares_counts_exactly_and_lengths_within_the_policy() -> None:
    check_result("t", Status.OPTIMAL, 100.0, 100.0 * (1 - 0.5 * LENGTH_RTOL))
    with pytest.raises(InternalError, match="below"):
        check_result("t", Status.OPTIMAL, 100.0, 100.0 * (1 - 2 * LENGTH_RTOL))
    with pytest.raises(InternalError, match="above"):
        check_result("t", Status.FEASIBLE, 100.0, 100.0 * (1 + 2 * LENGTH_RTOL))
    with pytest.raises(InternalError, match="below"):  # 4 999 999 of 5 000 000 is not optimal
        check_result("t", Status.OPTIMAL, 5_000_000, 4_999_999)


def test_two_dozen_random_trajectories_keep_the_policy() -> None:
    tally = run_all(24, 0, 1)  # bench.trajectory_tolerance runs 500
    assert tally.errors == [] and tally.violations == []
    assert tally.exact_optimal >= 20 and tally.shortest_optimal >= 20


@given(r=st.floats(1.0, 500.0), delta=st.sampled_from(BAND), angle=st.floats(0.0, math.pi))
def test_a_stop_at_r_plus_delta_is_served_exactly_within_cover_tol(
    r: float, delta: float, angle: float
) -> None:
    user = np.array([[3.0, -7.0]])
    stop = user + (r + delta) * np.array([[math.cos(angle), math.sin(angle)]])
    served = verify(Instance(users=user, radius=r), stop).all_served
    if delta <= 0.9 * COVER_TOL:
        assert served
    if delta >= 1.1 * COVER_TOL:
        assert not served


@settings(max_examples=40)
@given(r=st.floats(1.0, 500.0), delta=st.sampled_from(BAND), angle=st.floats(0.0, math.pi))
def test_no_certificate_is_contradicted_by_a_cover_verify_accepts(
    r: float, delta: float, angle: float
) -> None:
    # two users 2r + delta apart, and a third far away; the midpoint serves the pair when
    # delta is within 2 COVER_TOL
    d = np.array([math.cos(angle), math.sin(angle)])
    users = np.array([[0.0, 0.0], (2 * r + delta) * d, [10 * r, 10 * r]])
    inst = Instance(users=users, radius=r)
    mid = np.vstack([users[:2].mean(axis=0), users[2]])
    mid_ok = verify(inst, mid).all_served
    if delta <= 1.8 * COVER_TOL:
        assert mid_ok
    pack = packing_bound(inst)
    assert check_packing(inst, pack.users)
    lp = lp_bound(inst)
    proven = check_lp_dual(inst, lp.rows, lp.y)
    assert proven is not None and proven == lp.value
    if mid_ok:  # a verified 2-stop cover: nothing may prove 3
        assert pack.value <= 2 and proven <= 2
        assert not check_packing(inst, [0, 1, 2])
        assert check_lp_dual(inst, np.array([0, 1, 2]), np.ones(3)) is None
    if delta > 2 * CHECK_TOL * 1.01:  # beyond the certificates' band the bound is tight
        assert check_packing(inst, [0, 1, 2]) and pack.value == 3
    res = fast_cover(inst)
    assert verify(inst, res.stops).all_served and res.objective >= res.bound
    assert res.bound <= (2 if mid_ok else 3)


@given(r=st.floats(1.0, 100.0), delta=st.sampled_from(BAND))
def test_three_users_around_one_point_prove_no_more_than_one_stop(r: float, delta: float) -> None:
    ang = np.array([0.0, 2.1, 4.0])
    users = (r + delta) * np.column_stack([np.cos(ang), np.sin(ang)])
    inst = Instance(users=users, radius=r)
    centre_ok = verify(inst, [[0.0, 0.0]]).all_served
    lp = lp_bound(inst)
    proven = check_lp_dual(inst, lp.rows, lp.y)
    assert proven is not None
    if centre_ok:
        assert proven <= 1 and packing_bound(inst).value <= 1
        assert check_lp_dual(inst, np.array([0, 1]), np.array([0.6, 0.6])) is None
