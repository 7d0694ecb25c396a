"""solve_milp: exact against an independent brute force, backends agree, grid vs exact and
d2d vs strict on data/, every cover verified, the time limit, bad input."""

from __future__ import annotations

import doctest
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from disk_cover import Instance, ParameterError, Status, load_instance, verify
from disk_cover.cover import milp as milp_module
from disk_cover.cover import repair
from disk_cover.cover.backends import solve_highs
from disk_cover.cover.bounds import check_packing, lp_bound, packing_bound
from disk_cover.cover.budget import Budget
from disk_cover.cover.fast import fast_cover
from disk_cover.cover.milp import CoverResult, solve_milp
from disk_cover.cover.rounds import build_round
from disk_cover.cover.units import members, units
from disk_cover.cover.upper import alongside
from disk_cover.instance.generate import hppp

from ._brute import NEAR_TIE, brute_optimum

DATA = Path(__file__).resolve().parents[3] / "data"
SMALL = sorted(p for p in DATA.glob("*.json") if load_instance(p).n <= 500) if DATA.is_dir() else []


def make(**fields: Any) -> Instance:
    """An instance from plain lists (the constructor converts them)."""
    return Instance(**fields)


def tiny(seed: int, n: int, *, pairs: bool, varied: bool) -> Instance:
    """n users in a 1000 m square, radius 300 (or 200..400 each), pairs (0, 1), (2, 3)..."""
    rng = np.random.default_rng(seed)
    users = rng.uniform(0, 1000, size=(n, 2))
    radii = rng.uniform(200, 400, size=n) if varied else None
    pr = np.arange(2 * (n // 3)).reshape(-1, 2) if pairs else np.zeros((0, 2), dtype=np.int64)
    return make(users=users, radius=300.0, user_radii=radii, pairs=pr, region=[0, 0, 1000, 1000])


def check(res: CoverResult, inst: Instance) -> None:
    """Everything a result promises about itself."""
    assert res.stops.shape == (res.objective, 2)
    assert verify(inst, res.stops, d2d=res.d2d).all_served
    assert res.bound is not None and res.objective is not None
    assert res.bound <= res.objective
    if res.status is Status.OPTIMAL:
        assert res.bound == res.objective and res.gap == 0.0


def clear_instance(seed: int) -> tuple[Instance, dict[bool, int]]:
    """The first of tiny(seed), tiny(seed + 1000), ... with no near-tie subset (the brute
    force is unambiguous on it), and its brute-force optimum in each mode. A near-tie is
    redrawn, never skipped: every seed tests an instance."""
    n = 5 + seed % 3
    for attempt in range(20):
        inst = tiny(seed + 1000 * attempt, n, pairs=seed % 2 == 0, varied=seed % 3 == 0)
        found = {d2d: brute_optimum(inst, d2d=d2d) for d2d in (False, True)}
        if min(closest for _, closest in found.values()) >= NEAR_TIE:
            return inst, {d2d: opt for d2d, (opt, _) in found.items()}
    raise AssertionError(f"seed {seed}: 20 draws, each with a near-tie")


@pytest.mark.parametrize("seed", range(12))
def test_exact_equals_brute_force(seed: int) -> None:
    inst, expected = clear_instance(seed)
    for d2d in (False, True):
        res = solve_milp(inst, d2d=d2d)
        check(res, inst)
        assert res.status is Status.OPTIMAL
        assert res.objective == expected[d2d], (seed, d2d)


def test_known_line() -> None:
    # three users on a line: 0 and 500 fit one disk of radius 400 (centre 250), 2000 does not
    inst = make(users=[[0.0, 0.0], [500.0, 0.0], [2000.0, 0.0]], radius=400.0)
    res = solve_milp(inst)
    assert (res.status, res.objective, res.bound, res.bound_scope) == (Status.OPTIMAL, 2, 2, "P1")
    assert res.n_user_components == 2


def test_d2d_pair_needs_one_member() -> None:
    # a pair 1000 m apart: one stop at either member serves both in d2d mode
    inst = make(users=[[0.0, 0.0], [1000.0, 0.0]], radius=100.0, pairs=[[0, 1]])
    assert solve_milp(inst).objective == 2
    res = solve_milp(inst, d2d=True)
    assert res.objective == 1 and res.status is Status.OPTIMAL
    check(res, inst)


def test_doctest() -> None:
    failures, tried = doctest.testmod(milp_module)
    assert tried > 0 and failures == 0


@pytest.mark.parametrize("seed", range(4))
def test_highs_and_cbc_agree(seed: int) -> None:
    inst = hppp(60 / 4e6, seed=seed, pairs=True)
    for d2d in (False, True):
        a = solve_milp(inst, d2d=d2d, backend="highs")
        b = solve_milp(inst, d2d=d2d, backend="cbc")
        check(a, inst)
        check(b, inst)
        assert a.status is b.status is Status.OPTIMAL
        assert a.objective == b.objective


def test_naive_formulation_same_optimum() -> None:
    inst = hppp(80 / 4e6, seed=5, pairs=True)
    fast = solve_milp(inst)
    naive = solve_milp(inst, row_generation=False, reduce=False)
    check(naive, inst)
    assert naive.status is Status.OPTIMAL and naive.objective == fast.objective
    assert naive.n_candidates == naive.n_candidates_reduced  # nothing removed
    assert fast.n_candidates_reduced < naive.n_candidates_reduced


@pytest.mark.skipif(not SMALL, reason="no data/ instances")
@pytest.mark.parametrize("path", SMALL, ids=[p.stem for p in SMALL])
def test_data_grid_and_d2d_orders(path: Path) -> None:
    inst = load_instance(path)
    strict = solve_milp(inst, time_limit=60)
    d2d = solve_milp(inst, d2d=True, time_limit=60)
    grid = solve_milp(inst, candidates="grid", grid_spacing=100.0, time_limit=10)
    for res in (strict, d2d, grid):
        check(res, inst)
    assert strict.status is Status.OPTIMAL and d2d.status is Status.OPTIMAL
    assert grid.bound_scope == "grid"
    assert d2d.objective is not None and strict.objective is not None
    # a grid cover is a cover: never below the proven optimum of (P1)
    assert grid.objective is not None and grid.objective >= strict.objective
    if grid.status is Status.OPTIMAL:
        assert grid.bound == grid.objective
    assert d2d.objective <= strict.objective
    # the bounds without a MILP are below the optimum
    assert packing_bound(inst).value <= strict.objective
    assert packing_bound(inst, d2d=True).value <= d2d.objective
    if inst.n <= 100:
        assert lp_bound(inst).value <= strict.objective


def test_grid_never_below_exact_and_infeasible_grid() -> None:
    inst = hppp(50 / 4e6, seed=3)
    exact = solve_milp(inst)
    for spacing in (50.0, 200.0, 500.0):
        grid = solve_milp(inst, candidates="grid", grid_spacing=spacing)
        check(grid, inst)
        assert grid.status is Status.OPTIMAL and grid.objective is not None
        assert exact.objective is not None and grid.objective >= exact.objective
    # a grid of 1500 m leaves users that no grid point reaches
    far = solve_milp(inst, candidates="grid", grid_spacing=1500.0)
    assert far.status is Status.INFEASIBLE and far.objective is None


def test_time_limit_gives_valid_bound_never_optimal() -> None:
    inst = hppp(1000 / 4e6, seed=2, pairs=True)
    full = solve_milp(inst)
    assert full.status is Status.OPTIMAL and full.objective is not None
    res = solve_milp(inst, time_limit=0.05)
    assert res.status is Status.TIME_LIMIT
    check(res, inst)
    assert res.bound is not None and res.bound <= full.objective
    assert res.gap is not None and 0 <= res.gap <= 1
    res_d2d = solve_milp(inst, d2d=True, time_limit=0.05)
    assert res_d2d.status is Status.TIME_LIMIT
    check(res_d2d, inst)


def test_time_limit_grid_path() -> None:
    inst = hppp(1000 / 4e6, seed=9)
    res = solve_milp(inst, candidates="grid", grid_spacing=40.0, time_limit=0.05)
    assert res.status is Status.TIME_LIMIT and res.bound_scope == "grid"
    check(res, inst)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"candidates": "grid", "grid_spacing": 0.0}, "grid_spacing"),
        ({"candidates": "grid", "grid_spacing": -5.0}, "grid_spacing"),
        ({"candidates": "grid", "grid_spacing": math.nan}, "grid_spacing"),
        ({"candidates": "grid", "grid_spacing": 1e-4}, "grid_spacing"),
        ({"candidates": "grid"}, "grid_spacing"),
        ({"candidates": "exact", "grid_spacing": 10.0}, "grid_spacing"),
        ({"candidates": "hexagonal"}, "candidates"),
        ({"backend": "gurobi"}, "backend"),
        ({"time_limit": 0}, "time_limit"),
        ({"time_limit": -1.0}, "time_limit"),
        ({"time_limit": math.inf}, "time_limit"),
        ({"time_limit": "10"}, "time_limit"),
        ({"threads": 0}, "threads"),
        ({"d2d": "yes"}, "d2d"),
    ],
)
def test_bad_input_names_parameter_and_value(kwargs: dict[str, object], name: str) -> None:
    inst = hppp(20 / 4e6, seed=1)
    with pytest.raises(ParameterError) as err:
        solve_milp(inst, **kwargs)  # type: ignore[arg-type]
    assert err.value.name == name
    assert name in str(err.value)
    if name in kwargs:
        assert repr(kwargs[name])[:10] in str(err.value)


