"""The one tolerance policy of the toolkit (docs/tolerance.md).

Three numbers, and who uses them:

``COVER_TOL`` = 1e-6 m
    :func:`disk_cover.verify` serves user u from stop s when ||s - w_u|| <= r_u + COVER_TOL
    (absolute metres; coordinates are capped at 1e7 m by :mod:`disk_cover.limits`, where a
    float64 still resolves 2e-9 m). Every cover, path and trajectory is judged by this.
``CHECK_TOL`` = 2 COVER_TOL
    The reach slack of every lower-bound certificate and of its checker: the packing bound
    calls two users disjoint only when they are more than r_i + r_j + 2 CHECK_TOL apart,
    and the LP dual is checked against every candidate of the disks of radius r + CHECK_TOL.
    A bound proven for reach r + CHECK_TOL holds for verify's reach r + COVER_TOL (a cover
    within the smaller reach is one within the larger), so a certificate that a checker
    accepts cannot be contradicted by a cover that verify accepts, rounding included.
``LENGTH_RTOL`` = 1e-6 (relative)
    Float objectives against float bounds (path and trajectory lengths, from SOCPs solved
    to about 1e-8): a result is OPTIMAL when bound >= objective (1 - LENGTH_RTOL), and a
    bound above objective (1 + LENGTH_RTOL) is a contradiction, raised as InternalError,
    never clipped. Integer objectives (SP counts) against integer bounds compare exactly.
    Solvers may work tighter (HiGHS's gaps are 1e-9); none may declare OPTIMAL looser.
"""

from __future__ import annotations

__all__ = ["COVER_TOL", "CHECK_TOL", "LENGTH_RTOL", "length_slack"]

COVER_TOL = 1e-6
CHECK_TOL = 2.0 * COVER_TOL
LENGTH_RTOL = 1e-6


def length_slack(value: float) -> float:
    """The absolute slack LENGTH_RTOL gives a length (at least LENGTH_RTOL, for lengths near 0)."""
    return LENGTH_RTOL * max(1.0, abs(float(value)))
