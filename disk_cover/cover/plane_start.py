"""A cover of a large instance from the plane searches on a thinned working set of users: the
upper-bound start of :func:`disk_cover.solve_milp` (equal radii), from the parts of
:func:`disk_cover.fast_cover`.

The method (:func:`plane_start`):

1. **Start.** The clipped hexagonal covering (:func:`~disk_cover.cover.patterns.hex_cover`),
   verified on every user.
2. **Working set.** One user per square cell of side ``CELL`` x R (whole D2D pairs in d2d
   mode): about a thousand users however many the instance has, so one ``squeeze`` costs
   about as much at 10^5 users as at 10^4.
3. **Descent.** From the best cover less its least-loaded stop (padded back by
   farthest-point insertion), :func:`~disk_cover.cover.search.squeeze` looks for a cover of
   the working set with one stop fewer. A cover that misses users of the whole instance adds
   them to the working set and is squeezed again (at most ``GROW_ROUNDS`` times). Ends at the
   first stop count it cannot reach or at the floor.

:func:`pattern_cover` is a second way to a cover of k stops, for ``solve_milp`` once its
bound is one below its cover in d2d mode: ``squeeze`` from the column layouts of
:func:`~disk_cover.cover.patterns.column_layouts` that miss fewest users.

The work is a budget of squeeze starts (``tries`` per stop count), not of time, and the
randomness one ``numpy`` generator of seed 0: the same instance gives the same cover. A
deadline only cuts the descent short. Nothing here proves anything; every cover kept has
passed :func:`disk_cover.verify` on the whole instance.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.candidates import thin_by_cells
from disk_cover.cover.patterns import column_layouts, start_cover
from disk_cover.cover.search import pad, squeeze, unit_distance
from disk_cover.errors import InternalError
from disk_cover.instance.model import Instance
from disk_cover.verify import DEFAULT_TOL, verify

__all__ = [
    "CELL", "GROW_ROUNDS", "PlaneStart", "WorkingSet", "descend", "one_fewer", "pattern_cover", "plane_start",
    "squeeze_cover",
]

CELL = 1.0 / 6.0
"""Cell side (times the radius) of the working set's first users."""
GROW_ROUNDS = 8
"""Times a working-set cover may miss users of the instance and be squeezed again."""


@dataclass
class WorkingSet:
    """The users the plane searches run on (indices ``idx`` into the instance, their
    coordinates ``users`` and partners ``partner`` renumbered locally, -1 for none); grown by
    every user a candidate cover misses. Up to ``everyone_up_to`` users it is the whole
    instance from the start (``fast_cover``'s rule); above, one user per cell of side
    ``CELL`` x the smallest radius (whole D2D pairs in d2d mode). Shared by ``fast_cover``
    (:mod:`disk_cover.cover.fast`) and ``solve_milp``'s start."""

    instance: Instance
    d2d: bool
    everyone_up_to: int = 0
    idx: NDArray[np.int64] = field(init=False)
    users: NDArray[np.float64] = field(init=False)
    partner: NDArray[np.int64] = field(init=False)

    def __post_init__(self) -> None:
        if self.instance.n <= self.everyone_up_to:
            self._load(np.arange(self.instance.n, dtype=np.int64))
        else:
            xy = np.asarray(self.instance.users)
            self._load(thin_by_cells(xy, CELL * self.radius))

    @property
    def radius(self) -> float:
        """The instance's smallest radius."""
        return float(np.asarray(self.instance.radii).min())

    @property
    def everyone(self) -> bool:
        return int(self.idx.shape[0]) == self.instance.n

    def _load(self, idx: NDArray[np.int64]) -> None:
        """``idx`` with the partners of its users (d2d), sorted, once each, as the set."""
        all_partner = np.asarray(self.instance.partner)
        if self.d2d:
            p = all_partner[idx]
            idx = np.r_[idx, p[p >= 0]]
        self.idx = np.unique(idx).astype(np.int64)
        self.users = np.asarray(self.instance.users)[self.idx]
        local = np.full(self.instance.n, -1, dtype=np.int64)
        local[self.idx] = np.arange(self.idx.shape[0])
        p = all_partner[self.idx]
        self.partner = np.where(p >= 0, local[np.maximum(p, 0)], -1)
        self._sub: Instance | None = None

    @property
    def sub(self) -> Instance:
        """The working users as an instance of their own (the smallest radius, their pairs),
        for the searches that take an instance (``shrink``)."""
        if self._sub is None:
            n = self.idx.shape[0]
            a = np.flatnonzero((self.partner >= 0) & (np.arange(n) < self.partner))
            pairs = np.column_stack([a, self.partner[a]]) if a.size else np.zeros((0, 2), dtype=np.int64)
            self._sub = Instance(users=self.users, radius=self.radius, pairs=pairs, source="<working set>")
        return self._sub

    def accept(self, stops: NDArray[np.float64]) -> bool:
        """True when ``stops`` serve every user of the instance (``verify``); else the users
        they miss join the set (when it is not everyone already) and False."""
        check = verify(self.instance, stops, d2d=self.d2d)
        if check.all_served:
            return True
        if not self.everyone:
            self._load(np.r_[self.idx, check.unserved])
        return False


