"""The SPs that step 4 of K-means has placed so far, asked which users they cover.

:meth:`PlacedStops.covers` answers ``verify``'s test ``|user - SP| <= R_user + tol`` for many
users at once, with the same floating-point operations as ``verify``'s rule as step 4 always
applied it (``np.linalg.norm(user - SP)`` against ``R_user + tol``), so the same answers: a
KD-tree over all SPs but the latest few gives each user's nearest SP; a tree distance more
than a relative 1e-12 away from the limit decides (the tree's own rounding is ~1e-16), one in
that band is settled by the exact formula over the tree's SPs within reach; the latest SPs
(at most ``rebuild`` of them, not yet in the tree) are measured by the exact formula directly.
The tree is rebuilt over every SP once ``rebuild`` SPs wait outside it: O(m log m) over the
whole step, and O(w log m) per question about w users.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

__all__ = ["PlacedStops"]

_BAND = 1e-12
"""Relative margin around a limit inside which a tree distance is checked by the exact formula."""


class PlacedStops:
    """The SPs placed so far (at most ``capacity``), in the order they were placed."""

    def __init__(self, capacity: int, *, rebuild: int = 256) -> None:
        self._points = np.empty((max(capacity, 1), 2))
        self._count = 0
        self._built = 0  # the first _built SPs are in the tree
        self._tree: cKDTree | None = None
        self._rebuild = rebuild

    def __len__(self) -> int:
        return self._count

    def add(self, points: NDArray[np.float64]) -> None:
        """Append the SPs ``points`` ((b, 2))."""
        b = points.shape[0]
        self._points[self._count : self._count + b] = points
        self._count += b
        if self._count - self._built >= self._rebuild:
            # sliding-midpoint, uncompacted: about half the build time, and no slower to ask
            pts = self._points[: self._count]
            self._tree = cKDTree(pts, balanced_tree=False, compact_nodes=False)
            self._built = self._count

    def covers(self, xy: NDArray[np.float64], limit: NDArray[np.float64]) -> NDArray[np.bool_]:
        """(w,) whether some placed SP is within ``limit`` of each of the users ``xy``
        ((w, 2), ``limit`` (w,)), by ``np.linalg.norm(xy - SP) <= limit``."""
        out = np.zeros(xy.shape[0], dtype=bool)
        if xy.shape[0] == 0:
            return out
        if self._tree is not None:
            d, _ = self._tree.query(xy, k=1, distance_upper_bound=float(limit.max()) * 1.01)
            out = d <= limit * (1.0 - _BAND)
            for i in np.flatnonzero(~out & (d <= limit * (1.0 + _BAND))):
                near = self._tree.query_ball_point(xy[i], float(limit[i]) * (1.0 + 1e-9))
                pts = self._points[np.asarray(near, dtype=np.int64)]
                out[i] = bool((np.linalg.norm(xy[i] - pts, axis=1) <= limit[i]).any())
        if self._count > self._built:
            latest = self._points[self._built : self._count]
            dist = np.linalg.norm(xy[:, None, :] - latest[None, :, :], axis=2)
            out |= (dist <= limit[:, None]).any(axis=1)
        return out
