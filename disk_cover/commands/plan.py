"""``python -m disk_cover plan INSTANCE --out PLAN [--method NAME] [--d2d]``: one whole plan,
as ``bench.compare`` makes each of its rows: the method's stops (default the exact MILP; any
name of :mod:`bench.harness.methods`, or ``NAME=MODULE:FUNCTION``), verified, pathed (own order,
nearest, OR-Tools, exact), refined, priced in energy, held against the proven bounds, and
written as a plan file (``refined`` is the path flown, ``meta`` the row's figures)."""

from __future__ import annotations

from collections.abc import Sequence

from disk_cover.cli import ArgumentParser, run
from disk_cover.commands.common import add_mode, add_out_file, check_out_file, load, positive

PROG = "python -m disk_cover plan"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="Cover, path, refinement and energy: a plan file.")
    p.add_argument("instance", metavar="INSTANCE", help="the instance JSON file")
    p.add_argument("--method", default="milp-exact", metavar="NAME[=MODULE:FUNCTION]",
                   help="the method that places the stops (default milp-exact)")
    add_mode(p)
    p.add_argument("--time-limit", type=float, default=60.0, metavar="S", help="seconds of the method (default 60)")
    p.add_argument("--seed", type=int, default=0, help="seed of stochastic methods (default 0)")
    p.add_argument("--hover-s", type=float, default=None, metavar="S", help="hover seconds per stop")
    p.add_argument("--demand-mbit", type=float, default=None, metavar="MBIT",
                   help="per-user demand, Mbit (default 10 Mbit at 1 MHz)")
    p.add_argument("--speed", type=float, default=None, metavar="M_PER_S",
                   help="mission speed, m/s (default: the maximum-range speed)")
    add_out_file(p, "the plan", required=True)
    args = p.parse_args(argv)
    positive("--time-limit (s)", args.time_limit)
    positive("--speed (m/s)", args.speed)
    check_out_file(args.out)
    from bench.harness.evaluate import Settings, evaluate_mode
    from bench.harness.output import plan_of
    from disk_cover.energy.mission import hover_from_args
    from disk_cover.planfile import save_plan

    hover = hover_from_args(args.hover_s, args.demand_mbit)
    settings = Settings(methods=(args.method,), modes=("d2d" if args.d2d else "strict",),
                        time_limit=args.time_limit, seed=args.seed, speed=args.speed, hover=hover)
    inst, ref = load(args.instance)
    mode = settings.modes[0]
    (row,), covers, pathed = evaluate_mode(inst, mode, settings)
    if row.method not in pathed:
        print(f"{args.instance}: {row.method} FAILED: {row.note}")
        return 1
    save_plan(args.out, plan_of(inst, mode, row, covers[row.method], pathed[row.method][0], ref, hover))
    gap = "-" if row.path_gap is None else f"{100 * row.path_gap:.2f} %"
    print(f"{args.instance} ({mode}) {row.method}: {row.stops} SPs (proven bound {row.lower_bound}), "
          f"own path {row.own_length:.1f} m, toolkit path {row.path_length:.1f} m ({row.path_method}, "
          f"gap {gap}), {row.energy_kj:.2f} kJ, {row.status.name}")
    print(f"wrote {args.out}")
    return 0 if row.verified else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
