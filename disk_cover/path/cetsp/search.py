"""The CETSP search: the driver that alternates order and positions.

One *round* from a visiting sequence of disks and their points:

1. order   LKH-3 tour (or open path) through the current visit points;
2. descend the fixed-order problem solved exactly as an SOCP (:mod:`.socp`);
3. drop    visits whose group another leg already serves (:mod:`.essential`);
4. repair  re-insert groups the moved route no longer serves, at their cheapest leg, and
           descend again (repeated until every group is served).

Rounds repeat while they shorten the route; when a round does not, the Or-opt relocations
of :mod:`.moves` (each visit moved to the leg where it costs least, evaluated on the route's
own length) are tried and settled, and the climb goes on if they shorten it. Then *kicks*
diversify: the points are pulled towards their disk centres (see :func:`_kick`, a seeded
generator) and LKH orders the pulled points, or a window of visits is dropped and
repaired (:func:`_ruin`); the rounds run from there, and a kick is kept only when its
route is shorter than the best (:func:`_budget` sets how many). The first start is the LKH
tour of the essential disk centres, the later ones (:func:`_restarts`) LKH tours of greedy
hitting sets of the disks (:mod:`.starts`).

The budget is counted in kicks (deterministic: same targets and seed, same route); a
deadline, when given, can only cut it short. Opt-in (``fill_until``), the time the budget
leaves is spent on further starts, alternately new hitting sets and region crossovers of
two routes of a pool of the best (:mod:`.crossover`); with it, the first start is also
weighed against climbed sweep starts (:mod:`.strips`, :func:`_sweeps`) before the kicks.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from disk_cover.geometry import route_length
from disk_cover.path.cetsp.crossover import region_crossover
from disk_cover.path.cetsp.essential import essential_disks
from disk_cover.path.cetsp.moves import relocate
from disk_cover.path.cetsp.starts import hitting_visits
from disk_cover.path.cetsp.steps import Steps
from disk_cover.path.cetsp.strips import pick_sweep, sweep_starts
from disk_cover.path.targets import Targets

__all__ = ["Route", "search_route"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass
class Route:
    """A route: disks visited in order (indices into the targets), their points, length."""

    seq: IntArray
    points: FloatArray
    length: float
    stats: dict[str, int] = field(default_factory=dict)


def _kick(rng: np.random.Generator, pts: FloatArray, centres: FloatArray, k: int) -> FloatArray:
    """Points pulled towards their disk centres, for LKH to reorder.

    Routes of up to ``LOCAL_ABOVE`` visits: odd kicks pull every point by a random fraction
    in [0, 1]; even kicks move a random window (a fifth of the route, at least 3) fully and
    pull the others by fractions in [0, 0.3]. Longer routes: only a window of
    ``LOCAL_WINDOW`` visits moves (fully on even kicks, by random fractions on odd ones), so
    that a kick is a local change that the rest of the route does not undo."""
    m = pts.shape[0]
    if m > LOCAL_ABOVE:
        alpha: FloatArray = np.zeros(m)
        start = int(rng.integers(0, m - LOCAL_WINDOW + 1))
        part = np.asarray(rng.random(LOCAL_WINDOW), dtype=np.float64) if k % 2 else 1.0
        alpha[start : start + LOCAL_WINDOW] = part
        return pts + alpha[:, None] * (centres - pts)
    if k % 2:
        pull: FloatArray = np.asarray(rng.random(m), dtype=np.float64)
        return pts + pull[:, None] * (centres - pts)
    alpha = np.asarray(rng.random(m), dtype=np.float64) * KICK_PULL
    w = max(3, m // 5)
    start = int(rng.integers(0, max(m - w, 0) + 1))
    alpha[start : start + w] = 1.0
    return pts + alpha[:, None] * (centres - pts)


LOCAL_ABOVE = 80
LOCAL_WINDOW = 25
KICK_PULL = 0.3


class _Search(Steps):
    def __init__(self, t: Targets, closed: bool, seed: int) -> None:
        counts = {"rounds": 0, "socp_solves": 0, "lkh_calls": 0, "dropped": 0, "repaired": 0}
        super().__init__(t, closed, counts)
        self.seed = seed

    def settle(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray]:
        """The shared settle (:class:`.steps.Steps`); it must converge on the search's routes."""
        got = super().settle(seq, pts)
        if got is None:
            raise RuntimeError("repair did not converge")
        return got

    def round(self, seq: IntArray, pts: FloatArray, seed: int) -> tuple[IntArray, FloatArray]:
        self.counts["rounds"] += 1
        perm = self.order(pts, seed)
        return self.settle(seq[perm], pts[perm])

    def length(self, pts: FloatArray) -> float:
        return route_length(self.t.origin, pts, self.closed)

    def climb(
        self, seq: IntArray, pts: FloatArray, seed: int, deadline: float
    ) -> tuple[IntArray, FloatArray, float]:
        """Rounds while they shorten the route by more than 1e-7 relative."""
        length = self.length(pts)
        while time.monotonic() < deadline:
            s2, p2 = self.round(seq, pts, seed)
            l2 = self.length(p2)
            if l2 >= length * (1 - 1e-7):
                s2, p2 = self.relocate(seq, pts)
                l2 = self.length(p2)
            if l2 >= length * (1 - 1e-7):
                break
            seq, pts, length = s2, p2, l2
        return seq, pts, length

    def relocate(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray]:
        """Or-opt relocations on the route's length (:mod:`.moves`), then settled."""
        s2, p2, n = relocate(
            self.t.origin, seq, pts, self.t.centres, self.t.radii, closed=self.closed
        )  # fmt: skip
        self.counts["relocations"] = self.counts.get("relocations", 0) + n
        if n == 0:
            return seq, pts
        return self.settle(s2, p2)


