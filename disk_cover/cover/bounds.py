"""Lower bounds on (P1) without a MILP, each with the certificate that proves it.

* :func:`packing_bound`: users pairwise farther apart than r_i + r_j (no disk of their radii
  holds two of them) need one stop each; in d2d mode, units (a pair, or an unpaired user) no
  two of which one disk can serve. Certificate: the packed users, re-checked by
  :func:`check_packing`.
* :func:`lp_bound`: the LP relaxation of the set cover over the exact candidates. Certificate:
  its dual solution y, re-checked by :func:`check_lp_dual`: y >= 0 and, for every candidate c,
  the sum of y over the rows c serves is <= 1. Any disk serves a set of rows contained in some
  candidate's (the exactness argument of :func:`disk_cover.cover.candidates.exact_candidates`), so
  each stop of any solution of (P1) collects at most 1 of sum(y) and a solution needs at least
  ceil(sum(y)) stops.

Both are computed on a subset of the rows when the instance is large (a subset's bound is a
bound for the whole: serving fewer users never needs more stops).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from disk_cover.cover.candidates import exact_points, maximal_cell_points, thin_by_cells
from disk_cover.cover.coverage import bits_to_matrix, coverage_bitsets, coverage_of
from disk_cover.cover.lp import set_cover_highs
from disk_cover.cover.reduce import reduce_bitsets
from disk_cover.cover.units import first_members, row_of_users, unit_matrix, units
from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance
from disk_cover.tolerance import CHECK_TOL, COVER_TOL

__all__ = [
    "LPBound",
    "PackingBound",
    "check_lp_dual",
    "check_packing",
    "lp_bound",
    "lp_dual",
    "lp_value",
    "packing_bound",
]


@dataclass(frozen=True)
class PackingBound:
    """value: the bound (the number of packed units). users: one user per packed unit (in
    d2d mode the unit is that user with its partner). d2d: the mode it bounds."""

    value: int
    users: NDArray[np.int64]
    d2d: bool


@dataclass(frozen=True)
class LPBound:
    """value: ceil(sum(y)), a bound on (P1) in the mode given. lp_value: sum(y).
    rows: the rows of the LP (user indices; in d2d mode one user per unit, standing for the
    unit). y: the dual solution, one value per row. solver: how the LP was solved."""

    value: int
    lp_value: float
    rows: NDArray[np.int64]
    y: NDArray[np.float64]
    d2d: bool
    solver: str


# --------------------------------------------------------------------------- packing
def _with_partners(instance: Instance, users: NDArray[np.int64], d2d: bool) -> NDArray[np.int64]:
    """``users`` themselves (strict), or in d2d mode with their partners, sorted, once each."""
    if not d2d:
        return users
    partner = np.asarray(instance.partner)[users]
    return np.unique(np.r_[users, partner[partner >= 0]])


def _linked_units(instance: Instance, users: NDArray[np.int64], d2d: bool) -> tuple[NDArray[np.int64], NDArray[np.int64], int]:
    """Units of ``users`` and the edges between units one disk can serve together:
    (unit of each listed user, edges (e, 2) over unit numbers, unit count)."""
    xy = np.asarray(instance.users)
    radii = np.asarray(instance.radii)
    unit_of_all, _ = units(instance, d2d)
    members = _with_partners(instance, users, d2d)
    kinds, unit_local = np.unique(unit_of_all[members], return_inverse=True)
    unit_local = unit_local.reshape(-1)
    pairs = cKDTree(xy[members]).query_pairs(_pair_reach(radii[members]), output_type="ndarray")
    if pairs.shape[0]:
        a, b = members[pairs[:, 0]], members[pairs[:, 1]]
        d = np.hypot(*(xy[a] - xy[b]).T)
        close = d <= radii[a] + radii[b] + 2 * CHECK_TOL
        e = np.column_stack([unit_local[pairs[close, 0]], unit_local[pairs[close, 1]]])
        e = e[e[:, 0] != e[:, 1]]
    else:
        e = np.zeros((0, 2), dtype=np.int64)
    return unit_local, e.astype(np.int64), int(kinds.shape[0])


def _pair_reach(radii: NDArray[np.float64]) -> float:
    """The KD-tree query radius that finds every two users one disk of reach r + CHECK_TOL
    can serve (with room for the query's own rounding)."""
    reach = 2.0 * float(radii.max()) + 2 * CHECK_TOL
    return reach * (1.0 + 1e-12) + CHECK_TOL


def _maximal_independent_set(n: int, edges: NDArray[np.int64], priority: NDArray[np.float64]) -> NDArray[np.int64]:
    """A maximal independent set, vectorised in rounds: an active vertex whose priority is
    below all its active neighbours' joins, and its neighbours leave (Luby's scheme with the
    given priorities; O(log n) rounds in expectation)."""
    active = np.ones(n, dtype=bool)
    chosen = np.zeros(n, dtype=bool)
    a, b = np.r_[edges[:, 0], edges[:, 1]], np.r_[edges[:, 1], edges[:, 0]]
    while active.any():
        live = active[a] & active[b]
        best = np.full(n, np.inf)
        np.minimum.at(best, a[live], priority[b[live]])
        join = active & (priority < best)
        chosen |= join
        gone = join.copy()
        gone[b[join[a]]] = True
        active &= ~gone
    return np.flatnonzero(chosen).astype(np.int64)


def packing_bound(instance: Instance, *, d2d: bool = False, seed: int = 0) -> PackingBound:
    """Users (d2d: units) pairwise out of one disk's reach; their count bounds (P1) below.

    Notes
    -----
    Users i, j with ||w_i - w_j|| > r_i + r_j have disjoint disks of candidates, so no stop
    serves both; k such users need k stops. The set is a maximal independent set of the
    "one disk can serve both" graph, lowest degree first (ties at random from ``seed``), found
    on one user per square cell of side r_min / 4 (a subset of a packing is a packing, and the
    thinning keeps the graph small at 10^5 users). In d2d mode two units conflict when some
    member of one and some member of the other are within r_i + r_j.
    """
    rng = np.random.default_rng(seed)
    xy = np.asarray(instance.users)
    unit_of, n_units = units(instance, d2d)
    first = first_members(unit_of, n_units)
    reps = first[thin_by_cells(xy[first], float(instance.radii.min()) / 4.0)]
    unit_local, edges, k = _linked_units(instance, reps, d2d)
    # unit_local indexes the members; map each representative's unit to its local number
    members = reps
    if d2d:
        partner = np.asarray(instance.partner)[reps]
        members = np.unique(np.r_[reps, partner[partner >= 0]])
    rep_of_unit = np.empty(k, dtype=np.int64)
    is_rep = np.isin(members, reps)
    rep_of_unit[unit_local[is_rep]] = members[is_rep]
    degree = np.bincount(edges.reshape(-1), minlength=k).astype(np.float64)
    priority = degree + rng.random(k)
    chosen = _maximal_independent_set(k, edges, priority)
    users = np.sort(rep_of_unit[chosen])
    return PackingBound(value=int(users.shape[0]), users=users, d2d=bool(d2d))


def check_packing(instance: Instance, users: ArrayLike, *, d2d: bool = False) -> bool:
    """Re-derive a packing certificate from coordinates: True iff no two of the listed users
    (d2d: of their units, a user with its partner) can be served by one disk, i.e. every two
    members of different listed units are more than r_i + r_j apart, and no unit is listed
    twice. Then the bound is ``len(users)``.

    As strict as :func:`disk_cover.verify` and then some (docs/tolerance.md): two users count
    as out of one disk's reach only when they are more than r_i + r_j + 2 CHECK_TOL apart,
    where verify could serve both from one stop up to r_i + r_j + 2 COVER_TOL."""
    idx = np.asarray(users, dtype=np.int64).reshape(-1)
    if idx.size == 0:
        return True
    if idx.min() < 0 or idx.max() >= instance.n:
        return False
    unit_of, _ = units(instance, d2d)
    if np.unique(unit_of[idx]).shape[0] != idx.shape[0]:
        return False
    members = idx
    if d2d:
        partner = np.asarray(instance.partner)[idx]
        members = np.r_[idx, partner[partner >= 0]]
    xy = np.asarray(instance.users)[members]
    radii = np.asarray(instance.radii)[members]
    group = unit_of[members]
    pairs = cKDTree(xy).query_pairs(_pair_reach(radii), output_type="ndarray")
    if pairs.shape[0] == 0:
        return True
    a, b = pairs[:, 0], pairs[:, 1]
    other = group[a] != group[b]
    d = np.hypot(*(xy[a] - xy[b]).T)
    # verify covers w_u when ||s - w_u|| <= r_u + COVER_TOL; the check allows CHECK_TOL
    return bool(np.all(d[other] > radii[a[other]] + radii[b[other]] + 2 * CHECK_TOL))


# --------------------------------------------------------------------------- LP
def cover_lp(cover: sp.csc_matrix, *, upper: float, time_limit: float | None = None) -> Any:
    """A HiGHS solver holding the LP relaxation min{1x : cover x >= 1, 0 <= x <= upper} of a
    set cover (rows x columns), quiet, ready to run (the model of :mod:`disk_cover.cover.lp`)."""
    return set_cover_highs(cover, upper=upper, time_limit=time_limit)


def lp_dual(
    cover: sp.csc_matrix, *, solver: str = "highs", time_limit: float | None = None
) -> tuple[float, NDArray[np.float64]]:
    """A feasible dual of the set-cover LP min{1x : cover x >= 1, x >= 0}: y >= 0 with
    cover^T y <= 1, scaled down so that it holds exactly in floating point; (sum(y), y).

    ``solver``: "highs" (highspy, the dual values of the LP) or "clarabel" (cvxpy's interior
    point solver on the dual LP max{1y : cover^T y <= 1, y >= 0} directly). With a
    ``time_limit`` (highs) the dual at expiry is used: scaled, it is still a valid bound."""
    m, c = cover.shape
    if m == 0:
        return 0.0, np.zeros(0)
    if solver == "highs":
        import highspy

        h = cover_lp(cover, upper=highspy.kHighsInf, time_limit=time_limit)
        h.run()
        y = np.asarray(h.getSolution().row_dual, dtype=np.float64)
    elif solver == "clarabel":
        import cvxpy as cp

        yv = cp.Variable(m, nonneg=True)
        prob = cp.Problem(cp.Maximize(cp.sum(yv)), [cover.T.astype(np.float64) @ yv <= 1])
        prob.solve(solver=cp.CLARABEL)
        y = np.asarray(yv.value, dtype=np.float64).reshape(-1)
    else:
        raise ParameterError("solver", solver, "unknown LP solver (known: highs, clarabel)")
    y = np.maximum(np.nan_to_num(y, nan=0.0), 0.0)
    load = cover.T.astype(np.float64) @ y
    top = float(load.max()) if load.size else 0.0
    if top > 1.0:
        y = y / (top * (1 + 1e-12))
    return float(y.sum()), y


def lp_value(cover: sp.csc_matrix) -> float:
    """A proven lower bound on the set-cover optimum: the sum of a feasible dual."""
    return lp_dual(cover)[0]


def _rows_for(instance: Instance, users: ArrayLike | None, d2d: bool) -> NDArray[np.int64]:
    unit_of, n_units = units(instance, d2d)
    first = first_members(unit_of, n_units)
    if users is None:
        return first
    idx = np.asarray(users, dtype=np.int64).reshape(-1)
    if idx.size == 0 or idx.min() < 0 or idx.max() >= instance.n:
        raise ParameterError("users", users, f"must be user indices in 0..{instance.n - 1}")
    return np.unique(first[unit_of[idx]])


def _row_cover(instance: Instance, rows: NDArray[np.int64], d2d: bool) -> sp.csc_matrix:
    """The exact candidates of the rows' users and their coverage of the rows."""
    xy = np.asarray(instance.users)
    radii = np.asarray(instance.radii)
    unit_of, n_units = units(instance, d2d)
    members = _with_partners(instance, rows, d2d)
    row_of_member = row_of_users(unit_of, n_units, unit_of[rows], members)
    reach = radii[members] + CHECK_TOL  # the certificates' reach (docs/tolerance.md)
    points = maximal_cell_points(xy[members], reach)
    bits = coverage_bitsets(xy[members], reach, points, row_of_member, rows.shape[0], tol=COVER_TOL)
    keep = reduce_bitsets(bits, points)
    return bits_to_matrix(bits[keep], rows.shape[0])


def lp_bound(
    instance: Instance, *, d2d: bool = False, users: ArrayLike | None = None, solver: str = "highs"
) -> LPBound:
    """The LP relaxation bound over the exact candidates of the rows of ``users`` (default:
    every user; a subset gives a bound for the whole instance too).

    The dual y is made exactly feasible (scaled) before summing, so the bound ceil(sum(y) -
    1e-9) needs no trust in the LP solver's tolerances; :func:`check_lp_dual` re-derives it.
    Dominated candidates are left out of the LP: a dual feasible for the kept columns is
    feasible for the dominated ones too (their rows are a subset)."""
    rows = _rows_for(instance, users, d2d)
    cover = _row_cover(instance, rows, d2d)
    value, y = lp_dual(cover, solver=solver)
    return LPBound(
        value=max(0, int(math.ceil(value - 1e-9))),
        lp_value=value,
        rows=rows,
        y=y,
        d2d=bool(d2d),
        solver=solver,
    )


def check_lp_dual(instance: Instance, rows: ArrayLike, y: ArrayLike, *, d2d: bool = False) -> int | None:
    """Re-derive an LP certificate: rebuild every exact candidate of the rows' users (no
    reduction) and check y >= 0 and that every candidate serves rows of total y at most 1.
    Returns the bound it proves, ceil(sum(y) - 1e-9), or None when the certificate fails."""
    r = np.asarray(rows, dtype=np.int64).reshape(-1)
    yy = np.asarray(y, dtype=np.float64).reshape(-1)
    if r.shape != yy.shape or not np.all(np.isfinite(yy)) or np.any(yy < 0):
        return None
    if r.size and (r.min() < 0 or r.max() >= instance.n):
        return None
    unit_of, n_units = units(instance, d2d)
    if np.unique(unit_of[r]).shape[0] != r.shape[0]:
        return None
    xy = np.asarray(instance.users)
    radii = np.asarray(instance.radii)
    members = r
    if d2d:
        partner = np.asarray(instance.partner)[r]
        members = np.unique(np.r_[r, partner[partner >= 0]])
    # every candidate of the disks of radius r + CHECK_TOL, covering within a further
    # COVER_TOL: at least verify's reach r + COVER_TOL, so no stop verify accepts is missed
    reach = radii[members] + CHECK_TOL
    points = exact_points(xy[members], reach)
    cover = coverage_of(xy[members], reach, points, tol=COVER_TOL)
    local = np.full(n_units, -1, dtype=np.int64)
    local[unit_of[r]] = np.arange(r.shape[0])
    # one row per listed unit: a candidate serves a unit once even when it covers both members
    merged = unit_matrix(cover, local[unit_of[members]], r.shape[0])
    load = merged.T.astype(np.float64) @ yy
    if load.size and float(load.max()) > 1.0 + 1e-12:
        return None
    return max(0, int(math.ceil(float(yy.sum()) - 1e-9)))
