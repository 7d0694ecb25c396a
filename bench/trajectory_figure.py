"""``python -m bench.trajectory_figure [--instance data/X.json] [--out results/trajectory.png]``:
the shortest hover trajectory with its service disks beside the paper's K-means trajectory.

Left: :func:`disk_cover.shortest_trajectory` (hover, open, the mode given); its stops and
the disk of radius r_n around every user. Right: :func:`heuristics.kmeans.kmeans_plan`'s
final trajectory for the same instance and mode. Titles give the lengths and stop counts.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from disk_cover.cli import ArgumentParser, run
from disk_cover.instance.model import Instance, load_instance
from disk_cover.path.trajectory import shortest_trajectory

__all__ = ["trajectory_figure", "main"]

PROG = "python -m bench.trajectory_figure"


def _panel(ax, inst: Instance, stops: np.ndarray, title: str) -> None:
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    disks = [
        Circle((float(x), float(y)), float(r))
        for (x, y), r in zip(inst.users, inst.radii, strict=False)
    ]
    ax.add_collection(
        PatchCollection(
            disks, facecolor="tab:blue", alpha=0.06, edgecolor="tab:blue", linewidth=0.3
        )
    )
    ax.scatter(inst.users[:, 0], inst.users[:, 1], s=4, c="k", label="users")
    path = np.vstack([inst.origin[None, :], stops])
    ax.plot(path[:, 0], path[:, 1], "-", c="tab:red", lw=1.4, label="trajectory")
    ax.scatter(stops[:, 0], stops[:, 1], s=22, c="tab:red", marker="s", label="stops", zorder=3)
    ax.scatter(
        [inst.origin[0]],
        [inst.origin[1]],
        s=60,
        c="tab:green",
        marker="*",
        label="origin",
        zorder=4,
    )
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)


def trajectory_figure(inst: Instance, out: Path, *, d2d: bool = True, seed: int = 0) -> Path:
    """Draw the two trajectories side by side and save a PNG (Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from heuristics.kmeans import kmeans_plan

    res = shortest_trajectory(inst, service="hover", d2d=d2d, seed=seed)
    plan = kmeans_plan(inst, d2d=d2d, seed=seed)
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.4), sharex=True, sharey=True)
    _panel(
        axes[0],
        inst,
        res.points,
        f"shortest_trajectory (hover): {res.length:.0f} m, {res.points.shape[0]} stops",
    )
    _panel(
        axes[1],
        inst,
        plan.stops,
        f"K-means (the paper's): {plan.length:.0f} m, {plan.stops.shape[0]} stops",
    )
    axes[0].legend(loc="upper right", fontsize=7)
    fig.suptitle(f"{inst.name} ({'d2d' if d2d else 'strict'}, {inst.n} users)", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(out)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog=PROG, description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("--instance", default="data/paper-hppp-pairs-s2-n40.json")
    p.add_argument("--strict", action="store_true", help="strict service (default d2d)")
    p.add_argument("--out", default="results/trajectory.png", help="the PNG to write (default results/trajectory.png; the docs copy is docs/trajectory.png)")
    args = p.parse_args(argv)
    path = trajectory_figure(load_instance(args.instance), Path(args.out), d2d=not args.strict)
    print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
