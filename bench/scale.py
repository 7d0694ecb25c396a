"""Covers at scale: ``python -m bench.scale`` prints, per size, process and mode, the SPs of
``fast_cover``, its proven bound, the gap, seconds and the peak memory; optionally the same
for ``solve_milp`` under a time limit (``--milp``, slow).

Each case runs in a child process (``multiprocessing`` with the spawn start method), so the
peak resident memory (``resource.getrusage(RUSAGE_SELF).ru_maxrss`` of the child) belongs
to that case alone. A case is: generate the instance (:func:`disk_cover.instance.generate.large`) and save it
as JSON (not timed), load and validate it (:func:`disk_cover.load_instance`), cover it,
:func:`disk_cover.verify` the cover, plan a path through it (:func:`disk_cover.plan_path`,
nearest-next); "seconds" covers the last four, the peak memory the whole child.

``--small`` runs instead fast_cover against the optima that ``solve_milp`` proves on the
data/ instances of 50 to 500 users (the ratio target of issue 13).
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bench.harness.executor import in_child

__all__ = ["run_case", "main"]


def run_case(method: str, process: str, n: int, d2d: bool, seed: int, time_limit: float | None) -> dict[str, Any]:
    """One case, in this process: generate, cover, verify, path; the figures as a dict."""
    from disk_cover.cover.fast import fast_cover
    from disk_cover.cover.milp import solve_milp
    from disk_cover.instance.generate import large
    from disk_cover.instance.model import load_instance, save_instance
    from disk_cover.path.plan import plan_path
    from disk_cover.verify import verify

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        save_instance(large(process, n, seed=seed, pairs=d2d), Path(tmp) / "large.json")
        t1 = time.perf_counter()
        inst = load_instance(Path(tmp) / "large.json")
    t1, t0 = time.perf_counter(), t1
    if method == "fast":
        res: Any = fast_cover(inst, d2d=d2d, time_limit=time_limit, seed=seed)
    else:
        res = solve_milp(inst, d2d=d2d, time_limit=time_limit)
    t2 = time.perf_counter()
    ok = verify(inst, res.stops, d2d=d2d).all_served
    plan_path(inst.origin, res.stops, method="nearest")
    t3 = time.perf_counter()
    return {
        "method": method, "process": process, "n": inst.n, "mode": "d2d" if d2d else "strict",
        "sps": int(len(res.stops)), "bound": res.bound, "gap": res.gap, "status": res.status.name,
        "verified": ok, "load_s": t1 - t0, "cover_s": t2 - t1, "verify_path_s": t3 - t2,
        "seconds": t3 - t0, "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }




def _row(r: dict[str, Any]) -> str:
    gap = "-" if r["gap"] is None else f"{100 * r['gap']:.1f}%"
    return (f"| {r['method']} | {r['process']} | {r['n']} | {r['mode']} | {r['sps']} | {r['bound']} | "
            f"{gap} | {r['status']} | {r['load_s']:.1f} | {r['cover_s']:.1f} | {r['verify_path_s']:.1f} | "
            f"{r['seconds']:.1f} | {r['peak_mb']:.0f} | {'yes' if r['verified'] else 'NO'} |")


def small(paths: Sequence[str]) -> int:
    """fast_cover against solve_milp's proven optimum on each instance of 50-500 users."""
    from disk_cover.cover.fast import fast_cover
    from disk_cover.cover.milp import solve_milp
    from disk_cover.instance.model import load_instance

    print("| instance | users | mode | optimum | fast SPs | ratio | fast s |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    ratios: list[float] = []
    worst = 0.0
    for path in paths:
        inst = load_instance(path)
        if not 50 <= inst.n <= 500:
            continue
        for d2d in (False, True):
            opt = solve_milp(inst, d2d=d2d)
            if opt.status.name != "OPTIMAL" or opt.objective is None:
                continue
            res = fast_cover(inst, d2d=d2d)
            ratio = res.objective / opt.objective
            ratios.append(ratio)
            worst = max(worst, res.runtime)
            print(f"| {Path(path).stem} | {inst.n} | {'d2d' if d2d else 'strict'} | {opt.objective} | "
                  f"{res.objective} | {ratio:.3f} | {res.runtime:.2f} |", flush=True)
    if ratios:
        print(f"\nmean ratio {sum(ratios) / len(ratios):.4f} over {len(ratios)} cases; "
              f"max ratio {max(ratios):.3f}; slowest {worst:.2f} s")
    return 0


def main(argv: Sequence[str] | None = None, prog: str = "python -m bench.scale") -> int:
    from disk_cover.cli import ArgumentParser, comma_list

    p = ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", type=comma_list("--sizes", item=int), default=[100_000, 1_000_000],
                   metavar="N,N", help="comma-separated user counts (default 100000,1000000: "
                   "minutes and up to 0.5 GB each)")
    p.add_argument("--processes", type=comma_list("--processes", ("hppp", "thomas")),
                   default=["hppp", "thomas"], metavar="A,B", help="comma-separated, of: hppp, thomas (default both)")
    p.add_argument("--modes", type=comma_list("--modes", ("strict", "d2d")), default=["strict", "d2d"],
                   metavar="A,B", help="comma-separated, of: strict, d2d (default both)")
    p.add_argument("--seed", type=int, default=1, help="the instances' seed (default 1)")
    p.add_argument("--time-limit", type=float, default=None, metavar="S",
                   help="fast_cover's time limit, seconds (default: none)")
    p.add_argument("--milp", type=float, default=None, metavar="S",
                   help="also run solve_milp with this time limit, seconds (default: not run)")
    p.add_argument("--small", nargs="*", default=None, metavar="JSON",
                   help="instead: fast_cover vs solve_milp's optimum on these instance files "
                   "(none given: data/*.json)")
    args = p.parse_args(argv)
    if args.small is not None:
        return small(args.small or sorted(str(f) for f in Path("data").glob("*.json")))
    print("| method | process | users | mode | SPs | bound | gap | status | load s | cover s | verify+path s "
          "| seconds | peak MB | verified |")
    print("| --- " * 14 + "|")
    for n in args.sizes:
        for process in args.processes:
            for mode in args.modes:
                print(_row(in_child(run_case, "fast", process, n, mode == "d2d", args.seed, args.time_limit)), flush=True)
                if args.milp is not None:
                    print(_row(in_child(run_case, "milp", process, n, mode == "d2d", args.seed, args.milp)), flush=True)
    return 0


if __name__ == "__main__":
    from disk_cover.cli import run

    sys.exit(run(main, "python -m bench.scale"))
