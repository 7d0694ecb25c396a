"""The cheaper steps of the CETSP kicks: sparse served legs, ..."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from disk_cover.path.cetsp.essential import (
    leg_distances,
    redundant_visits,
    served_legs,
    unserved_groups,
    unserved_on,
)
from disk_cover.path.cetsp.geometry import polyline
from disk_cover.path.targets import Targets


def _field(seed: int, k: int = 300) -> Targets:
    rng = np.random.default_rng(seed)
    return Targets(
        origin=np.array([50.0, 50.0]),
        centres=rng.random((k, 2)) * 100,
        radii=rng.random(k) * 4 + 0.5,
        group=rng.integers(0, k // 2, k).astype(np.int64),  # groups of about two disks
        labels=np.arange(k // 2, dtype=np.int64),
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_served_legs_equal_the_dense_distances(seed: int) -> None:
    t = _field(seed)
    rng = np.random.default_rng(seed + 10)
    for m, spread in ((40, 3.0), (120, 0.5)):  # long random legs and short sorted ones
        idx = rng.choice(t.centres.shape[0], m, replace=False)
        pts = t.centres[idx] + rng.normal(size=(m, 2)) * spread
        if spread < 1:
            pts = pts[np.lexsort((pts[:, 0], np.floor(pts[:, 1] / 10)))]
        verts = polyline(t.origin, pts, True)
        dist = leg_distances(t, verts)
        served = served_legs(t, verts, cKDTree(t.centres))
        meets = dist <= t.radii[:, None] + 1e-9
        want = np.zeros_like(served)
        np.logical_or.at(want, t.group, meets)
        assert served.any() and (served == want).all()
        a, b = unserved_groups(t, dist), unserved_on(t, verts, served)
        assert a[0].size > 0 and (a[0] == b[0]).all() and (a[1] == b[1]).all()
        seq = idx.astype(np.int64)
        drop_dense = redundant_visits(t, seq, verts, dist)
        assert (drop_dense == redundant_visits(t, seq, verts, served=served)).all()
