"""The shortest trajectory through disks in a fixed order, with a dual lower bound.

Given the origin w_0 and a sequence of disks D_1..D_k (centre c_j, radius r_j), the
convex fixed-order problem (Coutinho, Nascimento, Pessoa & Subramanian, INFORMS Journal on
Computing 28(4), 2016) is the second-order cone program

    min   sum_{j=1..m} t_j
    s.t.  ||q_j - q_{j-1}|| <= t_j                 j = 1..m   (the legs)
          ||q_j - c_j||     <= r_j                 j = 1..k   (q_j in D_j)

with the point sequence q_0 = w_0, q_1..q_k and, when closed, q_{k+1} = w_0 (m = k or
k + 1 legs). Points of radius 0 (and the origin) are constants, not variables. It is built
as Clarabel's standard form ``A x + s = b, s in K`` (K a product of 3-dimensional second-
order cones) and solved by Clarabel directly (no modelling layer: the branch-and-bound
solves thousands of these).

Lower bound (weak duality). For unit-ball vectors u_1..u_m, ||v|| >= u . v, so every
trajectory through the disks in this order is at least

    g(u) = sum_i ( a_i . c_i - r_i ||a_i|| ),   a_i = u_i - u_{i+1}  (u_0 = u_{m+1} = 0),

the sum over all m + 1 points of the sequence (the origin with r = 0), since
min_{q in D(c, r)} a . q = a . c - r ||a||. The leg directions of the optimal trajectory
(or Clarabel's cone duals, where a leg has length 0) give g(u) = the optimum up to the
solver's tolerance; g(u) is what the branch-and-bound uses and what its checker re-evaluates.

This is the toolkit's one fixed-order SOCP builder: the branch-and-bound (:mod:`.bnb`, with
the bound, tolerances :data:`BOUND_TOL`) and the CETSP search's descent step
(:meth:`disk_cover.path.cetsp.steps.Steps.descend`, ``tol=None``: Clarabel's default
tolerances, ``bound=False``, and the input points kept when the answer is not shorter) both
call :func:`solve_fixed_order`. The two differ only in the tolerance. With 1e-10 the
search's lengths changed (kroD100rdmRad, ``bench.cetsp --time-limit 20``: 141.852 instead of
142.007, 6.3 s instead of 5.7 s, measured when the search had its own builder), so it keeps
Clarabel's defaults, which its table was measured with. ``tests/test_kernel.py`` fails when another module builds an SOCP
on Clarabel.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import clarabel
import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from disk_cover.geometry import project_disks

__all__ = [
    "BOUND_TOL", "FixedOrder", "solve_fixed_order", "fixed_order_points", "dual_value",
    "point_sequence",
]  # fmt: skip

BOUND_TOL = 1e-10
"""Clarabel's gap and feasibility tolerances for the bound (the default of ``tol``)."""


@functools.lru_cache(maxsize=256)
def _zeros(n: int) -> sparse.csc_matrix:
    """The objective's (zero) quadratic part P, n x n."""
    return sparse.csc_matrix((n, n))


@functools.lru_cache(maxsize=8)
def _settings(tol: float | None) -> clarabel.DefaultSettings:
    """Quiet settings; gap and feasibility tolerances ``tol`` (None: Clarabel's defaults)."""
    s = clarabel.DefaultSettings()
    s.verbose = False
    if tol is not None:
        s.tol_gap_abs = tol
        s.tol_gap_rel = tol
        s.tol_feas = tol
        s.max_iter = 200
    return s


@dataclass(frozen=True)
class FixedOrder:
    """The fixed-order optimum of one sequence.

    points: (k, 2) the visit points q_1..q_k, each inside its disk (projected after the solve).
    length: the trajectory's length through ``points`` (an upper bound of the optimum).
    lower: g(u) for ``duals``, a proven lower bound of every trajectory in this order
        (0, the trivial bound, when solved without the bound).
    duals: (m, 2) the unit-ball vectors u_1..u_m of the bound.
    solved: False when Clarabel returned no finite point (``points`` are then the centres).
    """

    points: NDArray[np.float64]
    length: float
    lower: float
    duals: NDArray[np.float64]
    solved: bool = True


