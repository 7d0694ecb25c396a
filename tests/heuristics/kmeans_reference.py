"""A frozen copy of step 4 and of the nearest-next order as they were before the spatial
index (heuristics/added_stops.py and disk_cover/geometry.py at a21865d), kept here, not in the
package, as the reference the fast versions must reproduce exactly (same SPs, same order).

Slow on purpose: every SP builds its segment's chain point by point, scans the whole
trajectory for its ends and marks coverage by a KD-tree ball over every user; the order is the
O(m^2) walk. Do not "improve" this file: its only job is to be the old algorithm.
"""

from __future__ import annotations

import time
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from disk_cover.errors import ParameterError
from disk_cover.geometry import nearest_segments, segment_distances
from disk_cover.instance.model import Instance
from disk_cover.plan import AddedStop, Strategy
from disk_cover.verify import DEFAULT_TOL, as_stops, verify

__all__ = ["new_stop_for", "add_stop_points", "nearest_order", "ORIGIN"]

Segments = Literal["initial", "current"]
UserOrder = Literal["distance", "index"]

ORIGIN = -1
"""Index of the origin in a trajectory's list of SP indices."""


def new_stop_for(
    user: ArrayLike, a: ArrayLike, b: ArrayLike, radius: float, *, is_last: bool
) -> tuple[NDArray[np.float64], Strategy]:
    """The new SP for one uncovered user assigned to segment AB (strategies 2 and 3).

    Parameters
    ----------
    user: (2,) the user's location (D_3 or D_5 in Fig. 2).
    a, b: (2,) the segment's ends, in flying order (A may be the origin).
    radius: the user's coverage radius R.
    is_last: B is the last SP of the trajectory.

    Returns the new SP and the strategy that placed it:

    * E when dist(user, AB) <= R: the point of AB nearest the user (the foot of the
      perpendicular when it falls inside AB);
    * F when B is the last SP: ``user + R (B - user) / |B - user|``;
    * otherwise C = ``user + R (B - user) / |B - user|`` or D = ``user + R (P - user) /
      |P - user|`` with P the foot of the perpendicular from the user on the line AB (the
      point of AB nearest the user if the user lies on that line), whichever gives the
      shorter |AX| + |XB| (ties to D).
    """
    p = np.asarray(user, dtype=np.float64).reshape(2)
    pa = np.asarray(a, dtype=np.float64).reshape(2)
    pb = np.asarray(b, dtype=np.float64).reshape(2)
    d, t = segment_distances(p[None, :], pa[None, :], pb[None, :])
    q = pa + t[0, 0] * (pb - pa)
    if d[0, 0] <= radius:
        return q, Strategy.E
    to_b = pb - p
    c = p + radius * to_b / np.linalg.norm(to_b)
    if is_last:
        return c, Strategy.F
    ab = pb - pa
    ab2 = float(ab @ ab)
    foot = pa + (float((p - pa) @ ab) / ab2) * ab if ab2 > 0 else pa  # on the line AB
    to_foot = foot - p
    if np.linalg.norm(to_foot) <= 1e-9 * max(1.0, radius):  # the user is on the line AB
        to_foot = q - p
    dd = p + radius * to_foot / np.linalg.norm(to_foot)
    via_c = np.linalg.norm(c - pa) + np.linalg.norm(pb - c)
    via_d = np.linalg.norm(dd - pa) + np.linalg.norm(pb - dd)
    if via_c < via_d:
        return c, Strategy.C
    return dd, Strategy.D


def _cheapest_gap(
    chain: list[int], pts: dict[int, NDArray[np.float64]], x: NDArray[np.float64]
) -> int:
    """Position i in ``chain`` such that inserting x between chain[i] and chain[i + 1]
    adds the least length (ties to the first)."""
    c = np.array([pts[i] for i in chain])
    u, v = c[:-1], c[1:]
    extra = (
        np.linalg.norm(u - x, axis=1)
        + np.linalg.norm(v - x, axis=1)
        - np.linalg.norm(v - u, axis=1)
    )
    return int(np.argmin(np.round(extra, 9)))


class _Coverage:
    """Which users the SPs so far serve (``verify``'s rule in this mode), updated by each new
    SP through a KD-tree ball query: O(log n + k) per SP instead of a pass over the users."""

    def __init__(
        self, instance: Instance, stops: NDArray[np.float64], d2d: bool, tol: float
    ) -> None:
        self.users, self.radii, self.partner = instance.users, instance.radii, instance.partner
        self.d2d, self.tol = d2d, tol
        self.covered = np.array(verify(instance, stops, tol=tol).covered, dtype=bool)
        self.reach = (float(self.radii.max()) + tol) * (1.0 + 1e-9) + 1e-9
        self._tree: cKDTree | None = None

    def served(self, u: int) -> bool:
        p = int(self.partner[u])
        return bool(self.covered[u] or (self.d2d and p >= 0 and self.covered[p]))

    def unserved(self) -> NDArray[np.int64]:
        served = self.covered.copy()
        if self.d2d:
            has = self.partner >= 0
            served[has] |= self.covered[self.partner[has]]
        return np.flatnonzero(~served)

    def add(self, point: NDArray[np.float64], u: int) -> None:
        """The new SP ``point`` placed for user ``u`` (which it covers by construction)."""
        if self._tree is None:
            self._tree = cKDTree(self.users)
        near = np.asarray(self._tree.query_ball_point(point, self.reach), dtype=np.int64)
        dist = np.linalg.norm(self.users[near] - point, axis=1)
        self.covered[near[dist <= self.radii[near] + self.tol]] = True
        self.covered[u] = True