def _ruin(rng: np.random.Generator, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray]:
    """Ruin and recreate: drop a random window of visits (a tenth of the route, at least 2,
    at most 15); the repair step re-inserts the groups left unserved at their cheapest legs."""
    m = seq.size
    w = min(m - 1, max(2, min(m // 10, 15)))
    start = int(rng.integers(0, m - w + 1))
    keep = np.ones(m, dtype=bool)
    keep[start : start + w] = False
    return seq[keep], pts[keep]


def _budget(route_size: int) -> int:
    """Default kicks, from the route's size after the first descent (each kick costs about
    that much): 40 000 / (m + 50), between 12 and 100 (200 before the relocations made a
    kick's climb dearer: ``bench.compare``'s trajectory rows keep their time)."""
    return int(np.clip(40000 // (route_size + 50), 12, 100))


def _start(s: _Search, keep: IntArray, restart: int, seed: int) -> tuple[IntArray, FloatArray]:
    """A first route, settled: the LKH tour of the essential disks' centres (restart 0) or
    of a greedy hitting set of them (later restarts, :mod:`.starts`; the greedy's tie-break
    seeded by the restart and ``seed``)."""
    t = s.t
    if restart == 0:
        seq = keep[s.order(t.centres[keep], seed)]
        return s.settle(seq, t.centres[seq].copy())
    disks, pts = hitting_visits(t, keep, 7919 * seed + restart - 1)
    perm = s.order(pts, seed + 7919 * restart)
    return s.settle(disks[perm], pts[perm])


def _restarts(kicks: int) -> int:
    """Independent starts sharing the kick budget: 4 from 80 kicks, else 1."""
    return 4 if kicks >= RESTART_KICKS else 1


RESTART_KICKS = 80


def search_route(
    t: Targets,
    *,
    closed: bool,
    seed: int,
    kicks: int | None = None,
    deadline: float = float("inf"),
    fill_until: float | None = None,
) -> Route:
    """The shortest route found that serves every group of ``t``.

    The budget: ``kicks`` (default :func:`_budget`) shared by :func:`_restarts` starts; a
    ``deadline`` can only cut it short. ``fill_until`` (a ``time.monotonic()`` value, opt-in)
    spends the time left after the budget on further starts (alternately hitting sets of
    later seeds and crossovers of two routes of the pool, each with the same share of
    kicks) until ``FILL_PATIENCE`` starts in a row bring nothing, the best route kept: the
    result then depends on the machine's speed. With ``fill_until``, a block of kicks (a
    start's, or a continuation's) that shortens the best route is followed by another block
    of kicks on the best route before the next start ("continued"; a continuation that brings
    nothing does not count against the patience): on bubbles9 the climbed sweep start goes
    2287.4 -> 2208.1 -> 2197.0 -> 2172.0 in three blocks of 25 kicks, where the hitting-set
    starts after the first block brought nothing."""
    s = _Search(t, closed, seed)
    s.quick = fill_until is not None  # the short LKH of :mod:`.steps`: more kicks in the time
    keep = essential_disks(t)
    s.counts["essential_disks"] = int(keep.size)
    rng = np.random.default_rng(seed)
    seq, pts = _start(s, keep, 0, seed)
    seq, pts, best = s.climb(seq, pts, seed, deadline)
    if fill_until is not None:
        seq, pts, best = _sweeps(s, keep, (seq, pts, best), seed, deadline, fill_until)
    total = _budget(seq.size) if kicks is None else kicks
    n_starts = _restarts(total)
    s.counts["kicks"] = 0
    pool: list[tuple[IntArray, FloatArray, float]] = []
    r = stale = more = 0
    again = False
    while again or r < n_starts or _filling(fill_until, stale):
        end = deadline if r < n_starts else min(deadline, fill_until or deadline)
        if (r or again) and time.monotonic() >= end:
            s.counts["stopped_by_time"] = 1
            break
        if again:  # the best route's kicks go on (fill_until only, after an improvement)
            more += 1
            s.counts["continued"] = more
            pool = [x for x in pool if x[0] is not seq]
            cs, cp, cl = seq, pts, best
        elif r == 0:
            cs, cp, cl = seq, pts, best
        else:
            cs, cp = _begin(s, keep, pool, rng, r, r >= n_starts and r % 2 == 0, seed)
            cs, cp, cl = s.climb(cs, cp, seed, end)
        block = seed + 1000 * r + 100 * more * again
        cs, cp, cl = _kicks(s, rng, cs, cp, cl, total // n_starts, block, end)
        pool = sorted([*pool, (cs, cp, cl)], key=lambda x: x[2])[:POOL]
        stale += 0 if again else 1
        improved = cl < best * (1 - 1e-9)
        if improved:
            seq, pts, best, stale = cs, cp, cl, 0
            s.counts["best_start"] = r - 1 if again else r
        r += 0 if again else 1
        again = fill_until is not None and improved
    s.counts["restarts"] = r
    return Route(seq, pts, s.length(pts), s.counts)


def _filling(fill_until: float | None, stale: int) -> bool:
    """Whether the filling phase goes on: time is left and one of the last
    ``FILL_PATIENCE`` starts improved the best route (the patience rule of Lei & Hao)."""
    return fill_until is not None and time.monotonic() < fill_until and stale < FILL_PATIENCE


FILL_PATIENCE = 10
POOL = 8
"""Routes kept for the crossovers of the filling phase (the shortest, one per start)."""
SWEEP_SHARE = 0.2
"""At most this share of the time to ``fill_until`` goes to the sweep starts' climbs."""


def _sweeps(
    s: _Search,
    keep: IntArray,
    first: tuple[IntArray, FloatArray, float],
    seed: int,
    deadline: float,
    fill_until: float,
) -> tuple[IntArray, FloatArray, float]:
    """The shortest of ``first`` and the climbed strip starts, unless the shortest climbed
    ring is shorter than that by more than ``RING_MARGIN`` (:func:`.strips.pick_sweep`; the
    starts of :mod:`.strips` in the order of ``SWEEP_STARTS``, within ``SWEEP_SHARE`` of the
    time left): on fields of equal disks (Mennell's bubbles sets) a sweep is the route the
    kicks cannot reach."""
    now = time.monotonic()
    end = min(deadline, now + SWEEP_SHARE * max(fill_until - now, 0.0))
    climbed: list[tuple[IntArray, FloatArray, float]] = []
    for key, disks, pts in sweep_starts(s.t, keep):
        if time.monotonic() >= end:
            break
        s.counts["sweep_starts"] = s.counts.get("sweep_starts", 0) + 1
        perm = s.order(pts, seed + 7919 * key)
        climbed.append(s.climb(*s.settle(disks[perm], pts[perm]), seed, end))
    won = pick_sweep(first[2], [c[2] for c in climbed])
    if won < 0:
        return first
    s.counts["best_sweep"] = won + 1
    return climbed[won]


def _begin(
    s: _Search,
    keep: IntArray,
    pool: list[tuple[IntArray, FloatArray, float]],
    rng: np.random.Generator,
    r: int,
    cross: bool,
    seed: int,
) -> tuple[IntArray, FloatArray]:
    """The settled first route of start ``r``: a hitting-set start, or (``cross``, two
    routes in the pool) the :func:`.crossover.region_crossover` child of two of them."""
    if not cross or len(pool) < 2:
        return _start(s, keep, r, seed)
    s.counts["crossovers"] = s.counts.get("crossovers", 0) + 1
    i, j = rng.choice(len(pool), 2, replace=False).tolist()
    cs, cp = region_crossover(rng, pool[i][:2], pool[j][:2])
    perm = s.order(cp, seed + 7919 * r)
    return s.settle(cs[perm], cp[perm])


def _kicks(
    s: _Search,
    rng: np.random.Generator,
    seq: IntArray,
    pts: FloatArray,
    best: float,
    kicks: int,
    seed: int,
    deadline: float,
) -> tuple[IntArray, FloatArray, float]:
    """``kicks`` kicks from (seq, pts), each kept only when it shortens the route."""
    t = s.t
    for k in range(kicks):
        if time.monotonic() >= deadline:
            s.counts["stopped_by_time"] = 1
            break
        s.counts["kicks"] += 1
        if k % 3 == 2 and seq.size > 2:
            s2, p2 = s.settle(*_ruin(rng, seq, pts))
        else:
            perm = s.order(_kick(rng, pts, t.centres[seq], k), seed + k + 1)
            s2, p2 = s.settle(seq[perm], pts[perm])
        s2, p2, l2 = s.climb(s2, p2, seed, deadline)
        if l2 < best * (1 - 1e-9):
            seq, pts, best = s2, p2, l2
            s.counts["improving_kicks"] = s.counts.get("improving_kicks", 0) + 1
    return seq, pts, best
