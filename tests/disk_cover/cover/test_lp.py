"""The one set-cover model (cover.lp.set_cover_highs) with costs and a count of columns, as
the energy front's path-aware covers use it, against enumeration."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.sparse as sp

from disk_cover.cover.lp import set_cover_highs
from disk_cover.highs import read


@pytest.mark.parametrize("seed", range(4))
def test_weighted_cover_of_exactly_k_columns_is_the_enumerated_optimum(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rows, cols = 7, 9
    a = rng.random((rows, cols)) < 0.35
    a[np.arange(rows), rng.integers(0, cols, rows)] = True  # every row coverable
    cost = rng.uniform(1, 10, cols).round(3)
    for k in range(1, cols + 1):
        feasible = [c for c in itertools.combinations(range(cols), k) if a[:, list(c)].any(axis=1).all()]
        h = set_cover_highs(sp.csc_matrix(a), upper=1.0, integer=True, at_least=k, at_most=k, cost=cost)
        h.run()
        answer = read(h, integer=True)
        if not feasible:
            assert answer.x is None
            continue
        assert answer.x is not None
        chosen = np.flatnonzero(answer.x > 0.5)
        assert chosen.size == k and a[:, chosen].any(axis=1).all()
        assert cost[chosen].sum() == pytest.approx(min(cost[list(c)].sum() for c in feasible))


def test_the_default_model_is_unchanged_by_the_new_options() -> None:
    """Without cost or at_most: min number of columns, and at_least as before."""
    a = sp.csc_matrix(np.array([[1, 0, 1], [0, 1, 1], [1, 1, 0]], dtype=bool))
    for at_least, want in ((0, 2), (3, 3)):
        h = set_cover_highs(a, upper=1.0, integer=True, at_least=at_least)
        h.run()
        answer = read(h, integer=True)
        assert answer.objective == pytest.approx(want)
        assert h.getLp().num_row_ == 3 + (at_least > 1)
