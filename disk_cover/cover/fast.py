"""``fast_cover``: a near-optimal cover of (P1) in seconds at any size, with a proven bound.

The method, in order:

1. **Bound.** The packing bound (:func:`~disk_cover.cover.bounds.packing_bound`, its
   certificate re-checked by :func:`~disk_cover.cover.bounds.check_packing`) and an LP bound
   (its dual re-checked by :func:`~disk_cover.cover.bounds.check_lp_dual`): up to
   ``EXACT_USERS`` users the LP over the reduced exact family of every unit
   (:func:`~disk_cover.cover.rounding.lp_rounded_cover`), above it over the exact
   candidates of a thinned sample of the units (:func:`~disk_cover.cover.bounds.lp_bound`;
   serving a sample never needs more stops than serving everyone). The larger is the floor
   of the search.
2. **Starts.** Up to ``EXACT_USERS`` users the LP's rounded cover, improved by exchange
   moves (:mod:`disk_cover.cover.exchange`) while it is above the LP bound; when it meets
   the bound it is returned as it is (OPTIMAL). Otherwise also the greedy cover over the
   thinned family (:func:`~disk_cover.cover.greedy.greedy_cover`) and the clipped hexagonal
   covering (:func:`~disk_cover.cover.patterns.hex_cover`), each verified on every user.
3. **Descent.** On a *working set* of users (all of them up to ``WORK_USERS``; else one per
   small cell plus every user a candidate cover missed, whole D2D pairs): ``shrink`` drops
   stops one at a time, then ``squeeze`` looks for a cover with one stop fewer from the best
   cover less its least-loaded stop, with ``RESTARTS`` restarts per size. A cover of the
   working set that misses users of the whole instance adds them to the set and is searched
   again. Every kept cover passed :func:`disk_cover.verify` on the whole instance.

Equal radii are searched with that radius; per-user radii with the smallest one (a stop
within r_min of a user is within its own radius), so only greedy uses the exact radii.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover import bounds as bnd
from disk_cover.cover import candidates as cand
from disk_cover.cover.greedy import greedy_cover
from disk_cover.cover.patterns import start_cover
from disk_cover.cover.plane_start import WorkingSet
from disk_cover.cover.rounding import LPRounded, lp_rounded_cover
from disk_cover.cover.search import pad, shrink, squeeze, unit_distance
from disk_cover.cover.units import units
from disk_cover.errors import InternalError
from disk_cover.instance.model import Instance
from disk_cover.params import check_int, check_time_limit
from disk_cover.result import check_result, relative_gap
from disk_cover.status import Status
from disk_cover.verify import DEFAULT_TOL, verify

__all__ = ["FastCoverResult", "fast_cover"]

WORK_USERS = 20_000
"""Up to this many users the descent works on all of them, above it on a working set
(:class:`disk_cover.cover.plane_start.WorkingSet`: one user per cell of side R/6 first)."""
LP_ROWS = 160
"""Units in the LP bound's sample (one per cell of a grid sized to about this many)."""
RESTARTS = 6
"""squeeze starts per stop count (the deterministic budget); 1 where the LP was rounded
(its cover is rarely beaten by the plane search) and above ``WORK_USERS`` users."""
EXACT_USERS = 1000
"""Up to this many users the LP over the reduced exact family of every unit is solved,
rounded and improved by exchange (942 users: 1.5 to 6.3 s, at the optimum; at 1 936 users
the strict LP alone took minutes)."""
GROW_ROUNDS = 8
"""Times a working-set cover may miss users and be searched again."""


@dataclass(frozen=True)
class FastCoverResult:
    """The result protocol (:mod:`disk_cover.result`) of :func:`fast_cover`.

    stops: (k, 2) SPs serving every user (verified). objective: k. bound: the proven lower
    bound (max of packing and sampled LP, both re-checked). status: OPTIMAL when they meet,
    else FEASIBLE (TIME_LIMIT when the time limit cut the descent short). stats: counts.
    """

    stops: NDArray[np.float64]
    status: Status
    objective: int
    bound: int
    gap: float | None
    runtime: float
    d2d: bool
    stats: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_result("fast_cover", self.status, self.objective, self.bound)

    @property
    def n_stops(self) -> int:
        return int(self.stops.shape[0])


