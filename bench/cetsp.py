"""``python -m bench.cetsp --instances FILE... [--time-limit S] [--jobs N] [--out DIR] [--no-fill]``:
the close-enough TSP benchmark; ``python -m bench.cetsp --check-tours TOUR.json...`` re-checks
kept tours.

Per Mennell CETSP file (read by :func:`disk_cover.read_cetsp`): the closed fly-by tour of
:func:`disk_cover.shortest_trajectory` (the CETSP convention: from the depot and back), its
proven bound (the branch-and-bound of :mod:`disk_cover.path.length_bounds`), the runtime, the independent check
(:func:`disk_cover.check_trajectory`, fly-by, closed) and the published best-known length
of ``bench/cetsp_best_known.csv`` (Lei & Hao 2024, see the file) with the gap to it,
    gap_to_best = (length - best_known) / best_known   (negative: shorter than published).

Rows are written as they finish (results.md / .csv / .json in ``--out``, default
``results/cetsp``, each write atomic), so an interrupted run keeps what it finished.

Kept tours: every tour is written beside the table, ``<out>/tours/<instance>.json``
(``TOUR_FORMAT``: the instance name and file, the depot, the tour's points in visiting order
from the depot and back to it, the length, the bound, seed and time limit), so that anyone
can check a length. ``--check-tours`` re-reads each tour's instance file and re-derives the
length and the service by :func:`disk_cover.check_trajectory` (fly-by, closed), one line per
tour; exit status 1 when one fails. The summary line gives the mean and the
largest gap to the best-known lengths. Exit status 1 when a tour fails the check, 2 on a
bad file (one line on stderr; the other files still run).
"""

from __future__ import annotations

import csv
import json
import statistics
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from bench.harness.output import check_writable
from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import DiskCoverError, InstanceError, ParameterError
from disk_cover.files import atomic_write_text, write_json_csv
from disk_cover.instance.cetsp import read_cetsp
from disk_cover.path.trajectory import shortest_trajectory
from disk_cover.verify_trajectory import check_trajectory

__all__ = ["main", "evaluate", "best_known", "check_tour", "write_tour", "COLUMNS", "TOUR_FORMAT"]

PROG = "python -m bench.cetsp"
BEST_KNOWN = Path(__file__).with_name("cetsp_best_known.csv")
COLUMNS = (
    "instance",
    "targets",
    "length",
    "bound",
    "gap",
    "best_known",
    "gap_to_best",
    "runtime_s",
    "verified",
    "status",
    "points",
    "tour",
)
TOUR_FORMAT = "disk-cover-cetsp-tour-1"
"""The ``format`` field of a kept tour file."""


def best_known(path: Path = BEST_KNOWN) -> dict[str, float]:
    """instance name -> published best-known closed tour length."""
    with open(path, newline="", encoding="utf-8") as fh:
        return {
            row["instance"]: float(row["best_known"])
            for row in csv.DictReader(fh)
            if row["best_known"]
        }


def evaluate(path: str, time_limit: float | None, seed: int, fill: bool = True) -> dict[str, Any]:
    """One row: solve, check independently, compare with the best-known length. With a
    time limit and ``fill``, the search spends the time its work budget leaves (the
    ``fill_time`` of :func:`disk_cover.shortest_trajectory`)."""
    inst = read_cetsp(path)
    t0 = time.monotonic()
    res = shortest_trajectory(
        inst, service="flyby", closed=True, time_limit=time_limit, seed=seed,
        fill_time=fill and time_limit is not None,
    )  # fmt: skip
    runtime = time.monotonic() - t0
    ok = check_trajectory(inst, res.points, service="flyby", closed=True).ok
    best = best_known().get(inst.name)
    return {
        "instance": inst.name,
        "targets": inst.n,
        "length": res.length,
        "bound": res.bound,
        "gap": res.gap,
        "best_known": best,
        "gap_to_best": None if best is None else (res.length - best) / best,
        "runtime_s": runtime,
        "verified": ok,
        "status": res.status.name,
        "points": int(res.points.shape[0]),
        "tour": None,
        "_tour": {
            "format": TOUR_FORMAT,
            "instance": inst.name,
            "file": str(path),
            "depot": [float(v) for v in inst.origin],
            "closed": True,
            "points": [[float(x), float(y)] for x, y in res.points],
            "length": res.length,
            "bound": res.bound,
            "status": res.status.name,
            "seed": seed,
            "time_limit": time_limit,
        },
    }


def write_tour(row: dict[str, Any], out: Path) -> None:
    """Keep the row's tour in ``out/tours/<instance>.json`` and name the file in the row."""
    tour = row.pop("_tour")
    path = out / "tours" / f"{row['instance']}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(tour, indent=1) + "\n")
    row["tour"] = str(path)


