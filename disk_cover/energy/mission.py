"""The energy and duration of a fly-hover-serve mission through the stop points.

The UAV leaves the origin, flies each leg in a straight line at one cruise speed V (the
model's maximum-range speed unless given), hovers at each stop point (SP) while it serves
its users, and ends at the last SP (or flies back to the origin when ``closed``), as in the
fly-hover-communicate design of Zeng, Xu and Zhang (IEEE TWC 2019). With P the
:class:`~disk_cover.energy.power.RotaryWing` power model,

    E = sum_legs P(V) * len_l / V  +  sum_stops P(0) * T_m

Acceleration, turns, climbing to the altitude H and the radio's own power are not modelled.

Hover time T_m per SP (``hover_s``), one of

* a number: that many seconds at every SP (an (m,) array: one value per SP);
* a :class:`ServiceDemand`: every user n is sent ``bits`` from its nearest SP m(n), at the
  rate of the paper's eqs. (1)-(3), r_n = B log2(1 + gamma_n) with
  gamma_n = gamma_0^U / (H^2 + ||w_U[m(n)] - w_n||^2)^(alpha/2); the users of one SP are
  served one after another (time division, the whole bandwidth B to one user at a time), so
  T_m = sum over the users of m of bits / r_n. In d2d mode a user that no SP covers but whose
  D2D partner is covered gets its bits through the partner: the UAV sends them to the
  partner, at the partner's rate from the partner's nearest SP (the D2D hop costs the UAV
  nothing). A user served neither way still gets its bits from its nearest SP at its own
  (below-threshold) rate, and the mission says INCOMPLETE.

  Defaults (:data:`DEFAULT_HOVER`): 10 Mbit per user, B = 1 MHz; gamma_0^U and alpha from the
  instance's ``channel`` when it has one, else the paper's setting, gamma_0^U = 70 dB (P_U =
  20 dBm, beta_0 = -60 dB, sigma^2 = -110 dBm) and alpha = 2 (free space).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.energy.power import RotaryWing
from disk_cover.errors import InternalError, ParameterError
from disk_cover.instance.model import Instance
from disk_cover.result import NoBound, frozen_mapping, readonly
from disk_cover.status import Status
from disk_cover.verify import as_stops, verify

__all__ = [
    "hover_from_args",
    "DEFAULT_HOVER",
    "PAPER_SNR_REF_DB",
    "Mission",
    "ServiceDemand",
    "as_visiting_order",
    "hover_times",
    "mission",
    "mission_columns",
    "user_rates",
]

PAPER_SNR_REF_DB = 70.0
"""gamma_0^U of the paper's setting: P_U = 20 dBm, beta_0 = -60 dB, sigma^2 = -110 dBm."""
_ENERGY_RTOL = 1e-9


def _number(name: str, value: Any, *, minimum: float = 0.0, strict: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterError(name, value, "must be a number")
    ok = math.isfinite(value) and (value > minimum if strict else value >= minimum)
    if not ok:
        raise ParameterError(name, value, f"must be finite and {'>' if strict else '>='} {minimum}")
    return float(value)


@dataclass(frozen=True)
class ServiceDemand:
    """Hover as long as it takes to send ``bits`` to every user (module docstring).

    bits: per user (> 0).
    bandwidth_hz: B (> 0), default 1 MHz.
    snr_ref_db: gamma_0^U in dB; None: the instance's channel, else 70 dB (the paper's).
    path_loss_exponent: alpha (> 0); None: the instance's channel, else 2.
    """

    bits: float = 10e6
    bandwidth_hz: float = 1e6
    snr_ref_db: float | None = None
    path_loss_exponent: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "bits", _number("bits", self.bits))
        object.__setattr__(self, "bandwidth_hz", _number("bandwidth_hz", self.bandwidth_hz))
        if self.snr_ref_db is not None:
            v = self.snr_ref_db
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ParameterError("snr_ref_db", v, "must be a finite number (dB)")
            object.__setattr__(self, "snr_ref_db", float(v))
        if self.path_loss_exponent is not None:
            object.__setattr__(
                self, "path_loss_exponent", _number("path_loss_exponent", self.path_loss_exponent)
            )

    def channel_of(self, instance: Instance) -> tuple[float, float]:
        """(gamma_0^U in dB, alpha) for this instance."""
        ch = instance.channel or {}
        g0 = self.snr_ref_db
        if g0 is None:
            if "snr_ref_db" in ch:
                g0 = float(ch["snr_ref_db"])
            elif all(k in ch for k in ("tx_power_dbm", "gain_ref_db", "noise_dbm")):
                g0 = float(ch["tx_power_dbm"]) + float(ch["gain_ref_db"]) - float(ch["noise_dbm"])
            else:
                g0 = PAPER_SNR_REF_DB
        alpha = self.path_loss_exponent
        if alpha is None:
            alpha = float(ch.get("path_loss_exponent", 2.0))
        return g0, alpha

    def describe(self) -> str:
        return f"{self.bits / 1e6:g} Mbit per user at B = {self.bandwidth_hz / 1e6:g} MHz"


