"""Fleets and batteries: ``python -m bench.fleet`` prints, per instance, mode and battery, the
fleet size and its proven bound, the makespan of k UAVs and its bound, the energy, the
seconds and ``check_fleet``'s verdict, then the targets of issue 22.

Cases (either or both):

``--instances FILE...``  instance files, each at every ``--battery-kj`` (kJ) and/or every
                         ``--battery-x`` (a multiple of the farthest round trip, below);
``--paper N``            the paper setting (:func:`disk_cover.instance.generate.paper_setting`),
                         N HPPP and N clustered seeds (0..N-1), at every ``--battery-x``;
``--large N``            ``--large-seeds`` instances of about N users
                         (:func:`disk_cover.instance.generate.large`, HPPP), at every
                         ``--battery-x`` and/or ``--battery-mission`` (a fraction of the
                         single-UAV mission energy: the closed tour of ``fast_cover``'s stops
                         in nearest-next order, flight and hover at the same settings).

Battery multiples: E_far = P(V) 2 max_n ||w_n - w_0|| / V + P(0) hover_s, the energy of the
round trip to the farthest user with one hover there. Every case runs the fleet objective
and the makespan objective for every k of ``--uavs`` that is at least the fleet bound, at
``--speed`` (10 m/s by default) and ``--hover-s`` (30 s).

``--split`` also computes, for every case of up to ``SPLIT_MAX`` cover stops, the best split
of the exact cover's stops (``solve_milp``) into battery-feasible closed routes, exhaustively
over partitions (the closed tour of each subset by Held-Karp, then the fewest subsets that
partition the stops), with this module's own arithmetic; the target is fleet <= split.

Rows go to ``--out`` (default ``results/fleet/``) as results.json; ``--figure`` draws the
routes of the first case. ``--jobs`` runs cases in parallel processes.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from disk_cover.cli import ArgumentParser, run

__all__ = ["main", "run_case", "best_split", "far_round_trip_j"]

PROG = "python -m bench.fleet"
SPLIT_MAX = 12
"""The exhaustive split runs on covers of at most this many stops (3^12 submask pairs)."""


def far_round_trip_j(inst: Any, speed: float, hover_s: float) -> float:
    """E_far of the module docstring, joules."""
    from disk_cover.energy.power import RotaryWing

    uav = RotaryWing()
    d = float(np.linalg.norm(inst.users - inst.origin, axis=1).max())
    return float(uav.power(speed)) * 2.0 * d / speed + uav.hover_power * hover_s


def best_split(origin: np.ndarray, stops: np.ndarray, *, battery_j: float, speed: float,
               hover_s: float) -> int | None:
    """The fewest battery-feasible closed routes that partition ``stops`` (None: some stop
    alone is infeasible). Held-Karp gives each subset's shortest closed tour; a DP over
    subsets the fewest parts. Own arithmetic, independent of disk_cover.fleet."""
    from disk_cover.energy.power import RotaryWing

    uav = RotaryWing()
    per_m, stop_j = float(uav.power(speed)) / speed, uav.hover_power * hover_s
    m = stops.shape[0]
    full = (1 << m) - 1
    d0 = np.linalg.norm(stops - origin, axis=1)
    d = np.linalg.norm(stops[:, None] - stops[None, :], axis=2)
    # hk[mask][j]: shortest path from the depot through mask ending at j (j in mask)
    hk = np.full((1 << m, m), np.inf)
    for j in range(m):
        hk[1 << j, j] = d0[j]
    for mask in range(1, 1 << m):
        row = hk[mask]
        if not np.isfinite(row).any():
            continue
        for j in range(m):
            if mask >> j & 1:
                continue
            cand = row + d[:, j]
            hk[mask | 1 << j, j] = min(hk[mask | 1 << j, j], float(cand.min()))
    ok = np.zeros(1 << m, dtype=bool)
    for mask in range(1, 1 << m):
        tour = float((hk[mask] + d0).min())
        ok[mask] = per_m * tour + stop_j * bin(mask).count("1") <= battery_j * (1 + 1e-9)
    if not all(ok[1 << j] for j in range(m)):
        return None
    parts = np.full(1 << m, m + 1, dtype=np.int64)
    parts[0] = 0
    for mask in range(1, 1 << m):
        low = mask & -mask
        rest = mask ^ low
        sub = rest
        best = m + 1
        while True:
            s = sub | low
            if ok[s]:
                best = min(best, int(parts[mask ^ s]) + 1)
            if sub == 0:
                break
            sub = (sub - 1) & rest
        parts[mask] = best
    return int(parts[full])


def _mission_closed_j(inst: Any, d2d: bool, speed: float, hover_s: float, seed: int) -> float:
    """The single-UAV mission energy: fast_cover's stops, nearest-next closed tour."""
    from disk_cover.cover.fast import fast_cover
    from disk_cover.energy.mission import mission
    from disk_cover.path.plan import plan_path

    stops = fast_cover(inst, d2d=d2d, seed=seed).stops
    order = plan_path(inst.origin, stops, method="nearest").order
    return mission(inst, stops[np.asarray(order)], speed=speed, hover_s=hover_s, closed=True,
                   d2d=d2d).energy_j


