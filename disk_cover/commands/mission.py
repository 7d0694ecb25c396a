"""``python -m disk_cover mission USERS.geojson [--zones ZONES.geojson] --out DIR``: a field
mission from GeoJSON users (and no-fly zones): cover, path and refinement with the zones,
checked, written as ``DIR/mission.plan`` (QGroundControl), ``DIR/mission.waypoints``
(``QGC WPL 110``) and ``DIR/plan.geojson``, with a summary (stops, length, energy).

Formats, checks and the method: docs/geo.md. A bad input (a position out of range, a
self-intersecting polygon, an unknown geometry type, a user no allowed stop can serve, an
area too large for one UTM zone without ``--crs``) is one line on stderr naming the file,
the feature index and the field, exit status 2.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from disk_cover.cli import ArgumentParser, run
from disk_cover.instance.model import DEFAULT_ALTITUDE

PROG = "python -m disk_cover mission"


def _parser(prog: str) -> ArgumentParser:
    p = ArgumentParser(prog=prog, description="A field mission from GeoJSON users and no-fly zones.")
    p.add_argument("users", help="GeoJSON FeatureCollection (WGS 84 lon/lat): Point users, optional region, depot and no-fly polygons")
    p.add_argument("--zones", default=None, help="a second GeoJSON file of no-fly polygons (default: none)")
    p.add_argument("--radius", type=float, default=None, help="coverage radius R in metres (default: the channel model's R_C* at the altitude, 430 m at 100 m)")
    p.add_argument("--altitude", type=float, default=DEFAULT_ALTITUDE, help=f"flight altitude H in metres above the depot (default {DEFAULT_ALTITUDE:g})")
    p.add_argument("--d2d", action="store_true", help="the paper's D2D relaxation: a user whose partner is covered is served (default: off)")
    p.add_argument("--crs", default=None, help="projected CRS in metres, e.g. EPSG:25833 (default: the UTM zone of the data)")
    p.add_argument("--end", choices=("home", "last"), default="home", help="end back over the depot with return-to-launch, or land at the last stop (default home)")
    p.add_argument("--no-refine", action="store_true", help="keep the cover's stops (default: try refine_path and hover stops along the route, each kept only when checked and shorter)")
    p.add_argument("--time-limit", type=float, default=None, help="seconds for the cover and for the path each (default: none)")
    p.add_argument("--out", required=True, help="folder for mission.plan, mission.waypoints and plan.geojson (created)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return p


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    args = _parser(prog).parse_args(argv)
    from bench.harness.output import check_writable
    from disk_cover.errors import ParameterError
    from disk_cover.geo import plan_mission, read_geojson, to_waypoints, write_mission_files
    from disk_cover.params import check_positive, check_time_limit

    if args.radius is not None:
        check_positive("--radius", args.radius, "metres")
    check_positive("--altitude", args.altitude, "metres")
    limit = check_time_limit("--time-limit", args.time_limit)
    for name, path in (("users", args.users), ("--zones", args.zones)):
        if path is not None and not Path(path).is_file():
            raise ParameterError(name, path, "no such file")
    out = Path(args.out)
    check_writable(out)
    scenario = read_geojson(args.users, zones_path=args.zones, radius=args.radius, altitude=args.altitude, crs=args.crs)
    m = plan_mission(scenario, d2d=args.d2d, closed=args.end == "home", refine=not args.no_refine, time_limit=limit)
    inst = scenario.instance
    summary = {
        "users": inst.n, "zones": len(inst.no_fly), "crs": inst.crs, "d2d": m.d2d,
        "stops": int(m.stops.shape[0]), "stops_status": m.cover.status.name,
        "stops_bound": m.cover.bound, "length_m": round(m.length, 3),
        "path_status": m.path.status.name, "refined": m.refined, "along_route": m.along_route,
        "energy_kj": round(m.energy_j / 1e3, 3), "flight_s": round(m.flight_s, 1),
        "hover_s": round(m.hover_s, 1), "altitude_m": inst.altitude,
        "radius_m": None if inst.radius is None else round(float(inst.radius), 3),
    }
    paths = write_mission_files(to_waypoints(m), out, summary=summary)
    if not args.quiet:
        detours = int((m.stop_of[1:] < 0).sum()) - (1 if m.closed else 0)
        print(
            f"{inst.name}: {inst.n} users, {len(inst.no_fly)} no-fly zones, {inst.crs}, "
            f"R={summary['radius_m']} m, H={inst.altitude:g} m, {'d2d' if m.d2d else 'strict'}"
        )
        print(
            f"stops {summary['stops']} ({m.cover.status.name}, bound {m.cover.bound}); "
            f"route {m.length:.1f} m ({m.path.status.name} order, {detours} detour waypoints, "
            f"refined: {'yes' if m.refined else 'no'}, hover along the route: {'yes' if m.along_route else 'no'}); energy {m.energy_j / 1e3:.1f} kJ "
            f"({m.flight_s:.0f} s flying + {m.hover_s:.0f} s hovering); checked in {m.runtime:.1f} s"
        )
        for p in paths.values():
            print(f"wrote {p}")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
