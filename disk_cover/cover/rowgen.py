"""The row-generation driver of :func:`disk_cover.solve_milp`: :class:`RowGeneration`.

Its loop (:meth:`RowGeneration.run`) is the method of ``solve_milp``'s Notes, step by step:
build the round's model over a subset of units; try the repairs (the last optimum moved a
little); else solve the components; stop when the stops serve every user (OPTIMAL), when a
known cover meets the bound, or when time runs out; otherwise improve the upper bound and
grow the subset. Every deadline comes from one :class:`~disk_cover.cover.budget.Budget`;
the state of the run is one :class:`Progress`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from disk_cover.cover.backends import BACKENDS, Solved
from disk_cover.cover.budget import Budget
from disk_cover.cover.candidates import grid_candidates, thin_by_cells
from disk_cover.cover.options import MilpOptions
from disk_cover.cover.reduce import user_components
from disk_cover.cover.repair import complete_cover, neighbourhood_repair, swap_repair
from disk_cover.cover.result import CoverResult
from disk_cover.cover.rounds import (
    Cache,
    RoundModel,
    build_round,
    solve_components,
    split_components,
)
from disk_cover.cover.units import first_members, members, units
from disk_cover.cover.upper import SEARCH_SHARE, START_USERS, UpperSearch, alongside
from disk_cover.errors import InternalError, ParameterError
from disk_cover.instance.model import Instance
from disk_cover.result import relative_gap
from disk_cover.status import Status
from disk_cover.verify import DEFAULT_TOL, verify

__all__ = ["ADD_CELL", "BESIDE_ROWS", "INITIAL_CELL", "ONE_ABOVE_CELL", "SEARCH_AFTER", "Progress", "RowGeneration"]

INITIAL_CELL = 1.0  # row generation starts from one unit per cell of side INITIAL_CELL * r_min
ADD_CELL = 0.5  # and adds one unserved unit per cell of side ADD_CELL * r_min per round
SEARCH_AFTER = 3  # rounds before the first local search (early bounds are far below)
ONE_ABOVE_CELL = 0.5  # cells of the units added, times ADD_CELL, once the start's cover is one above
BESIDE_ROWS = 100  # with parallel=True, subset MILPs of at least this many rows run beside a search


@dataclass
class Progress:
    """The state of one row generation: the units modelled, the last round's stops, the best
    proven bound, the last model, the proven component optima and the counts."""

    subset: NDArray[np.int64]
    stops: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))
    best_bound: int = 0
    model: RoundModel | None = None
    n_components: int = 0
    rounds: int = 0
    history: list[tuple[int, int, int]] = field(default_factory=list)
    cache: Cache = field(default_factory=dict)

    def record(self) -> None:
        self.history.append((int(self.subset.shape[0]), self.best_bound, int(self.stops.shape[0])))


class RowGeneration:
    """One solve of :func:`disk_cover.solve_milp` (options checked, budget started)."""

    def __init__(self, instance: Instance, options: MilpOptions, budget: Budget) -> None:
        self.instance, self.opts, self.budget = instance, options, budget
        self.users = np.asarray(instance.users)
        self.radii = np.asarray(instance.radii)
        # a fixed pool of candidates: the grid, or with no-fly zones the exact family over
        # the allowed plane (disk_cover.geo.zones.allowed_candidates); None: each round's own
        self.grid = None
        self.zoned = bool(instance.no_fly)
        if options.candidates == "grid":
            assert options.grid_spacing is not None
            self.grid = grid_candidates(instance, options.grid_spacing)
        if self.zoned:
            from disk_cover.geo.zones import allowed_candidates, check_servable, zones_of

            zones = zones_of(instance)
            assert zones is not None
            if self.grid is not None:
                self.grid = self.grid[~zones.inside(self.grid)]
            else:
                check_servable(instance, zones, d2d=options.d2d)
                self.grid = allowed_candidates(instance, zones)
        self.unit_of, self.n_units = units(instance, options.d2d)
        try:
            self.n_user_components, _ = user_components(instance, d2d=options.d2d)
        except ParameterError:
            self.n_user_components = 0  # per-user radii and too dense to list: not counted
        self.rep = self.users[first_members(self.unit_of, self.n_units)]
        self.r_min = float(self.radii.min())
        self.backend = BACKENDS[options.backend]
        # upper bounds by local search: exact candidates and equal radii only
        self.searching = (
            options.candidates == "exact" and options.row_generation and float(np.ptp(self.radii)) == 0.0
            and not self.zoned  # the plane searches move stops anywhere, zones included
        )
        budget.keep(SEARCH_SHARE if self.searching else 0.0)
        self.upper = UpperSearch(instance, options.d2d, self.grid, budget)
        self.state = Progress(subset=self.initial_subset())

    # ------------------------------------------------------------------ the loop
    def run(self) -> CoverResult:
        s = self.state
        if self.grid_misses_a_unit():
            return self.result(Status.INFEASIBLE, np.zeros((0, 2)))
        self.start_upper()
        while True:
            s.rounds += 1
            s.model = self.build_round()
            rose = False
            if not self.repairs():
                rose, complete = self.solve_round()
                if not complete:
                    break
            coverage = verify(self.instance, s.stops, d2d=self.opts.d2d)
            if coverage.all_served:
                return self.result(Status.OPTIMAL, s.stops)
            if self.upper.meets(s.best_bound) or (rose and self.improve_upper_bound()):
                assert self.upper.upper is not None
                return self.result(Status.OPTIMAL, self.upper.upper)
            if self.budget.rounds_over():
                break
            s.subset = self.grow(coverage.unserved)
        return self.time_ran_out()

    # ------------------------------------------------------------------ steps
    def initial_subset(self) -> NDArray[np.int64]:
        """One unit per cell of side ``INITIAL_CELL`` x r_min (all units without row generation)."""
        if not self.opts.row_generation:
            return np.arange(self.n_units, dtype=np.int64)
        return np.sort(thin_by_cells(self.rep, self.r_min * INITIAL_CELL))

    def grid_misses_a_unit(self) -> bool:
        """Whether some unit has no grid point within reach (the grid problem is infeasible)."""
        if self.grid is None:
            return False
        if self.grid.shape[0] == 0:
            reachable = np.zeros(self.instance.n, dtype=bool)
        else:
            dist, _ = cKDTree(self.grid).query(self.users, k=1)
            reachable = dist <= self.radii + DEFAULT_TOL
        unit_ok = np.zeros(self.n_units, dtype=bool)
        unit_ok[self.unit_of[reachable]] = True
        return not bool(unit_ok.all())

    def start_upper(self) -> None:
        """On instances of at least ``START_USERS`` users (when searching): a cover from the
        plane searches before the first round, so that the round whose bound meets it ends
        the solve; with a cover known the rounds may use most of the time kept for the last
        search."""
        if self.searching and self.instance.n >= START_USERS:
            self.upper.start()
            self.budget.keep(SEARCH_SHARE / 5.0)

    def build_round(self) -> RoundModel:
        o = self.opts
        family = "grid" if self.grid is not None else o.candidates  # a pool: coverage of its points
        return build_round(self.instance, self.unit_of, self.n_units, self.state.subset, family, self.grid, o.reduce)

    def repairs(self) -> bool:
        """When the last optimum meets the bound: serve the grown subset with as many stops by
        a swap or a neighbourhood repair (then optimal for it). True when one did."""
        s = self.state
        assert s.model is not None
        if not (self.opts.row_generation and s.stops.shape[0] and s.stops.shape[0] == s.best_bound):
            return False
        args = (self.instance, self.unit_of, self.n_units, s.subset, s.stops)
        repaired = swap_repair(*args, s.model.points)
        if repaired is None and not self.one_above():
            repaired = neighbourhood_repair(
                *args, s.model, self.opts.d2d, self.backend, self.opts.threads, self.budget
            )
        if repaired is None:
            return False
        s.stops = repaired
        s.record()
        return True

    def solve_round(self) -> tuple[bool, bool]:
        """Solve the round's components (cached optima reused when they still serve the whole
        subset); returns (the bound rose, every component was solved)."""
        s = self.state
        assert s.model is not None
        comps = split_components(s.model.cover, self.opts.reduce or self.opts.row_generation)
        s.n_components = comps.count
        solve = partial(solve_components, s.model, comps, s.cache, self.solve_component, whole_bound=s.best_bound)
        answer = solve(use_cache=True)
        # a component's optimum depends on its rows only, but the rows the reduction dropped
        # as implied are implied by the current columns: reuse only if the subset is served
        if answer.complete and answer.reused and not self.serves_subset(answer.stops):
            answer = solve(use_cache=False)
        s.stops = answer.stops
        rose = answer.bound > s.best_bound
        s.best_bound = max(s.best_bound, answer.bound)
        s.record()
        return rose, answer.complete

    def solve_component(self, cover: sp.csc_matrix, at_least: int) -> Solved | None:
        """One component by the backend within the rounds' time (None: none left); with
        ``parallel`` a large one runs beside the upper-bound search."""
        left = self.budget.rounds_left()
        if left is not None and left <= 0:
            return None
        if self.opts.parallel and self.searching and cover.shape[0] >= BESIDE_ROWS:
            task = partial(self.backend, cover, left, 1, at_least)
            return alongside(task, partial(self.upper.beside, self.state.stops, self.state.best_bound))
        return self.backend(cover, left, self.opts.threads, at_least)

    def serves_subset(self, stops: NDArray[np.float64]) -> bool:
        subset = self.state.subset
        subset_users = members(self.unit_of, subset, self.n_units)
        served = verify(self.instance, stops, d2d=self.opts.d2d).served[subset_users]
        if not self.opts.d2d:
            return bool(served.all())
        ok = np.zeros(self.n_units, dtype=bool)
        ok[self.unit_of[subset_users[served]]] = True
        return bool(ok[subset].all())

    def grow(self, unserved: NDArray[np.int64]) -> NDArray[np.int64]:
        """The subset with the unserved units added, one per cell of side ``ADD_CELL`` x r_min,
        per cell the unit farthest from the stops (by its nearer member) first."""
        s = self.state
        add = np.unique(self.unit_of[unserved])
        if s.stops.shape[0]:
            far = np.full(self.n_units, np.inf)
            dist, _ = cKDTree(s.stops).query(self.users[unserved], k=1)
            np.minimum.at(far, self.unit_of[unserved], dist)
            add = add[np.argsort(-far[add], kind="stable")]
        cell = ADD_CELL * (ONE_ABOVE_CELL if self.one_above() else 1.0)
        add = add[thin_by_cells(self.rep[add], self.r_min * cell)]
        grown = np.union1d(s.subset, add)
        if grown.shape[0] == s.subset.shape[0]:
            raise InternalError("row generation: the subset's solution leaves its own rows unserved")
        return grown

    def one_above(self) -> bool:
        """Whether the start ran, the mode is strict and the best cover has one stop more than
        the bound. Then every round either serves its subset with bound stops or proves the
        cover optimal, so the rounds grow faster (cells of ``ONE_ABOVE_CELL`` x ``ADD_CELL``)
        and skip the neighbourhood repair (a failed one cost 36-46 s at n ~ 10^4; the swaps
        stay). Strict only: in d2d mode the start's cover is usually one above the optimum,
        which the rounds find faster with the repairs (measured: docs/bench/milp_scaling.md)."""
        u = self.upper
        return (
            not self.opts.d2d and u.work is not None and u.upper is not None
            and u.upper.shape[0] == self.state.best_bound + 1
        )  # fmt: skip

    def improve_upper_bound(self) -> bool:
        """After round ``SEARCH_AFTER``: local search from the round's stops; True when its
        cover meets the bound. Once a cover is known the rounds may use most of the time kept
        for the last search."""
        s = self.state
        if not (self.searching and s.rounds >= SEARCH_AFTER):
            return False
        self.upper.upper = self.upper.improve(s.stops, s.best_bound)
        if self.upper.meets(s.best_bound):
            return True
        self.budget.keep(SEARCH_SHARE / 5.0)
        return False

    def time_ran_out(self) -> CoverResult:
        """The last stops completed to a cover (and searched), TIME_LIMIT unless that cover
        meets the bound."""
        s = self.state
        stops = complete_cover(self.instance, s.stops, self.opts.d2d, self.grid)
        if self.searching:
            stops = self.upper.improve(stops, s.best_bound)
            if stops.shape[0] <= s.best_bound:  # the search met the bound as time ran out
                return self.result(Status.OPTIMAL, stops)
        return self.result(Status.TIME_LIMIT, stops)

    def result(self, status: Status, stops: NDArray[np.float64]) -> CoverResult:
        """The result, its cover checked by :func:`disk_cover.verify` first."""
        s, o, model = self.state, self.opts, self.state.model
        objective: int | None = None
        bound: int | None = None
        if status is not Status.INFEASIBLE:
            check = verify(self.instance, stops, d2d=o.d2d)
            if not check.all_served:
                raise InternalError(
                    f"cover of {stops.shape[0]} stops leaves {check.n_unserved} users unserved "
                    f"(first {check.unserved[:5].tolist()}); not returned"
                )
            objective = int(stops.shape[0])
            bound = int(s.best_bound)
            if bound > objective:  # a bound above a verified cover: a bug, never clipped away
                raise InternalError(
                    f"row generation: proven bound {bound} above the verified cover of "
                    f"{objective} stops ({o.scope} scope)"
                )
        return CoverResult(
            stops=stops, status=status, objective=objective, bound=bound, bound_scope=o.scope,
            gap=relative_gap(objective, bound), runtime=self.budget.elapsed(), d2d=o.d2d,
            candidates=o.candidates, backend=o.backend,
            n_candidates=model.n_candidates if model else 0,
            n_candidates_reduced=int(model.points.shape[0]) if model else 0,
            n_rows=model.n_rows if model else 0,
            n_rows_reduced=int(model.rows.shape[0]) if model else 0,
            n_users_modelled=model.n_users if model else 0,
            n_components=s.n_components, n_iterations=s.rounds,
            n_user_components=self.n_user_components, n_upper_start=self.upper.start_stops,
            history=tuple(s.history),
        )
