"""Colours, number lists and panel layouts shared by the report's figures."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bench.harness.methods import METHODS
from disk_cover.instance.model import Instance

__all__ = ["HOVER_USERS", "color_of", "route_color", "hover_list", "xy", "panel_layout"]

PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#17becf", "#bcbd22", "#7f7f7f")  # fmt: skip
ROUTE_PALETTE = ("#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4", "#f032e6",
                 "#469990", "#9a6324", "#800000")  # fmt: skip
HOVER_USERS = 24
"""User indices listed in a stop's hover at most (the count is always of all of them)."""


def color_of(method: str) -> str:
    """One colour per method, the same in every figure (bench.harness.methods' order)."""
    names = list(METHODS)
    i = names.index(method) if method in names else len(names) + sum(map(ord, method))
    return PALETTE[i % len(PALETTE)]


def route_color(uav: int) -> str:
    """One colour per UAV of a fleet."""
    return ROUTE_PALETTE[uav % len(ROUTE_PALETTE)]


def hover_list(users: NDArray[np.int64]) -> str:
    """``3, 8, 12`` or ``3, 8, ... (+40 more)``; ``none`` when empty."""
    if users.size == 0:
        return "none"
    head = ", ".join(str(int(u)) for u in users[:HOVER_USERS])
    more = users.size - HOVER_USERS
    return head + (f", ... (+{more} more)" if more > 0 else "")


def xy(points: NDArray[np.float64]) -> tuple[list[float], list[float]]:
    """x and y lists, rounded to 0.1 m (what the drawing needs; the files keep the rest)."""
    pts = np.round(np.asarray(points, dtype=np.float64).reshape(-1, 2), 1)
    return pts[:, 0].tolist(), pts[:, 1].tolist()


def _panel_title(method: str, row: Mapping[str, Any] | None) -> str:
    if row is None:
        return method
    status = row.get("status")
    length = row.get("path_length")
    gap = row.get("path_gap")
    bits = [str(status)] if status else []
    if isinstance(length, int | float):
        bits.append(f"{length:.1f} m")
    if isinstance(gap, int | float):
        bits.append(f"gap {100 * gap:.2f}%")
    return f"{method}: " + ", ".join(bits)


def _radius_text(instance: Instance | None) -> str:
    if instance is None:
        return "instance not found: users and disks not drawn"
    if instance.user_radii is None:
        return f"{instance.n} users, disks of R = {float(instance.radii.max()):g} m"
    return (f"{instance.n} users, radii {instance.radii.min():.0f}-{instance.radii.max():.0f} m: "
            f"disks drawn at the largest")


def panel_layout(
    name: str, mode: str, instance: Instance | None, beside: bool, rows: Mapping[str, Mapping[str, Any]]
) -> dict[str, Any]:
    """Equal-aspect axes, one or two panels (zoom and pan linked), a title per panel."""
    from bench.report.viewer import BESIDE, MAX_DRAWN_USERS

    sample = instance is not None and instance.n > MAX_DRAWN_USERS
    title = f"{name} ({mode}): {_radius_text(instance)}" + (
        f"; {MAX_DRAWN_USERS} of {instance.n} users drawn (uniform sample, seed 0)"
        if sample and instance is not None else ""
    )
    axis = {"showgrid": True, "zeroline": False, "title": {"text": "x (m)"}}
    yaxis = {**axis, "title": {"text": "y (m)"}}
    layout: dict[str, Any] = {
        "title": {"text": title, "font": {"size": 14}},
        "height": 560,
        "hovermode": "closest",
        "margin": {"l": 50, "r": 20, "t": 90, "b": 40},
        "legend": {"orientation": "h", "y": -0.12},
        "xaxis": {**axis, "domain": [0, 0.48] if beside else [0, 1]},
        "yaxis": {**yaxis, "scaleanchor": "x"},
        "plot_bgcolor": "white",
    }
    if beside:
        layout["xaxis2"] = {**axis, "domain": [0.52, 1], "anchor": "y2", "matches": "x"}
        layout["yaxis2"] = {**yaxis, "anchor": "x2", "matches": "y"}
        others = "<br>(and the others, in the legend)" if len(rows) > 2 else "<br>(the shortest trajectory)"
        heads = [_panel_title(BESIDE[0], rows.get(BESIDE[0])) + others,
                 _panel_title(BESIDE[1], rows.get(BESIDE[1])) + "<br>(the paper's)"]
        layout["annotations"] = [
            {"text": h, "xref": "paper", "yref": "paper", "x": x, "y": 1.0, "yanchor": "bottom",
             "showarrow": False, "font": {"size": 12}}
            for h, x in zip(heads, (0.24, 0.76), strict=True)
        ]
    return layout
