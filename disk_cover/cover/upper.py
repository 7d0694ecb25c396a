"""Upper bounds for row generation by local search on the full instance (exact candidates,
equal radii): :class:`UpperSearch` keeps the best verified cover, ``upper``.

``start`` (instances of at least ``START_USERS`` users) seeds ``upper`` before the first
round: the hexagonal covering descended by ``squeeze`` on a thinned working set of users
(:func:`disk_cover.cover.plane_start.plane_start`, the parts of ``fast_cover``), a budget of
``START_TRIES`` squeeze starts per stop count, cut short by at most ``START_SHARE`` of a
time limit. On such instances the squeezes of ``improve`` run on that working set too.
``improve`` moves a round's stops in the plane (:func:`disk_cover.cover.search.squeeze`) or
completes them to a cover of all users and shrinks it (:func:`disk_cover.cover.search.shrink`).
``beside`` is the opt-in parallel search (``solve_milp(parallel=True)``): while a subset
MILP runs in a worker thread (:func:`alongside`), it squeezes a cover with one stop fewer
than the best known. Its result depends on timing; the default never runs it.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover import search
from disk_cover.cover.budget import Budget
from disk_cover.cover.plane_start import (
    WorkingSet,
    descend,
    pattern_cover,
    plane_start,
    squeeze_cover,
)
from disk_cover.cover.repair import complete_cover
from disk_cover.instance.model import Instance
from disk_cover.verify import DEFAULT_TOL, verify

__all__ = [
    "PATTERNS", "PATTERN_TRIES", "SEARCH_SHARE", "SQUEEZE_TRIES", "START_SHARE", "START_TRIES", "START_USERS",
    "UpperSearch", "alongside",
]

SEARCH_SHARE = 0.15  # of a time limit kept for the last local search (upper bound)
SQUEEZE_TRIES = 6  # starts of one squeeze in ``improve`` (a budget of work, not of time)
START_USERS = 5_000  # instances from this many users get the plane-search start
START_TRIES = 2  # squeeze starts per stop count of the start's descent (work, not time)
START_SHARE = 0.1  # of a time limit the start may use at most
PATTERNS = 4  # column layouts squeezed once the d2d cover is one above the bound (work, not time)
PATTERN_TRIES = 12  # squeeze starts per layout


def alongside(task: Callable[[], Any], side: Callable[[Callable[[], bool]], None]) -> Any:
    """``task()`` in a worker thread while ``side(done)`` runs in this one (``done()`` turns
    True when the task has ended); returns the task's result once both have ended. The
    backends release the GIL while they solve (highspy's run, CBC's subprocess), so the two
    share the machine's cores."""
    with ThreadPoolExecutor(max_workers=1) as pool:
        future = pool.submit(task)
        side(future.done)
        return future.result()


