"""Hover stops along a fly-by route: where the route meets each user's disk, merged.

The route is a polyline; parametrise it by arc length s. User n's disk meets leg j in an
interval of s (:func:`disk_cover.geometry.leg_intervals`, the geometry kernel). A group (a
user; in d2d a pair) is served by a stop placed anywhere in one of its intervals. Stops: the classic greedy for stabbing intervals, by increasing right
end: an interval whose group is still unserved gets a stop at its right end, which serves
every group with an interval containing that point. (Fewest stops when every group has one
interval; a valid, short set otherwise.) Flying origin -> stops (-> origin) in the order
of s is never longer than the route (the triangle inequality), and every stop serves its
groups while the UAV hovers there.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from disk_cover.geometry import leg_intervals, point_at
from disk_cover.path.targets import Targets

__all__ = ["hover_stops"]

_INSET = 5e-7
"""Metres added to each radius when cutting intervals: half the checkers' 1e-6 tolerance,
so that a route passing at a rounding error outside a point target still gets a stop."""


def hover_stops(t: Targets, verts: NDArray[np.float64]) -> NDArray[np.float64]:
    """Stops along the polyline ``verts`` (origin first) serving every group it meets.

    The origin is not a stop: a polyline of the origin alone is read as a leg of length 0
    there, so the groups it serves get a stop at the origin."""
    if verts.shape[0] == 1:
        verts = np.vstack([verts, verts])
    lo, hi, disk = leg_intervals(t.centres, t.radii + _INSET, verts)
    grp = t.group[disk]
    order = np.argsort(hi, kind="stable")
    lo, hi, grp = lo[order], hi[order], grp[order]
    served = np.zeros(t.n_groups, dtype=bool)
    where: list[float] = []
    for k in range(hi.size):
        if served[grp[k]]:
            continue
        s = float(hi[k])
        where.append(s)
        served[grp[(lo <= s) & (hi >= s)]] = True
    return point_at(verts, np.asarray(where, dtype=np.float64)).reshape(-1, 2)
