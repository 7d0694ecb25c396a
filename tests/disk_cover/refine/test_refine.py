"""refine_path: known answers, never longer, never breaks coverage, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from disk_cover import Instance, ParameterError, Status, verify
from disk_cover.path.plan import path_length, plan_path
from disk_cover.refine.socp import refine_path


def _grid_cover(side: float, radius: float) -> np.ndarray:
    """Stops on a square grid whose cells (spacing radius * sqrt 2) the disks cover."""
    step = radius * np.sqrt(2.0) * 0.999
    k = int(np.ceil(side / step))
    g = (np.arange(k) + 0.5) * side / k
    return np.array([[x, y] for x in g for y in g])


def _instance(seed: int, n: int, *, pairs: bool, radii: bool = False) -> Instance:
    rng = np.random.default_rng(seed)
    users = rng.uniform(0, 2000, (n, 2))
    p = np.arange(n - n % 2).reshape(-1, 2) if pairs else np.zeros((0, 2), dtype=np.int64)
    user_radii = rng.uniform(380, 400, n) if radii else None
    return Instance(users=users, radius=400.0, pairs=p, user_radii=user_radii,
                    region=np.array([0, 0, 2000, 2000.0]))


# ------------------------------------------------------------- known answers
def test_one_user_the_stop_moves_to_the_disk_edge() -> None:
    inst = Instance(users=np.array([[100.0, 0.0]]), radius=50.0)
    r = refine_path(inst, [[100.0, 0.0]], [0])
    assert r.initial_length == pytest.approx(100.0)
    edge = 50.0 * (1 - 1e-6)  # the model's radius is shrunk by 1e-6 (module doc)
    assert r.length == pytest.approx(100.0 - edge, abs=1e-6)
    assert r.coverage.all_served and r.status is Status.FEASIBLE
    closed = refine_path(inst, [[100.0, 0.0]], [0], closed=True)
    assert closed.length == pytest.approx(2 * (100.0 - edge), abs=1e-6)  # 2 * (100 - 50)


def test_collinear_users_give_the_distance_to_the_far_disk() -> None:
    inst = Instance(users=np.array([[100.0, 0.0], [200.0, 0.0]]), radius=10.0)
    r = refine_path(inst, [[100.0, 0.0], [200.0, 0.0]], [0, 1], reorder=None)
    assert r.length == pytest.approx(190.0, abs=1e-4)
    assert verify(inst, r.stops).all_served


def test_d2d_only_one_member_of_a_pair_constrains() -> None:
    users = np.array([[100.0, 0.0], [0.0, 300.0]])
    inst = Instance(users=users, radius=20.0, pairs=np.array([[0, 1]]))
    # both members covered: the one whose disk comes nearer the path binds
    both = refine_path(inst, users, [0, 1], d2d=True)
    assert both.length == pytest.approx(80.0, abs=1e-4)
    assert both.coverage.all_served and both.coverage.d2d
    strict = refine_path(inst, users, [0, 1], d2d=False)
    assert strict.length > both.length + 100  # strict must reach both disks
    # only the far member covered: it is the one assigned
    far = refine_path(inst, users[[1]], [0], d2d=True)
    assert far.length == pytest.approx(280.0, abs=1e-4)
    assert far.coverage.n_via_partner == 1


# ------------------------------------------------------- invariants at scale
@settings(max_examples=6, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10_000), d2d=st.booleans(), radii=st.booleans())
def test_never_longer_never_uncovers(seed: int, d2d: bool, radii: bool) -> None:
    inst = _instance(seed, 300, pairs=True, radii=radii)
    rng = np.random.default_rng(seed)
    stops = _grid_cover(2000.0, 380.0) + rng.uniform(-5, 5, (16, 2))
    assert verify(inst, stops, d2d=d2d).all_served
    order = rng.permutation(stops.shape[0])  # a poor order, so there is something to gain
    r = refine_path(inst, stops, order, d2d=d2d, path_time_limit=0.2)
    assert r.length <= r.initial_length
    assert r.initial_length == pytest.approx(path_length(inst.origin, stops, order))
    assert r.length == pytest.approx(path_length(inst.origin, r.stops, r.order))
    assert sorted(r.order.tolist()) == list(range(stops.shape[0]))
    assert r.stops.shape == stops.shape
    assert verify(inst, r.stops, d2d=d2d).all_served
    assert r.coverage.all_served and r.coverage.d2d == d2d


@pytest.mark.parametrize("d2d", [False, True])
def test_refines_an_optimal_order_and_is_fast_at_thousands_of_users(d2d: bool) -> None:
    inst = _instance(3, 5000, pairs=True)
    stops = _grid_cover(2000.0, 400.0)
    plan = plan_path(inst.origin, stops, method="exact")
    r = refine_path(inst, stops, plan.order, d2d=d2d, path_time_limit=0.3)
    assert r.length < plan.length  # the grid's stops sit deep inside their disks
    assert verify(inst, r.stops, d2d=d2d).all_served
    assert r.constrained_users < inst.n  # the convex-hull cut removed the inner users
    assert r.socp_failures == 0


def test_closed_tour() -> None:
    inst = _instance(8, 200, pairs=False)
    stops = _grid_cover(2000.0, 400.0)
    plan = plan_path(inst.origin, stops, method="exact", closed=True)
    r = refine_path(inst, stops, plan.order, closed=True, path_time_limit=0.2)
    assert r.closed and r.length <= plan.length
    assert r.length == pytest.approx(path_length(inst.origin, r.stops, r.order, closed=True))
    assert verify(inst, r.stops).all_served


def test_solver_failure_falls_back_to_the_input(monkeypatch: pytest.MonkeyPatch) -> None:
    import types

    import clarabel

    class Failing:  # Clarabel returning no finite point (as on a numerical failure)
        def __init__(self, P: object, q: np.ndarray, *args: object) -> None:
            self.n = len(q)

        def solve(self) -> object:
            return types.SimpleNamespace(x=[float("nan")] * self.n, z=[])

    monkeypatch.setattr(clarabel, "DefaultSolver", Failing)
    inst = _instance(4, 100, pairs=False)
    stops = _grid_cover(2000.0, 400.0)
    r = refine_path(inst, stops, np.arange(stops.shape[0]), reorder=None)
    assert r.socp_failures == r.socp_solves >= 1
    assert np.array_equal(r.stops, stops) and r.length == r.initial_length


def test_stops_on_the_disk_boundary_stay_valid() -> None:
    """Stops exactly at circle intersections (as the exact MILP's candidates are)."""
    users = np.array([[0.0, 300.0], [600.0, 300.0], [300.0, 0.0], [300.0, 600.0]])
    inst = Instance(users=users, radius=300.0)
    stops = np.array([[300.0, 300.0]])  # on all four circles
    r = refine_path(inst, stops, [0])
    assert r.length <= r.initial_length
    assert verify(inst, r.stops).all_served


# --------------------------------------------------------------- bad input
def test_refuses_stops_that_do_not_serve_everyone() -> None:
    inst = Instance(users=np.array([[0.0, 0.0], [1000.0, 0.0]]), radius=10.0)
    with pytest.raises(ParameterError, match="unserved"):
        refine_path(inst, [[0.0, 0.0]], [0])


def test_refuses_a_bad_order() -> None:
    inst = Instance(users=np.array([[0.0, 0.0], [50.0, 0.0]]), radius=10.0)
    stops = [[0.0, 0.0], [50.0, 0.0]]
    for bad in ([0], [0, 0], [1, 2], [[0, 1]]):
        with pytest.raises(ParameterError, match="order"):
            refine_path(inst, stops, bad)
    with pytest.raises(ParameterError, match="reorder"):
        refine_path(inst, stops, [0, 1], reorder="magic")
    with pytest.raises(ParameterError, match="stops"):
        refine_path(inst, [[np.nan, 0.0], [50.0, 0.0]], [0, 1])


def test_no_stops_for_no_path() -> None:
    inst = Instance(users=np.array([[0.0, 0.0]]), radius=10.0)
    with pytest.raises(ParameterError, match="unserved"):
        refine_path(inst, np.zeros((0, 2)), [])


def test_same_inputs_same_refinement_and_the_result_protocol() -> None:
    inst = _instance(11, 60, pairs=True)
    stops = _grid_cover(2000.0, 400.0)
    order = plan_path(inst.origin, stops, method="nearest").order
    one = refine_path(inst, stops, order, d2d=True)
    two = refine_path(inst, stops, order, d2d=True)
    assert np.array_equal(one.stops, two.stops) and np.array_equal(one.order, two.order)
    assert one.length == two.length and dict(one.stats) == dict(two.stats)
    assert one.objective == one.length < one.initial_length
    assert one.bound is None and one.gap is None and one.status is Status.FEASIBLE
    assert one.rounds == one.stats["rounds"] >= 1
    assert one.socp_solves == one.stats["socp_solves"] >= one.rounds


def test_bad_path_time_limit() -> None:
    inst = Instance(users=np.array([[100.0, 0.0]]), radius=50.0)
    with pytest.raises(ParameterError, match="path_time_limit"):
        refine_path(inst, [[100.0, 0.0]], [0], path_time_limit=-1.0)
