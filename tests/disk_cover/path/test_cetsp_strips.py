"""The sweep (lawnmower) starts of the CETSP search: the fewest parallel lines stabbing the disks."""

from __future__ import annotations

import time

import numpy as np
import pytest

from disk_cover.geometry import polyline, route_length
from disk_cover.path.cetsp.search import search_route
from disk_cover.path.cetsp.steps import Steps
from disk_cover.path.cetsp.strips import (
    RING_MARGIN,
    SWEEP_STARTS,
    pick_sweep,
    ring_visits,
    strip_visits,
    sweep_starts,
)
from disk_cover.path.targets import Targets


def _targets(c: np.ndarray, r: np.ndarray) -> Targets:
    m = c.shape[0]
    return Targets(
        origin=np.zeros(2),
        centres=c,
        radii=r,
        group=np.arange(m, dtype=np.int64),
        labels=np.arange(m, dtype=np.int64),
    )


def test_a_grid_of_pitch_r_needs_a_line_per_three_rows() -> None:
    # 6 rows x 5 columns of radius-10 disks at pitch 10: a horizontal line meets the rows
    # within 10 of it, so 2 lines (at y = 10 and y = 40, the right ends of the rows 0 and 30)
    xs, ys = np.meshgrid(np.arange(5) * 10.0, np.arange(6) * 10.0)
    c = np.column_stack([xs.ravel(), ys.ravel()])
    r = np.full(c.shape[0], 10.0)
    disks, pts = strip_visits(_targets(c, r), np.arange(c.shape[0], dtype=np.int64), 0.0)
    assert sorted(disks.tolist()) == list(range(c.shape[0]))
    assert sorted(set(np.round(pts[:, 1], 9).tolist())) == [10.0, 40.0]
    assert np.allclose(pts[:, 0], c[disks, 0])  # each point straight above/below its centre


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_point_lies_in_its_disk_on_one_of_few_lines(seed: int) -> None:
    rng = np.random.default_rng(seed)
    m = 60
    c = rng.random((m, 2)) * 100
    r = rng.random(m) * 8 + 1
    keep = np.arange(m, dtype=np.int64)
    for theta in (0.0, 0.7, np.pi / 2, np.pi):
        disks, pts = strip_visits(_targets(c, r), keep, theta)
        assert np.all(np.linalg.norm(pts - c[disks], axis=1) <= r[disks] + 1e-9)
        n = np.array([-np.sin(theta), np.cos(theta)])
        levels = np.unique(np.round(pts @ n, 6))
        # each next line is the right end of an interval starting above the last line: > 2 r_min apart
        assert levels.size <= m and np.all(np.diff(levels) > 2 * r.min() - 1e-6)


def test_the_filled_search_climbs_every_sweep_and_serves_every_disk() -> None:
    # a 4 x 12 field of radius-1 disks at pitch 1, the origin off its corner: with the time
    # filled, each sweep start (rings and strips) is climbed (within its share of the time) before the kicks
    xs, ys = np.meshgrid(np.arange(12) * 1.0, np.arange(4) * 1.0)
    c = np.column_stack([xs.ravel(), ys.ravel()])
    t = _targets(c, np.ones(c.shape[0]))
    route = search_route(t, closed=True, seed=0, kicks=4, fill_until=time.monotonic() + 20.0)
    assert route.stats["sweep_starts"] == len(SWEEP_STARTS)
    verts = polyline(t.origin, route.points, True)
    a, b = verts[:-1], verts[1:]
    ab = b - a
    f = np.clip(
        np.einsum("kij,ij->ki", c[:, None, :] - a[None], ab) / np.einsum("ij,ij->i", ab, ab),
        0,
        1,
    )
    d = np.linalg.norm(c[:, None, :] - (a[None] + f[..., None] * ab[None]), axis=2).min(axis=1)
    assert np.all(d <= 1 + 1e-6)
    # no sweep on this field is longer than 2 x 12 + 2 x 2 (two lines and their ends) + the
    # origin's detour, and the search returns at most the shortest climbed sweep
    assert route.length <= 2 * 11 + 2 * 2 + 2 * np.hypot(3, 3) + 1e-6


def _holed_field() -> tuple[np.ndarray, np.ndarray]:
    # radius-10 disks on a 13 x 13 grid of pitch 10 about the origin, without the 5 x 5
    # block around it (a square hole around the depot, as in Mennell's bubbles sets)
    i, j = np.meshgrid(np.arange(-6, 7), np.arange(-6, 7))
    hole = (np.abs(i) <= 2) & (np.abs(j) <= 2)
    c = 10.0 * np.column_stack([i[~hole], j[~hole]]).astype(np.float64)
    return c, np.full(c.shape[0], 10.0)