def check_tour(tour_file: str | Path) -> tuple[bool, float, str]:
    """(served everyone, length re-derived, instance name) of a kept tour file: its instance
    file is read again and the tour checked by :func:`disk_cover.check_trajectory` (fly-by,
    closed, from the file's depot). The depot written must be the instance's."""
    try:
        tour = json.loads(Path(tour_file).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InstanceError(str(tour_file), "file", "-", f"cannot read a tour ({exc})") from None
    if not isinstance(tour, dict) or tour.get("format") != TOUR_FORMAT:
        raise InstanceError(str(tour_file), "format", tour.get("format") if isinstance(tour, dict) else "-",
                            f"must be {TOUR_FORMAT!r}")
    inst = read_cetsp(tour["file"])
    if [float(v) for v in inst.origin] != [float(v) for v in tour["depot"]]:
        raise InstanceError(str(tour_file), "depot", tour["depot"], f"differs from {tour['file']}")
    check = check_trajectory(inst, tour["points"], service="flyby", closed=True)
    return bool(check.ok), float(check.length), inst.name


def _fmt(v: Any, key: str) -> str:
    if v is None:
        return "-"
    if key in ("gap", "gap_to_best"):
        return f"{100 * v:+.2f}%" if key == "gap_to_best" else f"{100 * v:.2f}%"
    if isinstance(v, bool):
        return "yes" if v else "NO"
    if isinstance(v, float):
        return f"{v:.3f}" if key != "runtime_s" else f"{v:.1f}"
    return str(v)


def summary(rows: Sequence[dict[str, Any]]) -> str:
    """The figures of the issue targets: gaps to the best-known lengths (mean, max, within
    3 %), and of the proven bounds (proven optimal, median bound gap)."""
    gaps = [r["gap_to_best"] for r in rows if r["gap_to_best"] is not None]
    bound_gaps = sorted(r["gap"] for r in rows if r["gap"] is not None)
    proven = sum(r["status"] == "OPTIMAL" for r in rows)
    median = statistics.median(bound_gaps) if bound_gaps else None
    bounds = (
        f"proven optimal {proven}/{len(rows)}, median bound gap "
        + ("-" if median is None else f"{100 * median:.2f}%")
    )
    if not gaps:
        return f"no row has a best-known length; {bounds}"
    return (
        f"{len(gaps)} instances with a best-known length: mean gap {100 * sum(gaps) / len(gaps):+.2f}%, "
        f"max {100 * max(gaps):+.2f}%, within 3%: {sum(g <= 0.03 for g in gaps)}/{len(gaps)}; "
        f"{bounds}; max runtime {max(r['runtime_s'] for r in rows):.1f} s"
    )


def write(rows: Sequence[dict[str, Any]], out: Path) -> None:
    rows = sorted(rows, key=lambda r: r["instance"])
    write_json_csv(out, rows, COLUMNS)
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(r[c], c) for c in COLUMNS) + " |" for r in rows]
    atomic_write_text(out / "results.md", "\n".join(lines) + "\n\n" + summary(rows) + "\n")


def _check_tours(files: Sequence[str]) -> int:
    status = 0
    for f in files:
        try:
            ok, length, name = check_tour(f)
        except DiskCoverError as exc:
            print(f"{PROG}: error: {' '.join(str(exc).split())}", file=sys.stderr)
            status = max(status, 2)
            continue
        print(f"{f}: {name} length={length:.6f} served={'yes' if ok else 'NO'}")
        status = status if ok else max(status, 1)
    return status


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog=PROG, description="Closed fly-by tours on Mennell's CETSP files.")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--instances", nargs="+", help="Mennell CETSP files (space-separated)")
    what.add_argument("--check-tours", nargs="+", metavar="TOUR",
                      help="kept tour files (space-separated) to re-check; nothing is solved")
    p.add_argument("--time-limit", type=float, default=None,
                   help="seconds per instance (default: none, the deterministic work budget)")
    p.add_argument("--jobs", type=int, default=1, help="instances solved at once (default 1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    p.add_argument("--out", default="results/cetsp",
                   help="folder of the table and of tours/ (default results/cetsp)")
    p.add_argument(
        "--no-fill",
        action="store_true",
        help="stop on the work budget even when the time limit leaves time (reproducible)",
    )
    args = p.parse_args(argv)
    if args.check_tours:
        return _check_tours(args.check_tours)
    if args.jobs < 1:
        raise ParameterError("--jobs", args.jobs, "must be >= 1")
    out, rows, status = Path(args.out), [], 0
    check_writable(out)

    def done(row: dict[str, Any]) -> None:
        write_tour(row, out)
        rows.append(row)
        write(rows, out)
        print(" ".join(f"{c}={_fmt(row[c], c)}" for c in COLUMNS), flush=True)

    def failed(path: str, exc: BaseException) -> int:
        print(f"{PROG}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2 if isinstance(exc, DiskCoverError) else 1

    if args.jobs == 1:
        for path in args.instances:
            try:
                done(evaluate(path, args.time_limit, args.seed, not args.no_fill))
            except DiskCoverError as exc:
                status = max(status, failed(path, exc))
    else:
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            fill = not args.no_fill
            futs = {
                pool.submit(evaluate, f, args.time_limit, args.seed, fill): f
                for f in args.instances
            }
            for fut in as_completed(futs):
                try:
                    done(fut.result())
                except DiskCoverError as exc:
                    status = max(status, failed(futs[fut], exc))
    if rows:
        print(summary(rows))
    if any(not r["verified"] for r in rows):
        return 1
    return status


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
