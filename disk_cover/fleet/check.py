"""``check_fleet``: a fleet plan and its bounds re-derived from coordinates, independently.

This module shares no code with the fleet solver, on purpose: it evaluates the rotary-wing
power formula of Zeng, Xu and Zhang (2019) itself from the model's parameters (the fields
of :class:`~disk_cover.energy.power.RotaryWing`), recomputes every route's length, duration
and energy from its stop points, the coverage of the union of all stops with
:func:`disk_cover.verify.verify` (the toolkit's independent coverage check) in the plan's
mode, and re-derives the bounds from their certificates with the bounds' own checkers
(:func:`disk_cover.cover.bounds.check_packing`, :func:`disk_cover.path.length_check.check_length_bound`)
and its own arithmetic (the argument is in :mod:`disk_cover.fleet.bounds`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.bounds import check_packing
from disk_cover.errors import InternalError
from disk_cover.instance.model import Instance
from disk_cover.path.length_check import check_length_bound
from disk_cover.verify import Coverage, verify

if TYPE_CHECKING:  # types only: the checker runs none of the solver's code
    from disk_cover.energy.power import RotaryWing
    from disk_cover.fleet.result import FleetResult

__all__ = ["FleetCheck", "check_fleet", "rotor_power"]

_RTOL = 1e-9


def rotor_power(uav: RotaryWing, v: float) -> float:
    """P(V), watts, written out again from Zeng et al. (2019), eq. (12):
    P0 (1 + 3 V^2 / U_tip^2) + Pi (sqrt(1 + V^4 / (4 v0^4)) - V^2 / (2 v0^2))^(1/2)
    + (1/2) d0 rho s A V^3."""
    p0, pi_ = uav.blade_profile_power, uav.induced_power
    u_tip, v0 = uav.tip_speed, uav.induced_velocity
    d0, rho = uav.fuselage_drag_ratio, uav.air_density
    s, area = uav.rotor_solidity, uav.rotor_area
    x = v**2 / (2.0 * v0**2)
    # sqrt(1 + x^2) - x evaluated as 1 / (sqrt(1 + x^2) + x): no cancellation at speed
    induced = pi_ * math.sqrt(1.0 / (math.sqrt(1.0 + x * x) + x))
    return p0 * (1.0 + 3.0 * v**2 / u_tip**2) + induced + 0.5 * d0 * rho * s * area * v**3


@dataclass(frozen=True)
class FleetCheck:
    """ok: no problem found; problems: one line each. lengths_m, durations_s, energies_j:
    recomputed per route; coverage: of the union of the stops; fleet_bound, makespan_bound:
    the bounds re-derived from the certificates (for the plan's ``uavs``)."""

    ok: bool
    problems: tuple[str, ...]
    lengths_m: NDArray[np.float64]
    durations_s: NDArray[np.float64]
    energies_j: NDArray[np.float64]
    coverage: Coverage
    fleet_bound: int
    makespan_bound: float


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=_RTOL, abs_tol=1e-6)


def _groups(instance: Instance, d2d: bool) -> NDArray[np.int64]:
    g = np.arange(instance.n, dtype=np.int64)
    if d2d:
        for i, j in np.asarray(instance.pairs, dtype=np.int64):
            g[i] = g[j] = min(int(i), int(j))
    return g


def _pair_time(instance: Instance, d2d: bool, a: int, b: int, v: float, h: float) -> float:
    """The least time of a closed route from the depot that serves units a and b (users,
    d2d: with their partners), as :mod:`disk_cover.fleet.bounds` argues it, recomputed."""
    o = np.asarray(instance.origin, dtype=np.float64)

    def members(u: int) -> list[int]:
        p = int(instance.partner[u]) if d2d else -1
        return [u] if p < 0 else [u, p]

    best = math.inf
    for u in members(a):
        for w in members(b):
            ru, rw = float(instance.radii[u]), float(instance.radii[w])
            gu = max(float(np.hypot(*(instance.users[u] - o))) - ru, 0.0)
            gw = max(float(np.hypot(*(instance.users[w] - o))) - rw, 0.0)
            sep = float(np.hypot(*(instance.users[u] - instance.users[w]))) - ru - rw
            if sep <= 0.0:
                t = 2.0 * max(gu, gw) / v + h
            else:
                t = max(2.0 * max(gu, gw), gu + gw + sep) / v + 2.0 * h
            best = min(best, t)
    return best


def _pigeon(instance: Instance, d2d: bool, users: tuple[int, ...], k: int, v: float, h: float,
            problems: list[str]) -> float:
    """The pigeonhole makespan bound re-derived from its k + 1 users (0 when it fails)."""
    g = _groups(instance, d2d)
    idx = [int(u) for u in users]
    if len(idx) != k + 1 or any(not 0 <= u < instance.n for u in idx) or len({int(g[u]) for u in idx}) != len(idx):
        problems.append(f"the pigeonhole certificate for k = {k} is not {k + 1} distinct units")
        return 0.0
    return min(_pair_time(instance, d2d, a, b, v, h) for i, a in enumerate(idx) for b in idx[i + 1:])


