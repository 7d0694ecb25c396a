"""check_trajectory's sampled filter (fly-by, many users x legs) decides exactly as the
all-legs formula: the same served users on random polylines, with users placed on and just
beside the boundary of the reach r_n + tol."""

from __future__ import annotations

import numpy as np
import pytest

import disk_cover.verify_trajectory as vt
from disk_cover import Instance, check_trajectory


def _instance(seed: int, n: int) -> tuple[Instance, np.ndarray]:
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, 1000, (12, 2))
    users = rng.uniform(-100, 1100, (n, 2))
    radii = rng.uniform(5, 60, n)
    # users at exactly / just beyond the reach of a random point on a random leg
    k = n // 4
    leg = rng.integers(0, pts.shape[0] - 1, k)
    t = rng.uniform(0, 1, k)
    on = pts[leg] + t[:, None] * (pts[leg + 1] - pts[leg])
    d = pts[leg + 1] - pts[leg]
    normal = np.stack([-d[:, 1], d[:, 0]], axis=1) / np.linalg.norm(d, axis=1)[:, None]
    shift = radii[:k] + rng.choice([-1e-7, 0.0, 1e-7, 1e-3], k)
    users[:k] = on + shift[:, None] * normal
    inst = Instance(users=users, user_radii=radii, origin=pts[0])
    return inst, pts[1:]


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("closed", [False, True])
def test_sampled_filter_agrees_with_all_legs(monkeypatch: pytest.MonkeyPatch, seed: int,
                                             closed: bool) -> None:  # fmt: skip
    inst, pts = _instance(seed, 4000)
    monkeypatch.setattr(vt, "SAMPLED_ABOVE", 1 << 60)
    full = check_trajectory(inst, pts, service="flyby", closed=closed)
    monkeypatch.setattr(vt, "SAMPLED_ABOVE", 0)
    monkeypatch.setattr(vt, "MAX_SAMPLES", 500)  # a coarse spacing: many users between
    sampled = check_trajectory(inst, pts, service="flyby", closed=closed)
    assert 0 < full.unserved.size < inst.n
    np.testing.assert_array_equal(sampled.served, full.served)


def test_sampled_filter_sees_a_user_just_out_of_reach(monkeypatch: pytest.MonkeyPatch) -> None:
    inst = Instance(users=[[50.0, 10.0 + 2e-6], [50.0, 10.0], [0.0, 30.0]], radius=10.0)
    monkeypatch.setattr(vt, "SAMPLED_ABOVE", 0)
    check = check_trajectory(inst, [[100.0, 0.0]], service="flyby")
    assert check.unserved.tolist() == [0, 2]
