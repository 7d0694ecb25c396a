"""The geometry kernel: known answers, and each function against an independent check."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.distance import cdist

import disk_cover.geometry as geometry
from disk_cover.geometry import (
    nearest_order,
    nearest_order_matrix,
    order_cost,
    path_length,
    polyline_distance,
    segment_distances,
)


def test_segment_distances_known_answers() -> None:
    pts = np.array([[5.0, 3.0], [-4.0, 3.0], [13.0, -4.0], [1.0, 1.0]])
    a = np.array([[0.0, 0.0], [2.0, 2.0]])
    b = np.array([[10.0, 0.0], [2.0, 2.0]])  # the second segment has zero length
    d, t = segment_distances(pts, a, b)
    assert d[:, 0] == pytest.approx([3.0, 5.0, 5.0, 1.0])
    assert t[:, 0] == pytest.approx([0.5, 0.0, 1.0, 0.1])
    assert d[:, 1] == pytest.approx(np.linalg.norm(pts - [2.0, 2.0], axis=1))
    assert (t[:, 1] == 0.0).all()


def test_polyline_distance_matches_a_dense_sampling_of_the_polyline() -> None:
    rng = np.random.default_rng(0)
    path = rng.uniform(0, 100, (6, 2))
    pts = rng.uniform(-20, 120, (200, 2))
    s = np.linspace(0.0, 1.0, 2001)[:, None, None]
    dense = (path[:-1][None] + s * (path[1:] - path[:-1])[None]).reshape(-1, 2)
    sampled = cdist(pts, dense).min(axis=1)
    d = polyline_distance(pts, path)
    assert (d <= sampled + 1e-9).all()  # the true distance is at most any sample's
    assert (sampled - d).max() < 0.05  # and the samples are 0.05 m apart at most
    assert polyline_distance(pts, path[:1]) == pytest.approx(np.linalg.norm(pts - path[0], axis=1))


def test_polyline_distance_is_the_same_in_chunks(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(1)
    path, pts = rng.uniform(0, 100, (5, 2)), rng.uniform(0, 100, (50, 2))
    whole = polyline_distance(pts, path)
    monkeypatch.setattr(geometry, "_CHUNK", 7)
    assert np.array_equal(polyline_distance(pts, path), whole)


def test_path_length_and_order_cost_agree() -> None:
    stops = np.array([[3.0, 4.0], [3.0, 0.0], [0.0, 0.0]])
    assert path_length([0, 0], stops) == pytest.approx(5.0 + 4.0 + 3.0)
    assert path_length([0, 0], stops, [2, 1, 0], closed=True) == pytest.approx(0 + 3 + 4 + 5)
    rng = np.random.default_rng(2)
    s = rng.uniform(0, 1000, (9, 2))
    order = rng.permutation(9)
    pts = np.vstack([[0.0, 0.0], s])
    for closed in (False, True):
        assert order_cost(cdist(pts, pts), order, closed=closed) == pytest.approx(
            path_length([0, 0], s, order, closed=closed), rel=1e-12)


def test_nearest_order_follows_the_rule_and_breaks_ties_to_the_lower_index() -> None:
    stops = np.array([[0.0, 2.0], [0.0, -1.0], [0.0, 1.0], [0.0, 5.0]])
    assert nearest_order([0, 0], stops).tolist() == [1, 2, 0, 3]  # 1 and 2 tie: 1 first
    rng = np.random.default_rng(3)
    s = rng.uniform(0, 1000, (40, 2))
    order = nearest_order([0, 0], s)
    here, free = np.zeros(2), set(range(40))
    for j in order:  # each step goes to an unvisited stop at the least distance
        best = min(np.linalg.norm(s[i] - here) for i in free)
        assert np.linalg.norm(s[j] - here) == best
        free.remove(int(j))
        here = s[j]
    pts = np.vstack([[0.0, 0.0], s])
    assert np.array_equal(nearest_order_matrix(cdist(pts, pts)), order)
    assert nearest_order([0, 0], np.zeros((0, 2))).tolist() == []


# ------------------------------------------------- the row-wise, disk and polyline kernels
def test_row_wise_distances_are_the_matrix_diagonal_bit_for_bit() -> None:
    rng = np.random.default_rng(5)
    p, a, b = (rng.uniform(-50, 50, (40, 2)) for _ in range(3))
    b[:5] = a[:5]  # zero-length segments
    d, t = segment_distances(p, a, b)
    q, t_row = geometry.closest_points(p, a, b)
    assert np.array_equal(t_row, np.diag(t))
    assert np.array_equal(geometry.pair_distances(p, a, b), np.diag(d))
    assert np.array_equal(q[:5], a[:5]) and (t_row[:5] == 0).all()
    # q lies on the segment and no sample of the segment is nearer than q
    s = np.linspace(0.0, 1.0, 1001)[None, :, None]
    samples = a[:, None, :] + s * (b - a)[:, None, :]
    nearest = np.linalg.norm(samples - p[:, None, :], axis=2).min(axis=1)
    assert (np.diag(d) <= nearest + 1e-9).all()
    assert np.allclose(q, a + t_row[:, None] * (b - a))


def test_project_disks_keeps_inside_points_and_finds_the_nearest_boundary_point() -> None:
    rng = np.random.default_rng(6)
    c, r = rng.uniform(-10, 10, (50, 2)), rng.uniform(0, 3, 50)
    p = c + rng.normal(0, 3, (50, 2))
    q = geometry.project_disks(p, c, r)
    inside = np.linalg.norm(p - c, axis=1) <= r
    assert np.array_equal(q[inside], p[inside])
    assert np.allclose(np.linalg.norm(q[~inside] - c[~inside], axis=1), r[~inside])
    ang = np.linspace(0, 2 * np.pi, 4001)
    for k in np.flatnonzero(~inside)[:10]:
        circle = c[k] + r[k] * np.stack([np.cos(ang), np.sin(ang)], axis=1)
        assert np.linalg.norm(q[k] - p[k]) <= np.linalg.norm(circle - p[k], axis=1).min() + 1e-9


def test_leg_intervals_are_where_a_dense_sampling_is_inside() -> None:
    rng = np.random.default_rng(7)
    verts = rng.uniform(0, 100, (6, 2))
    c, r = rng.uniform(0, 100, (30, 2)), rng.uniform(2, 15, 30)
    lo, hi, disk = geometry.leg_intervals(c, r, verts, block=7)
    total = geometry.polyline_length(verts)
    s = np.linspace(0.0, total, 20001)
    pts = geometry.point_at(verts, s)
    inside = np.linalg.norm(pts[:, None, :] - c[None], axis=2) <= r[None]  # (samples, disks)
    covered = np.zeros_like(inside)
    for a, b, k in zip(lo, hi, disk, strict=True):
        covered[(s >= a - 1e-9) & (s <= b + 1e-9), k] = True
    assert np.array_equal(inside & ~covered, np.zeros_like(inside))  # every inside sample is in
    # and every interval's points are inside their disk
    mids = geometry.point_at(verts, 0.5 * (lo + hi))
    assert (np.linalg.norm(mids - c[disk], axis=1) <= r[disk] + 1e-9).all()


def test_point_at_vertices_and_route_lengths() -> None:
    verts = np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 0.0]])
    assert np.allclose(geometry.point_at(verts, np.array([0.0, 5.0, 7.0, 9.0, 50.0, -1.0])),
                       [[0, 0], [3, 4], [3, 2], [3, 0], [3, 0], [0, 0]])  # fmt: skip
    o, pts = np.array([1.0, 1.0]), np.array([[4.0, 5.0], [4.0, 1.0]])
    for closed in (False, True):
        v = geometry.polyline(o, pts, closed)
        assert v.shape[0] == 3 + closed
        assert geometry.route_length(o, pts, closed) == pytest.approx(path_length(o, pts, closed=closed))
    assert geometry.polyline_length(verts[:1]) == 0.0
