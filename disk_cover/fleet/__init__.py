"""Fleets and batteries: plans a real UAV can fly, one charge per route.

The mission model (:mod:`disk_cover.fleet.model`): closed routes from the depot (the
instance's origin), straight legs at speed V with energy P(V) d / V, hover ``hover_s`` at
every stop with energy P(0) hover_s (P: :class:`~disk_cover.energy.power.RotaryWing`), every
route's energy at most ``battery_j``; the union of the routes' stops serves every user in
the instance's mode.

``plan_fleet``      the fewest routes (then the least energy), or the least makespan of k
                    UAVs, with proven bounds (:mod:`~disk_cover.fleet.solver`,
                    :mod:`~disk_cover.fleet.bounds`); a :class:`FleetResult`.
``check_fleet``     the independent checker (:mod:`~disk_cover.fleet.check`).
``endurance``       whether an open plan flies on one charge, and its sorties when split at
                    the depot (:mod:`~disk_cover.fleet.endurance`).
"""

from disk_cover.fleet.bounds import FleetBounds, fleet_bounds
from disk_cover.fleet.check import FleetCheck, check_fleet
from disk_cover.fleet.endurance import Endurance, endurance
from disk_cover.fleet.model import DEFAULT_HOVER_S, FleetModel, UnreachableUserError
from disk_cover.fleet.result import FleetResult
from disk_cover.fleet.solver import OBJECTIVES, plan_fleet

__all__ = [
    "DEFAULT_HOVER_S",
    "Endurance",
    "FleetBounds",
    "FleetCheck",
    "FleetModel",
    "FleetResult",
    "OBJECTIVES",
    "UnreachableUserError",
    "check_fleet",
    "endurance",
    "fleet_bounds",
    "plan_fleet",
]
