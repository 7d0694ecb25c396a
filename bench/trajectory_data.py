"""``python -m bench.trajectory_data [--instances data/*.json] [--kicks K | --time-limit S]
[--baseline docs/results/compare/results.md] [--out DIR]``: hover trajectories on the data set
against the best paths of ``bench.compare``.

Per instance and mode (strict, d2d): the open hover trajectory of
:func:`disk_cover.shortest_trajectory` (verified by :func:`disk_cover.check_trajectory`),
and the shortest ``path_length`` that ``bench.compare`` found through any method's stop
points for that instance and mode (read from its results table, ``--baseline``), with
    saving = (baseline - length) / baseline     (positive: the trajectory is shorter).
Rows are written as they finish (results.md / .csv / .json, atomic writes).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from disk_cover.cli import ArgumentParser, run
from disk_cover.files import atomic_write_text, write_json_csv
from disk_cover.instance.model import load_instance
from disk_cover.path.trajectory import shortest_trajectory
from disk_cover.verify_trajectory import check_trajectory

__all__ = ["main", "baseline_paths"]

PROG = "python -m bench.trajectory_data"
COLUMNS = (
    "instance",
    "mode",
    "users",
    "length",
    "stops",
    "baseline",
    "saving",
    "runtime_s",
    "verified",
    "status",
)


def baseline_paths(path: Path) -> dict[tuple[str, str], float]:
    """(instance, mode) -> the shortest path_length of a bench.compare Markdown table."""
    out: dict[tuple[str, str], float] = {}
    head: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if "path_length" in cells:
            head = cells
            continue
        if not head or len(cells) != len(head) or cells[0].startswith("---"):
            continue
        row = dict(zip(head, cells, strict=False))
        try:
            value = float(row["path_length"])
        except ValueError:
            continue
        key = (row["instance"], row["mode"])
        out[key] = min(out.get(key, value), value)
    return out


def _row(
    path: str,
    d2d: bool,
    kicks: int | None,
    time_limit: float | None,
    base: dict[tuple[str, str], float],
) -> dict[str, Any]:
    inst = load_instance(path)
    mode = "d2d" if d2d else "strict"
    t0 = time.monotonic()
    res = shortest_trajectory(
        inst, service="hover", d2d=d2d, closed=False, kicks=kicks, time_limit=time_limit
    )
    runtime = time.monotonic() - t0
    ok = check_trajectory(inst, res.points, service="hover", d2d=d2d).ok
    ref = base.get((inst.name, mode))
    return {
        "instance": inst.name,
        "mode": mode,
        "users": inst.n,
        "length": res.length,
        "stops": int(res.points.shape[0]),
        "baseline": ref,
        "saving": None if ref is None else (ref - res.length) / ref,
        "runtime_s": runtime,
        "verified": ok,
        "status": res.status.name,
    }


def _write(rows: list[dict[str, Any]], out: Path) -> str:
    write_json_csv(out, rows, COLUMNS, allow_nan=True)

    def fmt(v: Any, c: str) -> str:
        if v is None:
            return "-"
        if c == "saving":
            return f"{100 * v:+.2f}%"
        if isinstance(v, bool):
            return "yes" if v else "NO"
        return f"{v:.1f}" if isinstance(v, float) else str(v)

    sav = [r["saving"] for r in rows if r["saving"] is not None]
    summary = (
        (
            f"{len(sav)} rows: mean saving {100 * sum(sav) / len(sav):+.2f}%, "
            f"min {100 * min(sav):+.2f}%, longer than the baseline: "
            f"{sum(s < 0 for s in sav)}; max runtime "
            f"{max(r['runtime_s'] for r in rows):.1f} s"
        )
        if sav
        else "no baseline"
    )
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    lines += ["| " + " | ".join(fmt(r[c], c) for c in COLUMNS) + " |" for r in rows]
    atomic_write_text(out / "results.md", "\n".join(lines) + "\n\n" + summary + "\n")
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog=PROG, description="Hover trajectories vs bench.compare paths.")
    p.add_argument(
        "--instances", nargs="+", default=sorted(str(f) for f in Path("data").glob("*.json"))
    )
    p.add_argument("--kicks", type=int, default=None)
    p.add_argument("--time-limit", type=float, default=None)
    p.add_argument("--baseline", default="docs/results/compare/results.md")
    p.add_argument("--out", default="results/trajectory_data")
    args = p.parse_args(argv)
    base = baseline_paths(Path(args.baseline))
    rows: list[dict[str, Any]] = []
    summary = ""
    for path in args.instances:
        for d2d in (False, True):
            rows.append(_row(path, d2d, args.kicks, args.time_limit, base))
            summary = _write(rows, Path(args.out))
            print(" ".join(f"{c}={rows[-1][c]}" for c in COLUMNS), flush=True)
    print(summary)
    return 0 if all(r["verified"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
