"""Shorten a UAV path by moving its stop points within the disks of the users they serve.

With the visiting order fixed and every user u assigned to a stop a(u) that serves it,

    min_{s_1..s_M}  ||s_{o(1)} - w_0|| + sum_{k=2..M} ||s_{o(k)} - s_{o(k-1)}||
                    (+ ||w_0 - s_{o(M)}|| when closed)
    s.t.            ||s_{a(u)} - w_u|| <= r_u         for every assigned user u

is a second-order cone program (w_0 the origin, o the order, r_u the user's radius): the
objective is a sum of Euclidean norms of affine expressions and each constraint a disk.
It is the fixed-order SOCP of :mod:`disk_cover.path.fixed_order` (the toolkit's one
builder, on Clarabel's own interface) with several disks on one point:
:func:`~disk_cover.path.fixed_order.fixed_order_points`. (Until issue 25 it was built here
with cvxpy: ``bench.path_quality --sections refine`` on the 10 paper instances of data/
gives the same refined lengths to the centimetre, 14 of 14 rows, in 0.07-0.48 s instead of
0.17-1.04 s; docs/kernel.md.)

Assignment. Strict mode: every user goes to its nearest stop (which serves it). d2d mode:
an unpaired user must be covered; of each D2D pair one member is assigned, a covered one,
and of two covered members the one whose disk comes nearer the current path (the smaller
distance from the polyline minus the radius), the less binding choice. Users whose
assigned stop is the same and whose radii are equal are cut to the vertices of their
convex hull: the farthest point of a set from any s is a hull vertex, so the hull
vertices' disks imply the others'.

Alternation. Refine the positions (SOCP), re-assign, re-order (``plan_path``), and repeat
while a round shortens the path by more than ``rel_tol``; a new order or new positions are
only taken when shorter. Every round's stops serve every user in the mode asked for (they
satisfy the constraints of the assignment, which serves everyone), so the result passes
:func:`disk_cover.verify` and is never longer than the input.

Safety against solver rounding. The model uses radii shrunk by ``1e-6`` (relative), but
never below the current distance (so the current stops are feasible and the SOCP always
has a solution). After the solve each stop is checked against its users' disks (radius
max(r_u, current distance)); one that a rounding error put outside is pulled back toward
its old position by bisection (the feasible set is convex and holds the old position).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull, QhullError

from disk_cover.errors import ParameterError
from disk_cover.geometry import path_length, polyline_distance
from disk_cover.instance.model import Instance
from disk_cover.params import check_int, check_time_limit
from disk_cover.path.fixed_order import fixed_order_points
from disk_cover.path.plan import METHODS, plan_path
from disk_cover.result import NoBound, frozen_mapping
from disk_cover.status import Status
from disk_cover.verify import Coverage, as_stops, verify

__all__ = ["RefineResult", "refine_path"]

_SHRINK = 1e-6


@dataclass(frozen=True)
class RefineResult(NoBound):
    """A refined path (the toolkit's result protocol: objective = length, no bound).

    stops: (m, 2) the moved stop points (same count and indices as the input).
    order: visiting order of ``stops`` after the origin.
    length: metres, recomputed from the coordinates; also ``objective``.
    initial_length: the input path's length.
    status: FEASIBLE (a local optimum of the alternation; no proven bound).
    runtime: seconds.
    coverage: :func:`disk_cover.verify` of the result in its mode (all served).
    d2d, closed: the coverage mode and whether the path returns to the origin.
    stats: ``rounds`` (refine/re-order rounds run), ``socp_solves`` and ``socp_failures``
        (cone programs solved and those whose answer could not be used),
        ``constrained_users`` (assigned users left in the last SOCP after the hull cut);
        each also an attribute.
    """

    stops: NDArray[np.float64]
    order: NDArray[np.int64]
    length: float
    initial_length: float
    status: Status
    runtime: float
    coverage: Coverage
    d2d: bool
    closed: bool
    stats: Mapping[str, int]

    def __post_init__(self) -> None:
        object.__setattr__(self, "stats", frozen_mapping(self.stats))

    @property
    def objective(self) -> float:
        return self.length

    @property
    def rounds(self) -> int:
        return self.stats["rounds"]

    @property
    def socp_solves(self) -> int:
        return self.stats["socp_solves"]

    @property
    def socp_failures(self) -> int:
        return self.stats["socp_failures"]

    @property
    def constrained_users(self) -> int:
        return self.stats["constrained_users"]

    @property
    def gain(self) -> float:
        """Metres saved."""
        return self.initial_length - self.length

    @property
    def relative_gain(self) -> float:
        return self.gain / self.initial_length if self.initial_length > 0 else 0.0


def _assign(
    instance: Instance, stops: NDArray[np.float64], order: NDArray[np.int64], d2d: bool,
    closed: bool,
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(users, their stops): the users whose disks constrain the stops."""
    cov = verify(instance, stops, d2d=d2d)
    covered = np.asarray(cov.covered)
    n = instance.n
    keep = covered.copy()
    if d2d and instance.pairs.shape[0]:
        pairs = instance.pairs
        a, b = pairs[:, 0], pairs[:, 1]
        both = covered[a] & covered[b]
        if both.any():
            o = instance.origin.reshape(1, 2)
            poly = np.vstack([o, stops[order], o] if closed else [o, stops[order]])
            ab = np.concatenate([a[both], b[both]])
            excess = np.full(n, np.inf)
            excess[ab] = polyline_distance(instance.users[ab], poly) - instance.radii[ab]
            drop_b = both & (excess[a] <= excess[b])
            drop_a = both & ~drop_b
            keep[b[drop_b]] = False
            keep[a[drop_a]] = False
    users = np.nonzero(keep)[0].astype(np.int64)
    return users, np.asarray(cov.nearest)[users]


def _hull_cut(
    instance: Instance, users: NDArray[np.int64], at: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Keep, per stop, the users that can bind (hull vertices of equal-radius groups)."""
    if users.size == 0:
        return users, at
    ix = np.argsort(at, kind="stable")
    users, at = users[ix], at[ix]
    bounds = np.flatnonzero(np.diff(at)) + 1
    keep = []
    for grp in np.split(np.arange(users.size), bounds):
        u = users[grp]
        r = instance.radii[u]
        if u.size > 3 and np.ptp(r) == 0.0:
            try:
                hull = ConvexHull(instance.users[u])
                keep.append(grp[np.sort(hull.vertices)])
                continue
            except QhullError:  # collinear or repeated points: keep them all
                pass
        keep.append(grp)
    sel = np.concatenate(keep)
    return users[sel], at[sel]


def _socp(
    instance: Instance, stops: NDArray[np.float64], order: NDArray[np.int64],
    users: NDArray[np.int64], at: NDArray[np.int64], closed: bool,
) -> NDArray[np.float64] | None:
    """The SOCP's stops (checked against the disks), or None if the solver failed. Solved
    by :func:`disk_cover.path.fixed_order.fixed_order_points` (Clarabel's default
    tolerances): stop order[k] is the trajectory's point k + 1, and each assigned user's
    disk holds its stop's point."""
    m = stops.shape[0]
    # work in a frame centred on the stops and scaled by the largest radius
    centre = stops.mean(axis=0)
    scale = float(instance.radii.max())
    w = (instance.users[users] - centre) / scale
    d_old = np.linalg.norm(stops[at] - instance.users[users], axis=1)
    r_allowed = np.maximum(instance.radii[users], d_old)
    r_model = np.maximum(instance.radii[users] * (1.0 - _SHRINK), d_old) / scale
    position = np.empty(m, dtype=np.int64)
    position[order] = np.arange(m)
    q = fixed_order_points((instance.origin - centre) / scale, m, position[at], w, r_model,
                           closed=closed)  # fmt: skip
    if q is None:
        return None
    new = np.empty_like(stops)
    new[order] = q * scale + centre
    # pull back any stop a rounding error put outside one of its disks
    dist = np.linalg.norm(new[at] - instance.users[users], axis=1)
    for j in np.unique(at[dist > r_allowed]):
        mine = at == j
        wj, rj = instance.users[users[mine]], r_allowed[mine]
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            p = stops[j] + mid * (new[j] - stops[j])
            if (np.linalg.norm(wj - p, axis=1) <= rj).all():
                lo = mid
            else:
                hi = mid
        new[j] = stops[j] + lo * (new[j] - stops[j])
    return new


def _check(
    m: int, order: ArrayLike, reorder: str | None, path_time_limit: float | None,
    max_rounds: int, rel_tol: float,
) -> NDArray[np.int64]:
    """Validate refine_path's parameters; the order as an int array."""
    o = np.asarray(order)
    if o.shape != (m,) or not np.array_equal(np.sort(o.astype(np.int64)), np.arange(m)):
        raise ParameterError("order", order, f"must be a permutation of 0..{m - 1}")
    if reorder is not None and reorder not in METHODS:
        raise ParameterError("reorder", reorder, f"unknown path method (known: {METHODS})")
    check_time_limit("path_time_limit", path_time_limit)
    check_int("max_rounds", max_rounds, 0)
    if isinstance(rel_tol, bool) or not (isinstance(rel_tol, (int, float)) and rel_tol >= 0):
        raise ParameterError("rel_tol", rel_tol, "must be a number >= 0")
    return o.astype(np.int64)


def refine_path(
    instance: Instance,
    stops: ArrayLike,
    order: ArrayLike,
    *,
    d2d: bool = False,
    closed: bool = False,
    reorder: str | None = "ortools",
    path_time_limit: float | None = None,
    max_rounds: int = 10,
    rel_tol: float = 1e-6,
) -> RefineResult:
    """Move the stops within their users' disks, and re-order them, to shorten the path.

    Parameters
    ----------
    instance: the instance (users, radii, pairs, origin).
    stops: (m, 2) stop points that serve every user in the mode asked for.
    order: the visiting order of ``stops`` after the origin (a permutation of 0..m-1).
    d2d: coverage mode: one covered member per D2D pair suffices.
    closed: the path returns to the origin.
    reorder: the ``plan_path`` method used to re-order between refinements, or None to
        keep the order fixed.
    path_time_limit: time limit of each re-ordering; None (default) for none, so that the
        answer depends only on the inputs (``plan_path``'s deterministic budget).
    max_rounds: most refine/re-order rounds.
    rel_tol: stop when a round shortens the path by less than this fraction.

    Raises ParameterError when the stops do not serve every user, the order is not a
    permutation, or a parameter is out of range.
    """
    t0 = time.perf_counter()
    s = as_stops(stops)
    m = s.shape[0]
    o = _check(m, order, reorder, path_time_limit, max_rounds, rel_tol)
    coverage = verify(instance, s, d2d=d2d)
    if not coverage.all_served:
        mode = "d2d" if d2d else "strict"
        raise ParameterError(
            "stops", f"<{m} stops>",
            f"{coverage.n_unserved} users unserved in {mode} mode; refine_path needs a cover",
        )
    origin = instance.origin
    initial = path_length(origin, s, o, closed=closed)
    best_s, best_o, best_len = s, o, initial
    stats = {"rounds": 0, "socp_solves": 0, "socp_failures": 0, "constrained_users": 0}
    while m > 0 and stats["rounds"] < max_rounds:
        stats["rounds"] += 1
        start_len = best_len
        users, at = _hull_cut(instance, *_assign(instance, best_s, best_o, d2d, closed))
        stats["constrained_users"] = int(users.size)
        new = _socp(instance, best_s, best_o, users, at, closed)
        stats["socp_solves"] += 1
        if new is None or not verify(instance, new, d2d=d2d).all_served:
            stats["socp_failures"] += 1
        else:
            length = path_length(origin, new, best_o, closed=closed)
            if length < best_len:
                best_s, best_len = new, length
        if reorder is not None and m > 1:
            plan = plan_path(origin, best_s, method=reorder, closed=closed,
                             time_limit=path_time_limit)
            if plan.length < best_len:
                best_o, best_len = plan.order, plan.length
        if start_len - best_len <= rel_tol * start_len:
            break
    coverage = verify(instance, best_s, d2d=d2d)
    if not coverage.all_served:  # cannot happen (each accepted step was verified); be safe
        best_s, best_o, best_len = s, o, initial
        coverage = verify(instance, s, d2d=d2d)
    return RefineResult(
        best_s, best_o, best_len, initial, Status.FEASIBLE, time.perf_counter() - t0,
        coverage, bool(d2d), bool(closed), stats,
    )
