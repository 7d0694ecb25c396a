"""Step 4 of the paper's K-means trajectory planning (section 3.2, Fig. 2): new stop points
for the users that the initial SPs leave unserved.

:func:`new_stop_for` places one SP for one user and its trajectory segment AB (strategies 2
and 3: E, C, D or F); :func:`add_stop_points` runs the loop over the unserved users and
inserts each new SP into the trajectory. The choices where the paper leaves room are listed
in :mod:`heuristics.kmeans`.
"""

from __future__ import annotations

import math
import time
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.errors import ParameterError
from disk_cover.geometry import nearest_segments, paired_segment_distances
from disk_cover.instance.model import Instance
from disk_cover.plan import AddedStop, Strategy
from disk_cover.verify import DEFAULT_TOL, as_stops, verify
from heuristics.placed_stops import PlacedStops

__all__ = ["new_stop_for", "new_stops", "add_stop_points", "STRATEGIES", "ORIGIN"]

Segments = Literal["initial", "current"]
UserOrder = Literal["distance", "index"]

ORIGIN = -1
"""Index of the origin in a trajectory's list of SP indices."""


STRATEGIES = (Strategy.E, Strategy.C, Strategy.D, Strategy.F)
"""The strategies in the order of the codes :func:`new_stops` returns (0 = E, ..., 3 = F)."""


