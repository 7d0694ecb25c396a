"""Column layouts (disk_cover.cover.patterns.column_layouts) and the d2d pattern search of
solve_milp's upper bound (disk_cover.cover.plane_start.pattern_cover, run from
UpperSearch once the d2d cover is one stop above the bound)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from disk_cover import Instance, verify
from disk_cover.cover import upper as upper_mod
from disk_cover.cover.budget import Budget
from disk_cover.cover.patterns import MAX_ORDERS, column_layouts
from disk_cover.cover.plane_start import WorkingSet, pattern_cover
from disk_cover.cover.upper import UpperSearch
from disk_cover.instance.generate import hppp


def test_column_layouts_spread_k_points_in_balanced_columns_both_ways() -> None:
    users = np.array([[100.0, 200.0], [2100.0, 1200.0], [600.0, 700.0]])
    layouts = column_layouts(users, 11)
    assert len(layouts) == len({x.tobytes() for x in layouts})  # each once
    half = len(layouts) // 2
    for i, x in enumerate(layouts):
        assert x.shape == (11, 2)
        assert np.all(x > users.min(axis=0)) and np.all(x < users.max(axis=0))
        xs = x[:, 1] if i >= half else x[:, 0]  # the column coordinate
        _, counts = np.unique(np.round(xs, 6), return_counts=True)
        assert 2 <= counts.size <= 10 and counts.max() - counts.min() <= 1
    # the 4-3-4 layout, columns at 1/6, 1/2, 5/6 of the width, and its swap
    want = np.array([[100 + 2000 * (j + 0.5) / 3, 200 + 1000 * (i + 0.5) / m] for j, m in enumerate((4, 3, 4))
                     for i in range(m)])
    assert any(np.allclose(x, want) for x in layouts[:half])
    assert not any(np.allclose(x, want) for x in layouts[half:])
    np.testing.assert_array_equal(np.vstack(column_layouts(users, 11)), np.vstack(layouts))  # fixed order


def test_column_layouts_are_capped_for_many_stops() -> None:
    # every order of the counts up to MAX_ORDERS per column count (k = 11: all 157 per side;
    # enumerating the permutations of the counts took minutes from k = 14)
    users = np.array([[0.0, 0.0], [1000.0, 1000.0]])
    assert len(column_layouts(users, 11)) == 2 * 157
    layouts = column_layouts(users, 30)
    assert len(layouts) == len({x.tobytes() for x in layouts})
    assert 2 * 28 < len(layouts) <= 2 * 28 * MAX_ORDERS and all(x.shape == (30, 2) for x in layouts)


def dense(n: int = 500, side: float = 1000.0, radius: float = 400.0) -> Instance:
    return Instance(users=np.random.default_rng(7).uniform(0, side, size=(n, 2)), radius=radius)


@pytest.mark.parametrize("d2d", [False, True])
def test_pattern_cover_finds_a_verified_cover_or_none(d2d: bool) -> None:
    inst = dense()
    got = pattern_cover(WorkingSet(inst, d2d), 4, patterns=2, tries=2, deadline=None, rng=np.random.default_rng(0))
    assert got is not None and got.shape == (4, 2) and verify(inst, got, d2d=d2d).all_served
    # 3 disks of radius 0.4 x side cannot cover a near-full square (that needs about 0.504 x side)
    assert pattern_cover(WorkingSet(inst, d2d), 3, patterns=2, tries=2, deadline=None,
                         rng=np.random.default_rng(0)) is None
    assert pattern_cover(WorkingSet(inst, d2d), 2, patterns=2, tries=2, deadline=None,
                         rng=np.random.default_rng(0)) is None


@pytest.mark.parametrize("d2d", [False, True])
def test_upper_search_tries_the_patterns_once_in_d2d_mode_only(d2d: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    inst = hppp(800 / 4e6, (0.0, 0.0, 2000.0, 2000.0), seed=3, radius=400.0, pairs=True)
    calls: list[int] = []
    real = upper_mod.pattern_cover

    def spy(work: WorkingSet, k: int, **kw: Any) -> Any:
        calls.append(k)
        return real(work, k, **kw)

    monkeypatch.setattr(upper_mod, "pattern_cover", spy)
    search = UpperSearch(inst, d2d, None, Budget(None))
    search.start()
    assert search.upper is not None
    size = search.upper.shape[0]
    floor = size - 1  # one above the bound: the descent from the start already failed at this size
    search.tried.add((size, "descend"))
    got = search.improve(search.upper, floor)
    assert verify(inst, got, d2d=d2d).all_served and got.shape[0] >= floor
    assert calls == ([floor] if d2d else [])
    search.improve(search.upper, floor)  # at the same size: not again
    assert calls == ([floor] if d2d else [])
