"""An independent coverage check: from coordinates, a KD-tree and nothing else.

Every solver and heuristic in the toolkit puts its answer through :func:`verify`; it
shares no code with them.

User n is *covered* by the stops when some stop lies within its radius r_n:
    min_m ||w_U[m] - w_n|| <= r_n (+ tol)
which, since only the nearest stop can be the minimum, is decided by one nearest-neighbour
query per user. In d2d mode a user that is not covered but whose D2D partner is covered is
*served through its partner* (the paper's strategy 1, Fig. 2).

On an instance with no-fly zones (``Instance.no_fly``) a stop inside a zone serves nobody
(the UAV may not hover there) and is listed in ``Coverage.in_zone``; the test is
:func:`disk_cover.verify_zones.points_in_zones` (numpy, no shared code either). The legs
between stops are checked apart, by :func:`disk_cover.verify_zones.check_legs`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance
from disk_cover.tolerance import COVER_TOL

__all__ = ["Coverage", "verify", "as_stops", "DEFAULT_TOL"]

DEFAULT_TOL = COVER_TOL
"""Metres of slack on every radius (:data:`disk_cover.tolerance.COVER_TOL`, the one policy):
stops computed in floating point (circle intersections, cone programs) may sit a rounding
error outside the disk they belong to."""


@dataclass(frozen=True)
class Coverage:
    """Which users a set of stops serves.

    covered: (n,) bool, covered directly by some stop.
    via_partner: (n,) bool, not covered but served through a covered D2D partner (d2d only).
    unserved: (k,) int, indices of users served neither way.
    nearest: (n,) int, index of each user's nearest stop (-1 when there are no stops).
    distance: (n,) float, distance to it (inf when there are no stops).
    d2d: the mode checked.
    in_zone: (j,) int, indices of stops inside a no-fly zone (they serve nobody); empty
        without zones.
    """

    covered: NDArray[np.bool_]
    via_partner: NDArray[np.bool_]
    unserved: NDArray[np.int64]
    nearest: NDArray[np.int64]
    distance: NDArray[np.float64]
    d2d: bool
    in_zone: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def served(self) -> NDArray[np.bool_]:
        return self.covered | self.via_partner

    @property
    def all_served(self) -> bool:
        """True when every user is served in the mode checked (and no stop lies inside a
        no-fly zone)."""
        return self.unserved.size == 0 and self.in_zone.size == 0

    @property
    def n_covered(self) -> int:
        return int(self.covered.sum())

    @property
    def n_via_partner(self) -> int:
        return int(self.via_partner.sum())

    @property
    def n_unserved(self) -> int:
        return int(self.unserved.size)

    def __repr__(self) -> str:
        mode = "d2d" if self.d2d else "strict"
        return (
            f"Coverage({mode}: covered={self.n_covered}, via_partner={self.n_via_partner}, "
            f"unserved={self.n_unserved}, all_served={self.all_served})"
        )


def as_stops(stops: ArrayLike, name: str = "stops") -> NDArray[np.float64]:
    """Stops as an (m, 2) float array; ParameterError on a bad shape or a non-finite value."""
    arr = np.asarray(stops, dtype=np.float64)
    if arr.size == 0:
        return np.zeros((0, 2))
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ParameterError(name, stops, "must be an (m, 2) array of stop points")
    if not np.isfinite(arr).all():
        i = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise ParameterError(f"{name}[{i}]", arr[i].tolist(), "must be finite")
    return arr


def verify(
    instance: Instance, stops: ArrayLike, *, d2d: bool = False, tol: float = DEFAULT_TOL
) -> Coverage:
    """Check which users ``stops`` serve.

    Parameters
    ----------
    instance: the instance.
    stops: (m, 2) stop points w_U[m].
    d2d: also count a user as served when its D2D partner is covered.
    tol: slack in metres on each user's radius (default 1e-6 m).

    Notes
    -----
    O((n + m) log m) with a KD-tree over the stops; about 0.1 s at 10^5 users.
    """
    if not (isinstance(tol, (int, float)) and np.isfinite(tol) and tol >= 0):
        raise ParameterError("tol", tol, "must be a finite number >= 0")
    pts = as_stops(stops)
    n = instance.n
    in_zone = np.zeros(0, dtype=np.int64)
    if instance.no_fly and pts.shape[0]:
        from disk_cover.verify_zones import points_in_zones

        in_zone = np.flatnonzero(points_in_zones(instance, pts) >= 0).astype(np.int64)
        pts = np.delete(pts, in_zone, axis=0)  # they serve nobody
    if pts.shape[0] == 0:
        nearest = np.full(n, -1, dtype=np.int64)
        distance = np.full(n, np.inf)
        covered = np.zeros(n, dtype=bool)
    else:
        distance, idx = cKDTree(pts).query(instance.users, k=1)
        nearest = np.asarray(idx, dtype=np.int64)
        if in_zone.size:  # back to the caller's stop indices
            nearest = np.delete(np.arange(pts.shape[0] + in_zone.size), in_zone)[nearest]
        distance = np.asarray(distance, dtype=np.float64)
        covered = distance <= instance.radii + tol
    via = np.zeros(n, dtype=bool)
    if d2d and instance.pairs.shape[0]:
        partner = instance.partner
        has = partner >= 0
        via[has] = ~covered[has] & covered[partner[has]]
    unserved = np.nonzero(~(covered | via))[0].astype(np.int64)
    for arr in (covered, via, unserved, nearest, distance, in_zone):
        arr.setflags(write=False)
    return Coverage(covered, via, unserved, nearest, distance, bool(d2d), in_zone)
