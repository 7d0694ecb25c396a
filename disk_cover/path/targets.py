"""Targets of a covering trajectory: disks, their groups, and the groups that matter.

A target group is a set of disks (centre c_i, radius r_i); a trajectory (the polyline from
the origin through its points, closed back to the origin or open) serves a group when it
meets at least one of its disks. Strict mode: every user's disk is its own group; D2D mode
(the paper's relaxation): a pair's two disks form one group. One model serves the CETSP
search (:mod:`disk_cover.path.cetsp`), the hover stops and the proven bounds
(:mod:`disk_cover.path.length_bounds`); the independent checkers do not use it.

Essential groups. A group g is left out of a search when every trajectory that serves some
other group h also serves g, so that serving the rest serves g too:

- a disk of g contains the origin (every trajectory starts there; ``at_origin``), or
- h <= g: every disk of h lies inside some disk of g (||c_i - c_j|| + r_j <= r_i + slack),
  so a trajectory meeting a disk of h meets a disk of g. The relation is a preorder; of each
  class of mutually dominating groups the lowest index is kept, and a group is dropped when
  a group strictly below it, or an equivalent one of lower index, exists. By transitivity a
  chain of witnesses ends at a kept group, which serves the dropped one (Mennell 2009; Lei &
  Hao 2024 remove such "dominated targets" before the search).

:func:`dominated_groups` is the toolkit's one domination reduction. Its two callers differ
only in its parameters: the proven bounds (:func:`essential_groups`: slack 0, so a dropped
group is served exactly, and the origin rule) and the CETSP search
(:func:`disk_cover.path.cetsp.essential.essential_disks`: slack ``1e-9`` m, which the search
was tuned with, no origin rule: a kept disk only costs the search time).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance

__all__ = [
    "Targets", "as_targets", "dominated_groups", "essential_groups", "targets_of",
    "trajectory_groups",
]  # fmt: skip


@dataclass(frozen=True, eq=False)
class Targets:
    """Validated targets. ``group`` holds compact labels 0..G-1 (``labels`` the given ones)."""

    origin: NDArray[np.float64]
    centres: NDArray[np.float64]
    radii: NDArray[np.float64]
    group: NDArray[np.int64]
    labels: NDArray[np.int64]

    @property
    def n_groups(self) -> int:
        return int(self.labels.size)

    def disks_of(self) -> list[NDArray[np.int64]]:
        """The disk indices of each compact group."""
        order = np.argsort(self.group, kind="stable")
        cuts = np.flatnonzero(np.diff(self.group[order])) + 1
        return [a.astype(np.int64) for a in np.split(order, cuts)]

    def subset(self, disks: NDArray[np.int64]) -> Targets:
        """The targets of ``disks`` only, groups renumbered 0..g'-1 in order."""
        kept, grp = np.unique(self.group[disks], return_inverse=True)
        return Targets(
            self.origin, self.centres[disks], self.radii[disks],
            grp.astype(np.int64).reshape(-1), self.labels[kept],
        )  # fmt: skip


def as_targets(
    origin: ArrayLike, centres: ArrayLike, radii: ArrayLike, groups: ArrayLike | None = None
) -> Targets:
    """Check the inputs once (ParameterError naming the field) and relabel the groups."""
    o = np.asarray(origin, dtype=np.float64)
    if o.shape != (2,) or not np.isfinite(o).all():
        raise ParameterError("origin", origin, "must be two finite numbers")
    c = np.asarray(centres, dtype=np.float64)
    if c.ndim != 2 or c.shape[1] != 2 or c.shape[0] == 0 or not np.isfinite(c).all():
        raise ParameterError("centres", centres, "must be a non-empty (k, 2) array of finite numbers")
    r = np.asarray(radii, dtype=np.float64)
    if r.shape != (c.shape[0],) or not np.isfinite(r).all() or (r < 0).any():
        raise ParameterError("radii", radii, f"must be {c.shape[0]} finite numbers >= 0")
    if groups is None:
        g = np.arange(c.shape[0], dtype=np.int64)
    else:
        graw = np.asarray(groups)
        if graw.shape != (c.shape[0],) or not np.issubdtype(graw.dtype, np.integer):
            raise ParameterError("groups", groups, f"must be {c.shape[0]} integers")
        g = graw.astype(np.int64)
    labels, compact = np.unique(g, return_inverse=True)
    return Targets(o, c, r, compact.astype(np.int64), labels.astype(np.int64))


