"""The LKH adapter (disk_cover.lkh): elkai's private interface, checked loudly.

The first test runs LKH through the adapter on a problem whose optimal tour is known; if
elkai's private ``_elkai.solve_problem`` disappears, changes its arguments or returns
something else than a tour, it fails (the adapter raises InternalError naming the version)."""

from __future__ import annotations

import itertools
import types

import numpy as np
import pytest

import disk_cover.lkh as lkh
from disk_cover.errors import InternalError
from disk_cover.path.cetsp.order import lkh_order


def _problem(xy: np.ndarray) -> str:
    lines = "\n".join(f"{i + 1} {x:.1f} {y:.1f}" for i, (x, y) in enumerate(xy))
    return (f"TYPE : TSP\nDIMENSION : {len(xy)}\nEDGE_WEIGHT_TYPE : EUC_2D\n"
            f"NODE_COORD_SECTION\n{lines}\nEOF\n")  # fmt: skip


def test_elkai_solves_a_known_tour_through_the_adapter() -> None:
    rng = np.random.default_rng(0)
    xy = rng.uniform(0, 1000, (8, 2)).round()
    tour = lkh.lkh_tour(_problem(xy), 8, runs=1, seed=0, trials=50)
    assert sorted(tour) == list(range(8))
    # the optimum by enumeration (7! orders from node 0), in TSPLIB's rounded metric
    d = np.rint(np.linalg.norm(xy[:, None] - xy[None], axis=2))
    best = min(d[0, p[0]] + sum(d[a, b] for a, b in itertools.pairwise(p)) + d[p[-1], 0]
               for p in itertools.permutations(range(1, 8)))  # fmt: skip
    got = sum(d[a, b] for a, b in itertools.pairwise(tour + tour[:1]))
    assert got == best
    assert lkh.lkh_tour(_problem(xy), 8, runs=1, seed=0, trials=50) == tour  # seeded


def test_the_search_orders_go_through_the_adapter(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[int] = []
    real = lkh.lkh_tour

    def spy(problem: str, dimension: int, **kw: object) -> list[int]:
        calls.append(dimension)
        return real(problem, dimension, **kw)  # type: ignore[arg-type]

    import disk_cover.path.cetsp.order as order

    monkeypatch.setattr(order, "lkh_tour", spy)
    pts = np.random.default_rng(1).uniform(0, 100, (12, 2))
    for closed in (True, False):
        o = lkh_order(np.zeros(2), pts, closed=closed)
        assert sorted(o.tolist()) == list(range(12))
    assert calls == [13, 14]  # the closed tour with the origin; the open path with a dummy


def test_a_changed_interface_fails_loudly(monkeypatch: pytest.MonkeyPatch) -> None:
    xy = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    gone = types.SimpleNamespace()  # solve_problem removed
    monkeypatch.setattr(lkh.importlib, "import_module", lambda name: gone)
    with pytest.raises(InternalError, match="solve_problem is missing in elkai"):
        lkh.lkh_tour(_problem(xy), 4, runs=1, seed=0, trials=4)
    for answer, reason in ((None, "not a list"), ([1, 2, 2, 4], "not a tour"), ([1, 2, 3], "not a tour")):
        fake = types.SimpleNamespace(solve_problem=lambda p, q, a=answer: a)
        monkeypatch.setattr(lkh.importlib, "import_module", lambda name, f=fake: f)
        with pytest.raises(InternalError, match=reason):
            lkh.lkh_tour(_problem(xy), 4, runs=1, seed=0, trials=4)