def run_case(case: dict[str, Any]) -> dict[str, Any]:
    """One instance, mode and battery: the fleet plan, the makespans, the split."""
    from disk_cover.cover.milp import solve_milp
    from disk_cover.errors import DiskCoverError
    from disk_cover.fleet import check_fleet, plan_fleet
    from disk_cover.instance.generate import large, paper_setting
    from disk_cover.instance.model import load_instance

    src = case["source"]
    if src[0] == "file":
        inst = load_instance(src[1])
    elif src[0] == "paper":
        inst = paper_setting(seed=src[2], distribution=src[1])
    else:
        inst = large("hppp", src[1], seed=src[2], pairs=case["d2d"])
    d2d, v, h = case["d2d"], case["speed"], case["hover_s"]
    if case["battery"][0] == "x":
        battery = case["battery"][1] * far_round_trip_j(inst, v, h)
    elif case["battery"][0] == "mission":
        battery = case["battery"][1] * _mission_closed_j(inst, d2d, v, h, case["seed"])
    else:
        battery = case["battery"][1] * 1e3
    row: dict[str, Any] = {"case": case["name"], "n": inst.n, "mode": "d2d" if d2d else "strict",
                           "battery_kj": battery / 1e3, "battery": case["label"]}
    t0 = time.perf_counter()
    try:
        res = plan_fleet(inst, battery_j=battery, d2d=d2d, speed=v, hover_s=h, seed=case["seed"],
                         time_limit=case["time_limit"])
    except DiskCoverError as exc:
        row.update(error=str(exc), seconds=time.perf_counter() - t0)
        return row
    chk = check_fleet(inst, res)
    row.update(fleet=res.n_routes, fleet_bound=res.bounds.fleet, status=str(res.status),
               energy_kj=res.energy_j / 1e3, makespan_s=res.makespan_s,
               seconds=time.perf_counter() - t0, check=chk.ok,
               stats={k: v for k, v in res.stats.items()})
    for k in case["uavs"]:
        if k < res.bounds.fleet:
            continue
        t1 = time.perf_counter()
        mk = plan_fleet(inst, battery_j=battery, d2d=d2d, speed=v, hover_s=h, uavs=k,
                        objective="makespan", seed=case["seed"], time_limit=case["time_limit"])
        row[f"makespan{k}_s"] = mk.makespan_s if mk.routes else None
        row[f"makespan{k}_bound_s"] = mk.bound
        row[f"makespan{k}_gap"] = mk.gap
        row[f"makespan{k}_seconds"] = time.perf_counter() - t1
        row[f"makespan{k}_check"] = check_fleet(inst, mk).ok if mk.routes else False
    if case["split"] and inst.n <= 5000:
        cover = solve_milp(inst, d2d=d2d)
        if cover.stops.shape[0] <= SPLIT_MAX:
            row["split"] = best_split(inst.origin, np.asarray(cover.stops), battery_j=battery,
                                      speed=v, hover_s=h)
    if case.get("figure"):
        from disk_cover.fleet.plot import save_routes_figure

        save_routes_figure(inst, res, case["figure"], title=f"{case['name']}, {row['mode']}, "
                           f"{case['label']}: {res.n_routes} UAVs (bound {res.bounds.fleet})")
    return row


