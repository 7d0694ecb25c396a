"""Proven lower bounds on the fleet size and the makespan, with their certificates.

Let m_lb be a proven lower bound on the number of stop points of any plan that serves
every user (a *packing*: users pairwise farther apart than r_i + r_j, no stop serves two,
:func:`disk_cover.cover.bounds.packing_bound`), and L_closed a proven lower bound on the
length of any closed walk from the depot that serves every user
(:func:`disk_cover.path.length_bounds.length_lower_bound`, ``closed=True``).

Fleet. Take any plan of k routes. Joined at the depot they form one closed walk that serves
everyone, so their total length is >= L_closed; together they hover at >= m_lb stops. So
their total energy is >= E_lb = P(V)/V * L_closed + P(0) hover_s m_lb, and since each route
has at most ``battery_j``, k >= ceil(E_lb / battery_j).

Makespan with k UAVs. The same argument on time: the routes' durations sum to >= T_lb =
L_closed / V + hover_s m_lb, so the longest is >= T_lb / k. And some route serves the user
whose cheapest service is farthest from the depot: it flies at least to the nearest point
that serves it and back, >= 2 max_u g_u / V + hover_s with g_u = max(0, ||w_u - w_0|| - r_u)
(d2d: the smaller over u and its partner). And, by pigeonhole, of any k + 1 units (users;
d2d: pairs) two are served by one route, which then flies from the depot to a point of
each one's disk and back: for units a, b (d2d: the least over their members' disks D_u,
D_v) it takes at least

    t(a, b) = 2 max(g_u, g_v) / V + h                             when D_u and D_v meet,
              max(2 max(g_u, g_v), g_u + g_v + ||w_u - w_v|| - r_u - r_v) / V + 2 h   else

(two stops; ||p|| >= g_u, ||q|| >= g_v, ||p - q|| >= ||w_u - w_v|| - r_u - r_v on the walk
o, p, q, o). So the makespan is >= min over the pairs of such a set of t(a, b); the set is
chosen among the ``PIGEON_UNITS`` units farthest from the depot, exhaustively when there
are at most ``PIGEON_SETS`` sets, else farthest-first. The makespan bound is the largest
of the three.

Beyond ``LENGTH_USERS`` users, L_closed is the bound for a subset of the users (the
packing's units and, in every square cell of side r_max, the unit farthest from the depot,
whole D2D pairs in d2d mode): a walk that serves every user serves the subset, so its bound
holds, and the branch-and-bound's cone programs stay small (at 3 000 users the bound on
all users took 81 s for 200 nodes).

The certificate holds the packing's users, the length bound's users and the length bound
(its own certificate);
:func:`disk_cover.fleet.check.check_fleet` re-derives both with the checkers of those
bounds and recomputes the rest from coordinates and the power formula, with no code of
this module.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.bounds import packing_bound
from disk_cover.fleet.model import FleetModel, unit_reach
from disk_cover.instance.model import Instance
from disk_cover.path.length_bounds import LengthBound, length_lower_bound
from disk_cover.path.targets import trajectory_groups

__all__ = ["FleetBounds", "fleet_bounds", "ceil_div", "pigeon_bound", "LENGTH_NODES",
           "PIGEON_UNITS", "PIGEON_SETS"]

LENGTH_NODES = 4000
"""Node limit of the closed-walk length bound's branch-and-bound (deterministic)."""
PIGEON_UNITS = 24
"""The pigeonhole bound picks its k + 1 units among this many farthest ones."""
PIGEON_SETS = 20_000
"""Exhaustive search over the (k + 1)-sets when there are at most this many."""
LENGTH_USERS = 300
"""Above this many users the closed-walk bound is computed on a subset (module docstring)."""
_CEIL_RTOL = 1e-12


def ceil_div(a: float, b: float) -> int:
    """ceil(a / b), forgiving a relative rounding error of 1e-12 above an integer."""
    return max(0, math.ceil(a / b * (1.0 - _CEIL_RTOL)))


@dataclass(frozen=True)
class FleetBounds:
    """stops: m_lb; packing_users: its certificate; length: the L_closed bound (with its
    certificate) on the users ``length_users``; energy_j: E_lb; time_s: T_lb; far_user: the user of the single-sortie
    term, far_s its round-trip time; fleet: ceil(E_lb / battery)."""

    stops: int
    packing_users: NDArray[np.int64]
    length: LengthBound
    length_users: NDArray[np.int64]
    energy_j: float
    time_s: float
    far_user: int
    far_s: float
    fleet: int
    pigeon: Mapping[int, tuple[float, tuple[int, ...]]] = field(default_factory=dict)

    def makespan(self, uavs: int) -> float:
        """max(T_lb / k, far_s, the pigeonhole bound when computed for k) for k UAVs."""
        return max(self.time_s / uavs, self.far_s, self.pigeon.get(uavs, (0.0, ()))[0])

    def with_pigeon(self, instance: Instance, model: FleetModel, uavs: int) -> FleetBounds:
        """These bounds with the pigeonhole bound for ``uavs`` UAVs added."""
        if uavs in self.pigeon:
            return self
        return replace(self, pigeon={**self.pigeon, uavs: pigeon_bound(instance, model, uavs)})


