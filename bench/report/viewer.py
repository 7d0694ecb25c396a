"""The plan viewer: one plotly figure per (instance, mode) of a run's saved plans.

What it draws, from the plan files and the instance (nothing here plans or refines):

- the users (grey dots) and their D2D pairs (segments);
- per method, one legend entry that toggles all of its layers: the flown trajectory from
  the origin (solid), the method's own trajectory through its own stops (dotted; the
  nearest-SP rule for a plan without an order, as the run scored it), the flown
  stops (hover: the stop's index in visiting order, the users it serves, its hover time),
  the coverage disks around them (the common radius R, or the largest per-user radius,
  said in the title), users left unserved (red crosses), and a fleet's routes when the plan
  holds them (one colour per UAV);
- no-fly zones (plan or instance ``no_fly``) as red polygons.

Which users a stop serves: those in its disk (the toolkit's coverage kernel), and in d2d mode
those in no disk whose D2D partner is in it (:func:`disk_cover.verify` on the flown stops, the
independent check, not the method that made them). A fly-by plan serves along its path, so
its stops list no users.
With the shortest trajectory (``trajectory``) and the paper's K-means (``kmeans``) both in
the run, they are drawn side by side (the others beside the trajectory, hidden until
toggled); else one panel, every method. Above ``MAX_DRAWN_USERS`` users a seeded uniform
sample is drawn, and the figure says so; the counts in the hover are always of every user.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bench.report.planview import PlanView
from bench.report.style import color_of, hover_list, route_color, xy
from disk_cover.geometry import nearest_order
from disk_cover.instance.model import Instance
from disk_cover.verify import verify

__all__ = ["MAX_DRAWN_USERS", "BESIDE", "plan_figure", "served_by_stop"]

MAX_DRAWN_USERS = 5000
"""Users drawn per instance at most (above: a uniform sample, seed 0)."""

BESIDE = ("trajectory", "kmeans")
"""The two methods drawn side by side: the proven-optimal trajectory and the paper's K-means."""


def served_by_stop(instance: Instance, flown: NDArray[np.float64], d2d: bool) -> tuple[
    list[NDArray[np.int64]], list[NDArray[np.int64]], NDArray[np.int64]
]:
    """Per flown stop, the users in its disk (a user in several disks is at each) and, in d2d
    mode, the users in no disk served through a D2D partner in this one; and the unserved
    users. The disks by :func:`disk_cover.cover.coverage.coverage_matrix` (the toolkit's one
    coverage kernel), the served and unserved users by :func:`disk_cover.verify`."""
    from disk_cover.cover.coverage import coverage_matrix

    cov = verify(instance, flown, d2d=d2d)
    m = flown.shape[0]
    if m == 0:
        return [], [], cov.unserved
    mat = coverage_matrix(instance, flown).tocsc()
    direct = [np.sort(mat.indices[mat.indptr[k] : mat.indptr[k + 1]]).astype(np.int64) for k in range(m)]
    through = np.nonzero(cov.via_partner)[0]
    partners = instance.partner[through]
    via = [through[np.isin(partners, direct[k])] for k in range(m)]
    return direct, via, cov.unserved


def drawn_users(instance: Instance) -> NDArray[np.int64]:
    """The users drawn: all, or a uniform sample of MAX_DRAWN_USERS (seed 0), sorted."""
    if instance.n <= MAX_DRAWN_USERS:
        return np.arange(instance.n, dtype=np.int64)
    rng = np.random.default_rng(0)
    return np.sort(rng.choice(instance.n, MAX_DRAWN_USERS, replace=False)).astype(np.int64)


