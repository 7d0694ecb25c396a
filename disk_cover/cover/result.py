"""What :func:`disk_cover.solve_milp` returns: :class:`CoverResult`, following the toolkit's
result protocol (:mod:`disk_cover.result`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InternalError
from disk_cover.result import check_result
from disk_cover.status import Status

__all__ = ["CoverResult"]


@dataclass(frozen=True)
class CoverResult:
    """What :func:`disk_cover.solve_milp` found.

    stops: (m, 2) the stop points w_U[m] (empty when INFEASIBLE).
    status: OPTIMAL (proven), TIME_LIMIT (best cover and best bound at expiry), INFEASIBLE
        (a grid leaves some user without any candidate that covers it).
    objective: the number of stops, None when INFEASIBLE.
    bound: a proven lower bound on the optimum of ``bound_scope``.
    bound_scope: ``"P1"`` (exact candidates: the bound holds for (P1) itself, in the mode
        solved) or ``"grid"`` (it bounds the grid problem only, not (P1)).
    gap: :func:`disk_cover.result.relative_gap` (objective, bound), the toolkit's one
        definition: (objective - bound) / objective, 0 when optimal.
    runtime: seconds, wall clock.
    d2d, candidates, backend: what was solved and how.
    n_candidates, n_candidates_reduced: candidate points of the final model before and after
        the reductions (summed over its components).
    n_rows, n_rows_reduced: its rows (users, or D2D units in d2d mode) before and after.
    n_users_modelled: users of the instance in the final model (row generation adds them).
    n_components: independent components of the final reduced model.
    n_iterations: row-generation rounds.
    n_user_components: components of the whole instance (users linked when one disk can
        cover both); 0 when not counted (per-user radii, too many linked pairs to list).
    n_upper_start: stops of the plane-search start cover of a large instance (0: none ran;
        see ``solve_milp``'s Notes).
    stats: the counts above as a read-only mapping (keys without the ``n_``).

    Checked on construction (:func:`disk_cover.result.check_result`, and the objective is the
    number of stops); a broken invariant is an :class:`InternalError`.
    """

    stops: NDArray[np.float64]
    status: Status
    objective: int | None
    bound: int | None
    bound_scope: Literal["P1", "grid"]
    gap: float | None
    runtime: float
    d2d: bool
    candidates: str
    backend: str
    n_candidates: int = 0
    n_candidates_reduced: int = 0
    n_rows: int = 0
    n_rows_reduced: int = 0
    n_users_modelled: int = 0
    n_components: int = 0
    n_iterations: int = 0
    n_user_components: int = 0
    n_upper_start: int = 0
    history: tuple[tuple[int, int, int], ...] = field(default=(), repr=False)
    """Per round: (rows modelled, bound, stops)."""

    def __post_init__(self) -> None:
        if self.status is Status.INFEASIBLE:
            return
        if self.objective != self.stops.shape[0]:
            raise InternalError(f"objective {self.objective} != {self.stops.shape[0]} stops")
        check_result("CoverResult", self.status, self.objective, self.bound)

    @property
    def optimal(self) -> bool:
        """Proven optimal for (P1) itself: OPTIMAL with exact candidates (a grid's OPTIMAL
        is optimal for the grid only)."""
        return self.status is Status.OPTIMAL and self.bound_scope == "P1"

    @property
    def status_text(self) -> str:
        """The status with what it proves: the status name for exact candidates,
        ``<NAME>_GRID`` (``OPTIMAL_GRID``, ``TIME_LIMIT_GRID``, ``INFEASIBLE_GRID``) when the
        result is about the grid problem only, the name to show in tables."""
        return self.status.name + ("" if self.bound_scope == "P1" else "_GRID")

    @property
    def stats(self) -> Mapping[str, int]:
        """The counts of the work: candidates, rows, users modelled, components, iterations,
        the start cover's stops."""
        return MappingProxyType(
            {
                "candidates": self.n_candidates,
                "candidates_reduced": self.n_candidates_reduced,
                "rows": self.n_rows,
                "rows_reduced": self.n_rows_reduced,
                "users_modelled": self.n_users_modelled,
                "components": self.n_components,
                "iterations": self.n_iterations,
                "user_components": self.n_user_components,
                "upper_start": self.n_upper_start,
            }
        )

    def __repr__(self) -> str:
        mode = "d2d" if self.d2d else "strict"
        return (
            f"CoverResult({self.status_text}, {mode}, objective={self.objective}, "
            f"bound={self.bound} ({self.bound_scope}), runtime={self.runtime:.2f}s, "
            f"candidates {self.n_candidates}->{self.n_candidates_reduced}, "
            f"rows {self.n_rows}->{self.n_rows_reduced})"
        )