def trajectory_groups(instance: Instance, *, d2d: bool) -> NDArray[np.int64]:
    """(n,) group labels of an instance's users: its index, or (d2d) its pair's lower index."""
    g = np.arange(instance.n, dtype=np.int64)
    if d2d and instance.pairs.shape[0]:
        p = instance.pairs
        g[p[:, 0]] = np.minimum(p[:, 0], p[:, 1])
        g[p[:, 1]] = np.minimum(p[:, 0], p[:, 1])
    return g


def targets_of(instance: Instance, d2d: bool) -> Targets:
    """The disks of ``instance`` (already validated) grouped for strict or d2d service."""
    labels, group = np.unique(trajectory_groups(instance, d2d=d2d), return_inverse=True)
    return Targets(
        np.asarray(instance.origin, dtype=np.float64),
        np.asarray(instance.users, dtype=np.float64),
        np.asarray(instance.radii, dtype=np.float64),
        group.astype(np.int64).reshape(-1),
        labels.astype(np.int64),
    )


def dominated_groups(t: Targets, *, slack: float = 0.0, at_origin: bool = True) -> NDArray[np.bool_]:
    """(G,) mask of the groups a search may leave out (the module doc): containment with
    ``slack`` metres, and (``at_origin``) the groups with a disk containing the origin.

    Containment needs ||c_i - c_j|| <= r_max + slack, so a KD-tree gives the candidate pairs;
    two sparse products count, for each (h, g), the disks of h inside some disk of g."""
    k, n_groups = t.centres.shape[0], t.n_groups
    drop = np.zeros(n_groups, dtype=bool)
    if at_origin:
        drop[t.group[np.linalg.norm(t.centres - t.origin, axis=1) <= t.radii]] = True
    pairs = cKDTree(t.centres).query_pairs(float(t.radii.max()) + slack, output_type="ndarray")
    if pairs.shape[0] == 0:
        return drop
    i, j = np.concatenate([pairs[:, 0], pairs[:, 1]]), np.concatenate([pairs[:, 1], pairs[:, 0]])
    d = np.linalg.norm(t.centres[i] - t.centres[j], axis=1)
    inside = d + t.radii[j] <= t.radii[i] + slack  # disk j inside disk i
    i, j = i[inside], j[inside]
    member = sp.csr_matrix((np.ones(k), (np.arange(k), t.group)), shape=(k, n_groups))
    contain = sp.csr_matrix((np.ones(i.size), (j, i)), shape=(k, k))
    in_group = (contain @ member) > 0  # disk j inside some disk of group g
    counts = (member.T @ in_group.astype(np.float64)).tocoo()  # [h, g]
    size = np.bincount(t.group, minlength=n_groups)
    h, g, v = counts.row, counts.col, counts.data
    dom = (v >= size[h]) & (h != g)  # h <= g
    h, g = h[dom], g[dom]
    mutual = set(zip(g.tolist(), h.tolist(), strict=True))
    for a, b in zip(h.tolist(), g.tolist(), strict=True):
        if not ((a, b) in mutual and a > b):  # b dropped: a strictly below, or equal and lower
            drop[b] = True
    return drop


def essential_groups(t: Targets) -> NDArray[np.int64]:
    """Compact ids of the groups a search must serve (see the module doc): slack 0 and the
    origin rule, as the proven bounds need."""
    return np.flatnonzero(~dominated_groups(t)).astype(np.int64)
