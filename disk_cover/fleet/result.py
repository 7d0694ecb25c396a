"""The result of :func:`disk_cover.fleet.plan_fleet`, in the toolkit's result protocol."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.fleet.bounds import FleetBounds
from disk_cover.fleet.model import FleetModel
from disk_cover.result import check_result, frozen_mapping, relative_gap
from disk_cover.status import Status

__all__ = ["FleetResult"]


@dataclass(frozen=True, eq=False)
class FleetResult:
    """Routes that serve every user, each a closed sortie on one charge.

    routes: one (k_i, 2) array per route (UAV or sortie): its stop points in visiting order,
        the depot excluded (every route starts and ends there).
    lengths_m, durations_s, energies_j: per route (:mod:`disk_cover.fleet.model`).
    kind: ``"fleet"`` (objective = the number of routes) or ``"makespan"`` (objective = the
        longest duration, s, over ``uavs`` UAVs).
    uavs: the UAVs the makespan is over (the fleet objective: the number of routes).
    bounds: the proven bounds and their certificates (:mod:`disk_cover.fleet.bounds`).
    status: OPTIMAL when the objective meets its bound (the fleet objective: the number of
        routes is then proven least; its tie-break, the total energy, is not proven);
        FEASIBLE otherwise; TIME_LIMIT when the time limit cut a search short (never
        OPTIMAL then); INCOMPLETE when no plan with ``uavs`` routes was found (no routes).
    model: the mission model (battery, speed, hover, mode, power model) it was planned for.
    runtime: seconds. stats: counts (cover stops, candidate points, groups, PyVRP runs...).
    """

    routes: tuple[NDArray[np.float64], ...]
    lengths_m: NDArray[np.float64]
    durations_s: NDArray[np.float64]
    energies_j: NDArray[np.float64]
    kind: str
    uavs: int
    bounds: FleetBounds
    status: Status
    model: FleetModel
    runtime: float
    stats: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_result("FleetResult", self.status, self.objective, self.bound)
        object.__setattr__(self, "stats", frozen_mapping(self.stats))

    @property
    def n_routes(self) -> int:
        return len(self.routes)

    @property
    def makespan_s(self) -> float:
        """The longest route's duration, seconds (0 without routes)."""
        return float(self.durations_s.max()) if self.durations_s.size else 0.0

    @property
    def energy_j(self) -> float:
        """The total energy of all routes, J."""
        return float(self.energies_j.sum())

    @property
    def stops(self) -> NDArray[np.float64]:
        """(m, 2) every route's stop points, route after route."""
        return np.vstack(self.routes) if self.routes else np.zeros((0, 2))

    @property
    def objective(self) -> float | None:
        if not self.routes:
            return None
        return float(self.n_routes) if self.kind == "fleet" else self.makespan_s

    @property
    def bound(self) -> float:
        b = self.bounds
        return float(b.fleet) if self.kind == "fleet" else b.makespan(self.uavs)

    @property
    def gap(self) -> float | None:
        return relative_gap(self.objective, self.bound)

    def __repr__(self) -> str:
        return (f"FleetResult({self.status}, {self.kind}: {self.n_routes} routes "
                f"(bound {self.bounds.fleet}), makespan {self.makespan_s:.1f} s "
                f"(bound {self.bounds.makespan(max(self.uavs, 1)):.1f} s), "
                f"{self.energy_j / 1e3:.1f} kJ, {self.runtime:.2f} s)")
