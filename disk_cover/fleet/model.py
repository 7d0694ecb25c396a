"""The mission model of a fleet: closed sorties from the depot, each on one charge.

Every route starts and ends at the depot (the instance's origin ``w_0``), flies straight
legs at the cruise speed V and hovers ``hover_s`` seconds at each of its stop points:

    length     L   = ||w_0 - q_1|| + sum_i ||q_i - q_{i+1}|| + ||q_k - w_0||      (metres)
    duration   T   = L / V + k * hover_s                                          (seconds)
    energy     E   = P(V) * L / V + P(0) * k * hover_s                            (joules)

with P the rotary-wing power of :class:`~disk_cover.energy.power.RotaryWing` (Zeng, Xu and
Zhang 2019), P(V) in flight and P(0) in hover, and every route's energy at most
``battery_j``, the usable energy of one charge. A user is served by the union of all
routes' stops in the instance's mode (strict: covered; d2d: covered or its D2D partner
covered, :func:`disk_cover.verify.verify`). A route is one UAV, or one sortie of a UAV that
swaps its battery at the depot.

The least energy that serves a user u on one charge is that of one sortie to the nearest
point of its disk and back: E_u = P(V) * 2 max(0, ||w_u - w_0|| - r_u) / V + P(0) hover_s
(d2d: the cheaper of u and its partner). A user with E_u > battery_j can be served by no
plan; :func:`check_reachable` says which, as :class:`UnreachableUserError`.

This module is the solver's kernel of the model; :mod:`disk_cover.fleet.check` has its own,
on purpose, so that the checker shares no code with the solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.energy.power import RotaryWing
from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance
from disk_cover.params import check_positive

__all__ = ["DEFAULT_HOVER_S", "FleetModel", "UnreachableUserError", "check_reachable"]

DEFAULT_HOVER_S = 30.0
"""Seconds of hover at every stop point (the paper setting's targets)."""


class UnreachableUserError(ParameterError):
    """A user that no route can serve on one charge: names the user, its distance from the
    depot and the energy its cheapest sortie needs (``parameter 'battery_j' = ...: ...``)."""

    def __init__(self, battery_j: float, user: int, distance_m: float, needed_j: float,
                 detail: str) -> None:
        self.user, self.distance_m, self.needed_j = user, distance_m, needed_j
        super().__init__(
            "battery_j", battery_j,
            f"user {user} is {distance_m:.1f} m from the depot and needs {needed_j / 1e3:.2f} kJ "
            f"on one charge ({detail}), more than the battery's {battery_j / 1e3:.2f} kJ",
        )


@dataclass(frozen=True)
class FleetModel:
    """The parameters of the mission model, checked once (module docstring).

    battery_j: usable energy of one charge, J (> 0).
    speed: cruise speed V, m/s, in (0, U_tip]; None in the constructor's caller means
        ``uav.max_range_speed`` (:meth:`make` resolves it).
    hover_s: seconds of hover at each stop point (>= 0).
    d2d: the coverage mode.
    uav: the power model.
    """

    battery_j: float
    speed: float
    hover_s: float
    d2d: bool
    uav: RotaryWing

    @classmethod
    def make(cls, *, battery_j: Any, speed: Any = None, hover_s: Any = DEFAULT_HOVER_S,
             d2d: Any = False, uav: RotaryWing | None = None) -> FleetModel:
        """Check every parameter (ParameterError naming it) and resolve the defaults."""
        model = RotaryWing() if uav is None else uav
        if not isinstance(model, RotaryWing):
            raise ParameterError("uav", uav, "must be a RotaryWing")
        battery = check_positive("battery_j", battery_j, "joules")
        v = model.max_range_speed if speed is None else check_positive("speed", speed, "m/s")
        if v > model.tip_speed:
            raise ParameterError("speed", speed, f"must be <= U_tip = {model.tip_speed} m/s")
        if isinstance(hover_s, (bool, np.bool_)) or not isinstance(
                hover_s, (int, float, np.integer, np.floating)):
            raise ParameterError("hover_s", hover_s,
                                 "must be seconds per stop point (one number; a ServiceDemand "
                                 "is not supported by the fleet planner)")
        if not (math.isfinite(hover_s) and hover_s >= 0):
            raise ParameterError("hover_s", hover_s, "must be finite and >= 0 (seconds)")
        if not isinstance(d2d, (bool, np.bool_)):
            raise ParameterError("d2d", d2d, "must be True or False")
        return cls(battery, float(v), float(hover_s), bool(d2d), model)

    @property
    def flight_power(self) -> float:
        """P(V), watts."""
        return float(self.uav.power(self.speed))

    @property
    def joules_per_metre(self) -> float:
        """P(V) / V, the flight energy of one metre at the cruise speed."""
        return self.flight_power / self.speed

    @property
    def stop_energy(self) -> float:
        """P(0) * hover_s, the hover energy of one stop point, J."""
        return self.uav.hover_power * self.hover_s

    def route_length(self, origin: NDArray[np.float64], stops: NDArray[np.float64]) -> float:
        """L of the closed route through ``stops`` in order (0 for an empty route)."""
        if stops.shape[0] == 0:
            return 0.0
        pts = np.vstack([origin, stops, origin])
        return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())

    def route_energy(self, length: float, n_stops: int) -> float:
        """E of a closed route of ``length`` metres and ``n_stops`` stop points."""
        return self.joules_per_metre * length + self.stop_energy * n_stops

    def route_duration(self, length: float, n_stops: int) -> float:
        """T of a closed route, seconds."""
        return length / self.speed + self.hover_s * n_stops

    def describe(self) -> str:
        return (f"battery {self.battery_j / 1e3:.2f} kJ, V = {self.speed:.2f} m/s, "
                f"hover {self.hover_s:g} s per SP, {'d2d' if self.d2d else 'strict'}")


def unit_reach(instance: Instance, d2d: bool) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """For every user: the least distance from the depot at which a stop serves it (its own
    disk, or in d2d mode the nearer of its own and its partner's), and which user's disk
    that is. Vectorised."""
    gap = np.maximum(np.linalg.norm(instance.users - instance.origin, axis=1) - instance.radii, 0.0)
    who = np.arange(instance.n, dtype=np.int64)
    if d2d and instance.pairs.shape[0]:
        partner = instance.partner
        has = partner >= 0
        better = np.zeros(instance.n, dtype=bool)
        better[has] = gap[partner[has]] < gap[has]
        who[better] = partner[better]
        gap = gap[who]
    return gap, who


def check_reachable(instance: Instance, model: FleetModel) -> None:
    """Raise :class:`UnreachableUserError` for the farthest user no sortie can serve on one
    charge (module docstring); nothing when every user can be served."""
    gap, who = unit_reach(instance, model.d2d)
    need = model.joules_per_metre * 2.0 * gap + model.stop_energy
    bad = np.flatnonzero(need > model.battery_j * (1.0 + 1e-12))
    if bad.size == 0:
        return
    u = int(bad[np.argmax(need[bad])])
    dist = float(np.linalg.norm(instance.users[u] - instance.origin))
    via = f" through partner {int(who[u])}" if int(who[u]) != u else ""
    raise UnreachableUserError(
        model.battery_j, u, dist, float(need[u]),
        f"a sortie of 2 x {gap[u]:.1f} m{via} at {model.speed:.2f} m/s and {model.hover_s:g} s "
        f"of hover; {bad.size} user(s) unreachable",
    )
