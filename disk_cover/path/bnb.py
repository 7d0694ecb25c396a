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
a node with g(u) >= (1 - 1e-7) * incumbent is pruned (a leaf). Without ``upper`` the search
first dives (best child first; branching there on whichever of the 3 farthest missed groups
has the largest least child bound) to an incumbent, then goes best-first; with ``upper`` (a
known trajectory's length) it goes best-first at once, so its bound rises from the first
expansion (a dive's open siblings keep the bound near the root's until the dive ends: on
concentricCircles2 under a load of 18 a 15 s search was still diving, bound 89.1 against
132.0 after 200 best-first expansions). Its proven bound is the least
g(u) over the leaves, open ones included when the time or node limit cuts it short.

Children without an SOCP (after the dive). A child sigma' inserts disk D at position i, that
is into leg i of the parent's trajectory P_0..P_m (P_0 the origin). Two unit-ball vectors
u' for sigma' are valid at once, so their g(u') bound every trajectory in the child's order:

- the parent's duals with u_i repeated on both halves of the split leg (u = 0 on a new last
  leg of an open path): then a' = 0 at D and every other a_j is unchanged, so g(u') is the
  parent's bound exactly;
- the leg directions of the parent's points with one point x of D inserted (x: the point of
  D nearest the split leg P_i P_{i+1}, or nearest P_i on a new last leg): near the child's
  optimum when it is the parent's trajectory plus a detour to D.

A child gets the larger (its ``lower``) and goes into the queue unsolved; its SOCP is solved
when it reaches the head of the queue (then it is re-queued with its exact bound, pruned, or
feasible), and a child whose cheap bound already reaches the incumbent is pruned without an
SOCP. Only solved nodes are expanded. The certificate is the same (sequence, u) per leaf:
the checker evaluates g(u) whatever produced u.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.geometry import polyline_distance, segment_distances
from disk_cover.path.fixed_order import point_sequence, solve_fixed_order
from disk_cover.path.targets import Targets

__all__ = ["Leaf", "SearchOutcome", "branch_and_bound"]

#: Relative slack of pruning: a leaf's bound is within this of the incumbent.
PRUNE_RTOL = 1e-7
#: After the dive, branch on whichever of this many farthest missed groups has the largest
#: least cheap child bound (SOCP-free, so strong branching costs no SOCP).
CHEAP_STRONG = 1


def _dual_values(c: NDArray[np.float64], r: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.float64]:
    """g(u) of each row: point sequences c (n, m + 1, 2), radii r (n, m + 1), duals u (n, m, 2)."""
    z = np.zeros((u.shape[0], 1, 2))
    a = np.concatenate([z, u], axis=1) - np.concatenate([u, z], axis=1)
    return (a * c).sum(axis=(1, 2)) - (r * np.sqrt((a * a).sum(axis=2))).sum(axis=1)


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
    solved: bool = True  # False: lower and duals are a child's cheap bound, no SOCP yet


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

    def __init__(self, t: Targets, targets: NDArray[np.int64], closed: bool, strong: int,
                 cheap_strong: int) -> None:
        self.t = t
        self.strong = strong
        self.cheap_strong = cheap_strong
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
        self.cheap = 0  # children given the SOCP-free bound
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
        cand = missed[np.argsort(gex[missed], kind="stable")[: max(self.strong, self.cheap_strong)]]
        branch = int(cand[0]) if cand.size else -1
        return _Node(seq, fo.lower, fo.length, fo.points, fo.duals, branch, cand)

    def insertions(self, node: _Node, g: int) -> list[_Node]:
        k = len(node.sequence)
        positions = [1] if (self.closed and k == 1) else range(k + 1)
        s = node.sequence
        return [self.make(s[:i] + (int(d),) + s[i:]) for d in self.disks[g] for i in positions]

    def cheap_insertions(self, node: _Node, g: int) -> list[_Node]:
        """The children of ``node`` for group ``g`` with the two SOCP-free duals of the
        module doc (unsolved nodes)."""
        k = len(node.sequence)
        positions = np.array([1] if (self.closed and k == 1) else range(k + 1), dtype=np.int64)
        ix = np.array(node.sequence, dtype=np.int64)
        o = self.t.origin.reshape(1, 2)
        pc, pr = point_sequence(self.t.origin, self.t.centres[ix].reshape(-1, 2), self.t.radii[ix], self.closed)
        pts = np.vstack([o, node.points, o] if self.closed else [o, node.points])
        disks = self.disks[g]
        nd, npos, m = disks.size, positions.size, pts.shape[0] - 1
        pos = np.tile(positions, nd)  # child c: disk disks[c // npos] at pos[c]
        dk = np.repeat(disks, npos)
        cd, rd = self.t.centres[dk], self.t.radii[dk]
        a = pts[pos]
        has_b = pos < m
        b = np.where(has_b[:, None], pts[np.minimum(pos + 1, m)], a)
        # the point of each split leg nearest the new disk's centre (the geometry kernel's
        # parameter t; the legs x children matrix is small: its diagonal is what is used)
        tt = np.diagonal(segment_distances(cd, a, b)[1])
        near = a + tt[:, None] * (b - a)
        off = near - cd
        dist = np.sqrt((off * off).sum(axis=1))
        x = np.where((dist <= rd)[:, None], near, cd + off * (rd / np.maximum(dist, 1e-300))[:, None])
        n = pos.size
        # child point sequences: rows 0..pos are the parent's, then x, then the rest
        idx = np.arange(m + 2)[None, :]
        src = np.where(idx <= pos[:, None], idx, idx - 1)  # parent row of each child row
        ins = idx == pos[:, None] + 1
        cpts = np.where(ins[..., None], x[:, None, :], pts[src])
        ccen = np.where(ins[..., None], cd[:, None, :], pc[src])
        crad = np.where(ins, rd[:, None], pr[src])
        legs = np.diff(cpts, axis=1)
        ln = np.sqrt((legs * legs).sum(axis=2, keepdims=True))
        u_det = np.where(ln > 0, legs / np.maximum(ln, 1e-300), 0.0)
        lidx = np.arange(m + 1)[None, :]  # child leg j <- parent leg j (j <= pos), j - 1 after
        usrc = np.where(lidx <= pos[:, None], lidx, lidx - 1)
        u_par = np.vstack([node.duals, np.zeros((1, 2))])[np.minimum(usrc, m)]
        best_u, best_v = u_par, _dual_values(ccen, crad, u_par)
        v_det = _dual_values(ccen, crad, u_det)
        take = v_det > best_v
        best_u = np.where(take[:, None, None], u_det, best_u)
        best_v = np.where(take, v_det, best_v)
        s = node.sequence
        empty = np.zeros(0, dtype=np.int64)
        out = []
        for c in range(n):
            i = int(pos[c])
            out.append(_Node(s[:i] + (int(dk[c]),) + s[i:], float(best_v[c]), math.inf,
                             node.points, best_u[c], -1, empty, solved=False))
        self.cheap += n
        return out

    def solve(self, node: _Node) -> _Node:
        """The unsolved ``node`` with its SOCP (keeping the cheap bound if that is larger)."""
        ev = self.make(node.sequence)
        if node.lower > ev.lower:
            ev.lower, ev.duals = node.lower, node.duals
        return ev

    def children(self, node: _Node) -> list[_Node]:
        """The children of the farthest missed group; during the first dive, of
        the one of the ``strong`` farthest whose least child bound is largest (strong
        branching: a better first trajectory; node.branch is set to the group chosen)."""
        best: list[_Node] = []
        make = self.insertions if self.diving else self.cheap_insertions
        pool = node.candidates[: self.strong if self.diving else self.cheap_strong]
        for g in pool.tolist():
            kids = make(node, int(g))
            if not best or min(c.lower for c in kids) > min(c.lower for c in best):
                best, node.branch = kids, int(g)
        return best

    def leaf(self, node: _Node) -> None:
        self.leaves.append(Leaf(node.sequence, node.lower, node.duals))


