"""Drawing one plan the way the paper's Figs. 4 to 7 do (matplotlib, no display needed).

Legend (the paper's, Fig. 4): D2D pairs as small hollow circles joined by their link, pink
when the initial trajectory serves them and black otherwise; SPs as red diamonds; added SPs
as stars (labelled with their strategy E, C, D or F); coverage circles in green; the initial
trajectory red dotted, the final trajectory black dotted; the origin as a black square.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from disk_cover.files import atomic_save_figure
from disk_cover.instance.model import Instance
from disk_cover.plan import Plan

__all__ = ["plot_plan", "save_plan_figure", "plan_title"]

PINK = "#e377c2"


def plan_title(plan: Plan) -> str:
    """A one-line summary: method, K, SP counts, L_i and L_f."""
    k = plan.params.get("K")
    head = f"{plan.method}" + (f", K = {k}" if k is not None else "")
    return (
        f"{head}: {plan.n_stops} SPs ({len(plan.added)} added), "
        f"$L_i$ = {plan.initial_length:.1f} m, $L_f$ = {plan.length:.1f} m"
    )


def _draw_users(ax: Axes, instance: Instance, plan: Plan) -> None:
    """Coverage circles of the final SPs, D2D links, served / unserved / via-partner users."""
    users = instance.users
    served0 = np.asarray(plan.initial_coverage.served)
    # coverage circles of the final SPs (the common radius, or the largest per-user one)
    r = instance.radius if instance.radius is not None else float(instance.radii.max())
    circles = [Circle((float(x), float(y)), r) for x, y in plan.stops]
    ax.add_collection(
        PatchCollection(circles, facecolor="none", edgecolor="green", linewidth=0.8, alpha=0.8)
    )
    # D2D links
    if instance.pairs.shape[0]:
        links = [users[list(pr)] for pr in instance.pairs]
        ax.add_collection(LineCollection(links, colors="0.5", linewidths=0.6))
    ax.scatter(
        users[served0, 0],
        users[served0, 1],
        s=18,
        facecolors="none",
        edgecolors=PINK,
        linewidths=1.0,
        label="DUs served by the initial trajectory",
    )
    ax.scatter(
        users[~served0, 0],
        users[~served0, 1],
        s=18,
        facecolors="none",
        edgecolors="black",
        linewidths=1.0,
        label="DUs not served by it",
    )
    if plan.d2d:
        via = np.asarray(plan.coverage.via_partner)
        if via.any():
            ax.scatter(
                users[via, 0],
                users[via, 1],
                s=40,
                marker="x",
                color="0.3",
                linewidths=0.8,
                label="served through the D2D partner",
            )


def _draw_trajectories(ax: Axes, plan: Plan) -> None:
    """The initial (dotted red) and final (dotted black) trajectories and the initial SPs."""
    init = plan.initial_trajectory
    final = plan.final_trajectory
    ax.plot(
        init[:, 0],
        init[:, 1],
        linestyle=":",
        color="red",
        linewidth=1.4,
        label=f"initial trajectory, $L_i$ = {plan.initial_length:.1f} m",
    )
    ax.plot(
        final[:, 0],
        final[:, 1],
        linestyle=(0, (1, 3)),
        color="black",
        linewidth=1.4,
        label=f"final trajectory, $L_f$ = {plan.length:.1f} m",
    )
    ax.scatter(
        plan.initial_stops[:, 0],
        plan.initial_stops[:, 1],
        marker="D",
        s=36,
        color="red",
        zorder=5,
        label="SPs",
    )


def _draw_added(ax: Axes, instance: Instance, plan: Plan) -> None:
    """The added SPs, each labelled with its strategy, and the origin."""
    if plan.added:
        added = plan.added_stops
        ax.scatter(
            added[:, 0],
            added[:, 1],
            marker="*",
            s=140,
            color="darkorange",
            edgecolors="black",
            linewidths=0.5,
            zorder=6,
            label="added SPs",
        )
        for a in plan.added:
            ax.annotate(
                a.strategy.value,
                (float(a.point[0]), float(a.point[1])),
                textcoords="offset points",
                xytext=(5, 5),
                fontsize=8,
            )
    ax.scatter(
        [instance.origin[0]],
        [instance.origin[1]],
        marker="s",
        s=36,
        color="black",
        zorder=6,
        label="origin",
    )


def _frame(ax: Axes, instance: Instance, plan: Plan, title: str | None) -> None:
    """Limits (the region, padded), labels, title and legend."""
    reg = instance.region
    assert reg is not None
    pad = 0.05 * max(reg[2] - reg[0], reg[3] - reg[1], 1.0)
    ax.set_xlim(reg[0] - pad, reg[2] + pad)
    ax.set_ylim(reg[1] - pad, reg[3] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(plan_title(plan) if title is None else title, fontsize=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3, fontsize=7, frameon=False)


def plot_plan(
    instance: Instance, plan: Plan, ax: Axes | None = None, title: str | None = None
) -> Axes:
    """Draw ``plan`` over ``instance`` on ``ax`` (a new figure's axes when None); returns ax."""
    if ax is None:
        ax = Figure(figsize=(6.4, 6.4)).add_subplot()
    _draw_users(ax, instance, plan)
    _draw_trajectories(ax, plan)
    _draw_added(ax, instance, plan)
    _frame(ax, instance, plan, title)
    return ax


def save_plan_figure(
    instance: Instance,
    plan: Plan,
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    dpi: int = 120,
) -> Path:
    """Draw one plan into a PNG at ``path``; returns the path.

    The folder of ``path`` must exist (ParameterError otherwise: nothing here creates
    folders). The figure goes to a temporary file renamed over ``path``
    (:func:`disk_cover.files.atomic_save_figure`): never half-written, and a symlink at
    ``path`` is replaced, its target untouched."""
    fig = Figure(figsize=(6.4, 6.4))
    plot_plan(instance, plan, fig.add_subplot(), title=title)
    fig.tight_layout()
    return atomic_save_figure(fig, Path(path), dpi=dpi, bbox_inches="tight")
