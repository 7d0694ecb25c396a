"""The one status enum that every solver, path planner and heuristic reports."""

from __future__ import annotations

import enum

__all__ = ["Status"]


class Status(enum.Enum):
    """How a method ended.

    OPTIMAL      the answer is proven optimal (its bound equals its objective).
    FEASIBLE     a valid answer without a proof of optimality (heuristics, or a solver
                 that stopped at a gap limit).
    TIME_LIMIT   the time limit expired; the result holds the best answer found (if any)
                 and the best proven bound. Never optimal, even when the gap happens to
                 be zero at expiry, unless the solver itself proved it.
    INFEASIBLE   the problem has no answer (for example a user no stop point can serve).
    INCOMPLETE   a heuristic's answer does not serve every user; it says so rather than
                 report coverage it does not have.
    FAILED       the method raised an error and returned nothing (bench rows only: the
                 error is in the row's note).
    """

    OPTIMAL = "OPTIMAL"
    FEASIBLE = "FEASIBLE"
    TIME_LIMIT = "TIME_LIMIT"
    INFEASIBLE = "INFEASIBLE"
    INCOMPLETE = "INCOMPLETE"
    FAILED = "FAILED"

    def __str__(self) -> str:
        return self.name
