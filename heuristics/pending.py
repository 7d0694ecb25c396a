"""The users that step 4 of K-means still has to serve, and a grid over them.

:class:`Pending` starts from the users the initial SPs leave unserved (``verify``'s rule in
the plan's mode) and marks them covered as SPs are added, by ``verify``'s own test
``|user - SP| <= R_user + tol`` (the same floating-point operations, so the same answers).
Only these users matter to step 4: a user served from the start stays served, and in d2d mode
the partner of an unserved user is unserved too (each user has at most one partner, and
neither is covered), so "served" never needs a user outside the set.

The spatial index is a uniform grid of cells of side h (about a quarter of the largest radius),
the pending users sorted by (row, column) so that the users of one row of cells between two
columns are one slice. A new SP scans, for each row of cells within reach, the columns that
the disk of radius ``reach`` (above every R_user + tol) meets in that row: a superset of the
users it can cover, and little more than the disk. Covered users leave the grid when it is
compacted, which happens once they outnumber a sixteenth of those still in it, so each user is
scanned about once as a newcomer plus a thin ring at each SP's edge: O(users + SPs) work where
a ball query over every user cost O(n pi R^2 / S) per SP.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from disk_cover.instance.model import Instance
from disk_cover.verify import verify

__all__ = ["Pending"]

_CELLS_PER_RADIUS = 4
"""Cells per largest radius along each axis (h = reach / 4): finer cells trim the scanned ring."""
_MAX_CELLS_PER_USER = 4
"""At most this many cells per pending user (plus 64): keeps the grid O(n) for spread users."""


class Pending:
    """The users left unserved by ``stops`` (in the mode ``d2d``) and which of them the SPs
    added since serve.

    Attributes
    ----------
    users: (p,) their indices in the instance, ascending (``verify``'s ``unserved``).
    served: (p,) True once the user is covered, or (d2d) its partner is.
    """

    def __init__(
        self, instance: Instance, stops: NDArray[np.float64], d2d: bool, tol: float
    ) -> None:
        self.users = np.asarray(verify(instance, stops, d2d=d2d, tol=tol).unserved, np.int64)
        p = self.users.size
        self.served = np.zeros(p, dtype=bool)
        self._covered = np.zeros(p, dtype=bool)
        self._xy = instance.users[self.users]
        self._limit = instance.radii[self.users] + tol  # verify's threshold
        self._at = np.full(instance.n, -1, dtype=np.int64)  # user -> its place in ``users``
        self._at[self.users] = np.arange(p)
        partner = instance.partner[self.users]
        self._partner = (
            np.where(partner >= 0, self._at[np.maximum(partner, 0)], -1)
            if d2d
            else np.full(p, -1, dtype=np.int64)
        )
        self.reach = (float(instance.radii.max()) + tol) * (1.0 + 1e-9) + 1e-9
        self._grid()

    # ------------------------------------------------------------------ the grid
    def _grid(self) -> None:
        xy = self._xy
        if xy.shape[0] == 0:
            lo, span = np.zeros(2), np.zeros(2)
        else:
            lo, span = xy.min(axis=0), np.ptp(xy, axis=0)
        cap = _MAX_CELLS_PER_USER * xy.shape[0] + 64
        h = max(self.reach / _CELLS_PER_RADIUS, float(span.max()) / (np.sqrt(cap) - 1.0), 1e-9)
        self._lo, self._h = lo, h
        self._nx, self._ny = (int(v) for v in np.floor(span / h).astype(np.int64) + 1)
        # a user's row may be off by a rounding from y_lo + row h: widen every test by this
        self._slack = 1e-9 * (float(np.abs(lo).max(initial=0.0)) + h * (self._nx + self._ny) + 1.0)
        cell = self._cells(xy)
        self._key = cell[:, 1] * self._nx + cell[:, 0]
        self._live = np.argsort(self._key, kind="stable")  # places in ``users``, by cell
        self._index()

    def _cells(self, xy: NDArray[np.float64]) -> NDArray[np.int64]:
        c = np.floor((xy - self._lo) / self._h).astype(np.int64)
        return np.clip(c, 0, [self._nx - 1, self._ny - 1])

    def _index(self) -> None:
        keys = self._key[self._live]
        self._start = np.searchsorted(keys, np.arange(self._nx * self._ny + 1))
        self._dead = 0  # covered users still in ``_live``

    def _compact(self) -> None:
        self._live = self._live[~self._covered[self._live]]
        self._index()

    def _near(self, point: NDArray[np.float64]) -> NDArray[np.int64]:
        """Places of the grid's users in the cells that the disk of radius ``reach`` around
        ``point`` meets (a superset of those within ``reach``)."""
        px, py = float(point[0]), float(point[1])
        h, slack, reach = self._h, self._slack, self.reach
        rows = np.arange(
            max(0, int(np.floor((py - reach - slack - self._lo[1]) / h))),
            min(self._ny - 1, int(np.floor((py + reach + slack - self._lo[1]) / h))) + 1,
        )
        if rows.size == 0:
            return np.zeros(0, dtype=np.int64)
        y0 = self._lo[1] + rows * h
        dy = np.maximum(np.maximum(y0 - py, py - (y0 + h)), 0.0)
        dy = np.maximum(dy - slack, 0.0)
        half = np.sqrt(np.maximum(reach * reach - dy * dy, 0.0)) + slack
        c0 = np.clip(np.floor((px - half - self._lo[0]) / h).astype(np.int64), 0, self._nx - 1)
        c1 = np.clip(np.floor((px + half - self._lo[0]) / h).astype(np.int64), 0, self._nx - 1)
        first = self._start[rows * self._nx + c0]
        end = self._start[rows * self._nx + c1 + 1]
        size = end - first
        total = int(size.sum())
        if total == 0:
            return np.zeros(0, dtype=np.int64)
        shift = np.repeat(first - (np.cumsum(size) - size), size)
        return self._live[np.arange(total) + shift]

    # ------------------------------------------------------------------ queries
    def unserved(self) -> NDArray[np.int64]:
        """The users (instance indices) not yet served, ascending."""
        return self.users[~self.served]

    def place(self, user: int) -> int:
        """The place of ``user`` (an instance index) in :attr:`users`, -1 if it is not pending."""
        return int(self._at[user])

    def add(self, point: NDArray[np.float64], user: int) -> NDArray[np.int64]:
        """The new SP ``point``, placed for ``user`` (which it covers by construction); returns
        the places (in :attr:`users`) of the users it newly serves."""
        near = self._near(point)
        dist = np.linalg.norm(self._xy[near] - point, axis=1)
        hit = near[dist <= self._limit[near]]
        own = self._at[user]
        if own >= 0:
            hit = np.append(hit, own)
        new = np.unique(hit[~self._covered[hit]])
        self._covered[new] = True
        mates = self._partner[new]
        newly = np.union1d(new, mates[mates >= 0])
        newly = newly[~self.served[newly]]
        self.served[newly] = True
        self._dead += new.size
        if self._dead > 256 and 16 * self._dead > self._live.size:
            self._compact()
        return newly