def _fixed_queue(
    pending: NDArray[np.int64], dist: NDArray[np.float64], user_order: UserOrder
) -> NDArray[np.int64]:
    """With fixed segments every user's distance to its nearest segment never changes, so the
    loop's order is one stable sort: nearest first (ties to the lower index), or by index."""
    if user_order == "index":
        return np.arange(pending.size)
    return np.argsort(dist, kind="stable")


def add_stop_points(
    instance: Instance,
    stops: ArrayLike,
    order: ArrayLike,
    *,
    d2d: bool = False,
    segments: Segments = "initial",
    origin_leg: bool = True,
    user_order: UserOrder = "distance",
    tol: float = DEFAULT_TOL,
    deadline: float | None = None,
) -> tuple[list[AddedStop], list[int]]:
    """Step 4: new SPs for every user the SPs ``stops`` leave unserved.

    ``order`` is the trajectory's visiting order of ``stops`` (from the origin). Returns
    the added SPs, in the order they were added, and the trajectory with them inserted, as
    indices into ``stops`` followed by the added SPs (no origin), E and C/D between the
    ends of their segment where they lengthen it least, F after the last SP.

    Loop: the unserved users (``verify``'s rule, with this mode's D2D relaxation) are
    handled one at a time, nearest the trajectory first (``user_order="distance"``); each
    gets :func:`new_stop_for` on its nearest segment, and the coverage is updated by the
    new SP before the next user is chosen. Every handled user is covered by its own SP
    (at distance at most R), so the loop ends after at most n SPs; in practice one per
    uncovered patch. With ``segments="initial"`` (the default) the segments are fixed, so
    the distances are computed once (O(n s)) and the loop walks one sorted queue, skipping
    users served meanwhile; with ``"current"`` they are recomputed after every SP (O(n s)
    per added SP). Coverage is updated by a KD-tree ball query around each new SP.
    ``deadline`` (a ``time.perf_counter()`` reading, or None): no SP is added after it, so
    users may be left unserved (the caller's ``verify`` says so).
    """
    base = as_stops(stops)
    traj = [int(i) for i in np.asarray(order, dtype=np.int64)]
    m0 = base.shape[0]
    if m0 == 0:
        raise ParameterError("stops", stops, "step 4 needs at least one initial SP")
    pts: dict[int, NDArray[np.float64]] = {i: base[i] for i in range(m0)}
    pts[ORIGIN] = np.asarray(instance.origin, dtype=np.float64)
    users, radii = instance.users, instance.radii

    def chain_segments(chain: list[int]) -> list[tuple[int, int]]:
        full = [ORIGIN, *chain]
        segs = list(zip(full[:-1], full[1:], strict=True))
        if not origin_leg and len(segs) > 1:
            segs = segs[1:]
        return segs

    def nearest(pending: NDArray[np.int64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        a_pts = np.array([pts[s[0]] for s in seg_list])
        b_pts = np.array([pts[s[1]] for s in seg_list])
        return nearest_segments(users[pending], a_pts, b_pts)

    seg_list = chain_segments(traj)  # with "initial", fixed for the whole loop
    last_initial = traj[-1]
    cov = _Coverage(instance, base, d2d, tol)
    added: list[AddedStop] = []
    pending = cov.unserved()
    dist, seg_of = nearest(pending)
    queue, head = _fixed_queue(pending, dist, user_order), 0
    while deadline is None or time.perf_counter() <= deadline:
        if segments == "current":
            if not pending.size:
                break
            j = int(np.argmin(dist)) if user_order == "distance" else 0
        else:  # coverage only grows: users served at the start never enter the queue
            while head < queue.size and cov.served(int(pending[queue[head]])):
                head += 1
            if head == queue.size:
                break
            j = int(queue[head])
        u = int(pending[j])
        sa, sb = seg_list[int(seg_of[j])]
        last = traj[-1] if segments == "current" else last_initial
        point, strategy = new_stop_for(
            users[u], pts[sa], pts[sb], float(radii[u]), is_last=sb == last
        )
        idx = m0 + len(added)
        pts[idx] = point
        added.append(AddedStop(point, strategy, u, pts[sa].copy(), pts[sb].copy()))
        traj = _insert(traj, idx, strategy, sa, sb, pts)
        cov.add(point, u)
        if segments == "current":
            seg_list = chain_segments(traj)
            pending = cov.unserved()
            dist, seg_of = nearest(pending)
    return added, traj


def _insert(
    traj: list[int],
    idx: int,
    strategy: Strategy,
    sa: int,
    sb: int,
    pts: dict[int, NDArray[np.float64]],
) -> list[int]:
    """The trajectory with the new SP ``idx`` inserted: F after the last SP, E, C and D
    between ``sa`` and ``sb`` (the ends of its segment) where it lengthens the chain least."""
    if strategy is Strategy.F:
        return [*traj, idx]
    full = [ORIGIN, *traj]
    lo, hi = full.index(sa), full.index(sb)
    at = lo + _cheapest_gap(full[lo : hi + 1], pts, pts[idx])
    full.insert(at + 1, idx)
    return full[1:]


def nearest_order(origin: ArrayLike, stops: ArrayLike) -> NDArray[np.int64]:
    """The O(m^2) nearest-next walk (disk_cover.geometry.nearest_order at a21865d)."""
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    s = as_stops(stops)
    m = s.shape[0]
    order = np.empty(m, dtype=np.int64)
    free = np.ones(m, dtype=bool)
    here = o
    for k in range(m):
        d = np.where(free, np.linalg.norm(s - here, axis=1), np.inf)
        j = int(np.argmin(d))
        order[k] = j
        free[j] = False
        here = s[j]
    return order
