"""``python -m bench.figures [--out docs/figures]``: figures like the paper's Figs. 4 to 7.

Writes, with matplotlib (no display needed), into ``--out``:

    fig4_scenarios.png   four distributions of D2D pairs in the paper's setting, one per case
                         of section 4.1: (a) case 1, full coverage after K-means thanks to
                         D2D (strategy 1); (b) full coverage by the initial SPs alone;
                         (c) case 2, SPs added on the initial trajectory (E only); (d)
                         case 3, SPs added off it (C, D or F), the trajectory changes
    fig5_strip.png       the strip-based waypoints baseline of [7] on the Figs. 6-7 instance
    fig6_k3_k4.png       K-means with K = 3 and K = 4 on that instance
    fig7_k5.png          K = 5 on it
    table.md             L_i, L_f and SP counts on our instances of the paper's setting next
                         to the paper's own numbers (the table is printed too)

The instances are ``disk_cover.generate.paper_setting`` (2 km x 2 km, H = 100 m,
R = 400 m, origin (0, 0), 20 D2D pairs at 10-50 m); the seeds shown are found by a
deterministic search (the first seed giving each case) and named in the titles and the
table. K-means runs in the paper's d2d mode; the strip baseline covers strictly.

The paper's numbers ("Trajectory Planning Based on K-Means in UAV-Assisted Networks with
Underlaid D2D Communications", section 4.2, Figs. 5 and 7): the strip baseline L = 8000 m;
K-means with K = 5, L_i = L_f = 3822.9 m, on their (unpublished) instance.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from disk_cover.instance.generate import paper_setting
from disk_cover.instance.model import Instance
from disk_cover.plan import Plan, Strategy
from disk_cover.plot import plot_plan
from disk_cover.status import Status
from heuristics.greedy import greedy_plan
from heuristics.kmeans import kmeans_plan
from heuristics.strip import strip_plan

__all__ = ["main", "case_of", "find_scenarios", "summary_table", "PAPER"]

PAPER = {"strip_L": 8000.0, "kmeans_K": 5, "kmeans_L_i": 3822.9, "kmeans_L_f": 3822.9}
"""The paper's reported numbers (section 4.2, Figs. 5 and 7)."""

CASES = {
    "d2d": "(a) Case 1: full coverage after K-means through D2D",
    "full": "(b) Full coverage by the initial SPs",
    "on": "(c) Case 2: SPs added, trajectory unchanged (E)",
    "off": "(d) Case 3: SPs added, trajectory changes (C/D/F)",
}


def case_of(plan: Plan) -> str:
    """Which case of section 4.1 a K-means plan shows: "full" (the initial SPs cover every
    user), "d2d" (no SP added, some user served through its partner), "on" (only E added)
    or "off" (some C, D or F added)."""
    if not plan.added:
        return "d2d" if plan.coverage.n_via_partner else "full"
    if all(a.strategy is Strategy.E for a in plan.added):
        return "on"
    return "off"


def find_scenarios(
    *, seeds: Sequence[int] = range(200), ks: Sequence[int] = (3, 4, 5)
) -> dict[str, tuple[Instance, Plan, int]]:
    """The first (seed, K) of the paper's setting (HPPP) that shows each case.

    Like the paper's panels, each is a simple instance of its case: "d2d" with one or two
    users that only need their partner (Fig. 4(a)), "on" with its E's leaving L_f = L_i,
    "on" and "off" with at most two added SPs. A case with no such (seed, K) falls back to
    its first (seed, K)."""
    found: dict[str, tuple[Instance, Plan, int]] = {}
    fallback: dict[str, tuple[Instance, Plan, int]] = {}
    for seed in seeds:
        inst = paper_setting(seed=seed)
        for k in ks:
            plan = kmeans_plan(inst, k=k, seed=seed, d2d=True)
            case = case_of(plan)
            if case in found:
                continue
            fallback.setdefault(case, (inst, plan, seed))
            if case == "on" and abs(plan.length - plan.initial_length) > 1e-6:
                continue
            if case == "d2d" and plan.coverage.n_via_partner > 2:
                continue
            if case in ("on", "off") and len(plan.added) > 2:
                continue
            found[case] = (inst, plan, seed)
        if len(found) == len(CASES):
            break
    return {c: found.get(c, fallback[c]) for c in CASES if c in found or c in fallback}


def find_k_instance(*, seeds: Sequence[int] = range(200)) -> int:
    """The first seed whose K = 5 initial SPs serve everyone (as in the paper's Fig. 7,
    L_i = L_f) while K = 3 and K = 4 need added SPs (Fig. 6)."""
    for seed in seeds:
        inst = paper_setting(seed=seed)
        k5 = kmeans_plan(inst, k=5, seed=seed, d2d=True)
        if k5.added:
            continue
        if all(kmeans_plan(inst, k=k, seed=seed, d2d=True).added for k in (3, 4)):
            return seed
    return 0


