"""``python -m bench.mission``: the worked example's mission, written and checked, timed.

Reads the users and zones of ``data/geo/`` (Munich North, ``bench.geo_example``), plans the
mission (:func:`disk_cover.geo.plan_mission`: cover, path, refinement with the zones, each
checked), writes ``mission.plan``, ``mission.waypoints`` and ``plan.geojson`` under
``--out`` (default ``results/mission/``), and checks the files: the ``.plan`` read back and
projected lands within 0.1 m of every planned stop, pymavlink's ``MAVWPLoader`` (the test
extra) loads the WPL file with one item per line. Prints each step's seconds and the total
against the 30 s target.

``--legs`` also measures the shortest zone-avoiding legs between the mission's points
(the depot and the stops) by the two libraries the issue names: this toolkit's visibility
graph on shapely + networkx (:class:`disk_cover.geo.Legs`) and extremitypathfinder (not a
dependency: ``pip install extremitypathfinder`` to measure it), and whether their lengths
agree.
"""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from bench.harness.output import check_writable
from disk_cover.cli import ArgumentParser, run

PROG = "python -m bench.mission"
USERS = "data/geo/munich-north-users.geojson"
ZONES = "data/geo/munich-north-zones.geojson"
TARGET_S = 30.0


def _check_files(paths: dict[str, str], m: object) -> tuple[float, str]:
    """(largest distance in metres of a stop read back from the .plan, the WPL reader's word)."""
    from disk_cover.geo import FieldMission
    from disk_cover.geo.writers import MAV_CMD_NAV_WAYPOINT

    assert isinstance(m, FieldMission)
    plan = json.loads(Path(paths["plan"]).read_text(encoding="utf-8"))
    items = [it for it in plan["mission"]["items"] if it["command"] == MAV_CMD_NAV_WAYPOINT and it["params"][0] > 0]
    back = m.scenario.projection.forward(np.array([[it["params"][5], it["params"][4]] for it in items]))
    if back.shape != m.stops.shape:
        raise SystemExit(f"{PROG}: the .plan holds {back.shape[0]} stops, the mission {m.stops.shape[0]}")
    worst = float(np.hypot(*(back - m.stops).T).max())
    try:
        from pymavlink import mavwp
    except ImportError:
        return worst, "pymavlink not installed (pip install -e '.[test]')"
    lines = Path(paths["waypoints"]).read_text(encoding="utf-8").splitlines()
    count = mavwp.MAVWPLoader().load(paths["waypoints"])
    word = "loads it" if count == len(lines) - 1 else f"read {count} of {len(lines) - 1} items"
    return worst, f"pymavlink MAVWPLoader {word}: {count} items"