@contextmanager
def _steps(show: bool, total: int) -> Iterator[Any]:
    """A rich progress bar over the method's steps when ``show``, else a silent stand-in."""
    if not show:
        class Quiet:
            def step(self, text: str) -> None:
                pass

        yield Quiet()
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("fast_cover {task.description}"), BarColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task("", total=total)

        class Loud:
            def step(self, text: str) -> None:
                bar.update(task, advance=1, description=text)

        yield Loud()


def _bound(instance: Instance, d2d: bool, seed: int,
           rounded: LPRounded | None) -> tuple[int, dict[str, int]]:
    """max(packing, LP) with both certificates re-checked (InternalError if not); the LP of
    ``rounded`` (every unit) when given, else of a thinned sample of the units."""
    pack = bnd.packing_bound(instance, d2d=d2d, seed=seed)
    if not bnd.check_packing(instance, pack.users, d2d=d2d):
        raise InternalError("fast_cover: packing certificate failed its check")
    if rounded is not None:
        pos = rounded.y > 0  # rows of y = 0 add nothing: the certificate is the rest
        checked = bnd.check_lp_dual(instance, rounded.rows[pos], rounded.y[pos], d2d=d2d)
        if checked is not None and checked >= int(np.ceil(rounded.lp_value - 1e-9)):
            return max(pack.value, checked), {"packing_bound": pack.value, "lp_bound": checked,
                                              "lp_rows": rounded.lp_rows, "lp_columns": rounded.columns}
        # the rounding's LP is over disks of radius r; its dual can fail the check at the
        # certificates' reach r + CHECK_TOL (users within the tolerance band of tangency):
        # refused, and the LP over every unit at that reach proves the bound instead
        lp = bnd.lp_bound(instance, d2d=d2d)
        pos = lp.y > 0
        checked = bnd.check_lp_dual(instance, lp.rows[pos], lp.y[pos], d2d=d2d)
        if checked is None or checked < lp.value:
            raise InternalError("fast_cover: LP dual certificate failed its check")
        return max(pack.value, checked), {"packing_bound": pack.value, "lp_bound": checked,
                                          "lp_rows": int(lp.rows.shape[0]), "lp_refused": 1}
    xy = np.asarray(instance.users)
    unit_of, n_units = units(instance, d2d)
    first = np.zeros(n_units, dtype=np.int64)
    first[unit_of[::-1]] = np.arange(instance.n)[::-1]
    span = float(np.max(np.ptp(xy, axis=0))) or 1.0
    sample = first[cand.thin_by_cells(xy[first], span / math.sqrt(LP_ROWS))] if n_units > LP_ROWS else first
    lp = bnd.lp_bound(instance, d2d=d2d, users=sample)
    pos = lp.y > 0
    checked = bnd.check_lp_dual(instance, lp.rows[pos], lp.y[pos], d2d=d2d)
    if checked is None or checked < lp.value:
        raise InternalError("fast_cover: LP dual certificate failed its check")
    return max(pack.value, checked), {"packing_bound": pack.value, "lp_bound": checked,
                                      "lp_rows": int(lp.rows.shape[0])}


def _descend(work: WorkingSet, best: NDArray[np.float64], floor: int, deadline: float | None,
             rng: np.random.Generator, stats: dict[str, int], restarts: int) -> NDArray[np.float64]:
    """Fewer stops than ``best`` (a verified cover) by shrink and squeeze; the best verified."""
    radius = work.radius + 0.5 * DEFAULT_TOL
    scale = work.idx.shape[0] < work.instance.n
    for _ in range(0 if scale else GROW_ROUNDS):  # at scale squeeze alone is faster
        trial = shrink(work.sub, best, work.d2d, floor, deadline)
        if trial.shape[0] == best.shape[0] or work.accept(trial):
            best = trial if trial.shape[0] < best.shape[0] else best
            break
        stats["grown"] += 1
    while best.shape[0] > max(floor, 1):
        if deadline is not None and time.perf_counter() >= deadline:
            break
        _, near, _ = unit_distance(work.users, work.partner, best, work.d2d)
        load = np.bincount(near, minlength=best.shape[0])
        start = pad(work.users, work.partner, np.delete(best, int(np.argmin(load)), axis=0),
                    best.shape[0] - 1, work.d2d)
        found = None
        for _ in range(GROW_ROUNDS):
            got = squeeze(work.users, work.partner, start, radius, work.d2d, deadline, rng,
                          max_tries=restarts)
            stats["squeezes"] += 1
            if got is None:
                break
            trial = got
            if work.accept(trial):
                found = trial
                break
            stats["grown"] += 1
            start = trial
        if found is None:
            break
        best = found
    return best