def new_stops(
    users: NDArray[np.float64],
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    radii: NDArray[np.float64],
    is_last: NDArray[np.bool_],
) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
    """:func:`new_stop_for` for p users at once: user i with segment (a[i], b[i]), radius
    radii[i], B the last SP when is_last[i]. users, a, b (p, 2); radii, is_last (p,).

    Returns the (p, 2) SPs and (p,) codes into :data:`STRATEGIES`. Every entry is computed by
    the operations of the one-user rule (so the same numbers); O(p).
    """
    d, t = paired_segment_distances(users, a, b)
    q = a + t[:, None] * (b - a)
    r = radii[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        to_b = b - users
        c = users + r * to_b / np.linalg.norm(to_b, axis=1)[:, None]
        ab = b - a
        ab2 = np.einsum("ij,ij->i", ab, ab)
        along = np.einsum("ij,ij->i", users - a, ab) / ab2
        foot = np.where((ab2 > 0)[:, None], a + along[:, None] * ab, a)  # on the line AB
        to_foot = foot - users
        on_line = np.linalg.norm(to_foot, axis=1) <= 1e-9 * np.maximum(1.0, radii)
        to_foot = np.where(on_line[:, None], q - users, to_foot)
        dd = users + r * to_foot / np.linalg.norm(to_foot, axis=1)[:, None]
        via_c = np.linalg.norm(c - a, axis=1) + np.linalg.norm(b - c, axis=1)
        via_d = np.linalg.norm(dd - a, axis=1) + np.linalg.norm(b - dd, axis=1)
    code = np.where(d <= radii, 0, np.where(is_last, 3, np.where(via_c < via_d, 1, 2)))
    point = np.where((code == 0)[:, None], q, np.where((code == 2)[:, None], dd, c))
    return point, code.astype(np.int8)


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

    One row of :func:`new_stops`, the rule step 4 applies to every user at once.
    """
    p, pa, pb = (np.asarray(v, dtype=np.float64).reshape(1, 2) for v in (user, a, b))
    point, code = new_stops(p, pa, pb, np.array([float(radius)]), np.array([bool(is_last)]))
    return point[0], STRATEGIES[int(code[0])]


class _Chain:
    """The part of the trajectory between the ends A and B of one fixed segment, with the
    SPs inserted into it: their coordinates (A first, B last, in growable arrays), the
    lengths of its legs, and the inserted SPs' indices in flying order. Lengths are
    ``sqrt(dx * dx + dy * dy)``, the operations of ``np.linalg.norm(..., axis=1)``."""

    def __init__(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> None:
        self.x, self.y, self.legs = np.empty(16), np.empty(16), np.empty(16)
        self.x[:2], self.y[:2] = (a[0], b[0]), (a[1], b[1])
        self.legs[0] = _length(float(b[0] - a[0]), float(b[1] - a[1]))
        self.n = 2
        self.inner: list[int] = []

    def insert(self, idx: int, point: NDArray[np.float64]) -> None:
        """SP ``idx`` at ``point`` between the two consecutive points where it adds the least
        length |ux| + |xv| - |uv|, rounded to 1e-9 m (ties to the first)."""
        n, px, py = self.n, float(point[0]), float(point[1])
        dx, dy = self.x[:n] - px, self.y[:n] - py
        to_x = np.sqrt(dx * dx + dy * dy)
        at = int(np.argmin(np.round(to_x[:-1] + to_x[1:] - self.legs[: n - 1], 9)))
        if n == self.x.size:
            self.x, self.y, self.legs = (
                np.concatenate([v, np.empty(n)]) for v in (self.x, self.y, self.legs)
            )
        ux, uy, vx, vy = (
            float(self.x[at]),
            float(self.y[at]),
            float(self.x[at + 1]),
            float(self.y[at + 1]),
        )
        self.x[at + 2 : n + 1], self.y[at + 2 : n + 1] = self.x[at + 1 : n], self.y[at + 1 : n]
        self.x[at + 1], self.y[at + 1] = px, py
        self.legs[at + 2 : n] = self.legs[at + 1 : n - 1]
        self.legs[at], self.legs[at + 1] = _length(px - ux, py - uy), _length(vx - px, vy - py)
        self.n = n + 1
        self.inner.insert(at, idx)


def _length(dx: float, dy: float) -> float:
    return math.sqrt(dx * dx + dy * dy)


def _fixed_queue(
    pending: NDArray[np.int64], dist: NDArray[np.float64], user_order: UserOrder
) -> NDArray[np.int64]:
    """With fixed segments every user's distance to its nearest segment never changes, so the
    loop's order is one stable sort: nearest first (ties to the lower index), or by index."""
    if user_order == "index":
        return np.arange(pending.size)
    return np.argsort(dist, kind="stable")


_WINDOW = 64
"""How many queued users the fixed-segment loop settles per vectorised round."""


class _Unserved:
    """The users the initial SPs leave unserved (``verify``'s rule in the mode), by place:
    their indices, locations, limits R_user + tol and, in d2d mode, the place of their partner
    (the partner of an unserved user is unserved too: each user has at most one, neither is
    covered), else -1."""

    def __init__(self, instance: Instance, unserved: NDArray[np.int64], d2d: bool, tol: float):
        self.users = np.asarray(unserved, dtype=np.int64)
        self.xy = instance.users[self.users]
        self.limit = instance.radii[self.users] + tol  # verify's threshold
        at = np.full(instance.n, -1, dtype=np.int64)
        at[self.users] = np.arange(self.users.size)
        partner = instance.partner[self.users]
        self.mate = np.where(partner >= 0, at[np.maximum(partner, 0)], -1) if d2d else at[:0] - 1
        self.d2d = d2d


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
    new SP before the next user is chosen. A user counts as covered once an SP is within its
    R + ``tol`` (``verify``'s test) or once it has been handled (its own SP covers it by
    construction). Every handled user is covered by its own SP, so the loop ends after at
    most n SPs; in practice one per uncovered patch.

    With ``segments="initial"`` (the default) the segments are fixed, so everything that
    depends only on them is computed once, vectorised: each unserved user's nearest segment
    (O(n s)), the queue (one stable sort) and the SP each user would get (:func:`new_stops`).
    The loop then settles the queue in windows of 64 users: whether the SPs placed before the
    window cover a user (and, in d2d mode, its partner) is one KD-tree question for the whole
    window (:class:`heuristics.placed_stops.PlacedStops`), whether the SPs of the window's
    earlier users do is one 64 x 64 distance matrix; only the choice, user by user, of who
    gets an SP is sequential. Each SP is inserted in its segment's chain (O(length of that
    chain)). About O(n log n + m (log m + chain)) in all, where the plain loop was O(n) per SP.
    With ``"current"`` the nearest segments are recomputed after every SP (O(n s) per SP).
    ``deadline`` (a ``time.perf_counter()`` reading, or None): no SP is added after it, so
    users may be left unserved (the caller's ``verify`` says so).
    """
    base = as_stops(stops)
    traj = [int(i) for i in np.asarray(order, dtype=np.int64)]
    if base.shape[0] == 0:
        raise ParameterError("stops", stops, "step 4 needs at least one initial SP")
    todo = _Unserved(instance, verify(instance, base, d2d=d2d, tol=tol).unserved, d2d, tol)
    step = _fixed_segments if segments == "initial" else _current_segments
    return step(instance, base, traj, todo, origin_leg, user_order, deadline)


def _chain_segments(chain: list[int], origin_leg: bool) -> list[tuple[int, int]]:
    """The trajectory's segments (ORIGIN, chain[0]), (chain[0], chain[1]), ...; without the
    origin's leg unless it is the only one."""
    full = [ORIGIN, *chain]
    segs = list(zip(full[:-1], full[1:], strict=True))
    if not origin_leg and len(segs) > 1:
        segs = segs[1:]
    return segs


def _ends(
    seg_list: list[tuple[int, int]], pts: dict[int, NDArray[np.float64]]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    return np.array([pts[s[0]] for s in seg_list]), np.array([pts[s[1]] for s in seg_list])


def _points(instance: Instance, base: NDArray[np.float64]) -> dict[int, NDArray[np.float64]]:
    pts: dict[int, NDArray[np.float64]] = {i: base[i] for i in range(base.shape[0])}
    pts[ORIGIN] = np.asarray(instance.origin, dtype=np.float64)
    return pts


def _within(
    xy: NDArray[np.float64], limit: NDArray[np.float64], points: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """(b, w): SP i of ``points`` ((b, 2)) within ``limit`` of user j of ``xy`` ((w, 2)), by
    ``np.linalg.norm(user - SP) <= limit`` (verify's test as step 4 applies it)."""
    return np.linalg.norm(xy[None, :, :] - points[:, None, :], axis=2) <= limit[None, :]


def _fixed_segments(
    instance: Instance,
    base: NDArray[np.float64],
    traj: list[int],
    todo: _Unserved,
    origin_leg: bool,
    user_order: UserOrder,
    deadline: float | None,
) -> tuple[list[AddedStop], list[int]]:
    """Step 4 on the initial trajectory's segments (see :func:`add_stop_points`)."""
    m0 = base.shape[0]
    seg_list = _chain_segments(traj, origin_leg)
    a_pts, b_pts = _ends(seg_list, _points(instance, base))
    dist, seg_of = nearest_segments(todo.xy, a_pts, b_pts)
    queue = _fixed_queue(todo.users, dist, user_order)
    last = np.array([s[1] == traj[-1] for s in seg_list])
    radii = instance.radii[todo.users]
    point, code = new_stops(todo.xy, a_pts[seg_of], b_pts[seg_of], radii, last[seg_of])
    chains = [_Chain(a_pts[j], b_pts[j]) for j in range(len(seg_list))]
    tail: list[int] = []  # F's, after the last SP
    placed = PlacedStops(todo.users.size)
    handled = np.zeros(todo.users.size, dtype=bool)
    added: list[AddedStop] = []
    for head in range(0, queue.size, _WINDOW):
        win = queue[head : head + _WINDOW]
        xy, limit, spots = todo.xy[win], todo.limit[win], point[win]
        served = placed.covers(xy, limit)  # by the SPs placed before this window
        by_window = _within(xy, limit, spots)  # [i, j]: user i's SP covers user j
        mate = todo.mate[win] if todo.d2d else np.full(win.size, -1)
        if todo.d2d:
            has = mate >= 0
            mxy, mlimit = todo.xy[mate[has]], todo.limit[mate[has]]
            served[has] |= placed.covers(mxy, mlimit)
            mate_by_window = np.zeros_like(by_window)
            mate_by_window[:, has] = _within(mxy, mlimit, spots)
        hit = np.zeros(win.size, dtype=bool)  # covered by the SPs of this window so far
        mine: list[int] = []
        for i in range(win.size):
            if served[i] or hit[i] or (mate[i] >= 0 and handled[mate[i]]):
                continue
            if deadline is not None and time.perf_counter() > deadline:
                placed.add(spots[mine])
                return added, _trajectory(seg_list, chains, tail)
            j = int(win[i])
            s, x = int(seg_of[j]), spots[i].copy()
            strategy = STRATEGIES[int(code[j])]
            idx = m0 + len(added)
            added.append(
                AddedStop(x, strategy, int(todo.users[j]), a_pts[s].copy(), b_pts[s].copy())
            )
            if strategy is Strategy.F:
                tail.append(idx)
            else:
                chains[s].insert(idx, x)
            handled[j] = True
            mine.append(i)
            hit |= by_window[i]
            if todo.d2d:
                hit |= mate_by_window[i]
        placed.add(spots[mine])
    return added, _trajectory(seg_list, chains, tail)


def _trajectory(
    seg_list: list[tuple[int, int]], chains: list[_Chain], tail: list[int]
) -> list[int]:
    """The SP indices in flying order (no origin): each segment's inserted SPs before its B,
    then the F's."""
    full = [ORIGIN] if seg_list[0][0] == ORIGIN else [ORIGIN, seg_list[0][0]]
    for (_, b), chain in zip(seg_list, chains, strict=True):
        full += [*chain.inner, b]
    return full[1:] + tail


def _current_segments(
    instance: Instance,
    base: NDArray[np.float64],
    traj: list[int],
    todo: _Unserved,
    origin_leg: bool,
    user_order: UserOrder,
    deadline: float | None,
) -> tuple[list[AddedStop], list[int]]:
    """Step 4 on the trajectory as updated by every SP (see :func:`add_stop_points`)."""
    m0 = base.shape[0]
    pts = _points(instance, base)
    covered = np.zeros(todo.users.size, dtype=bool)
    served = covered.copy()
    added: list[AddedStop] = []
    while deadline is None or time.perf_counter() <= deadline:
        pending = np.flatnonzero(~served)
        if not pending.size:
            break
        seg_list = _chain_segments(traj, origin_leg)
        a_pts, b_pts = _ends(seg_list, pts)
        dist, seg_of = nearest_segments(todo.xy[pending], a_pts, b_pts)
        j = int(np.argmin(dist)) if user_order == "distance" else 0
        u = int(todo.users[pending[j]])
        sa, sb = seg_list[int(seg_of[j])]
        x, strategy = new_stop_for(
            instance.users[u], pts[sa], pts[sb], float(instance.radii[u]), is_last=sb == traj[-1]
        )
        idx = m0 + len(added)
        pts[idx] = x
        added.append(AddedStop(x, strategy, u, pts[sa].copy(), pts[sb].copy()))
        traj = _insert(traj, idx, strategy, sa, sb, pts)
        covered |= _within(todo.xy, todo.limit, x[None, :])[0]
        covered[pending[j]] = True
        served = covered.copy()
        if todo.d2d:
            has = todo.mate >= 0
            served[has] |= covered[todo.mate[has]]
    return added, traj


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