def branch_and_bound(
    t: Targets, targets: NDArray[np.int64], *, closed: bool, time_limit: float | None = None,
    node_limit: int | None = None, upper: float | None = None, strong: int = 3,
    cheap_strong: int = CHEAP_STRONG,
) -> SearchOutcome:
    """Search the visiting orders of the ``targets`` groups (see the module doc)."""
    start = time.perf_counter()
    s = _Search(t, targets, closed, strong, cheap_strong)
    cap = math.inf if upper is None else float(upper)
    s.diving = upper is None  # with a known trajectory to prune with, best-first at once
    heap: list[tuple[float, int, _Node]] = []
    tick = 0
    expanded = 0
    nxt: _Node | None = s.make(())

    def cutoff() -> float:
        return min(s.best_length, cap) * (1.0 - PRUNE_RTOL)

    def settle(node: _Node) -> bool:
        """Leaf it if feasible or pruned (True), else leave it open (False)."""
        if node.solved and node.branch < 0:
            if node.length < s.best_length:
                s.best_length, s.best_points = node.length, node.points
            s.leaf(node)
            return True
        if node.lower >= cutoff():
            s.leaf(node)
            return True
        return False

    def push(node: _Node) -> None:
        nonlocal tick
        tick += 1
        heapq.heappush(heap, (node.lower, tick, node))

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
            push(nxt)
            complete = False
            break
        if not nxt.solved:  # its SOCP now; back to the queue with its exact bound
            node = s.solve(nxt)
            nxt = None
            if not settle(node):
                push(node)
            continue
        node, nxt = nxt, None
        expanded += 1
        kids = [c for c in s.children(node) if not settle(c)]
        s.internal.append((node.sequence, node.branch))
        s.diving = s.diving and s.best_points is None and bool(kids)
        if s.diving:  # continue with the best child
            kids.sort(key=lambda c: c.lower)
            nxt = kids.pop(0)
        for c in kids:
            push(c)
    for _, _, c in heap:
        s.leaf(c)
    bound = min(leaf.lower for leaf in s.leaves)
    stats = {"nodes": expanded + len(s.leaves), "expanded": expanded, "socps": s.socps,
             "leaves": len(s.leaves), "open": len(heap), "targets": int(targets.size),
             "cheap": s.cheap, "runtime": time.perf_counter() - start, "stopped_by_time": bool(over_time)}
    found = s.best_points is not None
    return SearchOutcome(bound, s.best_points if found else None,
                         s.best_length if found else None, complete, s.leaves, s.internal, stats)
