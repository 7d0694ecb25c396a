"""``python -m bench.pareto --instances FILE... --out DIR``: the SP / length Pareto front and
the mission energy of each instance.

Per instance and mode (``--modes``, default strict and d2d) it builds the front with
:func:`disk_cover.energy.build_front`: the exact MILP's cover, the paper's K-means plans (the
whole K sweep), the strip baseline, the greedy cover and the path-aware covers of k SPs,
every plan pathed, refined and verified, the dominated ones dropped. Each point is priced with
the default mission (maximum-range speed of ``RotaryWing()``, hover by
:data:`disk_cover.energy.DEFAULT_HOVER`, or ``--speed``, ``--hover-s``, ``--demand-mbit``).

It writes, after every instance (atomically, so an interrupted run keeps what it finished):

    DIR/fronts.json   [{"instance", "mode", "points": [{"stops": [[x, y], ...] in visiting
                      order, "length", "energy_kj", "n_stops", "mission_s", "source"}, ...],
                      "min_stops", "min_stops_status", "baselines": {...}}, ...]
    DIR/fronts.csv    one row per front point
    DIR/<instance>-<mode>.png   SP count against length, energy as colour

and prints, per instance and mode, the front, the point of least energy, and the energy of
the paper's K-means plan (``kmeans_plan(instance, d2d=...)``, its own trajectory) and of the
strip baseline (``strip_plan``, its own trajectory).

A bad instance file or option: one line on stderr, exit status 2 (the other instances go on).
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from disk_cover.cli import ArgumentParser, comma_list, run
from disk_cover.energy import (
    DEFAULT_HOVER,
    Front,
    RotaryWing,
    build_front,
    mission,
)
from disk_cover.energy.mission import Hover, hover_from_args
from disk_cover.errors import ParameterError
from disk_cover.files import atomic_save_figure, atomic_write_text, inside, safe_name
from disk_cover.instance.model import Instance

PROG = "python -m bench.pareto"
MODES = ("strict", "d2d")
CSV_COLUMNS = ["instance", "mode", "n_stops", "length", "energy_kj", "mission_s", "source"]


def default_sources() -> list[tuple[str, Callable[[Instance, bool], Any]]]:
    """The plan sources beside the MILP: the K-means sweep, strip, greedy, and the shortest
    trajectory (``disk_cover.shortest_trajectory``, hover, open: the front's short end)."""
    from disk_cover.path.trajectory import shortest_trajectory
    from heuristics import greedy_plan, kmeans_plan, strip_plan

    return [
        ("kmeans", lambda inst, d2d: kmeans_plan(inst, d2d=d2d).sweep),
        ("strip", lambda inst, d2d: strip_plan(inst)),
        ("greedy", lambda inst, d2d: greedy_plan(inst, d2d=d2d)),
        ("shortest", lambda inst, d2d: shortest_trajectory(inst, d2d=d2d)),
    ]


def baselines(
    instance: Instance, d2d: bool, *, speed: float | None, hover_s: Hover
) -> dict[str, dict[str, Any]]:
    """The paper's K-means plan and the strip baseline, each flown two ways, as bench.compare
    reports them: its own path (its SPs in its own order, unrefined: ``length``,
    ``energy_kj``) and the toolkit's path through the same SPs (best order, then SOCP
    refinement: ``toolkit_length``, ``toolkit_energy_kj``)."""
    from bench.harness.methods import Cover
    from bench.harness.paths import best_path
    from disk_cover.status import Status
    from heuristics import kmeans_plan, strip_plan

    out: dict[str, dict[str, Any]] = {}
    for name, plan in (
        ("kmeans", kmeans_plan(instance, d2d=d2d)),
        ("strip", strip_plan(instance)),
    ):
        m = mission(instance, plan, speed=speed, hover_s=hover_s, d2d=d2d)
        rec = {"n_stops": plan.n_stops, "length": plan.length, "energy_kj": m.energy_kj,
               "mission_s": m.mission_s, "verified": plan.all_served,
               "toolkit_length": None, "toolkit_energy_kj": None}
        if plan.all_served:
            cover = Cover(np.asarray(plan.stops, dtype=np.float64), True, Status.FEASIBLE, None, 0.0)
            flown = best_path(instance, d2d, cover, None)
            rec["toolkit_length"] = flown.length
            rec["toolkit_energy_kj"] = mission(instance, flown.stops, speed=speed, hover_s=hover_s,
                                               d2d=d2d).energy_kj
        out[name] = rec
    return out


# --------------------------------------------------------------------------- output
def front_record(front: Front, base: dict[str, dict[str, Any]]) -> dict[str, Any]:
    best = front.best_energy if front.points else None
    return {
        "instance": front.instance,
        "mode": front.mode,
        "points": [
            {
                "stops": p.stops.tolist(),
                "length": p.length,
                "energy_kj": p.energy_j / 1e3,
                "n_stops": p.n_stops,
                "mission_s": p.mission.mission_s,
                "source": p.source,
            }
            for p in front.points
        ],
        "min_stops": front.min_stops,
        "min_stops_status": front.min_stops_status.name,
        "best_energy_index": None if best is None else front.points.index(best),
        "baselines": base,
        "tried": [{"n_stops": n, "length": length, "source": src} for n, length, src in front.tried],
        "runtime_s": front.runtime,
        "stats": dict(front.stats),
    }


def fronts_csv(records: Sequence[dict[str, Any]]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    for rec in records:
        for p in rec["points"]:
            w.writerow({"instance": rec["instance"], "mode": rec["mode"],
                        **{k: p[k] for k in CSV_COLUMNS[2:]}})
    return buf.getvalue()


def save_front_figure(front: Front, base: dict[str, dict[str, Any]], path: Path) -> None:
    """SP count against length, energy as colour; the baselines as labelled crosses.
    Written to a temporary file and renamed (atomic)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    xs = [p.length for p in front.points]
    ys = [p.n_stops for p in front.points]
    energy = [p.energy_j / 1e3 for p in front.points] + [b["energy_kj"] for b in base.values()]
    lo, hi = min(energy), max(energy)
    if front.tried:
        ax.scatter([t[1] for t in front.tried], [t[0] for t in front.tried], s=14, c="0.75",
                   zorder=1, label="dominated plans (refined)")
    ax.step(xs, ys, where="post", color="0.5", zorder=1)
    sc = ax.scatter(xs, ys, c=energy[: len(xs)], cmap="viridis", vmin=lo, vmax=hi, s=60, zorder=2,
                    label="front")
    for name, b in base.items():
        ax.scatter([b["length"]], [b["n_stops"]], c=[b["energy_kj"]], cmap="viridis",
                   vmin=lo, vmax=hi, marker="X", s=90, edgecolors="k", zorder=3)
        ax.annotate(name, (b["length"], b["n_stops"]), textcoords="offset points", xytext=(6, 4))
    fig.colorbar(sc, ax=ax, label="mission energy (kJ)")
    ax.margins(x=0.1, y=0.1)
    ax.set_xlabel("trajectory length L (m)")
    ax.set_ylabel("stop points M")
    ax.set_title(f"{front.instance} ({front.mode})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    try:
        atomic_save_figure(fig, path, dpi=110, bbox_inches="tight")
    finally:
        plt.close(fig)


def report(rec: dict[str, Any]) -> str:
    """The lines printed for one instance and mode."""
    lines = [f"{rec['instance']} ({rec['mode']}): minimum SPs {rec['min_stops']} "
             f"({rec['min_stops_status']}), {len(rec['points'])} front points"]
    for i, p in enumerate(rec["points"]):
        star = "  <- least energy" if i == rec["best_energy_index"] else ""
        lines.append(f"  M = {p['n_stops']:3d}  L = {p['length']:8.1f} m  E = "
                     f"{p['energy_kj']:7.2f} kJ  T = {p['mission_s']:6.1f} s  "
                     f"[{p['source']}]{star}")
    for name, b in rec["baselines"].items():
        toolkit = ("" if b["toolkit_length"] is None else
                   f"; toolkit path L = {b['toolkit_length']:8.1f} m  E = {b['toolkit_energy_kj']:7.2f} kJ")
        lines.append(f"  {name:>6}: M = {int(b['n_stops']):3d}  own path L = {b['length']:8.1f} m  E = "
                     f"{b['energy_kj']:7.2f} kJ  T = {b['mission_s']:6.1f} s{toolkit}")
    return "\n".join(lines)


# --------------------------------------------------------------------------- command line
def _parser(prog: str) -> ArgumentParser:
    p = ArgumentParser(prog=prog, description="Pareto fronts of SP count against length, with energy.")
    p.add_argument("--instances", nargs="+", required=True, metavar="FILE", help="instance JSON files")
    p.add_argument("--out", default="results/pareto", metavar="DIR", help="output folder (default results/pareto/)")
    p.add_argument("--modes", type=comma_list("--modes", MODES), default=list(MODES), metavar="A,B",
                   help="comma-separated, of: strict, d2d (default both)")
    p.add_argument("--time-limit", type=float, default=60.0, help="seconds of the exact MILP (default 60)")
    p.add_argument("--path-time-limit", type=float, default=None,
                   help="seconds of each ordering (default: plan_path's own)")
    p.add_argument("--extra-stops", type=int, default=6,
                   help="path-aware covers up to max(M* + this, the reference's SPs) (default 6)")
    p.add_argument("--rounds", type=int, default=2,
                   help="path-aware passes, each around the then shortest trajectory (default 2)")
    p.add_argument("--speed", type=float, default=None,
                   help="cruise speed m/s (default: the maximum-range speed, 18.3 m/s)")
    p.add_argument("--hover-s", type=float, default=None,
                   help="fixed hover seconds per SP (default: the per-user demand rule)")
    p.add_argument("--demand-mbit", type=float, default=None,
                   help=f"per-user demand in Mbit for the hover rule (default {DEFAULT_HOVER.bits / 1e6:g})")
    p.add_argument("--no-report", action="store_true",
                   help="skip the page DIR/report.html (default: write it)")
    return p


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from bench.harness.output import check_writable
    from disk_cover.instance.model import load_instance

    args = _parser(prog).parse_args(argv)
    for flag, value in (("--time-limit", args.time_limit), ("--path-time-limit", args.path_time_limit)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ParameterError(flag, value, "must be a number > 0 (seconds)")
    for flag, count in (("--extra-stops", args.extra_stops), ("--rounds", args.rounds)):
        if count < 0:
            raise ParameterError(flag, count, "must be an integer >= 0")
    hover = hover_from_args(args.hover_s, args.demand_mbit)
    uav = RotaryWing()
    if args.speed is not None and not (0 < args.speed <= uav.tip_speed):
        raise ParameterError("--speed", args.speed, f"must be in (0, {uav.tip_speed}] m/s")
    out = Path(args.out)
    check_writable(out)
    instances = [load_instance(f) for f in dict.fromkeys(args.instances)]  # all checked first
    out.mkdir(parents=True, exist_ok=True)
    print(f"RotaryWing(): hover {uav.hover_power:.2f} W, maximum-range speed "
          f"{uav.max_range_speed:.2f} m/s ({float(uav.power(uav.max_range_speed)):.2f} W), "
          f"maximum-endurance speed {uav.max_endurance_speed:.2f} m/s "
          f"({float(uav.power(uav.max_endurance_speed)):.2f} W)")
    records: list[dict[str, Any]] = []
    sources = default_sources()
    for instance in instances:
        for mode in args.modes:
            d2d = mode == "d2d"
            front = build_front(instance, d2d=d2d, sources=sources, time_limit=args.time_limit,
                                extra_stops=args.extra_stops, rounds=args.rounds,
                                path_time_limit=args.path_time_limit,
                                speed=args.speed, hover_s=hover)
            base = baselines(instance, d2d, speed=args.speed, hover_s=hover)
            rec = front_record(front, base)
            records.append(rec)
            if front.points:
                name = safe_name(f"{instance.name}-{mode}") + ".png"
                save_front_figure(front, base, inside(out, name))
            atomic_write_text(out / "fronts.json", json.dumps(records, indent=1) + "\n")
            atomic_write_text(out / "fronts.csv", fronts_csv(records))
            print(report(rec), flush=True)
    page = ""
    if records and not args.no_report:
        from bench.report import write_report

        page = f", {write_report(out)}"
    print(f"wrote {out}/fronts.json, fronts.csv{page} and one figure per instance and mode with a front")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