def _bounds(instance: Instance, result: FleetResult, problems: list[str]) -> tuple[int, float]:
    """The fleet and makespan bounds re-derived from the certificate."""
    model, b = result.model, result.bounds
    d2d = bool(model.d2d)
    users = np.asarray(b.packing_users, dtype=np.int64)
    if not check_packing(instance, users, d2d=d2d):
        problems.append("the packing certificate fails check_packing")
        users = users[:0]
    if users.size < b.stops:
        problems.append(f"bound's stop count {b.stops} above its packing's {users.size}")
    try:
        sub = np.asarray(b.length_users, dtype=np.int64)
        if sub.size == 0 or sub.min() < 0 or sub.max() >= instance.n or np.unique(sub).size != sub.size:
            raise InternalError("its users are not distinct users of the instance")
        partner = instance.partner[sub] if d2d else np.full(sub.size, -1)
        if not np.isin(partner[partner >= 0], sub).all():
            raise InternalError("a D2D pair is split (a walk may serve it by the partner left out)")
        # a walk that serves every user serves these, so their bound holds for all
        length = check_length_bound(instance.origin, instance.users[sub], instance.radii[sub],
                                    b.length, groups=_groups(instance, d2d)[sub], closed=True)
    except InternalError as exc:
        problems.append(f"closed-walk length bound: {exc}")
        length = 0.0
    v, h, battery = float(model.speed), float(model.hover_s), float(model.battery_j)
    p_fly, p_hover = rotor_power(model.uav, v), rotor_power(model.uav, 0.0)
    energy = p_fly / v * length + p_hover * h * users.size
    fleet = max(1, math.ceil(energy / battery * (1.0 - 1e-12)))
    gap = np.linalg.norm(instance.users - instance.origin, axis=1) - instance.radii
    gap = np.maximum(gap, 0.0)
    if d2d:
        for i, j in np.asarray(instance.pairs, dtype=np.int64):
            gap[i] = gap[j] = min(gap[i], gap[j])
    far = 2.0 * float(gap.max()) / v + h
    k = max(int(result.uavs), 1)
    makespan = max((length / v + h * users.size) / k, far)
    if k in b.pigeon and b.pigeon[k][1]:  # an empty set claims nothing (fewer units than k + 1)
        makespan = max(makespan, _pigeon(instance, d2d, b.pigeon[k][1], k, v, h, problems))
    if b.fleet > fleet:
        problems.append(f"fleet bound {b.fleet} above the re-derived {fleet}")
    if b.makespan(k) > makespan * (1.0 + _RTOL):
        problems.append(f"makespan bound {b.makespan(k):.3f} s above the re-derived {makespan:.3f} s")
    return fleet, makespan


def check_fleet(instance: Instance, result: FleetResult) -> FleetCheck:
    """Re-derive a :class:`~disk_cover.fleet.FleetResult` (module docstring): every route's
    length, duration and energy, its battery, the coverage, the objective and the bounds.
    Returns the recomputed figures and the problems found (``ok`` when none)."""
    problems: list[str] = []
    model = result.model
    routes = [np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in result.routes]
    v, h, battery = float(model.speed), float(model.hover_s), float(model.battery_j)
    p_fly, p_hover = rotor_power(model.uav, v), rotor_power(model.uav, 0.0)
    o = np.asarray(instance.origin, dtype=np.float64)
    lengths: list[float] = []
    durations: list[float] = []
    energies: list[float] = []
    for i, r in enumerate(routes):
        if r.shape[0] == 0 or not np.isfinite(r).all():
            problems.append(f"route {i} is empty or not finite")
            for out in (lengths, durations, energies):
                out.append(0.0)
            continue
        walk = np.vstack([o, r, o])
        length = float(np.sqrt(((walk[1:] - walk[:-1]) ** 2).sum(axis=1)).sum())
        lengths.append(length)
        durations.append(length / v + h * r.shape[0])
        energies.append(p_fly * length / v + p_hover * h * r.shape[0])
        if energies[-1] > battery * (1.0 + _RTOL):
            problems.append(f"route {i} needs {energies[-1]:.1f} J > battery {battery:.1f} J")
    for name, mine in (("lengths_m", lengths), ("durations_s", durations), ("energies_j", energies)):
        theirs = np.asarray(getattr(result, name), dtype=np.float64)
        if theirs.shape != (len(mine),) or not all(map(_close, theirs, mine)):
            problems.append(f"{name} differ from the recomputed ones")
    stops = np.vstack(routes) if routes else np.zeros((0, 2))
    cov = verify(instance, stops, d2d=bool(model.d2d))
    if not cov.all_served:
        problems.append(f"{cov.n_unserved} users unserved (first: {int(cov.unserved[0])})")
    kind, uavs = result.kind, int(result.uavs)
    mine_obj = float(len(routes)) if kind == "fleet" else max(durations, default=0.0)
    obj = result.objective
    if routes and (obj is None or not _close(float(obj), mine_obj)):
        problems.append(f"objective {obj} differs from the recomputed {mine_obj}")
    if kind == "makespan" and len(routes) > uavs:
        problems.append(f"{len(routes)} routes for {uavs} UAVs")
    fleet, makespan = _bounds(instance, result, problems)
    if routes and len(routes) < fleet:
        problems.append(f"{len(routes)} routes below the re-derived fleet bound {fleet}")
    return FleetCheck(
        ok=not problems,
        problems=tuple(problems),
        lengths_m=np.array(lengths),
        durations_s=np.array(durations),
        energies_j=np.array(energies),
        coverage=cov,
        fleet_bound=fleet,
        makespan_bound=makespan,
    )
