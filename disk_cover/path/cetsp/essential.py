"""Target reduction: which groups a route must be made to serve, and which visits it can drop.

``essential_disks``  the disks of the groups no other group dominates (every disk of h
    inside some disk of g: a trajectory serving h serves g), by the toolkit's one
    domination reduction :func:`disk_cover.path.targets.dominated_groups`, with the
    search's slack of 1e-9 m.
``redundant_visits`` visits whose group is already served by a leg of the route that
    does not touch them (greedy, the largest saving first; legs next to a dropped visit no
    longer count, so what remains stays served).
``served_legs``  which legs serve which group, without the dense (disks x legs) distances:
    a disk meets leg [a, b] only if its centre lies within |b - a| / 2 + r of the leg's
    midpoint, so a KD-tree of the centres gives every pair that can meet (exact, not a
    cut-off). On bubbles9 (594 disks, routes of ~290 legs) 20 ms -> about 2 ms per call
    against the dense distances.
``unserved_on``  groups no leg serves (after the points moved), with their cheapest
    insertion: the disk and leg of least detour estimate 2 max(0, dist - r); only the few
    unserved disks get their distances to every leg.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from disk_cover.geometry import pair_distances, segment_distances
from disk_cover.path.targets import Targets, dominated_groups

__all__ = ["essential_disks", "redundant_visits", "served_legs", "unserved_on"]

_SLACK = 1e-9


def essential_disks(t: Targets) -> NDArray[np.int64]:
    """Indices of the disks of the groups that no other group dominates: the one domination
    reduction, :func:`disk_cover.path.targets.dominated_groups`, with slack ``_SLACK``."""
    drop = dominated_groups(t, slack=_SLACK, at_origin=False)
    return np.nonzero(~drop[t.group])[0].astype(np.int64)


def served_legs(
    t: Targets, vertices: NDArray[np.float64], tree: cKDTree | None = None
) -> NDArray[np.bool_]:
    """(g, l): group g served by leg l (a disk of g within its radius of the leg), from the
    distances of the pairs a KD-tree of the centres (``tree``, built when None) can match."""
    a, b = vertices[:-1], vertices[1:]
    tree = cKDTree(t.centres) if tree is None else tree
    reach = 0.5 * np.linalg.norm(b - a, axis=1) + float(t.radii.max()) + 2 * _SLACK
    hits = tree.query_ball_point(0.5 * (a + b), reach)
    sizes = np.fromiter((len(h) for h in hits), dtype=np.int64, count=len(hits))
    out = np.zeros((t.n_groups, a.shape[0]), dtype=bool)
    if sizes.sum() == 0:
        return out
    disk = np.concatenate([np.asarray(h, dtype=np.int64) for h in hits])
    leg = np.repeat(np.arange(a.shape[0]), sizes)
    meets = pair_distances(t.centres[disk], a[leg], b[leg]) <= t.radii[disk] + _SLACK
    out[t.group[disk[meets]], leg[meets]] = True
    return out


def redundant_visits(
    t: Targets,
    seq: NDArray[np.int64],
    vertices: NDArray[np.float64],
    served: NDArray[np.bool_],
) -> NDArray[np.bool_]:
    """Mask over ``seq`` of visits to drop. Visit k is vertex k + 1, between legs k, k + 1;
    ``served``: which legs serve which group (:func:`served_legs`)."""
    m = seq.size
    prev, cur = vertices[:m], vertices[1 : m + 1]
    saving = np.linalg.norm(cur - prev, axis=1)
    if vertices.shape[0] >= m + 2:  # closed: every visit has a next vertex
        nxt = vertices[2 : m + 2]
        saving += np.linalg.norm(nxt - cur, axis=1) - np.linalg.norm(nxt - prev, axis=1)
    else:  # open: all but the last
        nxt = vertices[2 : m + 1]
        saving[:-1] += np.linalg.norm(nxt - cur[:-1], axis=1) - np.linalg.norm(
            nxt - prev[:-1], axis=1
        )
    dead = np.zeros(served.shape[1], dtype=bool)
    drop = np.zeros(m, dtype=bool)
    n_legs = served.shape[1]
    for k in np.argsort(-saving, kind="stable").tolist():
        row = served[t.group[seq[k]]] & ~dead
        row[k] = False
        if k + 1 < n_legs:
            row[k + 1] = False
        if row.any():
            drop[k] = True
            dead[k] = True
            if k + 1 < n_legs:
                dead[k + 1] = True
    return drop


def unserved_on(
    t: Targets, vertices: NDArray[np.float64], served: NDArray[np.bool_]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(disks, legs): for every group no leg serves (``served``: :func:`served_legs`) its
    cheapest disk and the leg to detour from; only these groups' disks get their distances
    to every leg."""
    hit: NDArray[np.bool_] = np.asarray(served.any(axis=1))
    if hit.all():
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    disks = np.nonzero(~hit[t.group])[0]
    dist, _ = segment_distances(t.centres[disks], vertices[:-1], vertices[1:])
    return _cheapest(t, disks, dist)


def _cheapest(
    t: Targets, disks: NDArray[np.int64], dist: NDArray[np.float64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Per group of ``disks`` (rows of ``dist``: their leg distances) the disk and leg of
    least detour estimate 2 max(0, d - r)."""
    detour = np.maximum(dist - t.radii[disks, None], 0.0)
    best_leg = detour.argmin(axis=1)
    best = detour[np.arange(disks.size), best_leg]
    order = np.lexsort((best, t.group[disks]))
    grp = t.group[disks][order]
    first = np.concatenate([[True], grp[1:] != grp[:-1]])
    pick = order[first]
    return disks[pick].astype(np.int64), best_leg[pick].astype(np.int64)
