"""Proven lower bounds on the covering trajectory's length, and proven optimal trajectories.

    python -m bench.length_bounds                                 # data/*.json, both modes
    python -m bench.length_bounds --instances data/paper-*.json --time-limit 10
    python -m bench.length_bounds --node-limit 400     # deterministic: the same tree on any machine
    python -m bench.length_bounds --instances ../shared/data/cetsp/bubbles1.txt --time-limit 30
    python -m bench.length_bounds --node-limit 500 --upper --results docs/compare-5c6740a/ (git history) results.csv

Per instance and mode (a Markdown table on stdout): groups (users, or pairs and lone users
in d2d), essential groups, the disjoint-disk bound, the branch-and-bound's status, bound and
best trajectory length (``exact_trajectory``), the method and value of the returned bound,
the independent checker's re-derived value, runtime, and (data/ instances) the gap of today's
best path of ``bench.compare`` (docs/results/compare/results.md, the least ``path_length`` of any
method in that mode) to the bound: (best - bound) / best; and whether the search's hover
stops (``ExactTrajectory.stops``) serve every user by :func:`disk_cover.verify`.

Protocol: data/ instances: open paths from the origin, strict and d2d; ``*.txt`` files:
Mennell's close-enough TSP format (x y z radius demand; depot in a trailing comment), closed
tours, strict. One thread; the time limit applies to the branch-and-bound per instance and
mode (default 20 s), or ``--node-limit`` node expansions (deterministic figures); times are
wall clock on a shared machine (pessimistic).
"""

from __future__ import annotations

import csv
import glob
import re
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from bench.cetsp import best_known
from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import InstanceError
from disk_cover.instance.model import Instance, load_instance
from disk_cover.path.length_bounds import (
    check_length_bound,
    exact_trajectory,
    length_lower_bound,
)
from disk_cover.path.targets import as_targets, essential_groups, trajectory_groups
from disk_cover.result import relative_gap
from disk_cover.verify import verify

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "compare" / "results.md"
_DEPOT = re.compile(r"depot(?:\s+is|\s*:)\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)", re.IGNORECASE)


