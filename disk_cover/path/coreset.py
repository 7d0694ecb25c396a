"""The shortest trajectory at scale: a target coreset grown by its violators.

Above ``CORESET_ABOVE`` users, :func:`disk_cover.shortest_trajectory` does not hand every
user's disk to the CETSP search (its first LKH tour and SOCP run over all essential disks,
and its leg-distance and domination steps grow with their square: at 10^5 users it ran out
of memory). It searches over a *coreset* S of representative users instead, the idea that
:func:`disk_cover.fast_cover` uses above 20 000 users:

1. S_0: one user per occupied square cell of side ``CORESET_CELL`` x the smallest radius
   (the first user of each cell, :func:`disk_cover.cover.candidates.thin_by_cells`), with
   (d2d) the partners of its users, so that every target group of S is whole.
2. The CETSP search (:func:`disk_cover.path.cetsp.search.search_route`) on S's targets,
   its deterministic kick budget; under a time limit it leaves the growth a reserve.
3. The route is checked against *every* user by the independent checker
   (:func:`disk_cover.verify_trajectory.check_trajectory`, fly-by: the route's legs). The
   users it misses join S, thinned to the farthest from the route in each cell of a grid
   ``GROW_FINER`` times finer (whole pairs), and the route is warm-started on the grown S
   (:mod:`disk_cover.path.warm`): those groups inserted at their cheapest leg, then the
   search's own settle (fixed-order SOCP, drop the visits other legs serve, re-insert).
4. Repeated until the route serves every user; then LKH reorderings of the route
   (``MAX_CLIMBS`` at most) and 3-4 again while they shorten it. For hover, the stops that
   :func:`disk_cover.path.hover.hover_stops` places along the route for S are checked
   (``check_trajectory`` hover, i.e. :func:`disk_cover.verify`); users they miss (the route
   passes within reach, no stop does) join S, thinned, and the stops are placed again (any
   service model whose ``route_serves`` is False: its ``place``, checked in that model).

Termination. S's groups are served by the route (the search serves every group it is given),
so every growth adds a user not in S: at most n growths. After ``MAX_GROWTHS`` growths, or
``LATE_GROWTHS`` past the time limit, the users still missed are served by *spurs*
(:func:`disk_cover.path.warm.spurs`: the route keeps every old leg and gets a detour to each
missed disk; ``seq`` is -1 at the detours' anchors), in passes over the farthest missed user
per cell and a last pass over all; a pass cannot unserve anyone, so only the users missed
before it are checked again.

Why a bound of S bounds the instance: a trajectory that serves every user serves S, so the
optimum over S is at most the optimum over all users, and a lower bound proven for S's
targets (the branch-and-bound of :mod:`disk_cover.path.length_bounds`, certificate re-checked
on S's coordinates) is a lower bound for the instance.

Cost: each check is O(n x legs) in blocks (fly-by) or O(n log m) (hover, a KD-tree); the
searches run on |S| targets (about 900 users at R = 400 m in the paper's 2 km square, a few
thousand after growth); no structure of size n^2 or n x |S|. Same instance and seed, same
trajectory (the growth is deterministic; a time limit can only cut it short).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.candidates import thin_by_cells
from disk_cover.errors import InternalError
from disk_cover.geometry import polyline, polyline_distance, route_length
from disk_cover.instance.model import Instance
from disk_cover.path.cetsp.search import Route, search_route
from disk_cover.path.targets import Targets
from disk_cover.path.warm import Descent, spurs
from disk_cover.service import Flyby, ServiceModel, service_model
from disk_cover.verify_trajectory import check_trajectory

__all__ = ["CORESET_ABOVE", "CORESET_CELL", "GrownRoute", "grow_route"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

CORESET_ABOVE = 2500
"""Users above which shortest_trajectory searches over a coreset (data/ has at most 1 936,
Mennell's CETSP sets at most 1 000: they are solved over every disk, as before)."""
CORESET_CELL = 1.0 / 6.0
"""Cell side of the coreset's thinning, times the smallest radius (doubled while S_0 would
have more than ``MAX_START`` users)."""
MAX_START = 4000
GROW_FINER = 4.0
"""The users a route misses join the coreset thinned to cells this many times finer."""
RESERVE_CHECKS = 40
RESERVE_SHARE = 0.25
MIN_SEARCH_SHARE = 0.3
"""Under a time limit the first search (and its kicks) leaves the growth and the bound a
reserve of ``RESERVE_CHECKS`` checks of every user plus ``RESERVE_SHARE`` of the time (the
branch-and-bound's 200 nodes take about 10 s on a coreset of 2 400 users), and gets at
least ``MIN_SEARCH_SHARE`` of it (a check takes about 0.6 s at 10^6 users)."""
MAX_GROWTHS = 60
"""Warm-started growths before the users still missed are served by spurs."""
LATE_GROWTHS = 3
"""Warm-started growths allowed after the time limit (each costs a check of every user),
before the users still missed are served by spurs."""
MAX_CLIMBS = 8
"""LKH reorderings of the grown route (each followed by growth until it serves everyone)."""
_BLOCK = 4096
_TOL = 5e-7
"""Metres of slack when the solver decides a user is served (the checkers allow 1e-6)."""
_SPUR_PASSES = 4


@dataclass(frozen=True)
class GrownRoute:
    """A route serving every user, found over the coreset.

    route: visits (indices into ``targets``, -1 at a spur's anchor), points, length, stats.
    targets: the coreset's targets (a subset of the instance's, whole groups); the hover
        stops placed on the route for them serve every user.
    """

    route: Route
    targets: Targets


class _Coreset:
    """The coreset S: sorted user indices, whole groups, and their targets."""

    def __init__(self, instance: Instance, full: Targets, d2d: bool, cell: float) -> None:
        self.instance, self.full, self.d2d = instance, full, d2d
        self.xy = np.asarray(instance.users, dtype=np.float64)
        self.side = cell * float(np.min(instance.radii))
        while (first := thin_by_cells(self.xy, self.side)).size > MAX_START:
            self.side *= 2.0  # a few tiny radii must not make S_0 the whole instance
        self.users = self._whole(first)
        self.targets = full.subset(self.users)

    def _whole(self, idx: IntArray) -> IntArray:
        if not self.d2d:
            return np.unique(idx).astype(np.int64)
        p = np.asarray(self.instance.partner)[idx]
        return np.unique(np.r_[idx, p[p >= 0]]).astype(np.int64)

    def grow(self, missed: IntArray, *, thin: bool) -> IntArray:
        """Add ``missed`` (one per cell when ``thin``); the map from old to new S indices."""
        if thin:
            missed = missed[thin_by_cells(self.xy[missed], self.side / GROW_FINER)]
        old = self.users
        self.users = self._whole(np.r_[old, missed])
        self.targets = self.full.subset(self.users)
        return np.searchsorted(self.users, old).astype(np.int64)


def _remap(seq: IntArray, mapping: IntArray) -> IntArray:
    return np.where(seq >= 0, mapping[np.maximum(seq, 0)], -1).astype(np.int64)


_ROUTE = Flyby().name
"""The route itself is checked as a fly-by polyline (whatever the service model)."""


def _missed(instance: Instance, pts: FloatArray, service: str, d2d: bool, closed: bool) -> IntArray:
    check = check_trajectory(instance, pts, service=service, d2d=d2d, closed=closed)
    return np.asarray(check.unserved, dtype=np.int64)


class _Growth:
    """The state of the growth: the coreset, the route over it, the counts."""

    def __init__(self, instance: Instance, core: _Coreset, start: Route, service: str,
                 d2d: bool, closed: bool, seed: int, deadline: float) -> None:  # fmt: skip
        self.instance, self.core, self.service, self.d2d = instance, core, service, d2d
        self.closed, self.seed, self.deadline = closed, seed, deadline
        self.seq, self.pts = start.seq, start.points
        self.counts = dict(start.stats, coreset_start=int(core.users.size), growths=0, spurs=0,
                           climbs=0)  # fmt: skip

    def _far_first(self, missed: IntArray) -> IntArray:
        """``missed`` by decreasing distance from the route (so thinning keeps the farthest
        of each cell)."""
        verts = polyline(self.core.targets.origin, self.pts, self.closed)
        xy = self.core.xy[missed]
        dist = np.concatenate([polyline_distance(xy[s : s + _BLOCK], verts)
                               for s in range(0, missed.size, _BLOCK)])  # fmt: skip
        return missed[np.argsort(-dist, kind="stable")]

    def grow(self, missed: IntArray) -> None:
        """Missed users join S; the route is settled on it (or, late, spurs serve them)."""
        c = self.counts
        if time.monotonic() >= self.deadline:
            c["late_growths"] = c.get("late_growths", 0) + 1
        late = (
            c["spurs"] > 0 or c["growths"] >= MAX_GROWTHS or c.get("late_growths", 0) > LATE_GROWTHS
        )
        c["growths"] += 1
        if late:
            return self.spur(missed)
        self.seq = _remap(self.seq, self.core.grow(self._far_first(missed), thin=True))
        got = Descent(self.core.targets, self.closed, self.seed, c).settle(self.seq, self.pts)
        if got is None:
            return self.spur(missed)
        self.seq, self.pts = got
        return None

    def spur(self, missed: IntArray) -> None:
        """Spurs for the missed users: passes over them thinned, the last over all. A pass
        keeps every old leg, so only users missed before can be missed after it."""
        c = self.counts
        if time.monotonic() >= self.deadline:
            c["stopped_by_time"] = 1
        c["spurred_users"] = c.get("spurred_users", 0) + int(missed.size)
        for k in range(_SPUR_PASSES):
            last = k == _SPUR_PASSES - 1
            kept = self._far_first(missed)  # the farthest of each cell of S_0's side, then all
            kept = kept if last else kept[thin_by_cells(self.core.xy[kept], self.core.side)]
            self.seq = _remap(self.seq, self.core.grow(kept, thin=False))
            self.seq, self.pts = spurs(self.core.targets, self.seq, self.pts, self.closed)
            c["spurs"] += 1
            missed = self._still_missed(missed)
            if missed.size == 0:
                return
        raise InternalError("grow_route: users still missed after the spurs")

    def _still_missed(self, missed: IntArray) -> IntArray:
        """Which of ``missed`` the route still misses (solver-side distances; the loop's
        next check is the independent one on every user)."""
        missed = np.sort(missed)
        verts = polyline(self.core.targets.origin, self.pts, self.closed)
        xy, r = self.core.xy[missed], np.asarray(self.instance.radii)[missed]
        dist = np.concatenate([polyline_distance(xy[s : s + _BLOCK], verts)
                               for s in range(0, missed.size, _BLOCK)])  # fmt: skip
        ok = dist <= r + _TOL
        if self.d2d:  # a missed user's partner is missed too (both unserved)
            p = np.asarray(self.instance.partner)[missed]
            at = np.clip(np.searchsorted(missed, p), 0, missed.size - 1)
            ok |= (p >= 0) & (missed[at] == p) & ok[at]
        return missed[~ok]

    def climb(self) -> bool:
        """LKH reorderings on the grown S; True when they shortened the route."""
        c = self.counts
        if c["spurs"] or c["climbs"] >= MAX_CLIMBS or time.monotonic() >= self.deadline:
            return False
        c["climbs"] += 1
        before = route_length(self.core.targets.origin, self.pts, self.closed)
        d = Descent(self.core.targets, self.closed, self.seed, c)
        self.seq, self.pts = d.climb(self.seq, self.pts, self.deadline)
        return route_length(self.core.targets.origin, self.pts, self.closed) < before

    def serve_all(self) -> None:
        """Grow until the route serves every user; climb; again while the climb shortens."""
        while True:
            missed = _missed(self.instance, self.pts, _ROUTE, self.d2d, self.closed)
            if missed.size:
                self.grow(missed)
            elif not self.climb():
                return

    def place_points(self, model: ServiceModel) -> None:
        """Grow S (thinned) until the points ``model`` places for it serve every user (a
        model whose points need this check: hover)."""
        while True:
            verts = polyline(self.core.targets.origin, self.pts, self.closed)
            points = model.place(self.core.targets, verts, self.closed)
            missed = _missed(self.instance, points, model.name, self.d2d, self.closed)
            if missed.size == 0:
                return
            self.seq = _remap(self.seq, self.core.grow(missed, thin=True))
            self.counts["hover_growths"] = self.counts.get("hover_growths", 0) + 1


def _search_deadline(
    instance: Instance, core: _Coreset, d2d: bool, closed: bool, deadline: float
) -> float:
    """When the first search must stop: the time left less a reserve for the growth,
    ``RESERVE_CHECKS`` times one check of every user (timed on a polyline through 20 of
    S_0's users) plus ``RESERVE_SHARE`` of the time left; at least ``MIN_SEARCH_SHARE``."""
    if np.isinf(deadline):
        return deadline
    t0 = time.monotonic()
    _missed(instance, core.xy[core.users[:20]], _ROUTE, d2d, closed)
    now = time.monotonic()
    left = max(deadline - now, 0.0)
    reserve = RESERVE_CHECKS * (now - t0) + RESERVE_SHARE * left
    return now + max(MIN_SEARCH_SHARE * left, left - reserve)


def grow_route(
    instance: Instance,
    targets: Targets,
    *,
    service: str,
    d2d: bool,
    closed: bool,
    seed: int,
    kicks: int | None,
    deadline: float,
    cell: float = CORESET_CELL,
) -> GrownRoute:
    """The route over a coreset grown until it serves every user (see the module doc).

    ``targets``: the instance's (:func:`disk_cover.path.targets.targets_of`), one disk per
    user; ``deadline``: a ``time.monotonic()`` instant, or inf."""
    core = _Coreset(instance, targets, d2d, cell)
    first = _search_deadline(instance, core, d2d, closed, deadline)
    start = search_route(core.targets, closed=closed, seed=seed, kicks=kicks, deadline=first)
    g = _Growth(instance, core, start, service, d2d, closed, seed, deadline)
    g.serve_all()
    model = service_model(service)
    if not model.route_serves:
        g.place_points(model)
    g.counts["coreset_users"] = int(core.users.size)
    t = core.targets
    route = Route(g.seq, g.pts, route_length(t.origin, g.pts, closed), g.counts)
    return GrownRoute(route, t)
