"""Independent checker of trajectory length bounds: re-derive the value from coordinates.

Shares no code with the bounds (only numpy). It trusts nothing in the certificate but its
structure, and raises :class:`~disk_cover.errors.InternalError` when the claimed value does
not follow.

``disjoint-disks`` (certificate ``{"subset": [group labels]}``): recompute the weights
w(g, h) = min max(0, ||c_i - c_j|| - r_i - r_j), w(0, g) = min max(0, ||o - c_i|| - r_i)
and the exact open path / tour over the subset by a forward (push) dynamic program over
subsets. Valid: every trajectory meets the subset's groups in some order and crosses at
least those gaps (docs/trajectory_bounds.md).

``branch-and-bound`` (certificate ``{"internal": [(sequence, label)], "leaves":
[(sequence, duals)]}``, sequences of disk indices): check that the tree grows from the
empty sequence, that each internal node's children (its label's every disk inserted at
every position; at one element of a closed tour only appended) are all listed, that every
listed node is reached and no sequence repeats a group; then evaluate each leaf's
weak-duality bound g(u) = sum_i (a_i . c_i - r_i ||a_i||), a_i = u_i - u_{i+1}, over the
point sequence (origin, the leaf's disks, origin if closed) with the u rescaled into the
unit ball. The value is max(0, the least leaf bound).

``one-tree`` (certificate ``{"subset": [group labels], "penalties": [pi]}``): recompute the
gap weights of the subset (all its disks at once), the cycle graph (node 0 the origin, then
the subset's groups in the listed order, and for an open path a last node at weight 0 from
every node), and the 1-tree of the penalised weights w_ij + pi_i + pi_j (a spanning tree of
nodes 1.. by Prim's rule, plus the two cheapest edges at node 0); the value is its cost
minus 2 sum pi. Valid for any pi: every covering trajectory meets the subset's groups in
some order, crossing at least the gaps between consecutive ones (an open one is a cycle
through the extra node at no cost), and every cycle through all nodes is a 1-tree in which
each node has degree 2, so its penalised cost is its length plus 2 sum pi.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.errors import InternalError

__all__ = ["check_length_bound"]

_RTOL = 1e-9


def _gap_weights(o: NDArray[np.float64], c: NDArray[np.float64], r: NDArray[np.float64],
                 members: list[NDArray[np.int64]]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    s = len(members)
    w = np.zeros((s, s))
    w0 = np.zeros(s)
    for a in range(s):
        ca, ra = c[members[a]], r[members[a]]
        w0[a] = max(0.0, float((np.sqrt(((ca - o) ** 2).sum(axis=1)) - ra).min()))
        for b in range(s):
            if a != b:
                cb, rb = c[members[b]], r[members[b]]
                gap = np.sqrt(((ca[:, None, :] - cb[None, :, :]) ** 2).sum(axis=2)) - ra[:, None] - rb[None, :]
                w[a, b] = max(0.0, float(gap.min()))
    return w0, w


def _subset_optimum(w0: NDArray[np.float64], w: NDArray[np.float64], closed: bool) -> float:
    s = w0.size
    if s == 0:
        return 0.0
    best = np.full((1 << s, s), np.inf)
    for j in range(s):
        best[1 << j, j] = w0[j]
    for mask in range(1, 1 << s):
        row = best[mask]
        if not np.isfinite(row).any():
            continue
        reach = (row[:, None] + w).min(axis=0)  # cheapest arrival at each k from this mask
        for k in range(s):
            if not (mask >> k) & 1:
                nm = mask | (1 << k)
                if reach[k] < best[nm, k]:
                    best[nm, k] = reach[k]
    end = best[(1 << s) - 1] + (w0 if closed else 0.0)
    return float(end.min())


def _subset_graph(o: NDArray[np.float64], c: NDArray[np.float64], r: NDArray[np.float64],
                  members: list[NDArray[np.int64]], closed: bool) -> NDArray[np.float64]:
    owner = np.concatenate([np.full(mm.size, a, dtype=np.int64) for a, mm in enumerate(members)])
    idx = np.concatenate(members)
    cs, rs = c[idx], r[idx]
    s = len(members)
    gaps = np.sqrt(((cs[:, None, :] - cs[None, :, :]) ** 2).sum(axis=2)) - rs[:, None] - rs[None, :]
    gaps = np.clip(gaps, 0.0, None)
    per_row = np.full((s, idx.size), np.inf)  # least gap of each group to each disk
    np.minimum.at(per_row, owner, gaps)
    w = np.full((s, s), np.inf)
    np.minimum.at(w.T, owner, per_row.T)  # w[a, b] = min over disks of b of per_row[a, .]
    from_o = np.clip(np.sqrt(((cs - o) ** 2).sum(axis=1)) - rs, 0.0, None)
    w0 = np.full(s, np.inf)
    np.minimum.at(w0, owner, from_o)
    n = s + (1 if closed else 2)
    g = np.zeros((n, n))
    g[0, 1 : s + 1] = w0
    g[1 : s + 1, 0] = w0
    g[1 : s + 1, 1 : s + 1] = w
    np.fill_diagonal(g, 0.0)
    return g


def _least_one_tree(g: NDArray[np.float64]) -> float:
    n = g.shape[0]
    if n < 3:
        raise InternalError("length bound: a 1-tree needs at least 3 nodes")
    done = np.zeros(n, dtype=bool)
    done[[0, 1]] = True
    reach = np.where(done, np.inf, g[1])
    total = 0.0
    for _ in range(n - 2):
        v = int(np.argmin(reach))
        total += float(reach[v])
        done[v] = True
        reach = np.where(done, np.inf, np.minimum(reach, g[v]))
    return total + float(np.sort(g[0, 1:])[:2].sum())


def _dual_bounds(pc: NDArray[np.float64], pr: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.float64]:
    """g(u) of each of k sequences: points pc (k, m + 1, 2), radii pr (k, m + 1), duals u
    (k, m, 2), each u_i rescaled into the unit ball."""
    u = u / np.maximum(np.sqrt((u**2).sum(axis=2)), 1.0)[..., None]
    z = np.zeros((u.shape[0], 1, 2))
    a = np.concatenate([z, u], axis=1) - np.concatenate([u, z], axis=1)  # a_i = u_i - u_{i+1}, u_0 = u_{m+1} = 0
    return np.einsum("kij,kij->k", a, pc) - (pr * np.sqrt((a**2).sum(axis=2))).sum(axis=1)


def _check_tree(o: NDArray[np.float64], c: NDArray[np.float64], r: NDArray[np.float64],
                groups: NDArray[np.int64], cert: Mapping[str, Any], closed: bool) -> float:
    internal = {tuple(int(x) for x in s): int(g) for s, g in cert["internal"]}
    leaves = {tuple(int(x) for x in s): np.asarray(u, dtype=np.float64) for s, u in cert["leaves"]}
    if len(internal) != len(cert["internal"]) or len(leaves) != len(cert["leaves"]):
        raise InternalError("length bound: a sequence is listed twice")
    if set(internal) & set(leaves):
        raise InternalError("length bound: a sequence is both a leaf and an inner node")
    k = c.shape[0]
    members = {int(g): np.flatnonzero(groups == g) for g in np.unique(groups)}
    reached: set[tuple[int, ...]] = set()
    todo: list[tuple[int, ...]] = [()]
    while todo:
        seq = todo.pop()
        if seq in reached:
            continue
        if seq not in internal and seq not in leaves:
            raise InternalError(f"length bound: node {list(seq)} of the tree is missing")
        reached.add(seq)
        if any(d < 0 or d >= k for d in seq):
            raise InternalError(f"length bound: sequence {list(seq)} names a disk out of range")
        if seq in internal:
            g = internal[seq]
            if g not in members or any(int(groups[d]) == g for d in seq):
                raise InternalError(f"length bound: node {list(seq)} branches on group {g} badly")
            slots = [1] if (closed and len(seq) == 1) else list(range(len(seq) + 1))
            todo.extend(seq[:i] + (int(d),) + seq[i:] for d in members[g] for i in slots)
    if reached != set(internal) | set(leaves):
        raise InternalError("length bound: the certificate lists nodes outside the tree")
    by_size: dict[int, list[tuple[tuple[int, ...], NDArray[np.float64]]]] = {}
    for seq, u in leaves.items():
        by_size.setdefault(len(seq), []).append((seq, u))
    lowest = np.inf
    for size, group in by_size.items():  # all leaves of one length at once
        npts = size + (2 if closed else 1)
        if any(u.shape != (npts - 1, 2) for _, u in group):
            bad = next(list(q) for q, u in group if u.shape != (npts - 1, 2))
            raise InternalError(f"length bound: leaf {bad} has duals of the wrong shape")
        idx = np.array([list(q) for q, _ in group], dtype=np.int64).reshape(len(group), size)
        pc = np.empty((len(group), npts, 2))
        pr = np.zeros((len(group), npts))
        pc[:, 0] = o
        pc[:, 1 : size + 1] = c[idx]
        pr[:, 1 : size + 1] = r[idx]
        if closed:
            pc[:, -1] = o
        vals = _dual_bounds(pc, pr, np.stack([u for _, u in group]))
        lowest = min(lowest, float(vals.min()))
    return max(0.0, float(lowest))


def check_length_bound(
    origin: ArrayLike, centres: ArrayLike, radii: ArrayLike, bound: Any, *,
    groups: ArrayLike | None = None, closed: bool = False,
) -> float:
    """The value that ``bound`` (a LengthBound) proves, re-derived; InternalError if its
    claimed ``value`` exceeds it (relative slack 1e-9)."""
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    r = np.asarray(radii, dtype=np.float64).reshape(-1)
    g = np.arange(c.shape[0]) if groups is None else np.asarray(groups).astype(np.int64)
    cert = bound.certificate
    if bound.method == "disjoint-disks":
        labels = [int(x) for x in cert["subset"]]
        if len(set(labels)) != len(labels) or len(labels) > 16:
            raise InternalError("length bound: the subset repeats a group or is too large to check")
        members = [np.flatnonzero(g == lab) for lab in labels]
        if any(mm.size == 0 for mm in members):
            raise InternalError("length bound: the subset names a group that does not exist")
        w0, w = _gap_weights(o, c, r, members)
        value = _subset_optimum(w0, w, closed)
    elif bound.method == "branch-and-bound":
        value = _check_tree(o, c, r, g, cert, closed)
    elif bound.method == "one-tree":
        labels = [int(x) for x in cert["subset"]]
        pi = np.asarray(cert["penalties"], dtype=np.float64).reshape(-1)
        members = [np.flatnonzero(g == lab) for lab in labels]
        if len(set(labels)) != len(labels) or any(mm.size == 0 for mm in members):
            raise InternalError("length bound: the subset repeats a group or names a missing one")
        graph = _subset_graph(o, c, r, members, closed)
        if pi.shape != (graph.shape[0],) or not np.isfinite(pi).all():
            raise InternalError(f"length bound: {pi.size} penalties for {graph.shape[0]} nodes")
        value = max(0.0, _least_one_tree(graph + pi[:, None] + pi[None, :]) - 2.0 * float(pi.sum()))
    elif bound.method == "trivial":
        value = 0.0
    else:
        raise InternalError(f"length bound: unknown method {bound.method!r}")
    if float(bound.value) > value + _RTOL * max(1.0, abs(value)):
        raise InternalError(f"length bound: claimed {bound.value} but the certificate proves {value}")
    return value
