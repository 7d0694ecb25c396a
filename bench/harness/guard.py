"""bench.compare's guard: the rows that must not pass, each named in one line.

A row fails when its method raised (FAILED), when verify finds a user its SPs do not serve
(INFEASIBLE, or INCOMPLETE when the method said so itself: honest, but still no plan), when
it reports fewer SPs than the proven lower bound of its instance and mode or a path shorter
than the proven lower bound on the trajectory length (a bound, a cover or a path is wrong:
a bug), or when a method's claimed SP bound exceeds the SP count of a verified plan of the
same instance and mode (the claim is refuted). Any offence makes bench.compare exit 1; the
rows are written all the same.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

from bench.harness.evaluate import Row
from disk_cover.status import Status

__all__ = ["guard", "offences", "row_passes", "PATH_RTOL"]


PATH_RTOL = 1e-6
"""Relative slack of the path-length comparison (the bound and the length are floats)."""


def _below_path_bound(row: Row) -> bool:
    lb = row.path_lower_bound
    length = row.path_length
    return row.verified and lb is not None and length is not None and length < lb * (1 - PATH_RTOL)


def _offences(row: Row, fewest: int | None) -> list[str]:
    head = f"{row.instance} {row.method} {row.mode}"
    if row.status is Status.FAILED:
        return [f"{head}: FAILED: {row.note}"]
    bad = []
    if not row.verified:
        said = " (the method says INCOMPLETE)" if row.status is Status.INCOMPLETE else ""
        bad.append(f"{head}: INFEASIBLE: {row.unserved} of {row.users} users unserved by its "
                   f"{row.stops} SPs{said}")
    if row.verified and row.lower_bound is not None and row.stops < row.lower_bound:
        bad.append(f"{head}: {row.stops} SPs, below the proven lower bound {row.lower_bound}")
    if _below_path_bound(row):
        bad.append(f"{head}: path {row.path_length:.3f} m, below the proven trajectory bound "
                   f"{row.path_lower_bound:.3f} m")
    if row.claimed_bound is not None and fewest is not None and row.claimed_bound > fewest:
        bad.append(f"{head}: claims at least {row.claimed_bound:g} SPs, but a verified plan "
                   f"has {fewest}")
    return bad


def _fewest(rows: Sequence[Row]) -> dict[tuple[str, str], int]:
    out: dict[tuple[str, str], int] = defaultdict(lambda: 1 << 62)
    for r in rows:
        if r.verified:
            out[(r.instance, r.mode)] = min(out[(r.instance, r.mode)], r.stops)
    return dict(out)


def row_passes(row: Row, fewest: int | None = None) -> bool:
    return not _offences(row, fewest)


def offences(rows: Sequence[Row]) -> list[tuple[Row, str]]:
    """(row, line) per offence (see the module's docstring)."""
    fewest = _fewest(rows)
    return [(r, line) for r in rows for line in _offences(r, fewest.get((r.instance, r.mode)))]


def guard(rows: Sequence[Row]) -> list[str]:
    """One line per offence (see the module's docstring)."""
    return [line for _, line in offences(rows)]
