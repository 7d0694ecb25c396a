"""The CETSP search's relocation moves, hitting-set starts and opt-in time filling."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from disk_cover import ParameterError, Status, check_trajectory, read_cetsp, shortest_trajectory
from disk_cover.geometry import route_length
from disk_cover.path.cetsp.crossover import region_crossover
from disk_cover.path.cetsp.essential import essential_disks
from disk_cover.path.cetsp.moves import relocate
from disk_cover.path.cetsp.search import FILL_PATIENCE
from disk_cover.path.cetsp.starts import hitting_visits
from disk_cover.path.targets import targets_of

DATA = Path(__file__).resolve().parents[2] / "data" / "cetsp"


def test_relocate_moves_a_misplaced_visit_to_its_leg() -> None:
    # origin (20, -20), disks on the x axis at 10, 20, 30 (radius 1) visited 10 -> 30 -> 20:
    # the leg 10 -> 30 passes through the disk of 20, so relocating that visit there saves
    # |30 20| + |20 o| - |30 o| = 10 + 20 - sqrt(500) and costs nothing; the best move found
    # must gain at least that (it takes 10 to the leg 20 -> o, at (11, 0): 9.07)
    o = np.array([20.0, -20.0])
    c = np.array([[10.0, 0.0], [20.0, 0.0], [30.0, 0.0]])
    r = np.ones(3)
    seq = np.array([0, 2, 1])
    pts = c[seq].copy()
    before = route_length(o, pts, True)
    s2, p2, moves = relocate(o, seq, pts, c, r, closed=True)
    assert moves == 1 and sorted(s2.tolist()) == [0, 1, 2]
    assert np.all(np.linalg.norm(p2 - c[s2], axis=1) <= r[s2] + 1e-9)
    after = route_length(o, p2, True)
    assert after <= before - (30 - np.sqrt(500)) + 1e-9
    assert after == pytest.approx(22.3607 + 10 + 9 + np.hypot(9, 20), abs=1e-3)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_relocate_never_lengthens_and_keeps_points_in_their_disks(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m = 25
    c = rng.random((m, 2)) * 100
    r = rng.random(m) * 5 + 0.5
    o = np.array([50.0, 50.0])
    seq = rng.permutation(m).astype(np.int64)
    pts = c[seq].copy()
    for closed in (True, False):
        before = route_length(o, pts, closed)
        s2, p2, moves = relocate(o, seq, pts, c, r, closed=closed)
        assert sorted(s2.tolist()) == list(range(m))
        assert np.all(np.linalg.norm(p2 - c[s2], axis=1) <= r[s2] + 1e-9)
        after = route_length(o, p2, closed)
        assert moves > 0 and after < before  # a random order has profitable relocations


def test_hitting_visits_hit_every_essential_disk() -> None:
    t = targets_of(read_cetsp(DATA / "concentricCircles1.txt"), False)
    keep = essential_disks(t)
    for seed in (0, 3):
        disks, pts = hitting_visits(t, keep, seed)
        assert np.all(np.linalg.norm(pts - t.centres[disks], axis=1) <= t.radii[disks] + 1e-6)
        d = np.linalg.norm(pts[:, None, :] - t.centres[keep][None], axis=2)
        assert np.all((d <= t.radii[keep][None] + 1e-6).any(axis=0))
        assert disks.size < keep.size  # points in several disks at once


def test_fill_time_spends_the_time_left_and_says_why_it_stopped() -> None:
    inst = read_cetsp(DATA / "concentricCircles1.txt")
    plain = shortest_trajectory(inst, service="flyby", closed=True, kicks=4, bound_nodes=0)
    filled = shortest_trajectory(
        inst, service="flyby", closed=True, kicks=4, bound_nodes=0, time_limit=3.0, fill_time=True
    )
    assert plain.status is Status.FEASIBLE and "stopped_by_time" not in plain.stats
    assert filled.stats["restarts"] >= max(FILL_PATIENCE, plain.stats["restarts"] + 1) or (
        filled.status is Status.TIME_LIMIT
    )
    assert filled.status is (
        Status.TIME_LIMIT if "stopped_by_time" in filled.stats else Status.FEASIBLE
    )
    assert filled.length <= plain.length + 1e-9 and filled.runtime <= 3.0 + 0.5
    assert check_trajectory(inst, filled.points, service="flyby", closed=True).ok
    with pytest.raises(ParameterError, match="'fill_time'"):
        shortest_trajectory(inst, fill_time="yes")  # type: ignore[arg-type]


def test_fill_time_stops_at_its_share_of_a_short_limit() -> None:
    inst = read_cetsp(DATA / "rat195rdmRad.txt")
    res = shortest_trajectory(
        inst, service="flyby", closed=True, bound_nodes=0, time_limit=0.5, fill_time=True
    )
    assert res.status is Status.TIME_LIMIT and res.runtime < 0.5 + 1.0
    assert check_trajectory(inst, res.points, service="flyby", closed=True).ok


def test_region_crossover_takes_each_side_from_one_parent() -> None:
    rng = np.random.default_rng(0)
    a_pts, b_pts = rng.random((40, 2)) * 10, rng.random((30, 2)) * 10
    a_seq, b_seq = np.arange(40), np.arange(100, 130)
    seq, pts = region_crossover(np.random.default_rng(5), (a_seq, a_pts), (b_seq, b_pts))
    from_a, from_b = seq < 100, seq >= 100
    assert 0.2 * 40 - 1 <= from_a.sum() <= 0.5 * 40 + 1  # A's share: the quantile drawn
    assert np.array_equal(pts[from_a], a_pts[seq[from_a]])
    assert np.array_equal(pts[from_b], b_pts[seq[from_b] - 100])
    # the region is a disk: every A point taken is closer to its centre than every B point
    centre_candidates = a_pts[seq[from_a]]
    ok = False
    for c in centre_candidates:
        da = np.linalg.norm(pts[from_a] - c, axis=1).max()
        db = np.linalg.norm(pts[from_b] - c, axis=1).min()
        ok |= bool(da < db)
    assert ok