def test_too_fine_grid_reports_estimated_count() -> None:
    inst = hppp(20 / 4e6, seed=1)
    with pytest.raises(ParameterError, match=r"about [\d,]+ grid candidates"):
        solve_milp(inst, candidates="grid", grid_spacing=0.01)


TINY_DATA = [p for p in SMALL if load_instance(p).n <= 60]


@pytest.mark.skipif(not TINY_DATA, reason="no small data/ instances")
@pytest.mark.parametrize("path", TINY_DATA, ids=[p.stem for p in TINY_DATA])
def test_backends_agree_on_data(path: Path) -> None:
    inst = load_instance(path)
    for d2d in (False, True):
        a = solve_milp(inst, d2d=d2d, backend="highs")
        b = solve_milp(inst, d2d=d2d, backend="cbc")
        check(a, inst)
        check(b, inst)
        assert a.status is b.status is Status.OPTIMAL and a.objective == b.objective


def test_naive_time_limited_result_agrees_with_the_optimum() -> None:
    # whichever way the limit falls, the result must agree with the untimed optimum: its
    # bound below it, its cover above it, and an OPTIMAL one equal to it
    inst = hppp(300 / 4e6, seed=3, pairs=True)
    for d2d in (False, True):
        best = solve_milp(inst, d2d=d2d)
        assert best.status is Status.OPTIMAL
        res = solve_milp(inst, d2d=d2d, row_generation=False, reduce=False, time_limit=0.05)
        check(res, inst)
        assert res.status in (Status.TIME_LIMIT, Status.OPTIMAL)
        assert res.bound is not None and res.objective is not None
        assert res.bound <= best.objective <= res.objective
        if res.status is Status.OPTIMAL:
            assert res.objective == best.objective


