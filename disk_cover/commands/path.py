"""``python -m disk_cover path INSTANCE PLAN [--method exact] [--refine] [--out PLAN]``: an open
path from the origin through a plan's stops (:func:`disk_cover.plan_path`), optionally moved
by the SOCP refinement (:func:`disk_cover.refine_path`, coverage kept), written as a plan."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from disk_cover.cli import ArgumentParser, run
from disk_cover.commands.common import (
    add_mode,
    add_out_file,
    check_out_file,
    load,
    positive,
    write_plan,
)

PROG = "python -m disk_cover path"
PATH_METHODS = ("nearest", "ortools", "exact")


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="An open path from the origin through a plan's stops.")
    p.add_argument("instance", metavar="INSTANCE", help="the instance JSON file")
    p.add_argument("plan", metavar="PLAN", help="the plan JSON file (its stops)")
    p.add_argument("--method", choices=PATH_METHODS, default="ortools",
                   help="nearest: the nearest-next rule; ortools: OR-Tools; exact: proven optimal (default ortools)")
    p.add_argument("--refine", action="store_true", help="then move the stops by the SOCP refinement")
    add_mode(p)
    p.add_argument("--time-limit", type=float, default=None, metavar="S", help="seconds (default: the deterministic budget)")
    add_out_file(p, "the plan with its order (and refined stops)")
    args = p.parse_args(argv)
    positive("--time-limit (s)", args.time_limit)
    check_out_file(args.out)
    inst, ref = load(args.instance)
    from disk_cover.planfile import load_plan
    from disk_cover.verify import verify

    plan = load_plan(args.plan)
    from disk_cover.path.plan import plan_path

    res = plan_path(inst.origin, plan.stops, method=args.method, time_limit=args.time_limit)
    proven = ", proven optimal" if res.status.name == "OPTIMAL" else f", {res.status.name}"
    print(f"{args.method} path: {res.length:.1f} m{proven}, {res.runtime:.2f} s")
    refined = None
    if args.refine:
        from disk_cover.refine.socp import refine_path

        ref_res = refine_path(inst, plan.stops, res.order, d2d=args.d2d)
        refined = np.asarray(ref_res.stops)[np.asarray(ref_res.order)]
        print(f"refined: {ref_res.length:.1f} m, verified "
              f"{'yes' if verify(inst, refined, d2d=args.d2d).all_served else 'NO'}")
    mode = "d2d" if args.d2d else "strict"
    write_plan(args.out, replace(plan, order=np.asarray(res.order, dtype=np.int64), mode=mode,
                                 instance=ref, refined=refined))
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