def _users_traces(instance: Instance, axes: Sequence[tuple[str, str]]) -> list[dict[str, Any]]:
    shown = drawn_users(instance)
    keep = np.zeros(instance.n, dtype=bool)
    keep[shown] = True
    pairs = instance.pairs[keep[instance.pairs].all(axis=1)] if instance.pairs.shape[0] else instance.pairs
    seg_x: list[float | None] = []
    seg_y: list[float | None] = []
    for i, j in pairs:
        a, b = instance.users[i], instance.users[j]
        seg_x += [round(float(a[0]), 1), round(float(b[0]), 1), None]
        seg_y += [round(float(a[1]), 1), round(float(b[1]), 1), None]
    out: list[dict[str, Any]] = []
    for n, (xa, ya) in enumerate(axes):
        first = n == 0
        if len(pairs):
            out.append({"type": "scatter", "mode": "lines", "x": seg_x, "y": seg_y, "xaxis": xa,
                        "yaxis": ya, "name": "D2D pairs", "legendgroup": "pairs", "showlegend": first,
                        "line": {"color": "#999", "width": 1}, "hoverinfo": "skip"})
        x, y = xy(instance.users[shown])
        out.append({"type": "scatter", "mode": "markers", "x": x, "y": y, "xaxis": xa, "yaxis": ya,
                    "name": "users", "legendgroup": "users", "showlegend": first,
                    "marker": {"color": "#666", "size": 4}, "customdata": shown.tolist(),
                    "hovertemplate": "user %{customdata}<extra></extra>"})
        ox, oy = xy(instance.origin.reshape(1, 2))
        out.append({"type": "scatter", "mode": "markers", "x": ox, "y": oy, "xaxis": xa, "yaxis": ya,
                    "name": "origin", "legendgroup": "origin", "showlegend": first,
                    "marker": {"color": "black", "symbol": "square", "size": 9},
                    "hovertemplate": "origin<extra></extra>"})
    return out


def _stop_text(plan: PlanView, k: int, direct: NDArray[np.int64], via: NDArray[np.int64]) -> str:
    x, y = plan.flown[k]
    hover = "-" if plan.hover_s is None else f"{plan.hover_s[k]:.1f} s"
    lines = [
        f"<b>{plan.method}</b> stop {k} (visit {k + 1} of {plan.flown.shape[0]}) at ({x:.1f}, {y:.1f})",
    ]
    if plan.service == "flyby":
        lines.append("fly-by plan: users are served along the path")
    else:
        lines.append(f"covers {direct.size} users: {hover_list(direct)}")
    if via.size:
        lines.append(f"serves {via.size} more through their D2D partner: {hover_list(via)}")
    lines.append(f"hover time {hover}")
    return "<br>".join(lines)


