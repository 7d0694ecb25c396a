"""An exact answer for (P1) on tiny instances that shares nothing with the candidates.

A set S of users can be served by one stop iff the disks D(w_u, r_u), u in S, meet, decided
by the convex program t* = min_x max_u (||x - w_u|| - r_u) (cvxpy, CLARABEL): S is coverable
iff t* <= 0. Coverable sets are closed under subsets, so the minimum number of stops is the
minimum partition of the users into coverable sets (a DP over subsets).
"""

from __future__ import annotations

from functools import cache

import cvxpy as cp
import numpy as np

from disk_cover import Instance


def slack(users: np.ndarray, radii: np.ndarray, subset: list[int]) -> float:
    x = cp.Variable(2)
    t = cp.Variable()
    cons = [cp.norm(x - users[u]) <= radii[u] + t for u in subset]
    cp.Problem(cp.Minimize(t), cons).solve(solver=cp.CLARABEL)
    return float(np.asarray(t.value))


NEAR_TIE = 1e-3
"""Metres: a subset whose t* is within this of 0 is a near-tie (the brute force's own solver
tolerance could decide it either way); callers draw another instance instead."""


def coverable_sets(instance: Instance) -> tuple[np.ndarray, float]:
    """coverable[mask] for every mask, and the smallest |t*| seen (compare with NEAR_TIE)."""
    users, radii, n = np.asarray(instance.users), np.asarray(instance.radii), instance.n
    ok = np.zeros(1 << n, dtype=bool)
    ok[0] = True
    closest = np.inf
    for mask in range(1, 1 << n):
        members = [u for u in range(n) if mask >> u & 1]
        if len(members) == 1:
            ok[mask] = True
            continue
        # a superset of an uncoverable set is uncoverable
        if any(not ok[mask & ~(1 << u)] for u in members):
            continue
        t = slack(users, radii, members)
        closest = min(closest, abs(t))
        ok[mask] = t <= 0
    return ok, closest


def brute_optimum(instance: Instance, d2d: bool = False) -> tuple[int, float]:
    ok, closest = coverable_sets(instance)
    n = instance.n

    @cache
    def partition(mask: int) -> int:
        if mask == 0:
            return 0
        low = mask & -mask
        best = n + 1
        sub = mask
        while sub:
            if sub & low and ok[sub]:
                best = min(best, 1 + partition(mask & ~sub))
            sub = (sub - 1) & mask
        return best

    if not d2d:
        return partition((1 << n) - 1), closest
    partner = np.asarray(instance.partner)
    best = n + 1
    for direct in range(1, 1 << n):
        served = all(direct >> u & 1 or (partner[u] >= 0 and direct >> int(partner[u]) & 1) for u in range(n))
        if served:
            best = min(best, partition(direct))
    return best, closest
