"""The one result protocol of the toolkit.

Every solver, path planner, refinement and heuristic returns a frozen dataclass that has

``status``     a :class:`~disk_cover.status.Status` (OPTIMAL only when proven);
``objective``  the value of what it returns (SP count, path length, ...), None when it has
               nothing to return;
``bound``      a proven lower bound on the optimum of the problem it solved, None when it
               proves nothing (heuristics);
``gap``        :func:`relative_gap` of the two, the one definition used everywhere;
``runtime``    wall-clock seconds;
``stats``      a mapping of counts that explain the work (candidates, rows, rounds, moves).

All problems here are minimisations. A ratio against a bound that is defined otherwise (for
example bench's ``sp_ratio`` = objective / bound) has its own name, never "gap".
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

from disk_cover.errors import InternalError
from disk_cover.status import Status
from disk_cover.tolerance import LENGTH_RTOL

__all__ = ["Result", "NoBound", "LengthResult", "relative_gap", "check_result", "readonly", "frozen_mapping"]

#: Relative slack when comparing a float bound with a float objective (the one policy,
#: :data:`disk_cover.tolerance.LENGTH_RTOL`; integer objectives and bounds compare exactly).
BOUND_RTOL = LENGTH_RTOL


def relative_gap(objective: float | None, bound: float | None) -> float | None:
    """The gap of a minimisation: (objective - bound) / objective.

    0.0 when the two are equal (also when both are 0), None when either is missing. It lies
    in [0, 1] for a valid bound (0 <= bound <= objective), as in HiGHS and OR-Tools math_opt.

    >>> relative_gap(12, 11)
    0.08333333333333333
    >>> relative_gap(5, 5), relative_gap(5, None)
    (0.0, None)
    """
    if objective is None or bound is None:
        return None
    if objective == bound:
        return 0.0
    if objective == 0:
        return math.inf
    return (float(objective) - float(bound)) / abs(float(objective))


def check_result(
    name: str, status: Status, objective: float | None, bound: float | None
) -> None:
    """The invariants every result holds, raised as :class:`InternalError` when broken:
    a bound never above the objective, OPTIMAL only when the bound meets the objective
    (exactly for integers, within :data:`~disk_cover.tolerance.LENGTH_RTOL` for floats)."""
    if objective is None or bound is None:
        if status is Status.OPTIMAL and bound is None:
            raise InternalError(f"{name}: OPTIMAL without a proven bound")
        return
    integral = all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in (objective, bound))
    slack = 0.0 if integral else BOUND_RTOL * max(1.0, abs(float(objective)))
    if float(bound) > float(objective) + slack:
        raise InternalError(f"{name}: bound {bound} above objective {objective}")
    if status is Status.OPTIMAL and float(bound) < float(objective) - slack:
        raise InternalError(f"{name}: OPTIMAL with bound {bound} below objective {objective}")


@runtime_checkable
class Result(Protocol):
    """What every result has (a structural type: the concrete results are dataclasses)."""

    @property
    def status(self) -> Status: ...

    @property
    def objective(self) -> float | None: ...

    @property
    def bound(self) -> float | None: ...

    @property
    def gap(self) -> float | None: ...

    @property
    def runtime(self) -> float: ...

    @property
    def stats(self) -> Mapping[str, Any]: ...


class NoBound:
    """Mixin of the results that prove nothing (heuristics, refinements): no bound, no gap."""

    @property
    def bound(self) -> None:
        """Proves no bound."""
        return None

    @property
    def gap(self) -> None:
        """No bound, so no gap."""
        return None


class LengthResult:
    """Mixin of the frozen results whose objective is a ``length`` (paths and tours): checked
    by :func:`check_result` when made, ``stats`` frozen, ``gap`` by :func:`relative_gap`."""

    length: float
    bound: float | None
    status: Status
    stats: Mapping[str, Any]

    def __post_init__(self) -> None:
        check_result(type(self).__name__, self.status, self.length, self.bound)
        object.__setattr__(self, "stats", frozen_mapping(self.stats))

    @property
    def objective(self) -> float:
        return self.length

    @property
    def gap(self) -> float | None:
        return relative_gap(self.length, self.bound)


def readonly(arr: ArrayLike, dtype: DTypeLike = np.float64) -> NDArray[Any]:
    """A read-only copy of ``arr`` as ``dtype``, for the arrays a frozen result holds."""
    out = np.array(arr, dtype=dtype)
    out.setflags(write=False)
    return out


def frozen_mapping(m: Mapping[str, Any]) -> Mapping[str, Any]:
    """A read-only copy of ``m``, for a frozen result's ``stats`` (or ``params``)."""
    return MappingProxyType(dict(m))