def _panels(plans: Sequence[tuple[Instance, Plan, str]], path: Path, cols: int) -> Path:
    rows = (len(plans) + cols - 1) // cols
    fig = Figure(figsize=(6.0 * cols, 6.0 * rows))
    for i, (inst, plan, title) in enumerate(plans):
        plot_plan(inst, plan, fig.add_subplot(rows, cols, i + 1), title=title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    return path


def _title(prefix: str, plan: Plan, seed: int) -> str:
    k = plan.params.get("K")
    kk = f", K = {k}" if k is not None else ""
    return (
        f"{prefix}\nseed {seed}{kk}: {plan.n_stops} SPs ({len(plan.added)} added), "
        f"$L_i$ = {plan.initial_length:.1f} m, $L_f$ = {plan.length:.1f} m"
    )


def _fmt(values: Sequence[float], digits: int = 1) -> str:
    arr = np.asarray(values, dtype=float)
    return f"{arr.mean():.{digits}f} [{arr.min():.{digits}f}, {arr.max():.{digits}f}]"


def summary_table(
    seeds: Sequence[int], *, distribution: str = "hppp", milp: bool = True
) -> tuple[str, list[dict[str, object]]]:
    """Markdown table of mean [min, max] SPs, L_i and L_f per method over ``seeds`` of the
    paper's setting, with the paper's numbers beside; also the raw rows."""
    solve: Callable[..., object] | None = None
    if milp:
        try:
            from disk_cover.cover.milp import solve_milp as solve
        except ImportError:  # the exact solver is optional here
            solve = None
    methods: dict[str, Callable[[Instance, int], Plan]] = {
        "K-means, K swept from 3 (d2d)": lambda inst, s: kmeans_plan(inst, seed=s, d2d=True),
        "K-means, K = 3 (d2d)": lambda inst, s: kmeans_plan(inst, k=3, seed=s, d2d=True),
        "K-means, K = 4 (d2d)": lambda inst, s: kmeans_plan(inst, k=4, seed=s, d2d=True),
        "K-means, K = 5 (d2d)": lambda inst, s: kmeans_plan(inst, k=5, seed=s, d2d=True),
        "strip-based waypoints [7] (strict)": lambda inst, s: strip_plan(inst),
        "greedy set cover (d2d)": lambda inst, s: greedy_plan(inst, d2d=True),
        "greedy set cover (strict)": lambda inst, s: greedy_plan(inst, d2d=False),
    }
    paper = {
        "K-means, K = 5 (d2d)": f"L_i = L_f = {PAPER['kmeans_L_i']} m (their instance)",
        "strip-based waypoints [7] (strict)": f"L = {PAPER['strip_L']:.0f} m (their instance)",
    }
    rows: list[dict[str, object]] = []
    per: dict[str, list[Plan]] = {name: [] for name in methods}
    optimum: dict[bool, list[float]] = {True: [], False: []}
    proven = True
    for seed in seeds:
        inst = paper_setting(seed=seed, distribution=distribution)
        for name, make in methods.items():
            plan = make(inst, seed)
            assert plan.all_served, (name, seed)
            per[name].append(plan)
            rows.append(
                {
                    "seed": seed,
                    "method": name,
                    "K": plan.params.get("K"),
                    "SPs": plan.n_stops,
                    "L_i": plan.initial_length,
                    "L_f": plan.length,
                    "status": plan.status.name,
                }
            )
        if solve is not None:
            for d2d in (True, False):
                res: Any = solve(inst, d2d=d2d, time_limit=60.0)
                optimum[d2d].append(float(res.objective))
                proven = proven and res.status is Status.OPTIMAL
    lines = [
        f"Paper's setting ({distribution}, 20 D2D pairs, 2 km x 2 km, R = 400 m, origin (0, 0)), "
        f"seeds {seeds[0]}..{seeds[-1]} ({len(seeds)} instances); mean [min, max].",
        "",
        "| method | SPs | L_i (m) | L_f (m) | paper's numbers |",
        "|---|---|---|---|---|",
    ]
    for name, plans in per.items():
        lines.append(
            f"| {name} | {_fmt([p.n_stops for p in plans], 2)} | {_fmt([p.initial_length for p in plans])} "
            f"| {_fmt([p.length for p in plans])} | {paper.get(name, '')} |"
        )
    what = "exact optimum" if proven else "best MILP cover (not all proven optimal)"
    for d2d, label in ((True, "d2d"), (False, "strict")):
        if optimum[d2d]:
            lines.append(
                f"| {what} of (P1), {label} (solve_milp) | {_fmt(optimum[d2d], 2)} | | | |"
            )
    return "\n".join(lines), rows


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m bench.figures", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--out", default="results/figures", help="folder for the PNGs and table.md (default results/figures/; the docs copy is docs/figures/)")
    parser.add_argument(
        "--seeds", type=int, default=20, help="instances per distribution in the table"
    )
    parser.add_argument(
        "--no-milp", action="store_true", help="leave the exact optimum out of the table"
    )
    return parser