def read_cetsp_file(path: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(origin, centres, radii) of a Mennell CETSP file (a throwaway reader for this bench)."""
    rows, depot = [], None
    for line in Path(path).read_text().splitlines():
        text = line.strip()
        if text.startswith("//"):
            m = _DEPOT.search(text)
            if m:
                depot = [float(m.group(1)), float(m.group(2))]
            continue
        if text:
            try:
                rows.append([float(v) for v in text.split()[:4]])
            except ValueError:
                raise InstanceError(path, f"line {len(rows) + 1}", text, "must be 'x y z radius demand'") from None
    if depot is None or not rows:
        raise InstanceError(path, "depot", None, "no 'Depot is x, y, z' comment or no targets")
    a = np.array(rows)
    return np.array(depot), a[:, :2], a[:, 3]


def best_paths(results: Path = RESULTS) -> dict[tuple[str, str], float]:
    """The least path_length per (instance, mode) in bench.compare's results table
    (results.md, or results.csv at full precision)."""
    out: dict[tuple[str, str], float] = {}
    if not results.exists():
        return out
    if results.suffix == ".csv":
        with open(results, newline="", encoding="utf-8") as fh:
            for rec in csv.DictReader(fh):
                try:
                    key, value = (rec["instance"], rec["mode"]), float(rec["path_length"])
                except (KeyError, ValueError):
                    continue
                out[key] = min(out.get(key, np.inf), value)
        return out
    lines = [ln for ln in results.read_text().splitlines() if ln.startswith("|")]
    head = [h.strip() for h in lines[0].strip("|").split("|")]
    for ln in lines[2:]:
        cells = dict(zip(head, (c.strip() for c in ln.strip("|").split("|")), strict=False))
        try:
            key, value = (cells["instance"], cells["mode"]), float(cells["path_length"])
        except (KeyError, ValueError):
            continue
        out[key] = min(out.get(key, np.inf), value)
    return out


def measure(name: str, origin, centres, radii, groups, *, closed: bool, time_limit: float | None,
            node_limit: int | None, best: float | None, instance: Instance | None = None,
            d2d: bool = False, upper: float | None = None) -> dict[str, object]:
    start = time.perf_counter()
    t = as_targets(origin, centres, radii, groups)
    ess = essential_groups(t)
    quick = length_lower_bound(origin, centres, radii, groups=groups, closed=closed, node_limit=0)
    res = exact_trajectory(origin, centres, radii, groups=groups, closed=closed,
                           time_limit=time_limit, node_limit=node_limit, upper=upper)
    chosen = res.lower if res.bound >= quick.value else quick
    hover = None  # the hover stops checked by disk_cover.verify (data/ instances)
    if instance is not None and res.stops is not None:
        hover = "yes" if verify(instance, res.stops, d2d=d2d).all_served else "NO"
    checked = check_length_bound(origin, centres, radii, chosen, groups=groups, closed=closed)
    return {
        "instance": name, "groups": t.n_groups, "essential": int(ess.size),
        "disjoint": quick.value, "bnb_status": str(res.status), "bnb_bound": res.bound,
        "bnb_length": res.length, "method": chosen.method, "bound": chosen.value,
        "checked": checked, "nodes": res.stats["nodes"], "expanded": res.stats["expanded"],
        "runtime": time.perf_counter() - start, "best": best,
        "gap": relative_gap(best, chosen.value) if best else None, "hover_verified": hover,
    }


def _fmt(v: object, digits: int = 1) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


COLUMNS = ("instance", "mode", "groups", "essential", "disjoint", "bnb_status", "bnb_bound",
           "bnb_length", "method", "bound", "checked", "expanded", "nodes", "runtime", "best", "gap", "hover_verified")


def _row(rec: dict[str, object], digits: int = 1) -> str:
    cells = []
    for col in COLUMNS:
        v = rec.get(col)
        if col == "gap" and isinstance(v, float):
            cells.append(f"{100 * v:.1f}%")
        else:
            cells.append(_fmt(v, 1 if col == "runtime" else digits))
    return "| " + " | ".join(cells) + " |"


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog="python -m bench.length_bounds", description=__doc__)
    p.add_argument("--instances", nargs="+", default=sorted(glob.glob(str(ROOT / "data" / "*.json"))))
    p.add_argument("--time-limit", type=float, default=None, help="branch-and-bound seconds per run")
    p.add_argument("--node-limit", type=int, default=None,
                   help="branch-and-bound node expansions per run (deterministic)")
    p.add_argument("--results", default=str(RESULTS),
                   help=f"bench.compare's results.md or results.csv, for the 'best' column (default {RESULTS})")
    p.add_argument("--upper", action="store_true",
                   help="give the branch-and-bound the best path (CETSP files: the published "
                        "best-known length) as its incumbent, as shortest_trajectory does with its "
                        "own length (default: no incumbent)")
    args = p.parse_args(argv)
    if args.time_limit is None and args.node_limit is None:
        args.time_limit = 20.0
    best = best_paths(Path(args.results))
    cetsp_best = best_known()  # Mennell's sets: the published best-known tour lengths
    print(f"limits per instance and mode: time {args.time_limit} s, expansions {args.node_limit}\n")
    lim = {"time_limit": args.time_limit, "node_limit": args.node_limit}
    print("| " + " | ".join(COLUMNS) + " |")
    print("|" + " --- |" * len(COLUMNS))
    for path in args.instances:
        stem = Path(path).stem
        if path.endswith(".txt"):
            o, c, r = read_cetsp_file(path)
            known = cetsp_best.get(stem) if args.upper else None
            rec = measure(stem, o, c, r, None, closed=True, best=known, upper=known, **lim)
            print(_row({**rec, "mode": "closed"}, digits=2), flush=True)
            continue
        inst = load_instance(path)
        for mode in ("strict", "d2d"):
            groups = trajectory_groups(inst, d2d=mode == "d2d")
            known = best.get((stem, mode))
            rec = measure(stem, inst.origin, inst.users, inst.radii, groups, closed=False,
                          best=known, instance=inst, d2d=mode == "d2d",
                          upper=known if args.upper else None, **lim)
            print(_row({**rec, "mode": mode}), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, "python -m bench.length_bounds"))