def _legs(m: object) -> None:
    """Time the legs between the depot and the stops by networkx and extremitypathfinder."""
    from disk_cover.geo import FieldMission, Legs, zones_of

    assert isinstance(m, FieldMission)
    inst = m.scenario.instance
    pts = np.vstack([inst.origin, m.stops])
    t0 = time.perf_counter()
    nx_dist = Legs(zones_of(inst), pts).matrix()
    t_nx = time.perf_counter() - t0
    pairs = pts.shape[0] * (pts.shape[0] - 1) // 2
    print(f"legs: {pts.shape[0]} points, {pairs} pairs, {sum(len(z[0]) - 1 for z in inst.no_fly)} zone vertices")
    print(f"  shapely + networkx visibility graph: {t_nx:.3f} s for every pair")
    try:
        from extremitypathfinder import PolygonEnvironment
    except ImportError as exc:
        print(f"  extremitypathfinder: not installed ({exc})")
        return
    lo, hi = pts.min(axis=0) - 1000.0, pts.max(axis=0) + 1000.0
    for z in inst.no_fly:
        lo, hi = np.minimum(lo, z[0].min(axis=0) - 1000.0), np.maximum(hi, z[0].max(axis=0) + 1000.0)
    boundary = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
    holes = []
    for z in inst.no_fly:
        ring = z[0][:-1]
        area = float(np.sum(ring[:, 0] * np.roll(ring[:, 1], -1) - np.roll(ring[:, 0], -1) * ring[:, 1]))
        holes.append([tuple(p) for p in (ring[::-1] if area > 0 else ring)])  # holes clockwise
    t0 = time.perf_counter()
    env = PolygonEnvironment()
    env.store(boundary, holes, validate=True)
    ep = np.zeros_like(nx_dist)
    for i in range(pts.shape[0]):
        for j in range(i + 1, pts.shape[0]):
            _, length = env.find_shortest_path(tuple(pts[i]), tuple(pts[j]))
            ep[i, j] = ep[j, i] = np.inf if length is None else length
    t_ep = time.perf_counter() - t0
    diff = float(np.abs(ep - nx_dist).max())
    print(f"  extremitypathfinder: {t_ep:.3f} s for every pair; largest difference {diff:.2e} m")


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog=PROG, description="Time the worked example's mission files, written and checked.")
    p.add_argument("--users", default=USERS, help=f"users GeoJSON (default {USERS})")
    p.add_argument("--zones", default=ZONES, help=f"zones GeoJSON (default {ZONES})")
    p.add_argument("--d2d", action="store_true", help="the D2D relaxation (default: strict)")
    p.add_argument("--legs", action="store_true", help="also time the legs by networkx and extremitypathfinder")
    p.add_argument("--figure", default=None, help="also draw the mission as a PNG at this path (default: none)")
    p.add_argument("--out", default="results/mission", help="folder for the mission files (default results/mission)")
    args = p.parse_args(argv)
    out = Path(args.out)
    check_writable(out)
    t_start = time.perf_counter()
    from disk_cover.geo import plan_mission, read_geojson, to_waypoints, write_mission_files

    t_import = time.perf_counter() - t_start
    t0 = time.perf_counter()
    sc = read_geojson(args.users, zones_path=args.zones)
    t_read = time.perf_counter() - t0
    t0 = time.perf_counter()
    m = plan_mission(sc, d2d=args.d2d)
    t_plan = time.perf_counter() - t0
    t0 = time.perf_counter()
    paths = write_mission_files(to_waypoints(m), out, summary={"stops": int(m.stops.shape[0]), "length_m": round(m.length, 3)})
    t_write = time.perf_counter() - t0
    t0 = time.perf_counter()
    worst, reader = _check_files(paths, m)
    t_check = time.perf_counter() - t0
    total = time.perf_counter() - t_start
    inst = sc.instance
    print(f"{inst.name}: {inst.n} users, {len(inst.no_fly)} zones, {inst.crs}, R={inst.radius:.1f} m, {'d2d' if args.d2d else 'strict'}")
    print(f"stops {m.stops.shape[0]} ({m.cover.status.name}, bound {m.cover.bound}); route {m.length:.1f} m "
          f"({m.path.status.name} order, refined: {'yes' if m.refined else 'no'}, hover along the route: {'yes' if m.along_route else 'no'}); energy {m.energy_j / 1e3:.1f} kJ")
    print(f"checks: coverage all served, no stop in a zone; no leg crosses a zone; .plan stops within {worst:.2e} m; {reader}")
    print(f"seconds: import {t_import:.2f}, read {t_read:.2f}, plan {t_plan:.2f}, write {t_write:.2f}, check {t_check:.2f}")
    verdict = "met" if total < TARGET_S and worst < 0.1 else "NOT met"
    print(f"total {total:.2f} s (target < {TARGET_S:g} s, stops within 0.1 m): {verdict}")
    if args.figure is not None:
        from disk_cover.geo.figure import save_mission_figure

        save_mission_figure(m, args.figure)
        print(f"wrote {args.figure}")
    if args.legs:
        _legs(m)
    return 0 if verdict == "met" else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