DEFAULT_HOVER = ServiceDemand()
"""10 Mbit per user, 1 MHz, the instance's channel or the paper's 70 dB and alpha = 2."""

Hover = float | ServiceDemand | ArrayLike


def user_rates(
    instance: Instance, distance: ArrayLike, demand: ServiceDemand = DEFAULT_HOVER
) -> NDArray[np.float64]:
    """r = B log2(1 + gamma) in bit/s at each horizontal distance (m), eqs. (1)-(3)."""
    g0, alpha = demand.channel_of(instance)
    d = np.asarray(distance, dtype=np.float64)
    snr_db = g0 - 10.0 * alpha / 2.0 * np.log10(instance.altitude**2 + d * d)
    out: NDArray[np.float64] = demand.bandwidth_hz * np.log2(1.0 + 10.0 ** (snr_db / 10.0))
    return out


def hover_times(
    instance: Instance, stops: ArrayLike, hover_s: Hover = DEFAULT_HOVER, *, d2d: bool = False
) -> NDArray[np.float64]:
    """T_m, seconds at each SP (rules in the module docstring). Vectorised over users."""
    pts = as_stops(stops)
    m = pts.shape[0]
    if isinstance(hover_s, ServiceDemand):
        if m == 0:
            return np.zeros(0)
        cov = verify(instance, pts, d2d=d2d)
        receiver = np.arange(instance.n)
        if d2d:
            relay = cov.via_partner
            receiver[relay] = np.asarray(instance.partner)[relay]
        seconds = hover_s.bits / user_rates(instance, cov.distance[receiver], hover_s)
        return np.bincount(cov.nearest[receiver], weights=seconds, minlength=m).astype(np.float64)
    arr = np.asarray(hover_s, dtype=np.float64) if not isinstance(hover_s, bool) else None
    if arr is None or arr.ndim > 1 or (arr.ndim == 1 and arr.shape[0] != m):
        raise ParameterError(
            "hover_s", hover_s, f"must be seconds (one number, or one per SP: {m}) or a ServiceDemand"
        )
    if not (np.isfinite(arr).all() and (arr >= 0).all()):
        raise ParameterError("hover_s", hover_s, "must be finite and >= 0 (seconds)")
    return np.broadcast_to(arr, (m,)).astype(np.float64)


def as_visiting_order(plan_or_stops: Any) -> NDArray[np.float64]:
    """The SPs in visiting order of: an (m, 2) array; an object with ``.points`` (a
    trajectory's SPs in order); a :class:`~disk_cover.refine.RefineResult` (``stops[order]``);
    or any object with ``.stops`` in visiting order (a :class:`~disk_cover.plan.Plan`). A
    :class:`~disk_cover.CoverResult`'s stops are in no visiting order: path them first."""
    from disk_cover.refine.socp import RefineResult

    if isinstance(plan_or_stops, RefineResult):
        return as_stops(plan_or_stops.stops[np.asarray(plan_or_stops.order, dtype=np.int64)])
    for attr in ("points", "stops"):
        if hasattr(plan_or_stops, attr):
            return as_stops(getattr(plan_or_stops, attr), attr)
    return as_stops(plan_or_stops, "stops_in_order")


