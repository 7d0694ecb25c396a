"""A warm start for the CETSP search: its descent from a given route, and spurs.

:mod:`disk_cover.path.cetsp.search` always starts from the LKH tour of the essential disk
centres; the coreset growth (:mod:`disk_cover.path.coreset`) needs to go on from the route
it has when new targets join. ``Descent`` takes the search's own steps
(:class:`disk_cover.path.cetsp.steps.Steps`):

insert   every group the route misses, at its cheapest leg (the point of the leg nearest
         the disk centre, projected into the disk; estimate 2 max(0, d - r));
settle   insert, then the search's settle: the fixed-order SOCP (:mod:`.fixed_order`), drop
         the visits another leg serves (:func:`.cetsp.essential.redundant_visits`), the SOCP
         again, and insert / SOCP until every group is served;
climb    LKH reorderings of the visit points (:func:`.cetsp.order.lkh_order`), each settled,
         while they shorten the route by more than 1e-7 relative.

``spurs`` serves every group the route misses without moving it: on the leg a -> b nearest
the group's cheapest disk, from the leg's point p nearest the centre out to the disk's point
q nearest p and back, a -> p -> q -> p -> b. The old leg is kept as the pieces a -> p and
p -> b, so all that the route served stays served; 2 max(0, d - r) metres per spur.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from disk_cover.geometry import closest_points, polyline, project_disks, route_length
from disk_cover.path.cetsp.essential import served_legs, unserved_on
from disk_cover.path.cetsp.steps import Steps
from disk_cover.path.targets import Targets

__all__ = ["Descent", "spurs"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

class Descent(Steps):
    """The CETSP search's descent on fixed targets from a given route: the search's own
    steps (:class:`.cetsp.steps.Steps`; ``counts`` is updated in place: socp_solves,
    dropped, repaired, lkh_calls)."""

    def __init__(self, t: Targets, closed: bool, seed: int, counts: dict[str, int]) -> None:
        super().__init__(t, closed, counts)
        self.seed = seed

    def insert(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray, bool]:
        """Every unserved group inserted at its cheapest leg (True when there was none)."""
        return self.repair(seq, pts)

    def settle(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray] | None:
        """Insert what is unserved, then the search's settle (None when it does not converge)."""
        seq, pts, _ = self.insert(seq, pts)
        return super().settle(seq, pts)

    def climb(self, seq: IntArray, pts: FloatArray, deadline: float) -> tuple[IntArray, FloatArray]:
        """LKH reorderings of the points, each settled, while they shorten the route."""
        length = route_length(self.t.origin, pts, self.closed)
        while time.monotonic() < deadline:
            perm = self.order(pts, self.seed)
            got = self.settle(seq[perm], pts[perm])
            if got is None:
                break
            l2 = route_length(self.t.origin, got[1], self.closed)
            if l2 >= length * (1 - 1e-7):
                break
            (seq, pts), length = got, l2
        return seq, pts


def spurs(t: Targets, seq: IntArray, pts: FloatArray, closed: bool) -> tuple[IntArray, FloatArray]:
    """Every group of ``t`` the route misses served by a spur a -> p -> q -> p -> b."""
    verts = polyline(t.origin, pts, closed)
    disks, legs = unserved_on(t, verts, served_legs(t, verts))
    if disks.size == 0:
        return seq, pts
    a, b, c = verts[legs], verts[legs + 1], t.centres[disks]
    p, frac = closest_points(c, a, b)
    q = project_disks(p, c, t.radii[disks])
    s = disks.size
    major = np.concatenate([np.arange(seq.size) + 1.0, np.repeat(legs + 0.5, 3)])
    minor = np.concatenate([np.zeros(seq.size), np.repeat(frac, 3)])
    within = np.concatenate([np.zeros(seq.size), np.tile([0.0, 1.0, 2.0], s)])
    order = np.lexsort((within, minor, major))
    spur_pts = np.stack([p, q, p], axis=1).reshape(-1, 2)
    spur_seq = np.stack([np.full(s, -1), disks, np.full(s, -1)], axis=1).reshape(-1)
    return np.r_[seq, spur_seq][order].astype(np.int64), np.vstack([pts, spur_pts])[order]
