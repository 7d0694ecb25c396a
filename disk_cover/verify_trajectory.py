"""An independent check of a trajectory: from coordinates and nothing else.

Every trajectory that :func:`disk_cover.shortest_trajectory` returns goes through
:func:`check_trajectory`; it shares no code with the solver. Its point-to-segment distances
(:func:`_leg_distance`) are its own on purpose, not the geometry kernel's
(:mod:`disk_cover.geometry`), so that a bug there cannot hide here.

How points serve users is the service model's (:mod:`disk_cover.service`, by name): its
``served`` is the check of the built-in models below, and the D2D rule is applied here.

The trajectory is the polyline o -> q_1 -> ... -> q_m (-> o when closed).

fly-by  user n is served when some leg [a, b] passes within r_n of w_n:
            min_legs  || w_n - (a + clip(<w_n - a, b - a> / ||b - a||^2, 0, 1) (b - a)) ||
            <= r_n + tol,
        computed for all users and legs at once (in blocks of users, numpy). When users x legs
        exceeds ``SAMPLED_ABOVE`` a filter decides most users first, exactly: with the legs
        sampled at spacing at most h (both ends included), the distance d_s of w_n to the
        nearest sample satisfies  d_s - h/2 <= min_legs distance <= d_s, so a user with
        d_s <= r_n + tol - eps is served and one with d_s - h/2 > r_n + tol + eps is not
        (eps covers rounding); only the users between get the formula above.
hover   user n is served when some stop q_m is within r_n: :func:`disk_cover.verify`.
(another registered model: its own ``served``.)

In d2d mode a user is also served when its D2D partner is (the paper's strategy 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance
from disk_cover.service import service_model
from disk_cover.verify import DEFAULT_TOL, as_stops

__all__ = ["TrajectoryCheck", "check_trajectory", "served_by_legs"]

_BLOCK = 4096
SAMPLED_ABOVE = 1 << 22
"""Users x legs above which the sampled filter decides most users (module doc)."""
SPACING_SHARE = 0.05
MAX_SAMPLES = 20_000
"""The filter's spacing h: ``SPACING_SHARE`` of the smallest reach, but at least the length
over ``MAX_SAMPLES`` (denser samples make the tree's queries slow: on 10^6 users, 200 000
samples took 28 s against 1.6 s for all legs), and at least ``MIN_SPACING``."""
MIN_SPACING = 1e-3


@dataclass(frozen=True)
class TrajectoryCheck:
    """served (n,) bool; unserved (k,) user indices; length (m); the mode checked."""

    served: NDArray[np.bool_]
    unserved: NDArray[np.int64]
    length: float
    service: str
    d2d: bool
    closed: bool

    @property
    def ok(self) -> bool:
        return self.unserved.size == 0

    def __bool__(self) -> bool:
        return self.ok


def _leg_distance(
    users: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    """(n,) the distance of each user to the nearest leg."""
    out = np.full(users.shape[0], np.inf)
    d = b - a
    dd = (d * d).sum(axis=1)
    safe = np.where(dd > 0, dd, 1.0)
    for s in range(0, users.shape[0], _BLOCK):
        w = users[s : s + _BLOCK]
        wx = w[:, 0:1] - a[None, :, 0]
        wy = w[:, 1:2] - a[None, :, 1]
        t = np.clip((wx * d[None, :, 0] + wy * d[None, :, 1]) / safe[None, :], 0.0, 1.0)
        t = np.where(dd[None, :] > 0, t, 0.0)
        ex = wx - t * d[None, :, 0]
        ey = wy - t * d[None, :, 1]
        out[s : s + _BLOCK] = np.sqrt(ex * ex + ey * ey).min(axis=1)
    return out


def served_by_legs(
    users: NDArray[np.float64], reach: NDArray[np.float64], verts: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """(n,) whether each user is within ``reach`` (r_n + tol) of the polyline ``verts``
    (one vertex: of that point). The fly-by model's check."""
    if verts.shape[0] < 2:
        return np.asarray(np.sqrt(((users - verts[:1]) ** 2).sum(axis=1)) <= reach)
    a, b = verts[:-1], verts[1:]
    if users.shape[0] * a.shape[0] <= SAMPLED_ABOVE:
        return _leg_distance(users, a, b) <= reach
    lengths = np.sqrt(((b - a) ** 2).sum(axis=1))
    h = max(SPACING_SHARE * float(reach.min()), float(lengths.sum()) / MAX_SAMPLES, MIN_SPACING)
    k = np.ceil(lengths / h).astype(np.int64) + 1  # samples per leg, spacing <= h
    leg = np.repeat(np.arange(a.shape[0]), k)
    t = (np.arange(leg.size) - np.repeat(np.cumsum(k) - k, k)) / np.repeat(k - 1, k).clip(1)
    samples = a[leg] + t[:, None] * (b - a)[leg]
    eps = 1e-9 * max(1.0, float(np.abs(verts).max()), float(np.abs(users).max()))
    d_s, _ = cKDTree(samples).query(users, distance_upper_bound=float(reach.max()) + h + eps)
    served = d_s <= reach - eps
    unsure = np.nonzero(~served & (d_s - h / 2 <= reach + eps))[0]
    served[unsure] = _leg_distance(users[unsure], a, b) <= reach[unsure]
    return served


def check_trajectory(
    instance: Instance,
    points: ArrayLike,
    *,
    service: str = "hover",
    d2d: bool = False,
    closed: bool = False,
    tol: float = DEFAULT_TOL,
) -> TrajectoryCheck:
    """Which users the trajectory origin -> points (-> origin) serves."""
    model = service_model(service)
    if not (isinstance(tol, (int, float)) and np.isfinite(tol) and tol >= 0):
        raise ParameterError("tol", tol, "must be a finite number >= 0")
    pts = as_stops(points, "points")
    o = np.asarray(instance.origin, dtype=np.float64)[None, :]
    verts = np.vstack([o, pts, o] if closed else [o, pts])
    length = float(np.sqrt((np.diff(verts, axis=0) ** 2).sum(axis=1)).sum())
    served = np.array(model.served(instance, pts, verts, float(tol)), dtype=bool)
    if d2d and instance.pairs.shape[0]:
        partner = instance.partner
        has = partner >= 0
        served[has] |= served[partner[has]]
    unserved = np.nonzero(~served)[0].astype(np.int64)
    served.setflags(write=False)
    unserved.setflags(write=False)
    return TrajectoryCheck(served, unserved, length, service, bool(d2d), bool(closed))