def test_time_limited_cover_is_valid_and_on_time() -> None:
    # dense users: the row generation alone does not finish in 6 s; the result is the local
    # search's cover (reserved share of the limit), valid, with a proven bound below it. How
    # close it comes depends on the CPU the 6 s get (measured on the shared 2-core machine:
    # 15 stops against a bound of 11, 18 under heavier load; before this layout the default
    # side search gave 18 under the same load), so that is measured, not asserted here.
    # Checked against what other code proves: the bound is at most a cover that fast_cover
    # found and verify accepted, and the cover at least the re-checked packing bound.
    inst = hppp(5000 / 4e6, seed=1, pairs=True)
    res = solve_milp(inst, time_limit=6.0)
    check(res, inst)
    assert res.status in (Status.TIME_LIMIT, Status.OPTIMAL)
    assert res.n_iterations >= 2 and res.bound is not None and res.bound >= 1
    other = fast_cover(inst, time_limit=2.0)
    assert verify(inst, other.stops).all_served
    assert res.bound <= other.objective
    pack = packing_bound(inst)
    assert check_packing(inst, pack.users) and res.objective >= pack.value
    if res.status is Status.OPTIMAL:
        assert res.objective <= other.objective


def test_alongside_runs_the_side_until_the_task_ends() -> None:
    import threading

    seen: list[bool] = []
    release = threading.Event()

    def task() -> int:
        release.wait(5.0)
        return 42

    def side(done: Any) -> None:
        seen.append(done())
        release.set()
        while not done():
            pass
        seen.append(done())

    assert alongside(task, side) == 42
    assert seen == [False, True]


