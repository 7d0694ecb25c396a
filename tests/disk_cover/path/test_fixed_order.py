"""The one fixed-order SOCP builder (path.fixed_order): its two settings and its form with
several disks on one point, against brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from disk_cover.geometry import route_length
from disk_cover.path.fixed_order import fixed_order_points, solve_fixed_order


def _disk_grid(c: np.ndarray, r: float, n: int = 121) -> np.ndarray:
    g = np.linspace(-r, r, n)
    xy = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    return c + xy[np.linalg.norm(xy, axis=1) <= r]


@pytest.mark.parametrize("closed", [False, True])
def test_the_search_setting_and_the_bound_setting_agree(closed: bool) -> None:
    rng = np.random.default_rng(3)
    c, r, o = rng.uniform(0, 100, (12, 2)), rng.uniform(2, 9, 12), np.array([50.0, 50.0])
    bound = solve_fixed_order(o, c, r, closed=closed)
    search = solve_fixed_order(o, c, r, closed=closed, tol=None, bound=False)
    assert search.solved and bound.solved and search.lower == 0.0
    assert search.length == pytest.approx(bound.length, rel=1e-6)
    assert bound.lower <= bound.length and bound.lower == pytest.approx(bound.length, rel=1e-7)
    assert (np.linalg.norm(search.points - c, axis=1) <= r + 1e-12).all()
    assert route_length(o, search.points, closed) == pytest.approx(search.length)


def test_a_point_in_two_disks_lies_in_their_intersection() -> None:
    """Origin -> q -> origin, q in D((10, 0), 6) and D((10, 8), 6): the nearest point of the
    lens to the origin, found on a grid of the first disk."""
    o = np.zeros(2)
    centres = np.array([[10.0, 0.0], [10.0, 8.0]])
    q = fixed_order_points(o, 1, np.array([0, 0]), centres, np.array([6.0, 6.0]), closed=True)
    assert q is not None
    assert (np.linalg.norm(q - centres, axis=1) <= 6.0 + 1e-6).all()
    grid = _disk_grid(centres[0], 6.0, 601)
    lens = grid[np.linalg.norm(grid - centres[1], axis=1) <= 6.0]
    best = 2 * np.linalg.norm(lens, axis=1).min()
    assert 2 * np.linalg.norm(q[0]) <= best + 1e-9 and 2 * np.linalg.norm(q[0]) >= best - 0.05


def test_points_with_several_disks_and_none_match_brute_force() -> None:
    """Three points in order; point 0 in two disks, point 1 in none, point 2 in one: the
    optimum over grids of the disks (the free point then lies on the straight leg)."""
    o = np.array([0.0, 0.0])
    centres = np.array([[20.0, 0.0], [22.0, 3.0], [20.0, 20.0]])
    radii = np.array([4.0, 4.0, 3.0])
    owner = np.array([0, 0, 2])
    q = fixed_order_points(o, 3, owner, centres, radii, closed=False)
    assert q is not None and q.shape == (3, 2)
    assert (np.linalg.norm(q[owner] - centres, axis=1) <= radii + 1e-6).all()
    a = _disk_grid(centres[0], 4.0, 81)
    a = a[np.linalg.norm(a - centres[1], axis=1) <= 4.0]
    b = _disk_grid(centres[2], 3.0, 61)
    best = min(np.linalg.norm(p) + np.linalg.norm(b - p, axis=1).min() for p in a)
    got = route_length(o, q, False)
    assert best - 0.2 <= got <= best + 1e-9


def test_no_points_and_a_failed_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    o = np.zeros(2)
    assert fixed_order_points(o, 0, np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros(0), closed=True).shape == (0, 2)
    import types

    import clarabel

    class Failing:
        def __init__(self, P: object, q: np.ndarray, *args: object) -> None:
            self.n = len(q)

        def solve(self) -> object:
            return types.SimpleNamespace(x=[float("nan")] * self.n, z=[])

    monkeypatch.setattr(clarabel, "DefaultSolver", Failing)
    c, r = np.array([[5.0, 0.0], [5.0, 5.0]]), np.array([1.0, 1.0])
    assert fixed_order_points(o, 2, np.array([0, 1]), c, r, closed=False) is None
    fo = solve_fixed_order(o, c, r, closed=False, tol=None, bound=False)
    assert not fo.solved and np.array_equal(fo.points, c)  # the centres, flagged unsolved
    for perm in itertools.permutations(range(2)):  # the bound stays a bound when unsolved
        p = np.array(perm)
        fb = solve_fixed_order(o, c[p], r[p], closed=False)
        assert fb.lower <= fb.length