@dataclass(frozen=True, eq=False)
class Mission(NoBound):
    """A mission's energy and time, leg by leg and stop by stop.

    stops: (m, 2) the SPs in visiting order; closed: whether the last leg returns home.
    speed: V, m/s; flight_power, hover_power: P(V) and P(0), watts.
    leg_length, leg_time, leg_energy: per leg (origin -> SP 1, SP 1 -> SP 2, ...[, SP m ->
        origin]): metres, seconds (length / V), joules (P(V) * time).
    stop_hover_s, stop_energy: per SP, seconds and joules (P(0) * seconds).
    energy_j: the total, the objective; flight_s, hover_s: the two parts of the time.
    status: FEASIBLE when the SPs serve every user in the mode (``verify``), else INCOMPLETE.
    hover_rule: how the hover times were set. runtime: seconds to compute.
    The result protocol: ``objective`` = energy_j, ``bound`` and ``gap`` None (an evaluation
    proves nothing), ``stats`` the counts.
    """

    stops: NDArray[np.float64]
    closed: bool
    d2d: bool
    speed: float
    flight_power: float
    hover_power: float
    leg_length: NDArray[np.float64]
    leg_time: NDArray[np.float64]
    leg_energy: NDArray[np.float64]
    stop_hover_s: NDArray[np.float64]
    stop_energy: NDArray[np.float64]
    energy_j: float
    flight_s: float
    hover_s: float
    status: Status
    n_unserved: int
    hover_rule: str
    runtime: float = 0.0
    stats: Mapping[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        parts = float(self.leg_energy.sum() + self.stop_energy.sum())
        if not math.isclose(self.energy_j, parts, rel_tol=_ENERGY_RTOL, abs_tol=1e-9):
            raise InternalError(f"Mission: energy {self.energy_j} J != legs + hovers {parts} J")
        legs = self.stops.shape[0] + (1 if self.closed and self.stops.shape[0] else 0)
        if self.leg_length.shape != (legs,) or self.stop_hover_s.shape != (self.stops.shape[0],):
            raise InternalError("Mission: per-leg or per-stop arrays of the wrong length")
        object.__setattr__(self, "stats", frozen_mapping(self.stats))

    @property
    def objective(self) -> float:
        return self.energy_j

    @property
    def length(self) -> float:
        return float(self.leg_length.sum())

    @property
    def mission_s(self) -> float:
        return self.flight_s + self.hover_s

    @property
    def energy_kj(self) -> float:
        return self.energy_j / 1e3

    @property
    def flight_energy_j(self) -> float:
        return float(self.leg_energy.sum())

    @property
    def hover_energy_j(self) -> float:
        return float(self.stop_energy.sum())

    def __repr__(self) -> str:
        return (
            f"Mission({self.status}, SPs={self.stops.shape[0]}, L={self.length:.1f} m, "
            f"V={self.speed:.2f} m/s, E={self.energy_kj:.2f} kJ, "
            f"T={self.flight_s:.1f} s flying + {self.hover_s:.1f} s hovering)"
        )


def mission(
    instance: Instance,
    stops_in_order: Any,
    *,
    speed: float | None = None,
    hover_s: Hover = DEFAULT_HOVER,
    closed: bool = False,
    d2d: bool | None = None,
    model: RotaryWing | None = None,
) -> Mission:
    """The energy of flying ``stops_in_order`` from the instance's origin (module docstring).

    Parameters
    ----------
    stops_in_order: (m, 2) SPs in visiting order, or a Plan / trajectory / RefineResult
        (:func:`as_visiting_order`).
    speed: cruise speed V in m/s, in (0, U_tip]; None: ``model.max_range_speed``.
    hover_s: seconds per SP, one per SP, or a :class:`ServiceDemand` (default
        :data:`DEFAULT_HOVER`).
    closed: fly back to the origin at the end.
    d2d: the coverage mode (for the status and the demand rule); None: the plan's
        ``d2d`` when it has one, else False.
    model: the power model; None: ``RotaryWing()`` (Zeng et al. 2019).

    >>> inst = Instance(users=[[0.0, 300.0], [0.0, 600.0]], radius=400.0)
    >>> m = mission(inst, [[0.0, 300.0]], speed=10.0, hover_s=60.0)
    >>> round(m.flight_s, 1), m.hover_s, round(m.energy_kj, 3)
    (30.0, 60.0, 13.89)
    """
    t0 = time.perf_counter()
    uav = RotaryWing() if model is None else model
    if not isinstance(uav, RotaryWing):
        raise ParameterError("model", model, "must be a RotaryWing")
    if d2d is None:
        d2d = bool(getattr(stops_in_order, "d2d", False))
    pts = as_visiting_order(stops_in_order)
    v = uav.max_range_speed if speed is None else _number("speed", speed)
    if v > uav.tip_speed:
        raise ParameterError("speed", speed, f"must be <= U_tip = {uav.tip_speed} m/s")
    route = np.vstack([instance.origin, pts] + ([instance.origin[None, :]] if closed and len(pts) else []))
    leg_length = np.linalg.norm(np.diff(route, axis=0), axis=1)
    p_fly, p_hover = float(uav.power(v)), uav.hover_power
    leg_time = leg_length / v
    leg_energy = p_fly * leg_time
    hover = hover_times(instance, pts, hover_s, d2d=bool(d2d))
    stop_energy = p_hover * hover
    cov = verify(instance, pts, d2d=bool(d2d))
    rule = hover_s.describe() if isinstance(hover_s, ServiceDemand) else f"{hover_s} s per SP"
    return Mission(
        stops=readonly(pts),
        closed=bool(closed),
        d2d=bool(d2d),
        speed=v,
        flight_power=p_fly,
        hover_power=p_hover,
        leg_length=readonly(leg_length),
        leg_time=readonly(leg_time),
        leg_energy=readonly(leg_energy),
        stop_hover_s=readonly(hover),
        stop_energy=readonly(stop_energy),
        energy_j=float(leg_energy.sum() + stop_energy.sum()),
        flight_s=float(leg_time.sum()),
        hover_s=float(hover.sum()),
        status=Status.FEASIBLE if cov.all_served else Status.INCOMPLETE,
        n_unserved=cov.n_unserved,
        hover_rule=rule,
        runtime=time.perf_counter() - t0,
        stats={"stops": int(pts.shape[0]), "legs": int(leg_length.shape[0]),
               "users": instance.n, "unserved": cov.n_unserved},
    )


def mission_columns(
    instance: Instance,
    stops_in_order: Any,
    *,
    speed: float | None = None,
    hover_s: Hover = DEFAULT_HOVER,
    d2d: bool | None = None,
    model: RotaryWing | None = None,
) -> dict[str, float]:
    """The two bench.compare columns of a row: ``energy_kj`` and ``mission_s`` (flight plus
    hover), from :func:`mission` with these settings (open path)."""
    m = mission(instance, stops_in_order, speed=speed, hover_s=hover_s, d2d=d2d, model=model)
    return {"energy_kj": m.energy_kj, "mission_s": m.mission_s}


def hover_from_args(hover_s: float | None, demand_mbit: float | None) -> Hover:
    """The hover rule of the command line's ``--hover-s`` / ``--demand-mbit`` (at most one of
    the two; neither: DEFAULT_HOVER)."""
    if hover_s is not None and demand_mbit is not None:
        raise ParameterError("--hover-s", hover_s, "give --hover-s or --demand-mbit, not both")
    if hover_s is not None:
        if not (math.isfinite(hover_s) and hover_s >= 0):
            raise ParameterError("--hover-s", hover_s, "must be a number >= 0 (seconds)")
        return float(hover_s)
    if demand_mbit is not None:
        if not (math.isfinite(demand_mbit) and demand_mbit > 0):
            raise ParameterError("--demand-mbit", demand_mbit, "must be a number > 0")
        return ServiceDemand(bits=demand_mbit * 1e6)
    return DEFAULT_HOVER
