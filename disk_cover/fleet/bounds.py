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
(d2d: the smaller over u and its partner). The makespan bound is the larger of the two.

The certificate holds the packing's users and the length bound (its own certificate);
:func:`disk_cover.fleet.check.check_fleet` re-derives both with the checkers of those
bounds and recomputes the rest from coordinates and the power formula, with no code of
this module.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from disk_cover.cover.bounds import packing_bound
from disk_cover.fleet.model import FleetModel, unit_reach
from disk_cover.instance.model import Instance
from disk_cover.path.length_bounds import LengthBound, length_lower_bound
from disk_cover.path.targets import trajectory_groups

__all__ = ["FleetBounds", "fleet_bounds", "ceil_div", "LENGTH_NODES"]

LENGTH_NODES = 4000
"""Node limit of the closed-walk length bound's branch-and-bound (deterministic)."""
_CEIL_RTOL = 1e-12


def ceil_div(a: float, b: float) -> int:
    """ceil(a / b), forgiving a relative rounding error of 1e-12 above an integer."""
    return max(0, math.ceil(a / b * (1.0 - _CEIL_RTOL)))


@dataclass(frozen=True)
class FleetBounds:
    """stops: m_lb; packing_users: its certificate; length: the L_closed bound (with its
    certificate); energy_j: E_lb; time_s: T_lb; far_user: the user of the single-sortie
    term, far_s its round-trip time; fleet: ceil(E_lb / battery)."""

    stops: int
    packing_users: NDArray[np.int64]
    length: LengthBound
    energy_j: float
    time_s: float
    far_user: int
    far_s: float
    fleet: int

    def makespan(self, uavs: int) -> float:
        """max(T_lb / k, far_s) for k UAVs."""
        return max(self.time_s / uavs, self.far_s)


def fleet_bounds(instance: Instance, model: FleetModel, *, time_limit: float | None = None,
                 seed: int = 0) -> FleetBounds:
    """The bounds of the module docstring for this instance and model."""
    pack = packing_bound(instance, d2d=model.d2d, seed=seed)
    length = length_lower_bound(
        instance.origin, instance.users, instance.radii,
        groups=trajectory_groups(instance, d2d=model.d2d), closed=True,
        time_limit=time_limit, node_limit=LENGTH_NODES, seed=seed,
    )
    m_lb = int(pack.value)
    energy = model.joules_per_metre * length.value + model.stop_energy * m_lb
    time_s = length.value / model.speed + model.hover_s * m_lb
    gap, _ = unit_reach(instance, model.d2d)
    far = int(np.argmax(gap))
    return FleetBounds(
        stops=m_lb,
        packing_users=np.asarray(pack.users, dtype=np.int64),
        length=length,
        energy_j=float(energy),
        time_s=float(time_s),
        far_user=far,
        far_s=float(2.0 * gap[far] / model.speed + model.hover_s),
        fleet=max(1, ceil_div(energy, model.battery_j)),
    )
