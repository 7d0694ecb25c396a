"""The steps of the CETSP search on fixed targets: :class:`Steps`.

Shared by the search (:mod:`.search`) and the warm start of the coreset growth
(:mod:`disk_cover.path.warm`), so that both take exactly the same steps:

order    LKH-3 tour (or open path) through the visit points (:func:`.order.lkh_order`);
descend  the fixed-order problem solved as an SOCP (:func:`disk_cover.path.fixed_order.solve_fixed_order`,
         Clarabel's default tolerances, no bound); the answer is taken when it is not longer
         than the points it started from (the route never lengthens);
drop     the visits whose group another leg already serves (:func:`.essential.redundant_visits`;
         legs next to a dropped visit stop counting, so what remains stays served);
repair   every group the route misses inserted at its cheapest leg: the point of the leg
         nearest the disk centre, projected into the disk;
settle   descend, drop, descend, then repair / descend until every group is served.

``counts`` (updated in place) holds lkh_calls, socp_solves, dropped and repaired.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from disk_cover.geometry import closest_points, polyline, project_disks, route_length
from disk_cover.path.cetsp.essential import redundant_visits, served_legs, unserved_on
from disk_cover.path.cetsp.order import lkh_order
from disk_cover.path.fixed_order import solve_fixed_order
from disk_cover.path.targets import Targets

__all__ = ["MAX_REPAIRS", "Steps"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

MAX_REPAIRS = 20
"""Repair / descend rounds of a settle before it gives up."""
LKH_TRIALS = 20
LKH_PERIOD = 20
"""LKH's MAX_TRIALS and INITIAL_PERIOD in the order step of the time-filled search
(:attr:`Steps.quick`; otherwise 100 and LKH's default max(n / 2, 100)): on the 47 LKH calls
of 8 kicks on bubbles9 the tours' mean length -0.003 % in 0.3 of the time, so a filled
search makes more kicks. The kick-counted default keeps the former settings: with these,
``bench.trajectory_data --kicks 40`` (hover) came out longer on 6 of 28 rows (up to +1.76 %)
and shorter on 2."""


class Steps:
    """The search's steps on the targets ``t`` (open or ``closed`` route)."""

    def __init__(self, t: Targets, closed: bool, counts: dict[str, int]) -> None:
        self.t, self.closed, self.counts = t, closed, counts
        self.tree = cKDTree(t.centres)
        self.quick = False
        """Order with ``LKH_TRIALS`` / ``LKH_PERIOD`` (set by the time-filled search)."""

    def _count(self, key: str, k: int = 1) -> None:
        self.counts[key] = self.counts.get(key, 0) + k

    def order(self, pts: FloatArray, seed: int) -> IntArray:
        self._count("lkh_calls")
        trials = min(LKH_TRIALS if self.quick else 100, max(pts.shape[0], 1))
        period = LKH_PERIOD if self.quick else None
        return lkh_order(
            self.t.origin, pts, closed=self.closed, seed=seed, trials=trials, period=period
        )

    def descend(self, seq: IntArray, pts: FloatArray) -> FloatArray:
        self._count("socp_solves")
        if seq.size == 0:
            return pts
        fo = solve_fixed_order(self.t.origin, self.t.centres[seq], self.t.radii[seq],
                               closed=self.closed, tol=None, bound=False)  # fmt: skip
        before = route_length(self.t.origin, pts, self.closed)
        return fo.points if fo.solved and fo.length <= before else pts

    def drop(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray]:
        verts = polyline(self.t.origin, pts, self.closed)
        served = served_legs(self.t, verts, self.tree)
        mask = redundant_visits(self.t, seq, verts, served)
        self._count("dropped", int(mask.sum()))
        return seq[~mask], pts[~mask]

    def repair(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray, bool]:
        """Every unserved group inserted at its cheapest leg (True when there was none)."""
        verts = polyline(self.t.origin, pts, self.closed)
        disks, legs = unserved_on(self.t, verts, served_legs(self.t, verts, self.tree))
        if disks.size == 0:
            return seq, pts, True
        self._count("repaired", int(disks.size))
        a, b, c = verts[legs], verts[legs + 1], self.t.centres[disks]
        q, t = closest_points(c, a, b)
        frac = np.clip(t, 1e-3, 1 - 1e-3)
        order = np.argsort(np.concatenate([np.arange(seq.size) + 1.0, legs + frac]), kind="stable")
        new = project_disks(q, c, self.t.radii[disks])
        return np.concatenate([seq, disks])[order], np.vstack([pts, new])[order], False

    def settle(self, seq: IntArray, pts: FloatArray) -> tuple[IntArray, FloatArray] | None:
        """descend, drop, descend, repair / descend until every group is served (None when
        that does not converge in ``MAX_REPAIRS`` rounds)."""
        pts = self.descend(seq, pts)
        m = seq.size
        seq, pts = self.drop(seq, pts)
        if seq.size < m:  # else the same SOCP again: the same answer (the solver is not warm-started)
            pts = self.descend(seq, pts)
        for _ in range(MAX_REPAIRS):
            seq, pts, ok = self.repair(seq, pts)
            if ok:
                return seq, pts
            pts = self.descend(seq, pts)
        return None
