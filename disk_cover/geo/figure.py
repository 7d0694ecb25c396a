"""The picture of a field mission (matplotlib, no display needed): users, coverage disks,
no-fly zones, the flown route with its detours, the stops and the depot, in kilometres
east and north of the depot on the mission's CRS."""

from __future__ import annotations

import os

import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from disk_cover.geo.mission import FieldMission

__all__ = ["save_mission_figure"]


def save_mission_figure(m: FieldMission, path: str | os.PathLike[str], *, title: str | None = None) -> None:
    """Draw ``m`` and write it as a PNG."""
    inst = m.scenario.instance
    o = np.asarray(inst.origin)
    km = 1e-3
    fig = Figure(figsize=(9.0, 7.0), dpi=110)
    ax = fig.add_subplot(1, 1, 1)
    r = float(inst.radius) if inst.radius is not None else float(inst.max_radius)
    disks = [Circle(tuple((s - o) * km), r * km) for s in m.stops]
    ax.add_collection(PatchCollection(disks, facecolor="#2ca02c", alpha=0.08, edgecolor="#2ca02c", linewidth=0.6))
    zones = [Polygon((zone[0] - o) * km, closed=True) for zone in inst.no_fly]
    ax.add_collection(PatchCollection(zones, facecolor="#d62728", alpha=0.35, edgecolor="#d62728", linewidth=1.2))
    for zone, name in zip(inst.no_fly, m.scenario.zone_names, strict=True):
        cx, cy = (zone[0][:-1].mean(axis=0) - o) * km
        ax.annotate(name, (cx, cy), ha="center", va="center", fontsize=8, color="#7f0000")
    u = (np.asarray(inst.users) - o) * km
    ax.plot(u[:, 0], u[:, 1], ".", color="#1f77b4", markersize=2.5, label=f"users ({inst.n})")
    route = (m.route - o) * km
    ax.plot(route[:, 0], route[:, 1], "-", color="black", linewidth=0.9, label=f"route {m.length / 1e3:.2f} km")
    detour = route[m.stop_of < 0][1:]
    if m.closed:
        detour = detour[:-1]
    ax.plot(detour[:, 0], detour[:, 1], "o", markerfacecolor="none", color="#ff7f0e", markersize=5, label=f"detour waypoints ({detour.shape[0]})")
    s = (m.stops - o) * km
    ax.plot(s[:, 0], s[:, 1], "D", color="#d62728", markersize=3.5, label=f"stops ({s.shape[0]})")
    ax.plot([0.0], [0.0], "s", color="black", markersize=7, label="depot")
    ax.set_aspect("equal")
    ax.set_xlabel(f"km east of the depot ({inst.crs})")
    ax.set_ylabel("km north of the depot")
    ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    ax.set_title(title or f"{inst.name}: {s.shape[0]} stops ({m.cover.status.name}), R = {r:.0f} m, H = {inst.altitude:g} m", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
