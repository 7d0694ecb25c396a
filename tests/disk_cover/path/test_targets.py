"""The one domination reduction (targets.dominated_groups) against its definition."""

from __future__ import annotations

import numpy as np
import pytest

from disk_cover.path.cetsp.essential import essential_disks
from disk_cover.path.targets import as_targets, dominated_groups, essential_groups


def _brute(t, slack: float, at_origin: bool) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The module doc's rule, by loops over group pairs and disks."""
    g = t.n_groups
    disks = [np.flatnonzero(t.group == k) for k in range(g)]

    def below(h: int, k: int) -> bool:  # h <= k: every disk of h inside a disk of k
        return all(any(np.linalg.norm(t.centres[i] - t.centres[j]) + t.radii[j] <= t.radii[i] + slack
                       for i in disks[k]) for j in disks[h])  # fmt: skip

    drop = np.zeros(g, dtype=bool)
    for k in range(g):
        if at_origin and (np.linalg.norm(t.centres[disks[k]] - t.origin, axis=1) <= t.radii[disks[k]]).any():
            drop[k] = True
        for h in range(g):
            if h != k and below(h, k) and (not below(k, h) or h < k):
                drop[k] = True
    return drop


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize(("slack", "at_origin"), [(0.0, True), (1e-9, False)])
def test_dominated_groups_is_the_rule(seed: int, slack: float, at_origin: bool) -> None:
    rng = np.random.default_rng(seed)
    k = 40
    c = rng.uniform(0, 30, (k, 2)).round()  # integer grid: ties and equal disks happen
    r = rng.choice([1.0, 2.0, 5.0, 9.0], k)
    c[:4] = c[4:8]  # identical disks: mutual domination, the lower index kept
    r[:4] = r[4:8]
    groups = rng.integers(0, 25, k)
    t = as_targets([15.0, 15.0], c, r, groups)
    got = dominated_groups(t, slack=slack, at_origin=at_origin)
    assert np.array_equal(got, _brute(t, slack, at_origin))
    assert got.any() and not got.all()


def test_the_two_callers_are_its_two_settings() -> None:
    rng = np.random.default_rng(9)
    c, r = rng.uniform(0, 20, (30, 2)).round(), rng.choice([1.0, 3.0, 6.0], 30)
    t = as_targets([0.0, 0.0], c, r)
    assert np.array_equal(essential_groups(t), np.flatnonzero(~dominated_groups(t)))
    keep = ~dominated_groups(t, slack=1e-9, at_origin=False)
    assert np.array_equal(essential_disks(t), np.flatnonzero(keep[t.group]))
    # a disk inside another by less than the slack: the search's slack drops it, exact does not
    t2 = as_targets([50.0, 50.0], [[0.0, 0.0], [1.0 + 5e-10, 0.0]], [2.0, 1.0])
    assert dominated_groups(t2, at_origin=False).tolist() == [False, False]
    assert dominated_groups(t2, slack=1e-9, at_origin=False).tolist() == [True, False]
