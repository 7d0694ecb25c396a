"""Proven trajectory length bounds: validity against known optima, the checker's refusals,
the branch-and-bound against brute force over all orders."""

from __future__ import annotations

import dataclasses
import itertools

import cvxpy as cp
import numpy as np
import pytest

from disk_cover.errors import InternalError, ParameterError
from disk_cover.path.length_bounds import (
    check_length_bound,
    exact_trajectory,
    hover_stops,
    length_lower_bound,
)
from disk_cover.path.targets import as_targets, essential_groups
from disk_cover.status import Status


class _Brute:
    """Shortest trajectory through k disks in a given order: a cvxpy model with the disks
    as parameters (built once), solved for every order."""

    def __init__(self, origin: np.ndarray, k: int, closed: bool) -> None:
        self.c = cp.Parameter((k, 2))
        self.r = cp.Parameter(k, nonneg=True)
        q = cp.Variable((k, 2))
        o = origin.reshape(1, 2)
        pts = cp.vstack([o, q, o] if closed else [o, q])
        cons = [cp.norm(q[j] - self.c[j]) <= self.r[j] for j in range(k)]
        self.prob = cp.Problem(cp.Minimize(cp.sum(cp.norm(pts[1:] - pts[:-1], axis=1))), cons)

    def best(self, centres: np.ndarray, radii: np.ndarray) -> float:
        out = np.inf
        for perm in itertools.permutations(range(centres.shape[0])):
            self.c.value, self.r.value = centres[list(perm)], radii[list(perm)]
            out = min(out, self.prob.solve(solver=cp.CLARABEL))
        return float(out)


