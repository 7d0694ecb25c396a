"""``python -m bench.kmeans_scale [--n N,...] [--process hppp|thomas] [--modes strict,d2d]
[--seed S] [--plan-seed S] [--time-limit S] [--out DIR] [--quiet]``: the paper's K-means
(:func:`heuristics.kmeans_plan`, K swept from 3 as the paper does) at city scale.

Per size: one instance of :func:`disk_cover.instance.generate.large` (about N users in the
paper's 2 km square, R = 400 m, D2D pairs; the same instance for both modes). Per mode, in a
fresh spawned child (so that the peak memory, ``ru_maxrss``, is the plan's own, generation
included), one ``kmeans_plan(instance, d2d=..., seed=--plan-seed, time_limit=...)``:

seconds     wall-clock seconds of the call (the machine's load beside it: ``load``, the
            1-minute load average when the child started; the figure is only comparable
            between runs at similar load)
cpu_s       CPU seconds of the child during the call (less sensitive to the load)
K           the K of the plan returned, ``sweep`` how many K were tried, ``added`` the SPs
            step 4 added over the whole sweep
stops       the plan's SP count, ``length`` its L_f (m), ``status`` FEASIBLE / INCOMPLETE
verified    ``disk_cover.verify`` on the plan's stops, run again here (code that did not
            compute them) in the plan's mode
peak_mb     the child's peak resident memory (MB)

The rows are printed as they finish and written to ``--out`` (default
``results/kmeans_scale/``: results.md, results.json, results.csv). Exit status 0 when every
plan is verified, 1 otherwise, 2 on bad input.
"""

from __future__ import annotations

import os
import resource
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bench.harness.executor import in_child
from bench.harness.output import check_writable
from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import ParameterError
from disk_cover.files import atomic_write_text, write_json_csv

__all__ = ["main", "plan_case"]

PROG = "python -m bench.kmeans_scale"
COLUMNS = ("process", "users", "mode", "seconds", "cpu_s", "load", "K", "sweep", "added",
           "stops", "length", "status", "verified", "peak_mb")  # fmt: skip
MODES = ("strict", "d2d")


def plan_case(
    process: str, n: int, seed: int, d2d: bool, plan_seed: int, time_limit: float | None
) -> dict[str, Any]:
    """One K-means plan of the ``large`` instance (process, n, seed), in this process."""
    from disk_cover.instance.generate import large
    from disk_cover.verify import verify
    from heuristics.kmeans import kmeans_plan

    inst = large(process, n, seed=seed, pairs=True)
    load = os.getloadavg()[0]
    t0, c0 = time.perf_counter(), time.process_time()
    plan = kmeans_plan(inst, d2d=d2d, seed=plan_seed, time_limit=time_limit)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    ok = verify(inst, plan.stops, d2d=d2d).all_served
    return {"users": inst.n, "seconds": seconds, "cpu_s": cpu, "load": load,
            "K": plan.params["K"], "sweep": len(plan.sweep) or 1,
            "added": sum(len(p.added) for p in plan.sweep or (plan,)),
            "stops": plan.n_stops, "length": plan.length, "status": plan.status.name,
            "verified": ok,
            "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}  # fmt: skip




def _fmt(v: Any, c: str) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "NO"
    if c in ("seconds", "cpu_s", "load"):
        return f"{v:.1f}"
    if c in ("peak_mb", "length"):
        return f"{v:.0f}"
    return str(v)


def _table(rows: list[dict[str, Any]]) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(r.get(c), c) for c in COLUMNS) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _sizes(text: str) -> list[int]:
    try:
        sizes = [int(v) for v in text.split(",")]
    except ValueError:
        raise ParameterError("--n", text, "must be comma-separated user counts") from None
    if not sizes or min(sizes) < 1:
        raise ParameterError("--n", text, "user counts must be >= 1")
    return sizes


def _modes(text: str) -> list[str]:
    modes = text.split(",")
    bad = [m for m in modes if m not in MODES]
    if bad:
        raise ParameterError(
            "--modes", text, f"unknown mode {bad[0]!r} (known: {', '.join(MODES)})"
        )
    return modes


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from disk_cover.instance.generate import LARGE_PROCESSES

    p = ArgumentParser(prog=prog, description="The paper's K-means at 10^4-10^6 users.")
    p.add_argument("--n", default="100000", help="users, comma-separated (default 100000)")
    p.add_argument("--process", default="hppp", choices=list(LARGE_PROCESSES),
                   help="the users' point process (default hppp)")  # fmt: skip
    p.add_argument(
        "--modes", default="strict,d2d", help="coverage modes, comma-separated (default strict,d2d)"
    )
    p.add_argument("--seed", type=int, default=3, help="the instance's seed (default 3)")
    p.add_argument("--plan-seed", type=int, default=0, help="kmeans_plan's seed (default 0)")
    p.add_argument("--time-limit", type=float, default=None,
                   help="kmeans_plan's time limit in seconds (default none)")  # fmt: skip
    p.add_argument("--out", default="results/kmeans_scale",
                   help="folder for results.md/.json/.csv (default results/kmeans_scale)")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="print only the final table")
    args = p.parse_args(argv)
    sizes, modes = _sizes(args.n), _modes(args.modes)
    if args.time_limit is not None and not args.time_limit > 0:
        raise ParameterError("--time-limit", args.time_limit, "must be > 0 seconds")
    out = Path(args.out)
    check_writable(out)
    rows: list[dict[str, Any]] = []
    for n in sizes:
        for mode in modes:
            row = {"process": args.process, "mode": mode}
            row.update(
                in_child(plan_case,
                    args.process, n, args.seed, mode == "d2d", args.plan_seed, args.time_limit
                )
            )
            rows.append(row)
            if not args.quiet:
                print(
                    " ".join(f"{c}={_fmt(row.get(c), c)}" for c in COLUMNS),
                    file=sys.stderr,
                    flush=True,
                )
            write_json_csv(
                out, [{c: r.get(c) for c in COLUMNS} for r in rows], COLUMNS, allow_nan=True
            )
            atomic_write_text(out / "results.md", _table(rows))
    print(_table(rows), end="")
    return 0 if all(r["verified"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
