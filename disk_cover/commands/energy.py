"""``python -m disk_cover energy INSTANCE PLAN [--speed V] [--hover-s S] [--json]``: the
mission energy of a plan file (:func:`disk_cover.energy.mission`, open path from the
origin) along its ``refined`` path when it has one (``--own`` for its own order), in kJ."""

from __future__ import annotations

import json
from collections.abc import Sequence

from disk_cover.cli import ArgumentParser, run
from disk_cover.commands.common import add_mode, load, positive

PROG = "python -m disk_cover energy"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="The mission energy of a plan (rotary-wing model).")
    p.add_argument("instance", metavar="INSTANCE", help="the instance JSON file")
    p.add_argument("plan", metavar="PLAN", help="the plan JSON file")
    p.add_argument("--own", action="store_true", help="price the plan's own order, not its refined path")
    add_mode(p)
    p.add_argument("--speed", type=float, default=None, metavar="M_PER_S",
                   help="mission speed, m/s (default: the maximum-range speed)")
    p.add_argument("--hover-s", type=float, default=None, metavar="S", help="hover seconds per stop")
    p.add_argument("--demand-mbit", type=float, default=None, metavar="MBIT",
                   help="per-user demand, Mbit (default 10 Mbit at 1 MHz)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    positive("--speed (m/s)", args.speed)
    from disk_cover.energy.mission import hover_from_args, mission
    from disk_cover.planfile import load_plan

    inst, _ = load(args.instance)
    plan = load_plan(args.plan)
    stops = plan.own_stops if args.own or plan.refined is None else plan.refined
    d2d = args.d2d or plan.mode == "d2d"
    m = mission(inst, stops, speed=args.speed, hover_s=hover_from_args(args.hover_s, args.demand_mbit), d2d=d2d)
    out = {"energy_kj": m.energy_kj, "mission_s": m.mission_s, "flight_s": m.flight_s,
           "hover_s": m.hover_s, "length_m": float(m.leg_length.sum()), "stops": int(stops.shape[0]),
           "speed_m_per_s": m.speed, "path": "own" if stops is plan.own_stops else "refined"}
    print(json.dumps(out) if args.json else
          f"{out['energy_kj']:.2f} kJ: {out['length_m']:.1f} m at {m.speed:.2f} m/s "
          f"({m.flight_s:.0f} s) + {m.hover_s:.0f} s hovering at {out['stops']} SPs ({out['path']} path)")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
