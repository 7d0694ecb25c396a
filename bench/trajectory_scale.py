"""``python -m bench.trajectory_scale [--sizes N...] [--process hppp|thomas] [--modes ...]
[--time-limit S] [--seed K] [--baselines METHOD...] [--out DIR]``: the shortest hover
trajectory at 10^4 to 10^6 users against the cover + path pipeline of ``bench.compare``.

Per size: one instance of :func:`disk_cover.instance.generate.large` (about N users in the
paper's 2 km square, R = 400 m, D2D pairs; the same file for both modes), saved as JSON.
Per mode, in a fresh spawned child each (so the peak memory, ``ru_maxrss``, is the case's
own, loading the file included):

trajectory  :func:`disk_cover.shortest_trajectory` (hover, open, the time limit, seed):
            points, length, proven bound, gap, status, seconds (the call), peak MB, and
            ``verified`` = :func:`disk_cover.check_trajectory` on every user, run again here.
baselines   each method's SPs (``bench.harness.methods.run_method``, default ``fast`` and
            ``greedy``) pathed by ``bench.harness.paths.best_path`` exactly as ``bench.compare``
            does (nearest, OR-Tools, exact up to 40 SPs, then the SOCP refinement);
            ``best baseline`` is the shortest of them, and
                saving = (best baseline - length) / best baseline   (> 0: trajectory shorter).

Rows are written as they finish (``--out``: results.md / .json / .csv, and details.json
with the solver's stats and every baseline; atomic writes).
"""

from __future__ import annotations

import json
import resource
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bench.harness.executor import in_child
from disk_cover.cli import ArgumentParser, run
from disk_cover.files import atomic_write_text, write_json_csv

__all__ = ["main", "trajectory_case", "baseline_case"]

PROG = "python -m bench.trajectory_scale"
COLUMNS = ("process", "users", "mode", "points", "length", "bound", "gap", "status", "seconds",
           "peak_mb", "verified", "baseline", "baseline_method", "baseline_stops", "saving")  # fmt: skip


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def trajectory_case(path: str, d2d: bool, time_limit: float | None, seed: int) -> dict[str, Any]:
    """The trajectory row of one instance file and mode, in this process."""
    from disk_cover.instance.model import load_instance
    from disk_cover.path.trajectory import shortest_trajectory
    from disk_cover.verify_trajectory import check_trajectory

    inst = load_instance(path)
    t0 = time.monotonic()
    res = shortest_trajectory(inst, service="hover", d2d=d2d, time_limit=time_limit, seed=seed)
    seconds = time.monotonic() - t0
    ok = check_trajectory(inst, res.points, service="hover", d2d=d2d).ok
    return {"users": inst.n, "points": int(res.points.shape[0]), "length": res.length,
            "bound": res.bound, "gap": res.gap, "status": res.status.name, "seconds": seconds,
            "peak_mb": _peak_mb(), "verified": ok, "stats": dict(res.stats)}  # fmt: skip


def baseline_case(
    method: str, path: str, d2d: bool, time_limit: float | None, seed: int
) -> dict[str, Any]:
    """One method's SPs pathed as bench.compare paths them, in this process."""
    from bench.harness.methods import run_method
    from bench.harness.paths import best_path
    from disk_cover.instance.model import load_instance
    from disk_cover.verify import verify

    inst = load_instance(path)
    t0 = time.monotonic()
    cover = run_method(method, inst, d2d, 60.0 if time_limit is None else time_limit, seed)
    pathed = best_path(inst, d2d, cover, None)
    ok = verify(inst, pathed.stops, d2d=d2d).all_served
    return {"method": method, "stops": int(pathed.stops.shape[0]), "length": pathed.length,
            "path_by": pathed.method, "seconds": time.monotonic() - t0, "peak_mb": _peak_mb(),
            "verified": ok}  # fmt: skip


def _fmt(v: Any, c: str) -> str:
    if v is None:
        return "-"
    if c in ("gap", "saving"):
        return f"{100 * v:+.2f}%" if c == "saving" else f"{100 * v:.1f}%"
    if isinstance(v, bool):
        return "yes" if v else "NO"
    if c in ("peak_mb", "seconds"):
        return f"{v:.0f}" if c == "peak_mb" else f"{v:.1f}"
    return f"{v:.1f}" if isinstance(v, float) else str(v)


def _write(rows: list[dict[str, Any]], out: Path | None) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(r.get(c), c) for c in COLUMNS) + " |" for r in rows]
    table = "\n".join(lines) + "\n"
    if out is not None:
        write_json_csv(out, [{c: r.get(c) for c in COLUMNS} for r in rows], COLUMNS, allow_nan=True)
        atomic_write_text(out / "details.json", json.dumps(rows, indent=1, default=str) + "\n")
        atomic_write_text(out / "results.md", table)
    return table


def _case(process: str, n: int, mode: str, path: str, args: Any) -> dict[str, Any]:
    d2d = mode == "d2d"
    row: dict[str, Any] = {"process": process, "mode": mode}
    row.update(in_child(trajectory_case, path, d2d, args.time_limit, args.seed))
    bases = [in_child(baseline_case, m, path, d2d, args.time_limit, args.seed)
             for m in args.baselines]  # fmt: skip
    row["baselines"] = bases
    good = [b for b in bases if b["verified"]]
    if good:
        best = min(good, key=lambda b: b["length"])
        row.update(baseline=best["length"], baseline_method=best["method"],
                   baseline_stops=best["stops"],
                   saving=(best["length"] - row["length"]) / best["length"])  # fmt: skip
    return row


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog=PROG, description="Shortest trajectories at 10^4-10^6 users.")
    p.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    p.add_argument("--process", default="hppp", choices=["hppp", "thomas"])
    p.add_argument("--modes", nargs="+", default=["strict", "d2d"], choices=["strict", "d2d"])
    p.add_argument("--time-limit", type=float, default=60.0)
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--baselines", nargs="*", default=["fast", "greedy"])
    p.add_argument("--out", default=None)
    args = p.parse_args(argv)
    from disk_cover.instance.generate import large
    from disk_cover.instance.model import save_instance

    out = None if args.out is None else Path(args.out)
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            path = str(Path(tmp) / f"{args.process}-{n}.json")
            save_instance(large(args.process, n, seed=args.seed, pairs=True), path)
            for mode in args.modes:
                rows.append(_case(args.process, n, mode, path, args))
                table = _write(rows, out)
                print(" ".join(f"{c}={_fmt(rows[-1].get(c), c)}" for c in COLUMNS), flush=True)
    print(table)
    return 0 if all(r["verified"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