def _method_traces(
    plan: PlanView, instance: Instance | None, axes: tuple[str, str], visible: bool
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The traces and disk shapes of one plan (one legend group)."""
    xa, ya = axes
    color = color_of(plan.method)
    vis: bool | str = True if visible else "legendonly"
    common = {"xaxis": xa, "yaxis": ya, "legendgroup": plan.method, "visible": vis}
    origin = instance.origin if instance is not None else np.zeros(2)
    fx, fy = xy(np.vstack([origin, plan.flown]))
    own = plan.own
    if own is None:  # no order of its own: the nearest-SP rule stood in for it in the run
        own = plan.plan.stops[nearest_order(origin, plan.plan.stops)] if plan.plan.stops.size else plan.plan.stops
    ox, oy = xy(np.vstack([origin, own]))
    traces: list[dict[str, Any]] = [
        {"type": "scatter", "mode": "lines", "x": fx, "y": fy, "name": plan.method, "showlegend": True,
         "line": {"color": color, "width": 2}, "hoverinfo": "skip", **common},
        {"type": "scatter", "mode": "lines+markers", "x": ox, "y": oy,
         "name": f"{plan.method}: own path" + (" (nearest-SP rule)" if plan.own is None else ""),
         "showlegend": False, "line": {"color": color, "width": 1, "dash": "dot"},
         "marker": {"size": 5, "symbol": "circle-open", "color": color}, "hoverinfo": "skip", **common},
    ]
    shapes: list[dict[str, Any]] = []
    if instance is not None and plan.service != "flyby":
        direct, via, unserved = served_by_stop(instance, plan.flown, plan.mode == "d2d")
        texts = [_stop_text(plan, k, direct[k], via[k]) for k in range(plan.flown.shape[0])]
        r = float(instance.radii.max())  # the common radius, or the largest per-user one
        for px, py in plan.flown:
            shapes.append({"type": "circle", "xref": xa, "yref": ya, "x0": px - r, "x1": px + r,
                           "y0": py - r, "y1": py + r, "legendgroup": plan.method, "visible": vis,
                           "showlegend": False, "line": {"color": color, "width": 1},
                           "fillcolor": color, "opacity": 0.12, "layer": "below"})
        if unserved.size:
            ux, uy = xy(instance.users[unserved])
            traces.append({"type": "scatter", "mode": "markers", "x": ux, "y": uy,
                           "name": f"{plan.method}: unserved", "showlegend": False,
                           "marker": {"color": "red", "symbol": "x", "size": 9},
                           "customdata": unserved.tolist(),
                           "hovertemplate": "user %{customdata}: NOT served<extra></extra>", **common})
    else:
        texts = [_stop_text(plan, k, np.zeros(0, np.int64), np.zeros(0, np.int64))
                 for k in range(plan.flown.shape[0])]
    sx, sy = xy(plan.flown)
    traces.append({"type": "scatter", "mode": "markers", "x": sx, "y": sy, "name": f"{plan.method}: stops",
                   "showlegend": False, "marker": {"color": color, "size": 10, "symbol": "diamond",
                                                   "line": {"color": "white", "width": 1}},
                   "text": texts, "hovertemplate": "%{text}<extra></extra>", "meta": "stops", **common})
    for u, route in enumerate(plan.routes):
        rx, ry = xy(route)
        traces.append({"type": "scatter", "mode": "lines+markers", "x": rx, "y": ry,
                       "name": f"{plan.method}: UAV {u + 1}", "showlegend": True,
                       "line": {"color": route_color(u), "width": 2}, "marker": {"size": 5},
                       "hovertemplate": f"{plan.method}: UAV {u + 1}<extra></extra>", **common})
    return traces, shapes


def _no_fly(zones: Sequence[NDArray[np.float64]], axes: Sequence[tuple[str, str]]) -> list[dict[str, Any]]:
    out = []
    for n, (xa, ya) in enumerate(axes):
        x: list[float | None] = []
        y: list[float | None] = []
        for z in zones:
            zx, zy = xy(np.vstack([z, z[:1]]))
            x += [*zx, None]
            y += [*zy, None]
        out.append({"type": "scatter", "mode": "lines", "fill": "toself", "x": x, "y": y, "xaxis": xa,
                    "yaxis": ya, "name": "no-fly zones", "legendgroup": "no-fly", "showlegend": n == 0,
                    "line": {"color": "#c00", "width": 1}, "fillcolor": "rgba(200,0,0,0.18)",
                    "hovertemplate": "no-fly zone<extra></extra>"})
    return out


def plan_figure(
    instance_name: str,
    mode: str,
    plans: Sequence[PlanView],
    instance: Instance | None,
    extras: Mapping[str, Any],
    rows: Mapping[str, Mapping[str, Any]],
) -> dict[str, Any]:
    """The figure (plotly JSON: data and layout) of one (instance, mode); ``rows`` by method."""
    from bench.report.style import panel_layout

    methods = [p.method for p in plans]
    beside = all(m in methods for m in BESIDE)
    axes = [("x", "y"), ("x2", "y2")] if beside else [("x", "y")]
    shown = set(BESIDE) & set(methods) or {methods[0]}
    data: list[dict[str, Any]] = _users_traces(instance, axes) if instance is not None else []
    zones = [z for p in plans for z in p.no_fly] or [
        np.asarray(z, dtype=np.float64) for z in extras.get("no_fly") or []
    ]
    if zones:
        data += _no_fly(zones, axes)
    shapes: list[dict[str, Any]] = []
    for p in plans:
        on = axes[1] if beside and p.method == BESIDE[1] else axes[0]
        traces, disks = _method_traces(p, instance, on, p.method in shown)
        data += traces
        shapes += disks
    layout = panel_layout(instance_name, mode, instance, beside, rows)
    layout["shapes"] = shapes
    return {"data": data, "layout": layout}