def squeeze_cover(
    work: WorkingSet, start: NDArray[np.float64], tries: int, deadline: float | None, rng: np.random.Generator
) -> NDArray[np.float64] | None:
    """``start.shape[0]`` stops serving every user of the instance (verified), squeezed on
    the working set from ``start`` (``tries`` starts each time; a miss grows the set and
    squeezes again from the miss), or None."""
    radius = float(np.asarray(work.instance.radii).max()) + 0.5 * DEFAULT_TOL
    for _ in range(GROW_ROUNDS):
        got = squeeze(work.users, work.partner, start, radius, work.d2d, deadline, rng, max_tries=tries)
        if got is None:
            return None
        if work.accept(got):
            return got
        start = got
    return None


def one_fewer(
    work: WorkingSet, best: NDArray[np.float64], tries: int, deadline: float | None, rng: np.random.Generator
) -> NDArray[np.float64] | None:
    """A cover of the instance with one stop fewer than ``best`` (verified), or None: ``best``
    less its stop serving fewest working-set users, padded back to that count by
    farthest-point insertion, then :func:`squeeze_cover`."""
    _, near, _ = unit_distance(work.users, work.partner, best, work.d2d)
    load = np.bincount(near, minlength=best.shape[0])
    start = pad(work.users, work.partner, np.delete(best, int(np.argmin(load)), axis=0),
                best.shape[0] - 1, work.d2d)
    return squeeze_cover(work, start, tries, deadline, rng)


def pattern_cover(
    work: WorkingSet, k: int, *, patterns: int, tries: int, deadline: float | None, rng: np.random.Generator
) -> NDArray[np.float64] | None:
    """A cover of the instance with ``k`` stops (verified), or None: of the column layouts of
    ``k`` points (:func:`~disk_cover.cover.patterns.column_layouts`), the ``patterns`` that
    leave fewest users of the instance unserved (ties: the layouts' order), each in turn
    :func:`squeeze_cover`-ed with ``tries`` starts. A budget of work; the deadline only cuts
    it short."""
    if k < 3 or work.instance.n == 0:
        return None
    layouts = column_layouts(np.asarray(work.instance.users), k)
    misses = []
    for x in layouts:
        if deadline is not None and time.perf_counter() >= deadline:
            return None
        misses.append(verify(work.instance, x, d2d=work.d2d).n_unserved)
    for i in np.argsort(misses, kind="stable")[:patterns]:
        if deadline is not None and time.perf_counter() >= deadline:
            return None
        got = squeeze_cover(work, layouts[int(i)], tries, deadline, rng)
        if got is not None:
            return got
    return None


@dataclass(frozen=True)
class PlaneStart:
    """stops: the best verified cover. hex_stops: the hexagonal start's size. work_users:
    the working set's final size. squeezes: ``squeeze_cover`` calls. cut: the deadline ended
    the descent (else a failed step or the floor did)."""

    stops: NDArray[np.float64]
    hex_stops: int
    work_users: int
    squeezes: int
    cut: bool


def descend(
    work: WorkingSet, best: NDArray[np.float64], *, floor: int, tries: int, deadline: float | None,
    rng: np.random.Generator,
) -> tuple[NDArray[np.float64], int, bool]:
    """``best`` (a verified cover) made smaller by :func:`one_fewer` while it succeeds and
    the floor allows; returns the best cover, the steps tried and whether the deadline cut
    the descent short."""
    steps = 0
    while best.shape[0] > max(floor, 1):
        if deadline is not None and time.perf_counter() >= deadline:
            return best, steps, True
        found = one_fewer(work, best, tries, deadline, rng)
        steps += 1
        if found is None:
            return best, steps, deadline is not None and time.perf_counter() >= deadline
        best = found
    return best, steps, False


def plane_start(
    instance: Instance, d2d: bool, work: WorkingSet, *, floor: int, tries: int, deadline: float | None
) -> PlaneStart:
    """The hexagonal covering, descended on ``work`` one stop at a time while a cover with one
    stop fewer is found and the floor allows (see the module docstring). Equal radii."""
    radius = float(np.asarray(instance.radii).max())
    best, _ = start_cover(np.asarray(instance.users), radius, deadline=deadline)
    hex_stops = int(best.shape[0])
    if not verify(instance, best, d2d=d2d).all_served:  # the lattice covers the plane: never
        raise InternalError("plane_start: the hexagonal covering failed verify")
    best, steps, cut = descend(work, best, floor=floor, tries=tries, deadline=deadline, rng=np.random.default_rng(0))
    return PlaneStart(best, hex_stops, int(work.idx.shape[0]), steps, cut)
