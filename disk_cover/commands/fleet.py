"""``python -m disk_cover fleet INSTANCE --battery-kj E``: routes on one charge each.

Plans with :func:`disk_cover.fleet.plan_fleet` and prints one line per route (stops, length,
duration, energy) and the plan's objective, bound and check. ``--out`` writes the plan as
JSON, ``--figure`` the routes figure (one colour per UAV); both are checked writable before
any work. A user no sortie can serve on one charge is one line on stderr, exit status 2.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from disk_cover.cli import ArgumentParser, fail
from disk_cover.files import atomic_write_text
from disk_cover.fleet import DEFAULT_HOVER_S, OBJECTIVES, check_fleet, plan_fleet
from disk_cover.instance.model import load_instance

PROG = "python -m disk_cover fleet"
MODES = ("strict", "d2d")


def _parser(prog: str) -> ArgumentParser:
    p = ArgumentParser(prog=prog, description="Closed routes from the depot, each on one charge, "
                       "that serve every user: the fewest, or the least makespan of k UAVs.")
    p.add_argument("instance", help="instance JSON file")
    p.add_argument("--battery-kj", type=float, required=True,
                   help="usable energy of one charge, kJ (required)")
    p.add_argument("--mode", default="strict", help="strict or d2d (default strict)")
    p.add_argument("--objective", default="fleet",
                   help=f"{' or '.join(OBJECTIVES)} (default fleet)")
    p.add_argument("--uavs", type=int, default=None,
                   help="UAVs: required with makespan; with fleet an upper limit (default none)")
    p.add_argument("--speed", type=float, default=None,
                   help="cruise speed, m/s (default: the maximum-range speed)")
    p.add_argument("--hover-s", type=float, default=DEFAULT_HOVER_S,
                   help=f"hover per stop point, seconds (default {DEFAULT_HOVER_S:g})")
    p.add_argument("--time-limit", type=float, default=None,
                   help="seconds for the whole plan (default none: a fixed budget of work)")
    p.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    p.add_argument("--out", default=None, help="write the plan as JSON to this file (default none)")
    p.add_argument("--figure", default=None,
                   help="write the routes figure to this file, .png or .pdf (default none)")
    p.add_argument("--quiet", action="store_true", help="print only the summary line")
    return p


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from bench.harness.output import check_writable

    args = _parser(prog).parse_args(argv)
    if args.mode not in MODES:
        fail(prog, f"--mode {args.mode!r}: must be one of {', '.join(MODES)}")
    for flag, path in (("--out", args.out), ("--figure", args.figure)):
        if path is not None:
            check_writable(Path(path).resolve().parent, flag)
    inst = load_instance(args.instance)
    res = plan_fleet(inst, battery_j=args.battery_kj * 1e3, d2d=args.mode == "d2d",
                     speed=args.speed, hover_s=args.hover_s, uavs=args.uavs,
                     objective=args.objective, time_limit=args.time_limit, seed=args.seed)
    check = check_fleet(inst, res)
    if not args.quiet:
        for k, r in enumerate(res.routes):
            print(f"route {k + 1}: {r.shape[0]} SPs, {res.lengths_m[k]:.1f} m, "
                  f"{res.durations_s[k]:.1f} s, {res.energies_j[k] / 1e3:.2f} kJ")
    print(f"{args.instance}: {res.status}, {res.n_routes} routes (bound {res.bounds.fleet}), "
          f"makespan {res.makespan_s:.1f} s (bound {res.bounds.makespan(res.uavs):.1f} s for "
          f"{res.uavs} UAVs), {res.energy_j / 1e3:.2f} kJ, {res.runtime:.2f} s, "
          f"check {'ok' if check.ok else 'FAILED: ' + '; '.join(check.problems)}")
    if args.out is not None:
        atomic_write_text(args.out, json.dumps({
            "instance": args.instance, "mode": args.mode, "objective": res.kind,
            "status": str(res.status), "battery_j": res.model.battery_j,
            "speed_m_s": res.model.speed, "hover_s": res.model.hover_s,
            "routes": [r.tolist() for r in res.routes],
            "energies_j": res.energies_j.tolist(), "durations_s": res.durations_s.tolist(),
            "fleet_bound": res.bounds.fleet, "makespan_bound_s": res.bounds.makespan(res.uavs),
            "check_ok": check.ok,
        }, indent=1) + "\n")
    if args.figure is not None:
        from disk_cover.fleet.plot import save_routes_figure

        save_routes_figure(inst, res, args.figure)
    return 0 if check.ok else 1


if __name__ == "__main__":
    from disk_cover.cli import run

    raise SystemExit(run(main, PROG))
