"""Each route's stops moved within their cells: the shortest closed route in its order.

For a route o, q_1..q_k, o whose stop q_i stands for group g_i (its anchors R_i must stay
covered by it, :mod:`disk_cover.fleet.stops`), the second-order cone program

    minimise    ||p_1 - o|| + sum_i ||p_{i+1} - p_i|| + ||o - p_k||
    subject to  ||p_i - w_u|| <= r_u          for every anchor u in R_i, i = 1..k

(the toolkit's one fixed-order builder, :func:`disk_cover.path.fixed_order.fixed_order_points`
on Clarabel) gives the shortest route through the same groups in the same
order. Every user stays served (each anchor keeps a stop within its radius), the stop count
is unchanged, so the route's energy and duration fall with its length and it still flies on
one charge. A solver's point a rounding error outside a disk is pulled back along the
segment from the old stop (which is inside every disk) to the last point inside all; a
route is replaced only when it got shorter. Routes are independent (their anchors are
disjoint), so each is its own small program.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from disk_cover.fleet.stops import Candidates
from disk_cover.geometry import step_inside
from disk_cover.instance.model import Instance

__all__ = ["refine_route", "MAX_ANCHORS"]

MAX_ANCHORS = 5000
"""Routes whose stops have more anchors than this in all are left as they are."""


def _length(o: NDArray[np.float64], pts: NDArray[np.float64]) -> float:
    walk = np.vstack([o, pts, o])
    return float(np.linalg.norm(np.diff(walk, axis=0), axis=1).sum())


def refine_route(instance: Instance, cand: Candidates, route: list[int]) -> NDArray[np.float64]:
    """The route's stops (in its order) after the program of the module docstring."""
    from disk_cover.path.fixed_order import fixed_order_points

    o = np.asarray(instance.origin, dtype=np.float64)
    old = cand.points[np.asarray(route, dtype=np.int64)]
    anchors = [cand.anchors[int(cand.group[i])] for i in route]
    if sum(a.size for a in anchors) > MAX_ANCHORS:
        return old
    scale = max(1.0, float(np.abs(instance.users).max()))
    users = np.concatenate(anchors).astype(np.int64)
    owner = np.concatenate([np.full(a.size, i, dtype=np.int64) for i, a in enumerate(anchors)])
    q = fixed_order_points(o / scale, len(route), owner, instance.users[users] / scale,
                           instance.radii[users] / scale, closed=True)
    if q is None or not np.isfinite(q).all():
        return old
    new = np.asarray(q, dtype=np.float64) * scale
    new = np.array([step_inside(old[i], new[i], instance.users[a], instance.radii[a])
                    for i, a in enumerate(anchors)])
    return new if _length(o, new) < _length(o, old) else old