@dataclass
class UpperSearch:
    """The local searches of one solve and the best cover they found (``upper``)."""

    instance: Instance
    d2d: bool
    grid: NDArray[np.float64] | None
    budget: Budget
    upper: NDArray[np.float64] | None = None
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    work: WorkingSet | None = None
    start_stops: int = 0
    tried: set[tuple[int, str]] = field(default_factory=set)

    def __post_init__(self) -> None:
        self.users = np.asarray(self.instance.users)
        self.partner = np.asarray(self.instance.partner)
        self.radius = float(np.asarray(self.instance.radii).max()) + 0.5 * DEFAULT_TOL

    def meets(self, bound: int) -> bool:
        """Whether the best cover is proven optimal by ``bound``."""
        return self.upper is not None and self.upper.shape[0] <= bound

    def start(self) -> None:
        """Seed ``upper`` with the plane-search start (see the module docstring); its size
        is kept as ``start_stops``."""
        self.work = WorkingSet(self.instance, self.d2d)
        limit = self.budget.limit
        deadline = None if limit is None else self.budget.until(0.0, START_SHARE)
        got = plane_start(self.instance, self.d2d, self.work, floor=1, tries=START_TRIES, deadline=deadline)
        self.upper = got.stops
        self.start_stops = int(got.stops.shape[0])

    def _serves(self, stops: NDArray[np.float64]) -> bool:
        return verify(self.instance, stops, d2d=self.d2d).all_served

    def beside(self, last: NDArray[np.float64], bound: int, done: Callable[[], bool]) -> None:
        """While a subset MILP runs in another thread: covers of the full instance with one
        stop fewer than ``upper``, squeezed from the last round's stops padded to that many,
        until the MILP is done. Improves ``upper`` only by verified covers."""
        upper = self.upper
        if upper is None:
            upper = self.upper = complete_cover(self.instance, last, self.d2d, self.grid)
        while not done() and upper.shape[0] - 1 >= max(bound, 1):
            start = search.pad(self.users, self.partner, last, upper.shape[0] - 1, self.d2d)
            moved = search.squeeze(
                self.users, self.partner, start, self.radius, self.d2d, self.budget.final, self.rng, stop=done
            )
            if moved is None or not self._serves(moved):
                return
            upper = self.upper = moved

    def _squeeze_round(self, stops: NDArray[np.float64]) -> NDArray[np.float64] | None:
        """``stops`` moved by ``squeeze`` (``SQUEEZE_TRIES`` starts) to serve every user, or
        None: on the working set when there is one (a large instance), else on every user."""
        rng = np.random.default_rng(0)
        if self.work is not None:
            return squeeze_cover(self.work, stops, SQUEEZE_TRIES, self.budget.final, rng)
        moved = search.squeeze(
            self.users, self.partner, stops, self.radius, self.d2d, self.budget.final, rng, max_tries=SQUEEZE_TRIES
        )
        return moved if moved is not None and self._serves(moved) else None

    def _after_start(self, stops: NDArray[np.float64], floor: int) -> NDArray[np.float64]:
        """``improve`` once ``start`` ran (a large instance), on the working set: the start's
        descent goes on from ``upper`` with ``SQUEEZE_TRIES`` starts per step (more than the
        start's); when ``upper`` then has one stop more than the bound ``floor``, the round's
        stops are squeezed there, in d2d mode the ``PATTERNS`` column layouts of ``floor``
        stops that miss fewest users are squeezed (:func:`pattern_cover`; the d2d optimum
        at n ~ 10^4 is often one below the start, the strict one rarely), and ``upper`` is
        shrunk over every user. Each search runs
        once per size of ``upper`` (``tried``; all are deterministic, a repeat would find the
        same), except the round's squeeze, whose start is new each round. The full-instance
        ``shrink`` from far above the bound, which the start's descent replaces at a fraction
        of its cost, no longer runs."""
        assert self.upper is not None and self.work is not None
        if stops.shape[0] < self.upper.shape[0] and self._serves(stops):
            self.upper = stops
        rng = np.random.default_rng(0)
        if self.upper.shape[0] > floor and (self.upper.shape[0], "descend") not in self.tried:
            self.upper, _, cut = descend(
                self.work, self.upper, floor=floor, tries=SQUEEZE_TRIES, deadline=self.budget.final, rng=rng
            )
            if not cut:  # the step below this size failed: not again (a cut one may go on)
                self.tried.add((self.upper.shape[0], "descend"))
        if self.upper.shape[0] != floor + 1:
            return self.upper
        if stops.shape[0] == floor:
            moved = self._squeeze_round(stops)
            if moved is not None:
                return moved
        if self.d2d and (self.upper.shape[0], "patterns") not in self.tried:
            self.tried.add((self.upper.shape[0], "patterns"))
            moved = pattern_cover(
                self.work, floor, patterns=PATTERNS, tries=PATTERN_TRIES, deadline=self.budget.final, rng=rng
            )
            if moved is not None:
                return moved
        if (self.upper.shape[0], "shrink") in self.tried:
            return self.upper
        self.tried.add((self.upper.shape[0], "shrink"))
        return search.shrink(self.instance, self.upper, self.d2d, floor, self.budget.final)

    def improve(self, stops: NDArray[np.float64], floor: int) -> NDArray[np.float64]:
        """The better of ``upper`` and the local search from ``stops`` completed.

        The searches stop on a budget of work (``SQUEEZE_TRIES`` starts of ``squeeze``; one
        pass of ``shrink`` per dropped stop), not of time, so the same instance gives the
        same cover; a time limit of the solve only caps them (``budget.final``). After
        ``start``, see :meth:`_after_start`."""
        if self.work is not None and self.upper is not None:
            return self._after_start(stops, floor)
        if stops.shape[0] == floor and not self.meets(floor):
            # the round's optimum serves the subset with as many stops as the bound: moved
            # in the plane it may serve everyone, which proves it optimal
            moved = self._squeeze_round(stops)
            if moved is not None:
                return moved
        seed = complete_cover(self.instance, stops, self.d2d, self.grid)
        if self.upper is not None and self.upper.shape[0] <= seed.shape[0]:
            seed = self.upper
        return search.shrink(self.instance, seed, self.d2d, floor, self.budget.final)
