"""A fleet plan's routes, one colour per route (matplotlib, no display needed)."""

from __future__ import annotations

import os

import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from disk_cover.fleet.result import FleetResult
from disk_cover.instance.model import Instance

__all__ = ["plot_routes", "save_routes_figure"]


def plot_routes(instance: Instance, result: FleetResult, title: str | None = None) -> Figure:
    """Users (grey dots, D2D links), every route's stops and closed path in its own colour
    with its coverage circles, the depot as a black square."""
    fig = Figure(figsize=(6.4, 6.4))
    ax = fig.add_subplot()
    u = instance.users
    for i, j in instance.pairs:
        ax.plot(u[[i, j], 0], u[[i, j], 1], color="0.6", lw=0.6, zorder=1)
    ax.scatter(u[:, 0], u[:, 1], s=6 if instance.n > 500 else 12, color="0.35", zorder=2,
               label="users")
    colours = [f"C{i % 10}" for i in range(result.n_routes)]
    o = instance.origin
    for k, (route, c) in enumerate(zip(result.routes, colours, strict=True)):
        walk = np.vstack([o, route, o])
        ax.plot(walk[:, 0], walk[:, 1], color=c, lw=1.6, zorder=3,
                label=f"UAV {k + 1}: {result.energies_j[k] / 1e3:.1f} kJ, {result.durations_s[k]:.0f} s")
        ax.scatter(route[:, 0], route[:, 1], marker="D", s=30, color=c, zorder=4)
        ax.add_collection(PatchCollection(
            [Circle((float(x), float(y)), float(instance.max_radius)) for x, y in route],
            facecolor="none", edgecolor=c, lw=0.6, alpha=0.5, zorder=2))
    ax.scatter([o[0]], [o[1]], marker="s", s=50, color="black", zorder=5, label="depot")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left", fontsize=7, framealpha=0.8)
    m = result.model
    ax.set_title(title or (f"{result.n_routes} routes (bound {result.bounds.fleet}), "
                           f"battery {m.battery_j / 1e3:.1f} kJ, makespan {result.makespan_s:.0f} s"),
                 fontsize=9)
    return fig


def save_routes_figure(instance: Instance, result: FleetResult, path: str | os.PathLike[str],
                       title: str | None = None) -> None:
    """:func:`plot_routes` saved to ``path`` (the format from its suffix)."""
    plot_routes(instance, result, title).savefig(path, dpi=120, bbox_inches="tight")
