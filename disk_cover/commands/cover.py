"""``python -m disk_cover cover INSTANCE [--fast] [--d2d] [--out PLAN]``: a cover of one
instance, exact (:func:`disk_cover.solve_milp`, the default) or fast
(:func:`disk_cover.fast_cover`), verified, written as a plan file (stops only: no order)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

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

PROG = "python -m disk_cover cover"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="The fewest stop points that serve every user.")
    p.add_argument("instance", metavar="INSTANCE", help="the instance JSON file")
    p.add_argument("--fast", action="store_true",
                   help="fast_cover (10^5-10^6 users; proven bound, maybe not optimal) instead of the exact MILP")
    add_mode(p)
    p.add_argument("--time-limit", type=float, default=None, metavar="S", help="seconds (default: none)")
    p.add_argument("--seed", type=int, default=0, help="seed of fast_cover (default 0)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    add_out_file(p, "the cover as a plan file")
    args = p.parse_args(argv)
    positive("--time-limit (s)", args.time_limit)
    check_out_file(args.out)
    inst, ref = load(args.instance)
    from disk_cover.planfile import PlanFile
    from disk_cover.verify import verify

    res: Any
    if args.fast:
        from disk_cover.cover.fast import fast_cover

        res = fast_cover(inst, d2d=args.d2d, time_limit=args.time_limit, seed=args.seed,
                         progress=not args.quiet)
        method = "fast"
    else:
        from disk_cover.cover.milp import solve_milp

        res = solve_milp(inst, d2d=args.d2d, time_limit=args.time_limit)
        method = "milp-exact"
    stops = np.asarray(res.stops, dtype=np.float64).reshape(-1, 2)
    ok = verify(inst, stops, d2d=args.d2d).all_served
    print(f"{args.instance}: {stops.shape[0]} SPs, proven bound {res.bound:g}, {res.status.name}, "
          f"{res.runtime:.2f} s, verified {'yes' if ok else 'NO'}")
    mode = "d2d" if args.d2d else "strict"
    write_plan(args.out, PlanFile(stops, mode=mode, method=method, instance=ref,
                                  meta={"status": res.status.name, "bound": float(res.bound)}))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