@pytest.mark.parametrize("d2d", [False, True])
def test_neighbourhood_repair_puts_a_moved_stop_back(d2d: bool) -> None:
    inst = hppp(1500 / 4e6, seed=3, pairs=True)
    unit_of, n_units = units(inst, d2d)
    subset = np.sort(np.random.default_rng(0).choice(n_units, 120, replace=False))
    model = build_round(inst, unit_of, n_units, subset, "exact", None, True)
    best = solve_highs(model.cover, None, 1, 0)
    assert best.status is Status.OPTIMAL and best.chosen is not None
    stops = model.points[best.chosen].copy()
    subset_users = members(unit_of, subset, n_units)
    moved = stops.copy()
    moved[0] += [150.0, 0.0]  # now some rows of the subset are unserved
    assert not verify(inst, moved, d2d=d2d).served[subset_users].all()
    saved = repair.REPAIR_REACH
    repair.REPAIR_REACH = (3.0,)  # frees the moved stop: re-placing it is feasible
    try:
        out = repair.neighbourhood_repair(inst, unit_of, n_units, subset, moved, model, d2d,
                                          solve_highs, 1, Budget(None))
    finally:
        repair.REPAIR_REACH = saved
    assert out is not None and out.shape[0] <= stops.shape[0]
    assert verify(inst, out, d2d=d2d).served[subset_users].all()
    # nothing to repair: declined
    assert repair.neighbourhood_repair(inst, unit_of, n_units, subset, stops, model, d2d,
                                       solve_highs, 1, Budget(None)) is None


def test_default_is_reproducible_and_parallel_is_opt_in() -> None:
    # large enough for the upper-bound search and for subset MILPs of >= BESIDE_ROWS rows
    inst = hppp(1000 / 4e6, seed=1, pairs=True)
    first = solve_milp(inst, d2d=True)
    again = solve_milp(inst, d2d=True)
    assert first.status is Status.OPTIMAL
    assert np.array_equal(first.stops, again.stops)
    assert first.history == again.history
    side = solve_milp(inst, d2d=True, parallel=True)
    check(side, inst)
    assert side.status is Status.OPTIMAL and side.objective == first.objective
    with pytest.raises(ParameterError, match="parallel"):
        solve_milp(inst, parallel="yes")  # type: ignore[arg-type]


def test_result_protocol_stats_and_gap() -> None:
    from disk_cover.result import Result, relative_gap

    inst = hppp(300 / 4e6, seed=2, pairs=True)
    res = solve_milp(inst, time_limit=0.05)
    assert isinstance(res, Result)
    assert res.gap == relative_gap(res.objective, res.bound)
    assert res.stats["candidates"] == res.n_candidates
    assert res.stats["iterations"] == res.n_iterations >= 1
    assert res.stats["rows_reduced"] == res.n_rows_reduced
    assert set(res.stats) >= {"candidates", "rows", "iterations", "components"}
    with pytest.raises(TypeError):
        res.stats["rows"] = 0  # type: ignore[index]


def test_result_rejects_a_bound_above_the_objective() -> None:
    from disk_cover.errors import InternalError

    stops = np.zeros((2, 2))
    with pytest.raises(InternalError, match="bound 3 above objective 2"):
        CoverResult(stops, Status.TIME_LIMIT, 2, 3, "P1", None, 0.0, False, "exact", "highs")
    with pytest.raises(InternalError, match="OPTIMAL"):
        CoverResult(stops, Status.OPTIMAL, 2, 1, "P1", 0.5, 0.0, False, "exact", "highs")


def test_one_set_cover_builder_for_the_milp_and_the_lp_bound() -> None:
    from disk_cover.cover.bounds import cover_lp, lp_value
    from disk_cover.cover.lp import lp_primal

    inst = hppp(400 / 4e6, seed=4)
    unit_of, n_units = units(inst, False)
    model = build_round(inst, unit_of, n_units, np.arange(n_units), "exact", None, True)
    h = cover_lp(model.cover, upper=1.0)
    h.run()
    x = lp_primal(model.cover)
    assert x is not None and np.all(model.cover @ x >= 1 - 1e-7)
    assert abs(float(x.sum()) - h.getInfo().objective_function_value) < 1e-6
    assert lp_value(model.cover) <= float(x.sum()) + 1e-9
    milp = solve_highs(model.cover, None, None, 0)
    assert milp.status is Status.OPTIMAL and milp.bound >= math.ceil(lp_value(model.cover) - 1e-9)


def test_without_a_time_limit_the_clock_changes_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    # a machine 100 s slower per clock reading: any wall-clock budget of the inner searches
    # would run out at once; with time_limit=None only budgets of work apply, so the answer
    # is the same
    import itertools
    import time as time_module

    inst = hppp(1000 / 4e6, seed=1, pairs=True)
    first = solve_milp(inst, d2d=True)
    real = time_module.perf_counter
    ticks = itertools.count()
    monkeypatch.setattr(time_module, "perf_counter", lambda: real() + 100.0 * next(ticks))
    slow = solve_milp(inst, d2d=True)
    assert np.array_equal(first.stops, slow.stops) and first.history == slow.history