def _figures(
    out: Path, found: dict[str, Any], inst: Instance, seed: int, by_k: dict[int, Plan], strip: Plan
) -> list[Path]:
    """Figs. 4 (scenarios), 5 (strip), 6 (K = 3, 4) and 7 (K = 5) as PNGs in ``out``."""
    written: list[Path] = []
    panels = [
        (found[c][0], found[c][1], _title(CASES[c], found[c][1], found[c][2]))
        for c in CASES
        if c in found
    ]
    written.append(_panels(panels, out / "fig4_scenarios.png", cols=2))

    written.append(
        _panels(
            [
                (
                    inst,
                    strip,
                    _title("Strip-based waypoints [7] (cf. Fig. 5, L = 8000 m)", strip, seed),
                )
            ],
            out / "fig5_strip.png",
            cols=1,
        )
    )
    written.append(
        _panels(
            [
                (inst, by_k[k], _title(f"K-means, K = {k} (cf. Fig. 6)", by_k[k], seed))
                for k in (3, 4)
            ],
            out / "fig6_k3_k4.png",
            cols=2,
        )
    )
    written.append(
        _panels(
            [
                (
                    inst,
                    by_k[5],
                    _title("K-means, K = 5 (cf. Fig. 7, L_i = L_f = 3822.9 m)", by_k[5], seed),
                )
            ],
            out / "fig7_k5.png",
            cols=1,
        )
    )

    return written


def _figure_lines(seed: int, by_k: dict[int, Plan], strip: Plan) -> list[str]:
    """The table of the Figs. 5-7 plans next to the paper's numbers."""
    fig_lines = [
        f"Figs. 5-7 instance: paper_setting(seed={seed}).",
        "",
        "| method | SPs | L_i (m) | L_f (m) | paper's numbers (their instance) |",
        "|---|---|---|---|---|",
    ]
    for k, plan in by_k.items():
        note = f"K = 5: L_i = L_f = {PAPER['kmeans_L_i']} m" if k == 5 else ""
        fig_lines.append(
            f"| K-means, K = {k} | {plan.n_stops} | {plan.initial_length:.1f} | {plan.length:.1f} | {note} |"
        )
    fig_lines.append(
        f"| strip [7] | {strip.n_stops} | {strip.initial_length:.1f} | {strip.length:.1f} | L = {PAPER['strip_L']:.0f} m |"
    )
    return fig_lines


def _scenario_lines(found: dict[str, Any]) -> list[str]:
    """The table of the Fig. 4 scenario panels."""
    scen_lines = [
        "Fig. 4 scenarios:",
        "",
        "| panel | seed | K | SPs | added (strategies) | via D2D | L_i (m) | L_f (m) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c in CASES:
        if c in found:
            _, p, s = found[c]
            strategies = "".join(a.strategy.value for a in p.added) or "-"
            scen_lines.append(
                f"| {CASES[c]} | {s} | {p.params['K']} | {p.n_stops} | {len(p.added)} ({strategies}) "
                f"| {p.coverage.n_via_partner} | {p.initial_length:.1f} | {p.length:.1f} |"
            )
        else:
            scen_lines.append(f"| {CASES[c]} | not found in seeds 0..199 | | | | | | |")
    return scen_lines


def _write_table(args: argparse.Namespace, out: Path, text: str) -> Path:
    """``out/table.md``: the tables under the command that made them and the paper's source."""
    cmd = "python -m bench.figures" + (f" --out {args.out}" if args.out != "results/figures" else "")
    if args.seeds != 20:
        cmd += f" --seeds {args.seeds}"
    md = out / "table.md"
    cite = (
        "The paper's numbers: \"Trajectory Planning Based on K-Means in UAV-Assisted Networks "
        "with Underlaid D2D Communications\", section 4.2, Fig. 5 (strip, L = 8000 m) and Fig. 7 "
        "(K = 5, L_i = L_f = 3822.9 m), on the paper's own instance, which is not published.\n\n"
    )
    md.write_text(f"<!-- made by `{cmd}` -->\n\n{cite}{text}", encoding="utf-8")
    return md


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    found = find_scenarios()
    seed = find_k_instance()
    inst = paper_setting(seed=seed)
    by_k = {k: kmeans_plan(inst, k=k, seed=seed, d2d=True) for k in (3, 4, 5)}
    strip = strip_plan(inst)
    written = _figures(out, found, inst, seed, by_k, strip)
    fig_lines = _figure_lines(seed, by_k, strip)
    scen_lines = _scenario_lines(found)
    seeds = list(range(args.seeds))
    tables = [
        summary_table(seeds, distribution=d, milp=not args.no_milp)[0]
        for d in ("hppp", "clustered")
    ]
    text = "\n\n".join(["\n".join(fig_lines), "\n".join(scen_lines), *tables]) + "\n"
    written.append(_write_table(args, out, text))
    sys.stdout.write(text)
    for path in written:
        sys.stdout.write(f"wrote {path}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