@pytest.mark.parametrize(("inward", "levels"), [(False, [40.0, 70.0]), (True, [20.0, 50.0])])
def test_rings_are_nested_rectangles_stabbed_per_sector(inward: bool, levels: list[float]) -> None:
    # rows 30..60 above the hole: from the inside out a line at 40 meets the rows 30, 40, 50
    # and one at 70 the row 60; from the outside in, 50 (rows 60, 50, 40) and 20 (row 30)
    c, r = _holed_field()
    keep = np.arange(c.shape[0], dtype=np.int64)
    disks, pts = ring_visits(_targets(c, r), keep, inward=inward)
    assert sorted(disks.tolist()) == keep.tolist()
    assert np.all(np.linalg.norm(pts - c[disks], axis=1) <= r[disks] + 1e-9)
    u = c[disks]
    top = (u[:, 1] >= np.abs(u[:, 0])) & (u[:, 1] > 0)
    right = u[:, 0] > np.abs(u[:, 1])
    assert sorted(set(np.round(pts[top, 1], 9).tolist())) == levels
    assert sorted(set(np.round(pts[right, 0], 9).tolist())) == levels
    assert np.allclose(pts[top, 0], u[top, 0])  # moved along the sector's normal only
    # by symmetry the bottom and left sectors mirror them
    bottom = (-u[:, 1] >= np.abs(u[:, 0])) & (u[:, 1] < 0)
    assert sorted(set(np.round(-pts[bottom, 1], 9).tolist())) == levels


def test_on_a_holed_field_a_ring_settles_shorter_than_every_strip() -> None:
    # around the hole two nested squares serve every disk, while parallel lines must cross
    # the hole or turn around it: the settled ring route is the shortest of the starts
    c, r = _holed_field()
    t = _targets(c, r)
    steps = Steps(t, True, {})
    keep = np.arange(c.shape[0], dtype=np.int64)
    lengths = {}
    for i, (_, disks, pts) in enumerate(sweep_starts(t, keep)):
        perm = steps.order(pts, 0)
        got = steps.settle(disks[perm], pts[perm])
        assert got is not None
        lengths[i] = route_length(t.origin, got[1], True)
    rings = [lengths[i] for i, (kind, _, _) in enumerate(SWEEP_STARTS) if kind == "ring"]
    strips = [lengths[i] for i, (kind, _, _) in enumerate(SWEEP_STARTS) if kind == "strip"]
    assert len(rings) == 2 and len(strips) == 4
    assert min(rings) < min(strips)
    # the two squares x, y = +-40 and +-70 (inside out) are 8 x 80 + 8 x 140 long; the
    # route joins them and reaches the depot, so it is not much longer
    assert min(rings) <= 8 * 80 + 8 * 140 + 2 * 40 + 60


def test_a_ring_replaces_the_first_and_the_strips_only_when_clearly_shorter() -> None:
    kinds = [kind for kind, _, _ in SWEEP_STARTS]
    ring = [i for i, k in enumerate(kinds) if k == "ring"]
    strip = [i for i, k in enumerate(kinds) if k == "strip"]

    def lengths(ring_length: float, strip_length: float) -> list[float]:
        out = [200.0] * len(kinds)
        out[ring[1]], out[strip[2]] = ring_length, strip_length
        return out

    # the shortest strip beats the first start: it wins however little shorter it is
    assert pick_sweep(100.0, lengths(150.0, 99.9)) == strip[2]
    assert pick_sweep(100.0, lengths(150.0, 100.0)) == -1  # a tie keeps the first start
    # a ring must beat the shortest of them by more than RING_MARGIN
    assert pick_sweep(100.0, lengths(99.9 * (1 - RING_MARGIN) - 0.01, 99.9)) == ring[1]
    assert pick_sweep(100.0, lengths(99.9 * (1 - RING_MARGIN) + 0.01, 99.9)) == strip[2]
    assert pick_sweep(100.0, lengths(99.5, 150.0), margin=0.01) == -1
    assert pick_sweep(100.0, lengths(98.9, 150.0), margin=0.01) == ring[1]
    # only the climbs that ran (the time may stop the list early): the rings run first, so
    # that a loaded machine still climbs them
    assert kinds[:2] == ["ring", "ring"]
    assert pick_sweep(100.0, [90.0]) == 0
    assert pick_sweep(100.0, []) == -1