def point_sequence(
    origin: NDArray[np.float64], centres: NDArray[np.float64], radii: NDArray[np.float64],
    closed: bool,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(centres, radii) of q_0..q_m: the origin (radius 0), the disks, the origin if closed."""
    o = origin.reshape(1, 2)
    c = np.vstack([o, centres, o] if closed else [o, centres])
    r = np.concatenate([[0.0], radii, [0.0]] if closed else [[0.0], radii])
    return c, r


def dual_value(c: NDArray[np.float64], r: NDArray[np.float64], u: NDArray[np.float64]) -> float:
    """g(u) over the point sequence (c, r) of m + 1 points and m leg vectors u (norms <= 1)."""
    z = np.zeros((1, 2))
    a = np.vstack([z, u]) - np.vstack([u, z])
    return float((a * c).sum() - (r * np.linalg.norm(a, axis=1)).sum())


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    n = np.linalg.norm(v, axis=1, keepdims=True)
    return np.where(n > 0, v / np.maximum(n, 1e-300), 0.0)


def _clip(u: NDArray[np.float64]) -> NDArray[np.float64]:
    n = np.linalg.norm(u, axis=1, keepdims=True)
    return u / np.maximum(n, 1.0)


def _build(
    c: NDArray[np.float64], var: NDArray[np.int64], owner: NDArray[np.int64],
    dc: NDArray[np.float64], dr: NDArray[np.float64],
) -> tuple[sparse.csc_matrix, NDArray[np.float64], NDArray[np.float64]]:
    """Clarabel's (A, b, q) for the point sequence q_0..q_m (``c``: the coordinates of the
    constant points), the variable points ``var`` (ascending) and the disks (``dc``, ``dr``)
    that hold them: disk i holds point ``owner[i]``.

    Rows 3j..3j+2 are leg j+1's cone s = (t_{j+1}, q_{j+1} - q_j); rows 3m + 3i.. disk i's
    cone s = (r_i, q_{owner[i]} - c_i). Columns: t_1..t_m, then (x, y) of each variable
    point. Clarabel's form is s = b - A x, so a variable q enters its rows with -1 (the
    leg into it, its disks) or +1 (the leg out of it), and the constants go to b."""
    m = c.shape[0] - 1
    nv, nd = var.size, owner.size
    col = np.full(m + 1, -1, dtype=np.int64)
    col[var] = m + 2 * np.arange(nv)
    cc = np.where((col < 0)[:, None], c, 0.0)
    b = np.zeros(3 * (m + nd))
    b.reshape(-1, 3)[:m, 1:] = cc[1:] - cc[:-1]
    b.reshape(-1, 3)[m:, 0] = dr
    b.reshape(-1, 3)[m:, 1:] = -dc
    legs = np.arange(1, m + 1)
    into = legs[col[legs] >= 0]  # leg j ends at a variable q_j
    out = legs[col[legs - 1] >= 0]  # leg j starts at a variable q_{j-1}
    d = np.arange(2)[:, None]  # the x and y rows / columns
    rows = [3 * (legs - 1), (3 * into - 2 + d).ravel(), (3 * out - 2 + d).ravel(),
            (3 * (m + np.arange(nd)) + 1 + d).ravel()]  # fmt: skip
    cols = [legs - 1, (col[into] + d).ravel(), (col[out - 1] + d).ravel(), (col[owner] + d).ravel()]
    vals = [-np.ones(m), -np.ones(2 * into.size), np.ones(2 * out.size), -np.ones(2 * nd)]
    r_all, c_all = np.concatenate(rows), np.concatenate(cols)
    order = np.lexsort((r_all, c_all))  # CSC: by column, rows ascending (no duplicates)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(c_all, minlength=m + 2 * nv))])
    a = sparse.csc_matrix(
        (np.concatenate(vals)[order], r_all[order].astype(np.int32), indptr.astype(np.int32)),
        shape=(b.size, m + 2 * nv),
    )
    q = np.zeros(m + 2 * nv)
    q[:m] = 1.0
    return a, b, q


def _solve(
    c: NDArray[np.float64], var: NDArray[np.int64], owner: NDArray[np.int64],
    dc: NDArray[np.float64], dr: NDArray[np.float64], tol: float | None,
) -> tuple[NDArray[np.float64] | None, NDArray[np.float64]]:
    """(points q_0..q_m with the variable ones from Clarabel, or None when it returned no
    finite answer; the cone duals z)."""
    m = c.shape[0] - 1
    a, b, qv = _build(c, var, owner, dc, dr)
    cones = [clarabel.SecondOrderConeT(3)] * (m + owner.size)
    sol = clarabel.DefaultSolver(_zeros(qv.size), qv, a, b, cones, _settings(tol)).solve()
    x = np.asarray(sol.x)
    if not (x.size == qv.size and np.isfinite(x).all()):
        return None, np.asarray(sol.z)
    q_all = c.copy()
    q_all[var] = x[m:].reshape(-1, 2)
    return q_all, np.asarray(sol.z)


def fixed_order_points(
    origin: NDArray[np.float64], n_points: int, owner: NDArray[np.int64],
    centres: NDArray[np.float64], radii: NDArray[np.float64], *, closed: bool,
    tol: float | None = None,
) -> NDArray[np.float64] | None:
    """The shortest trajectory origin -> q_1 -> ... -> q_n (-> origin when ``closed``) with
    q_{owner[i] + 1} in disk i (``centres[i]``, ``radii[i]``) for every i: a point may lie in
    several disks (their intersection) or in none. The SOCP of the module doc, with the disk
    rows per (point, disk). Returns q_1..q_n ((n, 2), as Clarabel gives them, to be checked
    by the caller: a point in several disks is not projected), or None when Clarabel
    returned no finite answer. ``tol``: as in :func:`solve_fixed_order`."""
    o = origin.reshape(1, 2)
    c = np.vstack([o, np.zeros((n_points, 2))] + ([o] if closed else []))
    if n_points == 0:
        return np.zeros((0, 2))
    var = np.arange(1, n_points + 1, dtype=np.int64)
    q_all, _ = _solve(c, var, owner.astype(np.int64) + 1, centres, radii, tol)
    return None if q_all is None else q_all[1 : 1 + n_points]


def solve_fixed_order(
    origin: NDArray[np.float64], centres: NDArray[np.float64], radii: NDArray[np.float64],
    *, closed: bool, tol: float | None = BOUND_TOL, bound: bool = True,
) -> FixedOrder:
    """The fixed-order SOCP for the disks (centres, radii) in this order (see module doc).

    ``tol``: Clarabel's gap and feasibility tolerances (None: its defaults). ``bound``:
    compute the dual bound g(u) (else ``lower`` is 0 and ``duals`` are 0)."""
    c, r = point_sequence(origin, centres, radii, closed)
    m = c.shape[0] - 1
    k = centres.shape[0]
    if m == 0 or not (r > 0).any():
        u = _unit(np.diff(c, axis=0))
        length = float(np.linalg.norm(np.diff(c, axis=0), axis=1).sum())
        return FixedOrder(c[1 : 1 + k].copy(), length, dual_value(c, r, u), u)
    var = np.flatnonzero(r > 0)
    q_all, z = _solve(c, var, var, c[var], r[var], tol)
    solved = q_all is not None
    if q_all is None:
        q_all = c.copy()
    q_all = project_disks(q_all, c, r)
    legs = np.diff(q_all, axis=0)
    length = float(np.linalg.norm(legs, axis=1).sum())
    if not bound:
        return FixedOrder(q_all[1 : 1 + k].copy(), length, 0.0, np.zeros_like(legs), solved)
    lower, u = _dual_bound(c, r, legs, length, z, m + var.size)
    return FixedOrder(q_all[1 : 1 + k].copy(), length, lower, u, solved)


def _dual_bound(
    c: NDArray[np.float64], r: NDArray[np.float64], legs: NDArray[np.float64], length: float,
    z: NDArray[np.float64], n_cones: int,
) -> tuple[float, NDArray[np.float64]]:
    """The best g(u) (at most ``length``) of the candidate duals: the leg directions, and
    Clarabel's cone duals ``z`` (either sign convention), alone or where a leg has length 0."""
    m = legs.shape[0]
    cands = [_unit(legs)]
    first = dual_value(c, r, cands[0])
    if first >= length - 1e-9 * max(1.0, length):
        return min(first, length), cands[0]
    if z.size == 3 * n_cones and np.isfinite(z).all():
        zv = z[: 3 * m].reshape(m, 3)[:, 1:]
        cands += [_clip(zv), _clip(-zv)]
        short = np.linalg.norm(legs, axis=1) <= 1e-9 * max(1.0, length)
        for zz in (zv, -zv):
            mix = _unit(legs)
            mix[short] = zz[short]
            cands.append(_clip(mix))
    vals = [dual_value(c, r, u) for u in cands]
    best = int(np.argmax(vals))
    return min(vals[best], length), cands[best]
