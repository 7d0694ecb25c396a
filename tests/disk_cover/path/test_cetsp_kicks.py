"""The cheaper kicks of the CETSP search: served legs from a KD-tree, pruned relocation
pairs, LKH with a short ascent, and the continued kicks of the filling phase."""

from __future__ import annotations

import time

import numpy as np
import pytest
from scipy.spatial import cKDTree

from disk_cover.geometry import polyline, route_length, segment_distances
from disk_cover.path.cetsp.essential import redundant_visits, served_legs, unserved_on
from disk_cover.path.cetsp.moves import _gains
from disk_cover.path.cetsp.order import lkh_order
from disk_cover.path.cetsp.search import search_route
from disk_cover.path.cetsp.steps import LKH_PERIOD, LKH_TRIALS
from disk_cover.path.targets import Targets


def _field(seed: int, k: int = 300) -> Targets:
    rng = np.random.default_rng(seed)
    return Targets(
        origin=np.array([50.0, 50.0]),
        centres=rng.random((k, 2)) * 100,
        radii=rng.random(k) * 4 + 0.5,
        group=rng.permutation(np.arange(k) // 2).astype(np.int64),  # pairs: d2d groups
        labels=np.arange(k // 2, dtype=np.int64),
    )


def _dense_unserved(t: Targets, dist: np.ndarray, served: np.ndarray) -> tuple[list, list]:
    """Brute force: per unserved group (in group order) the disk and leg of least detour
    2 max(0, d - r), the first such pair in (disk, leg) order."""
    disks, legs = [], []
    for g in np.nonzero(~served.any(axis=1))[0]:
        best = None
        for k in np.nonzero(t.group == g)[0]:
            for j in range(dist.shape[1]):
                detour = max(dist[k, j] - t.radii[k], 0.0)
                if best is None or detour < best[0]:
                    best = (detour, k, j)
        assert best is not None
        disks.append(best[1])
        legs.append(best[2])
    return disks, legs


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
        dist, _ = segment_distances(t.centres, verts[:-1], verts[1:])
        served = served_legs(t, verts, cKDTree(t.centres))
        meets = dist <= t.radii[:, None] + 1e-9
        want = np.zeros_like(served)
        np.logical_or.at(want, t.group, meets)
        assert served.any() and (served == want).all()
        disks, legs = unserved_on(t, verts, served)
        assert disks.size > 0 and (disks.tolist(), legs.tolist()) == _dense_unserved(t, dist, want)
        drop = redundant_visits(t, idx.astype(np.int64), verts, served)
        assert drop.any() and not drop.all()


def _dense_gains(o: np.ndarray, pts: np.ndarray, c: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Brute force, closed route: gain of moving visit k to leg j (nan for k's own legs)."""
    v = polyline(o, pts, True)
    m = pts.shape[0]
    out = np.full((m, m + 1), np.nan)
    for k in range(m):
        save = (
            np.linalg.norm(v[k + 1] - v[k])
            + np.linalg.norm(v[k + 2] - v[k + 1])
            - np.linalg.norm(v[k + 2] - v[k])
        )
        for j in range(m + 1):
            if j in (k, k + 1):
                continue
            a, b = v[j], v[j + 1]
            ab = b - a
            s = np.clip(np.dot(c[k] - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
            p = a + s * ab
            d = np.linalg.norm(p - c[k])
            q = p if d <= r[k] else c[k] + (p - c[k]) * (r[k] / d)
            detour = np.linalg.norm(q - a) + np.linalg.norm(b - q) - np.linalg.norm(b - a)
            out[k, j] = save - detour
    return out


@pytest.mark.parametrize("seed", [0, 1])
def test_relocation_pairs_left_out_cannot_gain(seed: int) -> None:
    # the pruned evaluation must hold every (visit, leg) pair of positive gain, with the
    # brute-force gain, and leave out only pairs of negative gain
    rng = np.random.default_rng(seed)
    m = 40
    c = rng.random((m, 2)) * 100
    r = rng.random(m) * 6 + 0.5
    o = np.array([50.0, 50.0])
    seq = np.lexsort((c[:, 0], np.floor(c[:, 1] / 25)))  # rows: short legs, some bad visits
    seq[[3, 30]] = seq[[30, 3]]
    pts, cs, rs = c[seq], c[seq], r[seq]
    want = _dense_gains(o, pts, cs, rs)
    ks, js, gain, _ = _gains(o, pts, cs, rs, True)
    assert ks.size < 0.5 * np.isfinite(want).sum()  # most pairs are left out
    np.testing.assert_allclose(gain, want[ks, js], atol=1e-9)
    kept = np.zeros_like(want, dtype=bool)
    kept[ks, js] = True
    assert (want[~kept & np.isfinite(want)] < 0).all()
    assert (want[np.isfinite(want)] > 1e-9).sum() > 0


def test_lkh_with_a_short_ascent_still_finds_the_circle() -> None:
    # 60 points on a circle (shuffled): the shortest tour is the polygon, perimeter fixed
    rng = np.random.default_rng(4)
    ang = rng.permutation(60) * (2 * np.pi / 60)
    pts = np.c_[np.cos(ang), np.sin(ang)] * 100
    origin = np.array([100.0, 0.0]) * 1.05
    order = lkh_order(origin, pts, closed=True, seed=0, trials=LKH_TRIALS, period=LKH_PERIOD)
    assert sorted(order.tolist()) == list(range(60))
    length = route_length(origin, pts[order], True)
    polygon = 60 * 2 * 100 * np.sin(np.pi / 60)
    assert length <= polygon + 2 * 5.0 + 1e-6


def test_a_fill_continues_the_kicks_of_an_improving_route() -> None:
    # 60 random disks: the first start's kicks shorten its route, so with fill_until the
    # next block of kicks goes on from the best route (counts["continued"])
    t = _field(5, 60)
    plain = search_route(t, closed=True, seed=0, kicks=6)
    filled = search_route(t, closed=True, seed=0, kicks=6, fill_until=time.monotonic() + 4.0)
    assert plain.stats.get("improving_kicks", 0) > 0 and "continued" not in plain.stats
    assert filled.stats["continued"] >= 1
    assert filled.length <= plain.length + 1e-9
    served = served_legs(t, polyline(t.origin, filled.points, True))
    assert served.any(axis=1).all()