def _cases(args: argparse.Namespace) -> list[dict[str, Any]]:
    modes = [m.strip() for m in args.modes.split(",")]
    xs = [float(x) for x in args.battery_x.split(",")] if args.battery_x else []
    kjs = [float(x) for x in args.battery_kj.split(",")] if args.battery_kj else []
    fr = [float(x) for x in args.battery_mission.split(",")] if args.battery_mission else []
    uavs = [int(k) for k in args.uavs.split(",")] if args.uavs else []
    sources: list[tuple[str, tuple[Any, ...]]] = []
    for f in args.instances or []:
        sources.append((Path(f).stem, ("file", f)))
    for dist in ("hppp", "clustered"):
        for s in range(args.paper):
            sources.append((f"paper-{dist}-s{s}", ("paper", dist, s)))
    for s in range(args.large_seeds if args.large else 0):
        sources.append((f"large-hppp-n{args.large}-s{s}", ("large", args.large, s)))
    out = []
    for name, src in sources:
        batteries = ([("x", x, f"{x:g}x E_far") for x in xs] + [("kj", e, f"{e:g} kJ") for e in kjs]
                     + [("mission", f, f"{f:g} mission") for f in fr])
        for mode in modes:
            for b in batteries:
                out.append({"name": name, "source": src, "d2d": mode == "d2d", "battery": b[:2],
                            "label": b[2], "speed": args.speed, "hover_s": args.hover_s,
                            "uavs": uavs, "seed": args.seed, "time_limit": args.time_limit,
                            "split": args.split, "figure": None})
    return out


def _fmt(v: Any, nd: int = 1) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def _print_row(r: dict[str, Any], uavs: Sequence[int]) -> None:
    if "error" in r:
        print(f"{r['case']:<26} {r['mode']:<6} {r['battery']:<12} error: {r['error']}", flush=True)
        return
    mk = " ".join(f"k={k}: {_fmt(r.get(f'makespan{k}_s'), 0)}/{_fmt(r.get(f'makespan{k}_bound_s'), 0)} s"
                  f" ({_fmt(r.get(f'makespan{k}_seconds'))} s)" for k in uavs if f"makespan{k}_bound_s" in r)
    split = f" split {r['split']}" if "split" in r else ""
    print(f"{r['case']:<26} {r['mode']:<6} {r['battery']:<12} {r['battery_kj']:7.1f} kJ  "
          f"fleet {r['fleet']}/{r['fleet_bound']}{split}  {r['energy_kj']:7.1f} kJ  "
          f"{r['seconds']:6.1f} s  check {'ok' if r['check'] else 'FAILED'}  {mk}", flush=True)


def _summary(rows: list[dict[str, Any]], uavs: Sequence[int]) -> None:
    ok = [r for r in rows if "error" not in r]
    print(f"\n{len(rows)} cases, {len(rows) - len(ok)} errors")
    if not ok:
        return
    eq = sum(r["fleet"] == r["fleet_bound"] for r in ok)
    print(f"fleet = proven bound: {eq}/{len(ok)} = {100.0 * eq / len(ok):.1f} % (target >= 90 %)")
    print(f"fleet plans checked ok: {sum(r['check'] for r in ok)}/{len(ok)}; "
          f"max seconds {max(r['seconds'] for r in ok):.1f} (target < 10 s on the paper setting)")
    sp = [r for r in ok if r.get("split") is not None]
    if sp:
        worse = [r["case"] + "/" + r["mode"] + "/" + r["battery"] for r in sp if r["fleet"] > r["split"]]
        print(f"fleet <= best split of the exact cover's stops: {len(sp) - len(worse)}/{len(sp)}"
              + (f" (worse: {', '.join(worse)})" if worse else ""))
    for k in uavs:
        gaps = [r[f"makespan{k}_gap"] for r in ok if r.get(f"makespan{k}_gap") is not None]
        if gaps:
            secs = [r[f"makespan{k}_seconds"] for r in ok if f"makespan{k}_seconds" in r]
            chk = sum(bool(r.get(f"makespan{k}_check")) for r in ok if f"makespan{k}_bound_s" in r)
            print(f"makespan k={k}: mean gap to the proven bound {100.0 * float(np.mean(gaps)):.2f} % "
                  f"(max {100.0 * max(gaps):.2f} %, target mean <= 5 %) over {len(gaps)} cases; "
                  f"checked ok {chk}; max seconds {max(secs):.1f}")