def _start(instance: Instance, d2d: bool, seed: int, rounded: LPRounded | None, bound: int,
           stats: dict[str, int], deadline: float | None) -> NDArray[np.float64]:
    """The smallest verified of the starts: the rounded LP cover alone when it meets the
    bound (nothing can beat it), else also the clipped hexagonal covering and the greedy
    cover (up to ``WORK_USERS`` users, with per-user radii, or when the pattern fails verify)."""
    if rounded is not None:
        stats.update(lp_rounded_stops=rounded.rounded, exchanges=rounded.exchanges)
        if rounded.stops.shape[0] <= bound and verify(instance, rounded.stops, d2d=d2d).all_served:
            return rounded.stops
    hexa, kind = start_cover(np.asarray(instance.users), float(np.min(instance.radii)),
                             deadline=deadline)
    stats["hex_stops" if kind == "hex" else "user_stops"] = int(hexa.shape[0])
    ok = verify(instance, hexa, d2d=d2d).all_served
    best = hexa if ok else None
    if not ok or instance.n <= WORK_USERS or np.ptp(instance.radii) > 0:
        greedy = greedy_cover(instance, d2d=d2d, seed=seed)
        stats.update(greedy_stops=int(greedy.stops.shape[0]), candidates=greedy.candidates)
        if best is None or greedy.stops.shape[0] <= best.shape[0]:
            best = greedy.stops
    assert best is not None
    if rounded is not None:
        if rounded.stops.shape[0] < best.shape[0] and verify(instance, rounded.stops, d2d=d2d).all_served:
            best = rounded.stops
    return best


def fast_cover(instance: Instance, *, d2d: bool = False, time_limit: float | None = None,
               seed: int = 0, progress: bool = False) -> FastCoverResult:
    """A verified cover of every user (d2d: every unit) with few stops, and a proven bound.

    Parameters
    ----------
    instance: the instance.
    d2d: False (default): every user covered; True: one covered member per D2D pair.
    time_limit: seconds for the exchange and the descent (None: no cap; the budgets are
        ``rounding.EXCHANGE_STEPS`` steps per exchange and ``RESTARTS`` squeeze starts per
        stop count); a cut search returns the best cover found, TIME_LIMIT.
    seed: the randomness of the bound's ties and the searches' restarts.
    progress: show a rich progress bar of the steps.

    Notes
    -----
    See the module docstring. Same instance, mode and seed give the same stops when no time
    limit cuts the search.

    Examples
    --------
    >>> import numpy as np
    >>> from disk_cover import Instance
    >>> users = np.array([[0.0, 0.0], [700.0, 0.0], [2000.0, 2000.0]])
    >>> fast_cover(Instance(users=users, radius=400.0)).objective
    2
    """
    limit = check_time_limit("time_limit", time_limit)
    check_int("seed", seed, 0)
    t0 = time.perf_counter()
    deadline = None if limit is None else t0 + limit
    rng = np.random.default_rng(seed)
    stats: dict[str, int] = {"grown": 0, "squeezes": 0}
    with _steps(progress, 3) as bar:
        bar.step("bound")
        small = instance.n <= EXACT_USERS
        rounded = lp_rounded_cover(instance, d2d, seed=seed, deadline=deadline) if small else None
        bound, bstats = _bound(instance, d2d, seed, rounded)
        stats.update(bstats)
        bar.step("starts")
        best = _start(instance, d2d, seed, rounded, bound, stats, deadline)
        bar.step("descent (shrink, squeeze)")
        work = WorkingSet(instance, d2d, everyone_up_to=WORK_USERS)
        restarts = 1 if rounded is not None or instance.n > WORK_USERS else RESTARTS
        best = _descend(work, best, bound, deadline, rng, stats, restarts)
        stats["work_users"] = int(work.idx.shape[0])
    if not verify(instance, best, d2d=d2d).all_served:
        raise InternalError("fast_cover: the returned cover failed verify")
    k = int(best.shape[0])
    cut = deadline is not None and time.perf_counter() >= deadline
    status = Status.OPTIMAL if k == bound else (Status.TIME_LIMIT if cut else Status.FEASIBLE)
    return FastCoverResult(
        stops=best, status=status, objective=k, bound=bound, gap=relative_gap(k, bound),
        runtime=time.perf_counter() - t0, d2d=bool(d2d), stats=stats,
    )

