"""The disjoint-disk bound: an exact tour over far-apart target groups.

Weights. Between two groups g, h: w(g, h) = min over their disks i in g, j in h of
max(0, ||c_i - c_j|| - r_i - r_j), the least distance between a point of g's disks and a
point of h's; from the origin: w(0, g) = min_i max(0, ||w_0 - c_i|| - r_i).

Argument. Take any subset S of groups and any trajectory T serving all groups. Order S by
the first point at which T meets each group. T travels from the origin to the first group
(at least w(0, g_1)), between consecutive groups (at least w(g_a, g_{a+1})), and when
closed back to the origin (at least w(g_s, 0)). So length(T) >= the optimum of the open
path (or tour) over S from the origin with these weights, which need not be metric; it is
solved exactly by Held-Karp dynamic programming (2^|S| |S|^2 work, |S| <= ``MAX_SUBSET``):

    F(M, j) = min_{i in M - j} F(M - j, i) + w(i, j),   F({j}, j) = w(0, j),
    bound   = min_j F(S, j) (+ w(j, 0) when closed).

Choice of S. Weights are 0 between overlapping disks, and a big disk between two others
can lower the optimum, so S is grown greedily by farthest insertion (the group whose least
weight to S and the origin is largest), from several starting groups; every prefix is
scored by Held-Karp and the best kept. The certificate is S; the checker recomputes the
weights and the optimum.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from disk_cover.path.targets import Targets

__all__ = ["group_weights", "held_karp", "disjoint_disk_bound", "MAX_SUBSET", "one_tree", "one_tree_bound",
           "one_tree_graph", "held_karp_one_tree"]

MAX_SUBSET = 13
POOL = 600


def group_weights(t: Targets, groups: NDArray[np.int64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(w0, W): origin-to-group and group-to-group weights of the listed compact groups."""
    disks = t.disks_of()
    idx = np.concatenate([disks[g] for g in groups])
    owner = np.concatenate([np.full(disks[g].size, a) for a, g in enumerate(groups)])
    c, r = t.centres[idx], t.radii[idx]
    d = np.linalg.norm(c[:, None, :] - c[None, :, :], axis=2) - r[:, None] - r[None, :]
    d = np.maximum(d, 0.0)
    s = groups.size
    w = np.full((s, s), np.inf)
    np.minimum.at(w, (owner[:, None], owner[None, :]), d)
    np.fill_diagonal(w, 0.0)
    w0 = np.full(s, np.inf)
    np.minimum.at(w0, owner, np.maximum(np.linalg.norm(c - t.origin, axis=1) - r, 0.0))
    return w0, w


def held_karp(w0: NDArray[np.float64], w: NDArray[np.float64], closed: bool) -> float:
    """Exact open path (from the origin) or tour over all nodes, layer by layer in |M|."""
    s = w0.size
    if s == 0:
        return 0.0
    full = 1 << s
    f = np.full((full, s), np.inf)
    f[1 << np.arange(s), np.arange(s)] = w0
    masks = np.arange(full)
    pop = np.array([bin(m).count("1") for m in range(full)])
    bits = (masks[:, None] >> np.arange(s)[None, :]) & 1
    for size in range(2, s + 1):
        layer = masks[pop == size]
        for j in range(s):
            mj = layer[bits[layer, j] == 1]
            prev = mj ^ (1 << j)
            f[mj, j] = (f[prev] + w[:, j][None, :]).min(axis=1)
    last = f[full - 1] + (w0 if closed else 0.0)
    return float(last.min())


def _grow(w0: NDArray[np.float64], w: NDArray[np.float64], first: int, cap: int) -> list[int]:
    chosen = [first]
    near = np.minimum(w[first], w0)
    near[first] = -1.0
    while len(chosen) < cap:
        nxt = int(np.argmax(near))
        if near[nxt] <= 0.0:
            break
        chosen.append(nxt)
        near = np.minimum(near, w[nxt])
        near[chosen] = -1.0
    return chosen