def _line(closed: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    centres = np.array([[10.0, 0.0], [30.0, 0.0], [20.0, 0.0]])
    radii = np.ones(3)
    opt = 29.0 * (2 if closed else 1)  # fly to the far disk's near edge (and back)
    return np.zeros(2), centres, radii, opt


@pytest.mark.parametrize("closed", [False, True])
def test_line_optimum_in_closed_form(closed: bool) -> None:
    o, c, r, opt = _line(closed)
    res = exact_trajectory(o, c, r, closed=closed)
    assert res.status is Status.OPTIMAL
    assert res.length == pytest.approx(opt, rel=1e-7)
    assert res.bound <= opt * (1 + 1e-9)
    assert res.bound >= opt * (1 - 1e-6)
    quick = length_lower_bound(o, c, r, closed=closed, node_limit=0)
    assert quick.method == "disjoint-disks" and 0 < quick.value <= opt * (1 + 1e-9)


@pytest.mark.parametrize("closed", [False, True])
def test_two_and_three_disks_never_above_brute_force(closed: bool) -> None:
    rng = np.random.default_rng(3)
    for k in (2, 3):
        c, r = rng.uniform(0, 100, (k, 2)), rng.uniform(2, 15, k)
        opt = _Brute(np.zeros(2), k, closed).best(c, r)
        for limit in (0, 1, None):
            b = length_lower_bound([0, 0], c, r, closed=closed, node_limit=limit)
            assert b.value <= opt * (1 + 1e-7)
        assert b.value == pytest.approx(opt, rel=1e-6)


@pytest.mark.parametrize(("closed", "k"), [(False, 6), (True, 5)])
def test_bnb_matches_brute_force(closed: bool, k: int) -> None:
    rng = np.random.default_rng(11)
    c, r = rng.uniform(0, 100, (k, 2)), rng.uniform(3, 10, k)
    opt = _Brute(np.array([50.0, -20.0]), k, closed).best(c, r)
    res = exact_trajectory([50.0, -20.0], c, r, closed=closed)
    assert res.status is Status.OPTIMAL
    assert res.length == pytest.approx(opt, rel=1e-6)
    assert res.points is not None and res.points.shape[1] == 2
    assert res.stats["socps"] > 1


def _d2d_case() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # Two far users, each paired with a near one: d2d serves each pair by its near member.
    c = np.array([[100.0, 0.0], [10.0, 0.0], [0.0, 100.0], [0.0, 10.0]])
    return c, np.full(4, 3.0), np.array([0, 0, 1, 1])


def test_d2d_groups_lower_the_bound() -> None:
    c, r, groups = _d2d_case()
    strict = exact_trajectory([0, 0], c, r)
    d2d = exact_trajectory([0, 0], c, r, groups=groups)
    assert strict.status is Status.OPTIMAL and d2d.status is Status.OPTIMAL
    assert d2d.length < 0.5 * strict.length
    assert d2d.bound <= d2d.length * (1 + 1e-9) and strict.bound > d2d.length


def test_essential_groups_drop_dominated_and_origin_disks() -> None:
    c = np.array([[50.0, 0.0], [52.0, 0.0], [0.0, 1.0], [80.0, 80.0], [80.0, 80.0]])
    r = np.array([10.0, 2.0, 5.0, 4.0, 4.0])
    kept = essential_groups(as_targets([0, 0], c, r)).tolist()
    # 0 contains 1; 2 contains the origin; 3 and 4 coincide (the lower index is kept).
    assert kept == [1, 3]


def _tampered(bound, **changes):
    return dataclasses.replace(bound, **changes)


def test_checker_rejects_tampered_tree() -> None:
    rng = np.random.default_rng(5)
    c, r = rng.uniform(0, 100, (6, 2)), rng.uniform(3, 8, 6)
    b = length_lower_bound([0, 0], c, r)
    assert b.method == "branch-and-bound"
    assert check_length_bound([0, 0], c, r, b) == pytest.approx(b.value, rel=1e-9)
    with pytest.raises(InternalError):
        check_length_bound([0, 0], c, r, _tampered(b, value=b.value * 1.01))
    leaves = list(b.certificate["leaves"])
    with pytest.raises(InternalError, match="missing"):  # a missing leaf
        cert = {**b.certificate, "leaves": leaves[1:]}
        check_length_bound([0, 0], c, r, _tampered(b, certificate=cert))
    seq, u = next((s, u) for s, u in leaves if len(s) >= 2)
    wrong = [(s[::-1] if s == seq else s, uu) for s, uu in leaves]  # a wrong order
    with pytest.raises(InternalError):
        check_length_bound([0, 0], c, r, _tampered(b, certificate={**b.certificate, "leaves": wrong}))
    zero = [(s, np.zeros_like(uu)) for s, uu in leaves]  # duals that prove nothing
    with pytest.raises(InternalError, match="proves"):
        check_length_bound([0, 0], c, r, _tampered(b, certificate={**b.certificate, "leaves": zero}))


def test_checker_rejects_tampered_subset() -> None:
    o, c, r, opt = _line(False)
    b = length_lower_bound(o, c, r, node_limit=0)
    assert check_length_bound(o, c, r, b) == pytest.approx(b.value)
    with pytest.raises(InternalError):
        check_length_bound(o, c, r, _tampered(b, value=b.value + 1.0))
    with pytest.raises(InternalError):
        check_length_bound(o, c, r, _tampered(b, certificate={"subset": [0, 0]}))


def test_upper_prunes_and_limits_cut_short() -> None:
    rng = np.random.default_rng(8)
    c, r = rng.uniform(0, 100, (8, 2)), rng.uniform(2, 6, 8)
    full = exact_trajectory([0, 0], c, r)
    assert full.status is Status.OPTIMAL and full.length is not None
    pruned = exact_trajectory([0, 0], c, r, upper=full.length)
    assert pruned.bound >= full.length * (1 - 1e-6)
    assert pruned.stats["nodes"] <= full.stats["nodes"]
    cut = exact_trajectory([0, 0], c, r, node_limit=1)
    assert cut.status is Status.TIME_LIMIT and cut.bound <= full.length * (1 + 1e-9)


def test_bad_input_names_the_field() -> None:
    with pytest.raises(ParameterError, match="radii"):
        length_lower_bound([0, 0], [[1, 1]], [-1.0])
    with pytest.raises(ParameterError, match="groups"):
        length_lower_bound([0, 0], [[1, 1]], [1.0], groups=[0.5])
    with pytest.raises(ParameterError, match="time_limit"):
        exact_trajectory([0, 0], [[1, 1]], [1.0], time_limit=-1)


@pytest.mark.parametrize("closed", [False, True])
def test_hover_stops_serve_every_group_at_the_same_length(closed: bool) -> None:
    rng = np.random.default_rng(21)
    c, r = rng.uniform(0, 100, (9, 2)), rng.uniform(4, 12, 9)
    res = exact_trajectory([0, 0], c, r, closed=closed)
    assert res.stops is not None and res.points is not None
    o = np.zeros((1, 2))
    poly = np.vstack([o, res.stops, o] if closed else [o, res.stops])
    length = float(np.linalg.norm(np.diff(poly, axis=0), axis=1).sum())
    assert length == pytest.approx(res.length, rel=1e-9)
    reach = np.linalg.norm(c[:, None, :] - res.stops[None], axis=2).min(axis=1)
    assert (reach <= r + 1e-6).all()
    assert res.stops.shape[0] >= res.points.shape[0]


@pytest.mark.parametrize("closed", [False, True])
def test_bnb_matches_brute_force_with_pairs(closed: bool) -> None:
    # Three D2D pairs and a lone user: the optimum over every choice of one disk per group
    # and every order, against the branch-and-bound (children per disk of a group; the
    # closed tour's mirror rule).
    rng = np.random.default_rng(17)
    c, r = rng.uniform(0, 100, (7, 2)), rng.uniform(3, 8, 7)
    groups = np.array([0, 0, 1, 1, 2, 2, 3])
    brute = _Brute(np.zeros(2), 4, closed)
    opt = np.inf
    for pick in itertools.product([0, 1], [2, 3], [4, 5], [6]):
        opt = min(opt, brute.best(c[list(pick)], r[list(pick)]))
    res = exact_trajectory([0, 0], c, r, groups=groups, closed=closed)
    assert res.status is Status.OPTIMAL
    assert res.length == pytest.approx(opt, rel=1e-6)
    assert check_length_bound([0, 0], c, r, res.lower, groups=groups, closed=closed) <= opt * (1 + 1e-9)


def test_points_of_radius_zero_give_the_tsp_optimum() -> None:
    # Radius 0: the tour must pass through the point (CETSP convention), so the optimum
    # is the Euclidean TSP tour, brute-forced here; plus the all-served-at-origin case.
    rng = np.random.default_rng(2)
    c = rng.uniform(0, 50, (6, 2))
    o = np.array([25.0, 25.0])
    tour = min(
        float(np.linalg.norm(np.diff(np.vstack([o, c[list(p)], o]), axis=0), axis=1).sum())
        for p in itertools.permutations(range(6))
    )
    res = exact_trajectory(o, c, np.zeros(6), closed=True)
    assert res.status is Status.OPTIMAL and res.length == pytest.approx(tour, rel=1e-9)
    home = exact_trajectory([0, 0], [[1.0, 0.0], [0.0, 2.0]], [5.0, 5.0])
    assert home.status is Status.OPTIMAL and home.length == 0.0 and home.bound == 0.0


def test_hover_stop_at_the_origin_for_a_group_served_only_there() -> None:
    # The origin is no stop: the disk around it must get one (at no extra length).
    c = np.array([[1.0, 1.0], [40.0, 0.0]])
    r = np.array([3.0, 2.0])
    res = exact_trajectory([0, 0], c, r)
    assert res.stops is not None and res.length == pytest.approx(38.0, rel=1e-9)
    reach = np.linalg.norm(c[:, None, :] - res.stops[None], axis=2).min(axis=1)
    assert (reach <= r + 1e-6).all()


@pytest.mark.parametrize("closed", [False, True])
def test_hover_stops_at_the_origin_when_every_disk_holds_it(closed: bool) -> None:
    # The length-0 trajectory (no visit point): its groups are served at the origin only,
    # so the one stop is the origin (the origin itself is not a stop).
    c, r = np.array([[10.0, 10.0], [20.0, 30.0]]), np.array([50.0, 50.0])
    stops = hover_stops([0, 0], np.zeros((0, 2)), c, r, closed=closed)
    assert stops.shape == (1, 2) and np.allclose(stops, 0.0)
    res = exact_trajectory([0, 0], c, r, closed=closed)
    assert res.length == 0.0 and res.stops is not None and res.stops.shape == (1, 2)


def test_hover_stops_merge_groups_met_at_one_point() -> None:
    # Three disks on one straight leg, overlapping around x = 50: one stop serves all three,
    # where one stop per vertex and per leg-only group would give three.
    c, r = np.array([[45.0, 0.0], [50.0, 3.0], [55.0, -3.0]]), np.array([8.0, 8.0, 8.0])
    stops = hover_stops([0, 0], [[100.0, 0.0]], c, r)
    assert stops.shape[0] == 1
    assert (np.linalg.norm(c - stops[0], axis=1) <= r + 1e-6).all()


def test_cheap_children_never_above_their_fixed_order_optimum() -> None:
    from disk_cover.path import bnb
    from disk_cover.path.fixed_order import solve_fixed_order
    from disk_cover.path.length_check import _dual_bounds

    rng = np.random.default_rng(21)
    for closed in (False, True):
        c, r = rng.uniform(0, 100, (9, 2)), rng.uniform(2, 9, 9)
        t = as_targets([50.0, 50.0], c, r)
        s = bnb._Search(t, essential_groups(t), closed, 3, 1)
        node = s.make((0, 4, 7))
        for g in (2, 5):
            kids = s.cheap_insertions(node, g)
            assert len(kids) == 4  # one disk, k + 1 positions
            for kid in kids:
                assert not kid.solved and kid.lower >= node.lower - 1e-9 * node.lower
                ix = list(kid.sequence)
                opt = solve_fixed_order(t.origin, t.centres[ix], t.radii[ix], closed=closed).length
                assert kid.lower <= opt * (1 + 1e-9)
                # the checker's own g(u) of the cheap duals is the claimed value
                pc = np.vstack([t.origin[None], t.centres[ix]] + ([t.origin[None]] if closed else []))
                pr = np.concatenate([[0.0], t.radii[ix]] + ([[0.0]] if closed else []))
                assert _dual_bounds(pc[None], pr[None], kid.duals[None])[0] == pytest.approx(kid.lower, rel=1e-9)


@pytest.mark.parametrize("closed", [False, True])
def test_one_tree_bound_below_brute_force_and_rechecked(closed: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    from disk_cover.path import disjoint, length_bounds

    monkeypatch.setattr(disjoint, "MAX_SUBSET", 2)  # let it run on a subset of 5
    monkeypatch.setattr(length_bounds, "ONE_TREE_SHARE", 0.0)
    rng = np.random.default_rng(4)
    c, r = rng.uniform(0, 100, (5, 2)), rng.uniform(1, 4, 5)
    opt = _Brute(np.zeros(2), 5, closed).best(c, r)
    t = as_targets([0, 0], c, r)
    b = length_bounds._one_tree(t, essential_groups(t), closed, opt, {})
    assert b.method == "one-tree" and 0.5 * opt < b.value <= opt * (1 + 1e-9)
    assert check_length_bound([0, 0], c, r, b, closed=closed) == pytest.approx(b.value, rel=1e-9)
    with pytest.raises(InternalError, match="proves"):
        check_length_bound([0, 0], c, r, _tampered(b, value=b.value * 1.01), closed=closed)
    short = {**b.certificate, "penalties": b.certificate["penalties"][:-1]}
    with pytest.raises(InternalError, match="penalties"):
        check_length_bound([0, 0], c, r, _tampered(b, certificate=short), closed=closed)
    # any penalties are valid: zero penalties give the plain 1-tree, never above the optimum
    plain = {**b.certificate, "penalties": [0.0] * len(b.certificate["penalties"])}
    assert check_length_bound([0, 0], c, r, _tampered(b, value=0.0, certificate=plain), closed=closed) <= b.value + 1e-9
