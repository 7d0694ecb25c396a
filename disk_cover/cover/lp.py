"""The set cover in HiGHS: the one model builder (MILP and LP relaxation), the LP primal and
LP diving.

The model, over a 0/1 coverage matrix A (rows x candidate columns) and column costs w
(1 by default: the number of stops):

    minimise    sum_c w_c x_c
    subject to  sum_c A[u, c] x_c >= 1       for every row u
                at_least <= sum_c x_c <= at_most
                                             (only when at_least > 1 or at_most is given)
                0 <= x_c <= upper,  x_c integer when ``integer``

:func:`set_cover_highs` builds it for :mod:`disk_cover.cover.backends` (the MILP), for
:func:`disk_cover.cover.bounds.cover_lp` (the LP whose dual is a bound) and for the
path-aware covers of :mod:`disk_cover.energy.front` (w the candidates' distances to a
reference path, exactly k stops: at_least = at_most = k). No other module builds a
set-cover model for HiGHS.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from disk_cover.highs import new_highs, read
from disk_cover.status import Status

__all__ = ["dive", "lp_primal", "set_cover_highs"]


def set_cover_highs(
    cover: sp.csc_matrix,
    *,
    upper: float,
    integer: bool = False,
    at_least: int = 0,
    at_most: int | None = None,
    cost: ArrayLike | None = None,
    time_limit: float | None = None,
    threads: int | None = None,
    **options: Any,
) -> Any:
    """A quiet ``highspy.Highs`` holding the model of the module docstring, ready to run
    (``options`` are further HiGHS options). ``cost``: (c,) column costs (default 1)."""
    import highspy

    m, c = cover.shape
    a = cover.tocsc()
    rhs = np.ones(m)
    rhs_up = np.full(m, np.inf)
    if at_least > 1 or at_most is not None:
        a = sp.vstack([a, sp.csc_matrix(np.ones((1, c), dtype=bool))]).tocsc()
        rhs = np.r_[rhs, float(at_least)]
        rhs_up = np.r_[rhs_up, np.inf if at_most is None else float(at_most)]
        m += 1
    a.sort_indices()
    h = new_highs(time_limit=time_limit, threads=threads, **options)
    model = highspy.HighsLp()
    model.num_col_ = c
    model.num_row_ = m
    model.col_cost_ = np.ones(c) if cost is None else np.asarray(cost, dtype=np.float64)
    model.col_lower_ = np.zeros(c)
    model.col_upper_ = np.full(c, upper)
    model.row_lower_ = rhs
    model.row_upper_ = np.where(np.isinf(rhs_up), highspy.kHighsInf, rhs_up)
    model.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    model.a_matrix_.start_ = a.indptr.astype(np.int32)
    model.a_matrix_.index_ = a.indices.astype(np.int32)
    model.a_matrix_.value_ = np.ones(a.nnz)
    if integer:
        model.integrality_ = [highspy.HighsVarType.kInteger] * c
    h.passModel(model)
    return h


def lp_primal(cover: sp.csc_matrix, time_limit: float | None = None) -> NDArray[np.float64] | None:
    """The LP relaxation's primal x of min{1x : cover x >= 1, 0 <= x <= 1} (highspy);
    None when the time limit ends it first."""
    h = set_cover_highs(cover, upper=1.0, time_limit=time_limit)
    h.run()
    answer = read(h, integer=False)
    return answer.x if answer.status is Status.OPTIMAL else None


def dive(cover: sp.csc_matrix, deadline: float | None = None) -> NDArray[np.int64] | None:
    """LP diving: solve the LP over the unserved rows, take the column with the largest x
    (and every column at 1), repeat. One LP per chosen stop (tens). None if the deadline
    (a ``time.perf_counter`` value) passes first."""
    m, _ = cover.shape
    csr = cover.tocsr()
    rows = np.arange(m)
    chosen: list[int] = []
    while rows.size:
        left = None if deadline is None else deadline - time.perf_counter()
        if left is not None and left <= 0:
            return None
        x = lp_primal(csr[rows].tocsc(), left)
        if x is None:
            return None
        take = np.flatnonzero(x >= 1.0 - 1e-9)
        if take.size == 0:
            take = np.array([int(np.argmax(x))])
        chosen.extend(int(j) for j in take)
        served = np.asarray(cover[:, take].sum(axis=1)).reshape(-1) > 0
        rows = rows[~served[rows]]
    return np.unique(np.array(chosen, dtype=np.int64))