def disjoint_disk_bound(
    t: Targets, groups: NDArray[np.int64], *, closed: bool, tries: int = 6, seed: int = 0
) -> tuple[float, NDArray[np.int64]]:
    """(bound, S as compact group ids) of the best subset found (see the module doc)."""
    if groups.size == 0:
        return 0.0, groups
    pool = groups
    if pool.size > POOL:  # the groups farthest from the origin, and a seeded sample of the rest
        d0 = np.maximum(np.linalg.norm(t.centres - t.origin, axis=1) - t.radii, 0.0)
        g0 = np.full(t.n_groups, np.inf)
        np.minimum.at(g0, t.group, d0)
        ranked = pool[np.argsort(-g0[pool], kind="stable")]
        rest = np.random.default_rng(seed).choice(ranked[POOL // 4 :], POOL - POOL // 4, replace=False)
        pool = np.sort(np.concatenate([ranked[: POOL // 4], rest]))
    w0, w = group_weights(t, pool)
    rng = np.random.default_rng(seed)
    starts = [int(np.argmax(w0))] + rng.choice(pool.size, min(tries, pool.size), replace=False).tolist()
    best, best_s = 0.0, pool[:0]
    seen: set[tuple[int, ...]] = set()
    for first in starts:
        order = _grow(w0, w, first, MAX_SUBSET)
        for size in range(1, len(order) + 1):
            key = tuple(sorted(order[:size]))
            if key in seen:
                continue
            seen.add(key)
            sub = np.array(order[:size])
            val = held_karp(w0[sub], w[np.ix_(sub, sub)], closed)
            if val > best:
                best, best_s = val, pool[sub]
    return best, np.sort(best_s).astype(np.int64)


# --- The 1-tree (Held-Karp) bound over a larger subset ------------------------------------

#: Subgradient steps of the 1-tree bound (a fixed count: the same instance, the same bound).
ONE_TREE_STEPS = 100
#: Largest subset the 1-tree bound runs on (an MST of it per step).
ONE_TREE_MAX = 600


def one_tree_graph(w0: NDArray[np.float64], w: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    """The symmetric weight matrix of the cycle problem: node 0 the origin, 1..s the groups,
    and when open a last node at weight 0 from everyone (a cycle through it is an open path
    with any two ends, of which the paths from the origin are some)."""
    s = w0.size
    n = s + 1 + (0 if closed else 1)
    g = np.zeros((n, n))
    g[0, 1 : s + 1] = w0
    g[1 : s + 1, 0] = w0
    g[1 : s + 1, 1 : s + 1] = np.minimum(w, w.T)
    np.fill_diagonal(g, 0.0)
    return g


def one_tree(g: NDArray[np.float64]) -> tuple[float, NDArray[np.int64]]:
    """(cost, degrees) of the least 1-tree of the complete graph ``g``: a minimum spanning
    tree of nodes 1..n-1 by Prim's rule (O(n^2), dense) plus the two cheapest edges of node 0."""
    n = g.shape[0]
    deg = np.zeros(n, dtype=np.int64)
    key = g[1].copy()
    parent = np.ones(n, dtype=np.int64)
    key[:2] = np.inf
    done = np.zeros(n, dtype=bool)
    done[:2] = True
    cost = 0.0
    for _ in range(n - 2):
        j = int(np.argmin(key))
        cost += float(key[j])
        deg[j] += 1
        deg[parent[j]] += 1
        done[j] = True
        row = g[j]
        closer = row < key
        closer[done] = False
        key[closer] = row[closer]
        parent[closer] = j
        key[j] = np.inf
    two = np.argsort(g[0, 1:], kind="stable")[:2] + 1
    cost += float(g[0, two].sum())
    deg[0] += 2
    deg[two] += 1
    return cost, deg


def held_karp_one_tree(
    g: NDArray[np.float64], upper: float, steps: int = ONE_TREE_STEPS, stop_at: float = math.inf
) -> tuple[float, NDArray[np.float64]]:
    """(bound, penalties): the best of ``steps`` subgradient steps on the node penalties pi
    of the 1-tree bound L(pi) = one_tree(g_ij + pi_i + pi_j) - 2 sum pi (Held & Karp 1970),
    step lambda (upper - L) / ||d - 2||^2 with lambda halved after 10 steps without gain;
    fewer steps when ``time.perf_counter()`` passes ``stop_at`` (any pi gives a valid bound)."""
    n = g.shape[0]
    pi = np.zeros(n)
    best, best_pi = -np.inf, pi.copy()
    lam, stall = 2.0, 0
    for _ in range(steps):
        if time.perf_counter() >= stop_at:
            break
        cost, deg = one_tree(g + pi[:, None] + pi[None, :])
        val = cost - 2.0 * float(pi.sum())
        if val > best + 1e-12 * max(1.0, abs(val)):
            best, best_pi, stall = val, pi.copy(), 0
        else:
            stall += 1
            if stall >= 10:
                lam, stall = lam / 2.0, 0
        sub = (deg - 2).astype(np.float64)
        norm = float(sub @ sub)
        if norm == 0.0 or lam < 1e-6:
            break
        pi = pi + lam * max(upper - val, 1e-9 * max(1.0, upper)) / norm * sub
    return float(best), best_pi


def one_tree_subsets(t: Targets, groups: NDArray[np.int64]) -> list[NDArray[np.int64]]:
    """Candidate subsets: the groups whose smallest disk is at most the median radius, and a
    maximal set of pairwise disjoint groups taken smallest disk first (big disks that touch
    many others make the gap weights 0 and weaken the bound), each at most ONE_TREE_MAX."""
    disks = t.disks_of()
    rmin = np.array([t.radii[disks[g]].min() for g in groups])
    order = groups[np.argsort(rmin, kind="stable")]
    half = np.sort(groups[rmin <= np.median(rmin)][:ONE_TREE_MAX])
    chosen: list[int] = []
    cc = np.zeros((0, 2))
    cr = np.zeros(0)
    for g in order.tolist():
        c, r = t.centres[disks[g]], t.radii[disks[g]]
        d = np.linalg.norm(c[:, None, :] - cc[None, :, :], axis=2) - r[:, None] - cr[None, :]
        if (d > 0).all():
            chosen.append(g)
            cc, cr = np.vstack([cc, c]), np.concatenate([cr, r])
            if len(chosen) >= ONE_TREE_MAX:
                break
    return [s for s in (half, np.sort(np.array(chosen, dtype=np.int64))) if s.size > MAX_SUBSET]


def one_tree_bound(
    t: Targets, groups: NDArray[np.int64], *, closed: bool, upper: float, share: float = 0.0,
    stop_at: float = math.inf,
) -> tuple[float, NDArray[np.int64], NDArray[np.float64]]:
    """(bound, S, penalties) of the best 1-tree bound over :func:`one_tree_subsets`, ``upper``
    the length of a known trajectory (the subgradient's target); a subset whose plain 1-tree
    (pi = 0) is below ``share`` x ``upper`` is skipped (its gaps are mostly 0)."""
    best: tuple[float, NDArray[np.int64], NDArray[np.float64]] = (0.0, groups[:0], np.zeros(0))
    for sub in one_tree_subsets(t, groups):
        w0, w = group_weights(t, sub)
        g = one_tree_graph(w0, w, closed)
        if one_tree(g)[0] < share * upper:
            continue
        val, pi = held_karp_one_tree(g, upper, stop_at=stop_at)
        if val > best[0]:
            best = (val, sub, pi)
    return best