def _parser() -> ArgumentParser:
    p = ArgumentParser(prog=PROG, description="Fleet sizes and makespans against proven bounds.")
    p.add_argument("--instances", nargs="*", default=None, help="instance JSON files (default none)")
    p.add_argument("--paper", type=int, default=0,
                   help="paper-setting seeds per distribution, HPPP and clustered (default 0)")
    p.add_argument("--large", type=int, default=0, help="users of large HPPP instances (default 0: none)")
    p.add_argument("--large-seeds", type=int, default=1, help="seeds of --large (default 1)")
    p.add_argument("--battery-kj", default="", help="batteries, kJ, comma-separated (default none)")
    p.add_argument("--battery-x", default="",
                   help="batteries as multiples of E_far, comma-separated (default none)")
    p.add_argument("--battery-mission", default="",
                   help="batteries as fractions of the single-UAV mission energy (default none)")
    p.add_argument("--modes", default="strict,d2d", help="strict,d2d (default both)")
    p.add_argument("--uavs", default="2,3", help="k of the makespan runs, comma-separated (default 2,3)")
    p.add_argument("--speed", type=float, default=10.0, help="cruise speed, m/s (default 10)")
    p.add_argument("--hover-s", type=float, default=30.0, help="hover per SP, seconds (default 30)")
    p.add_argument("--seed", type=int, default=0, help="seed of every search (default 0)")
    p.add_argument("--time-limit", type=float, default=None,
                   help="seconds per plan (default none: the fixed budget)")
    p.add_argument("--split", action="store_true", help="also the exhaustive best split (slow beyond 10 SPs)")
    p.add_argument("--jobs", type=int, default=1, help="parallel processes (default 1)")
    p.add_argument("--figure", default=None, help="routes figure of the first case, .png (default none)")
    p.add_argument("--out", default="results/fleet", help="folder of results.json (default results/fleet)")
    p.add_argument("--quiet", action="store_true", help="print only the summary")
    return p


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from bench.harness.output import check_writable
    from disk_cover.files import atomic_write_text

    args = _parser().parse_args(argv)
    if args.modes and not set(args.modes.split(",")) <= {"strict", "d2d"}:
        _parser().error(f"--modes {args.modes!r}: strict and/or d2d")
    out = Path(args.out)
    check_writable(out)
    if args.figure:
        check_writable(Path(args.figure).resolve().parent, "--figure")
    cases = _cases(args)
    if not cases:
        _parser().error("no cases: give --instances, --paper or --large, and a battery")
    if args.figure:
        cases[0]["figure"] = args.figure
    uavs = [int(k) for k in args.uavs.split(",")] if args.uavs else []
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    if args.jobs > 1:
        with mp.get_context("spawn").Pool(args.jobs) as pool:
            for r in pool.imap(run_case, cases):
                rows.append(r)
                if not args.quiet:
                    _print_row(r, uavs)
    else:
        for c in cases:
            rows.append(run_case(c))
            if not args.quiet:
                _print_row(rows[-1], uavs)
    _summary(rows, uavs)
    print(f"total {time.perf_counter() - t0:.1f} s")
    atomic_write_text(out / "results.json", json.dumps(rows, indent=1, default=str,
                                                       allow_nan=True) + "\n")
    return 0 if all(r.get("check", False) for r in rows if "error" not in r) else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
