"""Branch-and-bound over visiting orders: the shortest covering trajectory, proven.

After Coutinho, Nascimento, Pessoa & Subramanian (INFORMS Journal on Computing 28(4), 2016).

Node. A sequence sigma = (d_1..d_k) of disks of distinct target groups. Its value is the
fixed-order optimum through D_{d_1}..D_{d_k} (:mod:`disk_cover.path.fixed_order`), with the
dual lower bound g(u) that a checker re-evaluates.

Why it is a lower bound. Let T be any trajectory that serves every group. For each group
take the first point of T that meets one of its disks (ties to the lower disk index); this
gives the groups an order and each a disk. T is *consistent* with sigma when those disks
are sigma's and their order is sigma's order. Then T passes through points of D_{d_1}..
D_{d_k} in this order, so length(T) >= the fixed-order optimum >= g(u).

Branching. At a node whose trajectory misses a target group, take the missed group g
farthest from the trajectory and create the children sigma with (d, i) inserted: every
disk d of g at every position i = 0..k. A T consistent with sigma is consistent with
exactly one child, so the leaves of any tree grown this way from the empty sequence cover
every T, and min over leaves of g(u) <= the optimum. Closed tours: a tour and its
reversal have the same length, and so do a sequence and its mirror; at k = 1 only the
child with g appended is made (the other subtree is the mirror of this one, leaf by leaf).

A node whose trajectory serves every target group is feasible (an upper bound) and a leaf;
a node with g(u) >= (1 - 1e-7) * incumbent is pruned (a leaf). The search first dives
(best child first; branching there on whichever of the 3 farthest missed groups has the
largest least child bound) to an incumbent, then goes best-first. Its proven bound is the least
g(u) over the leaves, open ones included when the time or node limit cuts it short.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.geometry import polyline_distance
from disk_cover.path.fixed_order import solve_fixed_order
from disk_cover.path.targets import Targets

__all__ = ["Leaf", "SearchOutcome", "branch_and_bound"]

#: Relative slack of pruning: a leaf's bound is within this of the incumbent.
PRUNE_RTOL = 1e-7


@dataclass(frozen=True)
class Leaf:
    """A leaf of the tree: its disk sequence, its proven bound g(u) and the duals u."""

    sequence: tuple[int, ...]
    lower: float
    duals: NDArray[np.float64]


@dataclass
class _Node:
    sequence: tuple[int, ...]
    lower: float
    length: float
    points: NDArray[np.float64]
    duals: NDArray[np.float64]
    branch: int  # compact group to branch on, -1 when feasible
    candidates: NDArray[np.int64]  # missed groups, farthest first


@dataclass
class SearchOutcome:
    """What the search proved and found."""

    bound: float
    points: NDArray[np.float64] | None
    length: float | None
    complete: bool
    leaves: list[Leaf]
    internal: list[tuple[tuple[int, ...], int]]  # (sequence, compact group branched on)
    stats: dict[str, Any] = field(default_factory=dict)


class _Search:
    """The search state: targets, the tree so far, the incumbent."""

    def __init__(self, t: Targets, targets: NDArray[np.int64], closed: bool, strong: int) -> None:
        self.t = t
        self.strong = strong
        self.closed = closed
        self.targets = targets
        disks = t.disks_of()
        self.disks = [disks[g] for g in range(t.n_groups)]
        tdisks = np.concatenate([self.disks[g] for g in targets]) if targets.size else np.zeros(0, np.int64)
        self.tdisks = tdisks.astype(np.int64)
        sizes = np.array([self.disks[g].size for g in targets], dtype=np.int64)
        self.starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        self.tgroup = t.group[self.tdisks]
        self.tol = 1e-9 * max(1.0, float(np.abs(t.centres).max()), float(np.abs(t.origin).max()))
        self.best_length = math.inf
        self.best_points: NDArray[np.float64] | None = None
        self.leaves: list[Leaf] = []
        self.internal: list[tuple[tuple[int, ...], int]] = []
        self.socps = 0
        self.diving = True  # until the first dive ends

    def make(self, seq: tuple[int, ...]) -> _Node:
        ix = np.array(seq, dtype=np.int64)
        fo = solve_fixed_order(self.t.origin, self.t.centres[ix].reshape(-1, 2), self.t.radii[ix], closed=self.closed)
        self.socps += 1
        o = self.t.origin.reshape(1, 2)
        path = np.vstack([o, fo.points, o] if self.closed else [o, fo.points])
        excess = polyline_distance(self.t.centres[self.tdisks], path) - self.t.radii[self.tdisks]
        gex = np.full(self.t.n_groups, -np.inf)  # -(least excess of each target group)
        if self.targets.size:
            gex[self.targets] = -np.minimum.reduceat(excess, self.starts)
        missed = self.targets[-gex[self.targets] > self.tol]
        cand = missed[np.argsort(gex[missed], kind="stable")[: self.strong]]
        branch = int(cand[0]) if cand.size else -1
        return _Node(seq, fo.lower, fo.length, fo.points, fo.duals, branch, cand)

    def insertions(self, node: _Node, g: int) -> list[_Node]:
        k = len(node.sequence)
        positions = [1] if (self.closed and k == 1) else range(k + 1)
        s = node.sequence
        return [self.make(s[:i] + (int(d),) + s[i:]) for d in self.disks[g] for i in positions]

    def children(self, node: _Node) -> list[_Node]:
        """The children of the farthest missed group; during the first dive, of
        the one of the ``strong`` farthest whose least child bound is largest (strong
        branching: a better first trajectory; node.branch is set to the group chosen)."""
        best: list[_Node] = []
        pool = node.candidates if self.diving else node.candidates[:1]
        for g in pool.tolist():
            kids = self.insertions(node, int(g))
            if not best or min(c.lower for c in kids) > min(c.lower for c in best):
                best, node.branch = kids, int(g)
        return best

    def leaf(self, node: _Node) -> None:
        self.leaves.append(Leaf(node.sequence, node.lower, node.duals))


def branch_and_bound(
    t: Targets, targets: NDArray[np.int64], *, closed: bool, time_limit: float | None = None,
    node_limit: int | None = None, upper: float | None = None, strong: int = 3,
) -> SearchOutcome:
    """Search the visiting orders of the ``targets`` groups (see the module doc)."""
    start = time.perf_counter()
    s = _Search(t, targets, closed, strong)
    cap = math.inf if upper is None else float(upper)
    heap: list[tuple[float, int, _Node]] = []
    tick = 0
    expanded = 0
    nxt: _Node | None = s.make(())

    def cutoff() -> float:
        return min(s.best_length, cap) * (1.0 - PRUNE_RTOL)

    def settle(node: _Node) -> bool:
        """Leaf it if feasible or pruned (True), else leave it open (False)."""
        if node.branch < 0:
            if node.length < s.best_length:
                s.best_length, s.best_points = node.length, node.points
            s.leaf(node)
            return True
        if node.lower >= cutoff():
            s.leaf(node)
            return True
        return False

    assert nxt is not None
    complete, over_time = True, False
    if settle(nxt):
        nxt = None
    while True:
        if nxt is None:
            while heap and heap[0][2].lower >= cutoff():
                s.leaf(heapq.heappop(heap)[2])
            if not heap:
                break
            nxt = heapq.heappop(heap)[2]
        over_time = time_limit is not None and time.perf_counter() - start >= time_limit
        if over_time or (node_limit is not None and expanded >= node_limit):
            tick += 1
            heapq.heappush(heap, (nxt.lower, tick, nxt))
            complete = False
            break
        node, nxt = nxt, None
        expanded += 1
        kids = [c for c in s.children(node) if not settle(c)]
        s.internal.append((node.sequence, node.branch))
        s.diving = s.diving and s.best_points is None and bool(kids)
        if s.diving:  # continue with the best child
            kids.sort(key=lambda c: c.lower)
            nxt = kids.pop(0)
        for c in kids:
            tick += 1
            heapq.heappush(heap, (c.lower, tick, c))
    for _, _, c in heap:
        s.leaf(c)
    bound = min(leaf.lower for leaf in s.leaves)
    stats = {"nodes": expanded + len(s.leaves), "expanded": expanded, "socps": s.socps,
             "leaves": len(s.leaves), "open": len(heap), "targets": int(targets.size),
             "runtime": time.perf_counter() - start, "stopped_by_time": bool(over_time)}
    found = s.best_points is not None
    return SearchOutcome(bound, s.best_points if found else None,
                         s.best_length if found else None, complete, s.leaves, s.internal, stats)
