"""``endurance``: does a plan fly on one charge, and how many sorties if split at the depot?

A plan of the toolkit is an open path from the origin through its stops in visiting order
s_1..s_m (:func:`disk_cover.energy.mission` prices it). ``one_charge`` says whether that open
mission's energy (flight plus hover, the same settings as ``mission``) is within
``battery_j``. ``sorties`` splits the same sequence, in order, into closed sorties from the
depot, each within the battery: o, s_i..s_j, o with energy P(V)/V (||o - s_i|| + sum of the
legs + ||s_j - o||) + P(0) (T_i + ... + T_j).

The split is greedy: a sortie takes the next stop while it can still return on its charge.
Greedy is optimal among in-order splits: dropping the first or last stop of a sortie never
raises its energy (triangle inequality: ||o - s_{j-1}|| <= ||s_{j-1} - s_j|| + ||s_j - o||,
and hover energies are >= 0), so every sub-run of a feasible run is feasible, and then
ending every sortie as late as possible gives the fewest (the usual exchange argument;
``tests/disk_cover/fleet/test_endurance.py`` holds it against a dynamic programme).

A stop that alone (o, s_i, o) exceeds the battery makes the split impossible: ``sorties``
is then None and ``unreachable`` lists such stops.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from disk_cover.energy.mission import DEFAULT_HOVER, Hover, mission
from disk_cover.energy.power import RotaryWing
from disk_cover.instance.model import Instance
from disk_cover.params import check_positive

__all__ = ["Endurance", "endurance"]

_RTOL = 1e-12


@dataclass(frozen=True)
class Endurance:
    """one_charge: the open plan's energy <= battery. sorties: closed sorties of the greedy
    in-order split (None when some stop alone exceeds the battery). energy_j: the open
    plan's energy, J. sorties_energy_j: the split's total (None without a split).
    splits: (first, last) stop indices of each sortie. unreachable: stops alone over the
    battery. battery_j: the battery it was judged against."""

    one_charge: bool
    sorties: int | None
    energy_j: float
    sorties_energy_j: float | None
    splits: tuple[tuple[int, int], ...]
    unreachable: tuple[int, ...]
    battery_j: float


def endurance(
    instance: Instance,
    flown_stops: Any,
    *,
    battery_j: float,
    speed: float | None = None,
    hover_s: Hover = DEFAULT_HOVER,
    d2d: bool | None = None,
    uav: RotaryWing | None = None,
) -> Endurance:
    """Judge the plan ``flown_stops`` (stops in visiting order, or a Plan / trajectory /
    RefineResult, as :func:`disk_cover.energy.mission` takes) against one battery.

    ``speed``, ``hover_s``, ``d2d`` and ``uav`` as in :func:`~disk_cover.energy.mission`
    (the default hover is its per-user demand model, :data:`~disk_cover.energy.mission.DEFAULT_HOVER`).
    """
    battery = check_positive("battery_j", battery_j, "joules")
    m = mission(instance, flown_stops, speed=speed, hover_s=hover_s, closed=False, d2d=d2d,
                model=uav)
    pts, hover_e = m.stops, m.stop_energy
    per_m = m.flight_power / m.speed
    home = np.linalg.norm(pts - instance.origin, axis=1) * per_m  # J, depot <-> stop
    legs = m.leg_energy[1:]  # J, stop i -> stop i + 1
    cap = battery * (1.0 + _RTOL)
    alone = 2.0 * home + hover_e
    unreachable = tuple(int(i) for i in np.flatnonzero(alone > cap))
    splits: list[tuple[int, int]] = []
    total = 0.0
    if not unreachable and pts.shape[0]:
        first, used = 0, home[0] + hover_e[0]  # energy so far of the open sortie first..j
        for j in range(1, pts.shape[0] + 1):
            if j < pts.shape[0] and used + legs[j - 1] + hover_e[j] + home[j] <= cap:
                used += legs[j - 1] + hover_e[j]
                continue
            splits.append((first, j - 1))
            total += used + home[j - 1]
            if j < pts.shape[0]:
                first, used = j, home[j] + hover_e[j]
    return Endurance(
        one_charge=m.energy_j <= cap,
        sorties=None if unreachable else len(splits),
        energy_j=m.energy_j,
        sorties_energy_j=None if unreachable else total,
        splits=tuple(splits),
        unreachable=unreachable,
        battery_j=battery,
    )
