"""verify on hand-made cases, strict and d2d, per-user radii, the boundary, and scale."""

from __future__ import annotations

import numpy as np
import pytest

from disk_cover import Instance, ParameterError, verify


def line() -> Instance:
    # users on the x axis at 0, 10, 100, 200; pairs (1, 2) and (0, 3)
    return Instance(
        users=np.array([[0.0, 0.0], [10.0, 0.0], [100.0, 0.0], [200.0, 0.0]]),
        radius=20.0,
        pairs=np.array([[1, 2], [0, 3]]),
    )


def test_strict() -> None:
    c = verify(line(), [[5.0, 0.0]])
    assert c.covered.tolist() == [True, True, False, False]
    assert c.unserved.tolist() == [2, 3]
    assert not c.all_served
    assert c.via_partner.sum() == 0


def test_d2d_partner_serves() -> None:
    c = verify(line(), [[5.0, 0.0]], d2d=True)
    assert c.covered.tolist() == [True, True, False, False]
    assert c.via_partner.tolist() == [False, False, True, True]
    assert c.all_served and c.n_unserved == 0


def test_d2d_unpaired_user_needs_direct_cover() -> None:
    inst = Instance(
        users=np.array([[0.0, 0.0], [100.0, 0.0], [300.0, 0.0]]),
        radius=20.0,
        pairs=np.array([[0, 1]]),
    )
    c = verify(inst, [[0.0, 0.0]], d2d=True)
    assert c.unserved.tolist() == [2]
    assert c.via_partner.tolist() == [False, True, False]


def test_boundary_and_tolerance() -> None:
    inst = Instance(users=np.array([[0.0, 0.0]]), radius=20.0)
    assert verify(inst, [[20.0, 0.0]]).all_served
    assert verify(inst, [[20.0 + 5e-7, 0.0]]).all_served  # inside the 1e-6 m slack
    assert not verify(inst, [[20.0 + 1e-5, 0.0]]).all_served
    assert not verify(inst, [[20.0 + 5e-7, 0.0]], tol=0.0).all_served


def test_per_user_radii() -> None:
    inst = Instance(
        users=np.array([[0.0, 0.0], [0.0, 0.0]]), radius=1.0, user_radii=np.array([5.0, 15.0])
    )
    c = verify(inst, [[10.0, 0.0]])
    assert c.covered.tolist() == [False, True]


def test_no_stops_and_nearest() -> None:
    c = verify(line(), np.zeros((0, 2)))
    assert c.unserved.tolist() == [0, 1, 2, 3] and c.nearest.tolist() == [-1] * 4
    c = verify(line(), [[0.0, 0.0], [190.0, 0.0]])
    assert c.nearest.tolist() == [0, 0, 1, 1]
    assert np.allclose(c.distance, [0.0, 10.0, 90.0, 10.0])


def test_bad_stops() -> None:
    with pytest.raises(ParameterError):
        verify(line(), [[np.nan, 0.0]])
    with pytest.raises(ParameterError):
        verify(line(), [1.0, 2.0, 3.0])


def test_agrees_with_brute_force_at_scale() -> None:
    rng = np.random.default_rng(7)
    n = 100_000
    users = rng.uniform(0, 2000, size=(n, 2))
    pairs = np.arange(n).reshape(-1, 2)
    inst = Instance(
        users=users, radius=400.0, user_radii=rng.uniform(200, 400, size=n), pairs=pairs
    )
    stops = rng.uniform(0, 2000, size=(12, 2))
    c = verify(inst, stops, d2d=True)
    d = np.sqrt(((users[:, None, :] - stops[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    covered = d <= inst.radii + 1e-6
    assert np.array_equal(c.covered, covered)
    partner_cov = covered[inst.partner]
    assert np.array_equal(c.via_partner, ~covered & partner_cov)
    assert 0 < c.n_unserved < n