def _pair_times(instance: Instance, model: FleetModel, reps: NDArray[np.int64]) -> NDArray[np.float64]:
    """t(a, b) of the module docstring for the units of the users ``reps`` (d2d: with their
    partners), as a matrix."""
    members = [reps]
    if model.d2d and instance.pairs.shape[0]:
        partner = instance.partner[reps]
        members.append(np.where(partner >= 0, partner, reps))
    o, v, h = instance.origin, model.speed, model.hover_s
    best = np.full((reps.size, reps.size), np.inf)
    for mu in members:
        for mv in members:
            wu, wv = instance.users[mu], instance.users[mv]
            ru, rv = instance.radii[mu], instance.radii[mv]
            gu = np.maximum(np.linalg.norm(wu - o, axis=1) - ru, 0.0)
            gv = np.maximum(np.linalg.norm(wv - o, axis=1) - rv, 0.0)
            sep = np.linalg.norm(wu[:, None, :] - wv[None, :, :], axis=2) - ru[:, None] - rv[None, :]
            two = np.maximum(2.0 * np.maximum(gu[:, None], gv[None, :]), gu[:, None] + gv[None, :] + sep)
            t = np.where(sep <= 0.0, 2.0 * np.maximum(gu[:, None], gv[None, :]) / v + h,
                         two / v + 2.0 * h)
            best = np.minimum(best, t)
    return best


def pigeon_bound(instance: Instance, model: FleetModel, uavs: int) -> tuple[float, tuple[int, ...]]:
    """(the pigeonhole makespan bound for ``uavs`` UAVs, one user per unit of its set)."""
    gap, _ = unit_reach(instance, model.d2d)
    unit_of = trajectory_groups(instance, d2d=model.d2d)
    _, first = np.unique(unit_of, return_index=True)  # one user per unit
    reps = first[np.argsort(-gap[first], kind="stable")][:PIGEON_UNITS].astype(np.int64)
    size = uavs + 1
    if reps.size < size:
        return 0.0, ()
    t = _pair_times(instance, model, reps)
    np.fill_diagonal(t, np.inf)
    if math.comb(reps.size, size) <= PIGEON_SETS:
        sets = np.array(list(itertools.combinations(range(reps.size), size)), dtype=np.int64)
        a, b = np.triu_indices(size, 1)
        worst = t[sets[:, a], sets[:, b]].min(axis=1)  # each set's least pair time
        i = int(np.argmax(worst))  # the first best set, as the sets are in lexicographic order
        best, chosen = float(worst[i]), tuple(int(x) for x in sets[i])
    else:
        pick: list[int] = [0]
        while len(pick) < size:
            rest = np.setdiff1d(np.arange(reps.size), pick)
            pick.append(int(rest[np.argmax(t[np.ix_(rest, np.asarray(pick))].min(axis=1))]))
        chosen = tuple(pick)
        best = float(t[np.ix_(np.asarray(pick), np.asarray(pick))].min())
    return best, tuple(int(reps[i]) for i in chosen)


def _length_users(instance: Instance, d2d: bool, packing: NDArray[np.int64]) -> NDArray[np.int64]:
    """All users up to LENGTH_USERS, else the subset of the module docstring (sorted)."""
    if instance.n <= LENGTH_USERS:
        return np.arange(instance.n, dtype=np.int64)
    gap, _ = unit_reach(instance, d2d)
    cell = np.floor((instance.users - instance.users.min(axis=0)) / instance.max_radius).astype(np.int64)
    key = cell[:, 0] * (int(cell[:, 1].max()) + 1) + cell[:, 1]
    order = np.lexsort((-gap, key))  # by cell, farthest first within it
    first = order[np.r_[True, key[order][1:] != key[order][:-1]]]
    pick = np.union1d(first, packing)
    if d2d and instance.pairs.shape[0]:
        partner = instance.partner[pick]
        pick = np.union1d(pick, partner[partner >= 0])
    return pick.astype(np.int64)


def fleet_bounds(instance: Instance, model: FleetModel, *, uavs: int | None = None,
                 time_limit: float | None = None, seed: int = 0) -> FleetBounds:
    """The bounds of the module docstring for this instance and model (the pigeonhole
    makespan bound for ``uavs`` UAVs when given)."""
    pack = packing_bound(instance, d2d=model.d2d, seed=seed)
    sub = _length_users(instance, model.d2d, np.asarray(pack.users, dtype=np.int64))
    length = length_lower_bound(
        instance.origin, instance.users[sub], instance.radii[sub],
        groups=trajectory_groups(instance, d2d=model.d2d)[sub], closed=True,
        time_limit=time_limit, node_limit=LENGTH_NODES, seed=seed,
    )
    m_lb = int(pack.value)
    energy = model.joules_per_metre * length.value + model.stop_energy * m_lb
    time_s = length.value / model.speed + model.hover_s * m_lb
    gap, _ = unit_reach(instance, model.d2d)
    far = int(np.argmax(gap))
    out = FleetBounds(
        stops=m_lb,
        packing_users=np.asarray(pack.users, dtype=np.int64),
        length=length,
        length_users=sub,
        energy_j=float(energy),
        time_s=float(time_s),
        far_user=far,
        far_s=float(2.0 * gap[far] / model.speed + model.hover_s),
        fleet=max(1, ceil_div(energy, model.battery_j)),
    )
    return out if uavs is None else out.with_pigeon(instance, model, uavs)
