"""Candidate stop points for the routes: every stop of a cover, with the places it may move to.

The stops are chosen together with the routes. A cover's stop m keeps every user served as
long as it stays in the intersection I_m of the disks of its *anchors* R_m (the users it
must cover itself: strict mode, the users whose nearest stop it is; d2d mode, one covered
member of every pair, the other served through it). So each stop becomes a *group* of
alternative points of I_m, of which a route visits exactly one:

* the stop itself;
* the point of I_m reached from the stop towards the depot (the largest t in [0, 1] with
  q + t (w_0 - q) in every disk of R_m): a far stop's cheaper place, nearer home;
* the same towards each of the ``NEIGHBOURS`` nearest other stops: places that shorten
  the leg between two stops of one route.

A stop whose every alternative is too far for a sortie on one charge (2 ||q - w_0|| P(V) / V
+ P(0) hover_s > battery) is *split*: its anchors are covered again, farthest first, by
stops at the point of each anchor's disk nearest the depot, each taking every anchor
within reach. Such a point is as near home as any stop serving that anchor can be, so the
split stop alone flies on one charge whenever the anchor can be served at all
(:func:`disk_cover.fleet.model.check_reachable`). In d2d mode the anchor of a far pair is
its member nearer the depot.

Vectorised over the anchors of each stop; the loop is over stops (tens, at 10^5 users).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from disk_cover.fleet.model import FleetModel, unit_reach
from disk_cover.geometry import step_inside
from disk_cover.instance.model import Instance
from disk_cover.verify import verify

__all__ = ["Candidates", "NEIGHBOURS", "candidate_stops", "anchors_of"]

NEIGHBOURS = 3
"""Alternatives towards this many nearest other stops, per stop."""
_MARGIN = 1e-7  # metres inside the disk for the split stops


@dataclass(frozen=True)
class Candidates:
    """points: (A, 2) alternative stop points; group: (A,) the stop (group) of each;
    anchors: per group, the users its point must cover; n_split: stops split for reach."""

    points: NDArray[np.float64]
    group: NDArray[np.int64]
    anchors: tuple[NDArray[np.int64], ...]
    n_split: int

    @property
    def n_groups(self) -> int:
        return len(self.anchors)


def anchors_of(instance: Instance, stops: NDArray[np.float64], d2d: bool) -> list[NDArray[np.int64]]:
    """R_m for every stop (module docstring); the stops must serve every user."""
    cov = verify(instance, stops, d2d=d2d)
    anchor = cov.covered.copy()
    if d2d and instance.pairs.shape[0]:
        p = instance.pairs
        both = cov.covered[p[:, 0]] & cov.covered[p[:, 1]]
        # both covered: keep the member with more slack inside its nearest stop's disk
        slack = instance.radii - cov.distance
        drop = np.where(slack[p[:, 0]] >= slack[p[:, 1]], p[:, 1], p[:, 0])
        anchor[drop[both]] = False
    users = np.flatnonzero(anchor)
    owner = cov.nearest[users]
    order = np.argsort(owner, kind="stable")
    users, owner = users[order], owner[order]
    cuts = np.searchsorted(owner, np.arange(stops.shape[0] + 1))
    return [users[cuts[m]:cuts[m + 1]].astype(np.int64) for m in range(stops.shape[0])]


def _split(instance: Instance, anchors: NDArray[np.int64], d2d: bool
           ) -> list[tuple[NDArray[np.float64], NDArray[np.int64]]]:
    """The anchors covered again from the points of their disks nearest the depot."""
    gap, who = unit_reach(instance, d2d)
    todo = np.unique(who[anchors])  # d2d: the member nearer home stands for the pair
    todo = todo[np.argsort(-gap[todo], kind="stable")]
    o = instance.origin
    out = []
    left = np.ones(todo.size, dtype=bool)
    for i, u in enumerate(todo):
        if not left[i]:
            continue
        w = instance.users[u]
        dist = float(np.linalg.norm(w - o))
        r = float(instance.radii[u])
        p = o.copy() if dist <= r else o + (w - o) * (1.0 - (r - _MARGIN) / dist)
        near = left & (np.linalg.norm(instance.users[todo] - p, axis=1) <= instance.radii[todo] - _MARGIN)
        near[i] = True
        out.append((p, todo[near].astype(np.int64)))
        left &= ~near
    return out


def candidate_stops(instance: Instance, stops: NDArray[np.float64], model: FleetModel) -> Candidates:
    """The groups of alternative stop points of a cover ``stops`` (module docstring)."""
    o = np.asarray(instance.origin, dtype=np.float64)
    far = 0.5 * (model.battery_j - model.stop_energy) / model.joules_per_metre  # reach, metres
    groups: list[tuple[NDArray[np.float64], NDArray[np.int64]]] = []
    n_split = 0
    for m, anchors in enumerate(anchors_of(instance, stops, model.d2d)):
        if anchors.size == 0:
            continue
        home = step_inside(stops[m], o, instance.users[anchors], instance.radii[anchors])
        if np.linalg.norm(home - o) > far:
            groups.extend(_split(instance, anchors, model.d2d))
            n_split += 1
        else:
            groups.append((stops[m], anchors))
    seeds = np.array([g[0] for g in groups]).reshape(-1, 2)
    k = min(NEIGHBOURS + 1, len(groups))
    _, nbr = cKDTree(seeds).query(seeds, k=k) if len(groups) else (None, np.zeros((0, 1), int))
    nbr = np.asarray(nbr).reshape(len(groups), -1)
    points, label = [], []
    for g, (q, anchors) in enumerate(groups):
        c, r = instance.users[anchors], instance.radii[anchors]
        alts = [q, step_inside(q, o, c, r)] + [step_inside(q, seeds[j], c, r) for j in nbr[g] if j != g]
        keep: list[NDArray[np.float64]] = []
        for a in alts:
            if all(float(np.linalg.norm(a - b)) > 1.0 for b in keep):
                keep.append(a)
        points.extend(keep)
        label.extend([g] * len(keep))
    return Candidates(
        points=np.array(points, dtype=np.float64).reshape(-1, 2),
        group=np.array(label, dtype=np.int64),
        anchors=tuple(g[1] for g in groups),
        n_split=n_split,
    )
