"""``python -m disk_cover trajectory INSTANCE [--service flyby] [--d2d] [--closed] [--out
PLAN]``: the shortest trajectory found (:func:`disk_cover.shortest_trajectory`) with its
proven length bound, checked by :func:`disk_cover.check_trajectory`, written as a plan (its
points in visiting order)."""

from __future__ import annotations

from collections.abc import Sequence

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

PROG = "python -m disk_cover trajectory"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="The shortest trajectory that serves every user, with its proven bound.")
    p.add_argument("instance", metavar="INSTANCE", help="the instance JSON file")
    p.add_argument("--service", choices=("hover", "flyby"), default="hover",
                   help="hover: served at stops; flyby: served from any point of a leg (default hover)")
    add_mode(p)
    p.add_argument("--closed", action="store_true", help="return to the origin (default: open path)")
    p.add_argument("--time-limit", type=float, default=None, metavar="S", help="seconds (default: the deterministic budget)")
    p.add_argument("--seed", type=int, default=0, help="seed of LKH and the kicks (default 0)")
    add_out_file(p, "the trajectory as a plan file")
    args = p.parse_args(argv)
    positive("--time-limit (s)", args.time_limit)
    check_out_file(args.out)
    inst, ref = load(args.instance)
    from disk_cover.path.trajectory import shortest_trajectory
    from disk_cover.planfile import PlanFile
    from disk_cover.verify_trajectory import check_trajectory

    res = shortest_trajectory(inst, service=args.service, d2d=args.d2d, closed=args.closed,
                              time_limit=args.time_limit, seed=args.seed)
    ok = check_trajectory(inst, res.points, service=args.service, d2d=args.d2d, closed=args.closed).ok
    bound = "-" if res.bound is None else f"{res.bound:.1f} m"
    print(f"{args.instance}: {res.length:.1f} m, proven bound {bound}, {res.status.name}, "
          f"{res.points.shape[0]} points, {res.runtime:.2f} s, checked {'yes' if ok else 'NO'}")
    pts = np.asarray(res.points, dtype=np.float64)
    write_plan(args.out, PlanFile(pts, order=np.arange(pts.shape[0], dtype=np.int64),
                                  mode="d2d" if args.d2d else "strict", method="trajectory",
                                  instance=ref, service=args.service,
                                  meta={"status": res.status.name, "length": res.length,
                                        "length_bound": res.bound, "closed": args.closed}))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
