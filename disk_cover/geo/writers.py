"""Mission files, written with the standard library: ``plan.geojson``, a QGroundControl
``.plan`` and a ``QGC WPL 110`` waypoint file (Mission Planner, MAVProxy, pymavlink).

All three come from one :class:`Waypoints` list (the flown route in longitude/latitude):

* item 0, home: the depot (``plannedHomePosition`` in the .plan, line 0 of the WPL file);
* ``MAV_CMD_NAV_TAKEOFF`` (22) to the altitude H above the depot;
* one ``MAV_CMD_NAV_WAYPOINT`` (16) per route vertex: a stop holds for its hover time
  (param 1, seconds), a detour vertex around a zone holds 0;
* ``MAV_CMD_NAV_RETURN_TO_LAUNCH`` (20, frame ``MAV_FRAME_MISSION``) when the route has come
  back over the depot, else ``MAV_CMD_NAV_LAND`` (21) at the last stop.

Altitudes are H relative to home (``MAV_FRAME_GLOBAL_RELATIVE_ALT`` = 3); home itself is
written at 0 m in the global frame (0), its altitude above sea level being unknown here.
QGroundControl writes positions as [lat, lon], GeoJSON as [lon, lat]; the no-fly zones go
to the .plan's geofence as exclusion polygons (exterior rings: a QGC fence polygon has no
holes, so a zone's hole is fenced too, which is the safe side).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.files import atomic_write_text

__all__ = [
    "MAV_CMD_NAV_LAND", "MAV_CMD_NAV_RETURN_TO_LAUNCH", "MAV_CMD_NAV_TAKEOFF",
    "MAV_CMD_NAV_WAYPOINT", "MAV_FRAME_GLOBAL", "MAV_FRAME_GLOBAL_RELATIVE_ALT", "MAV_FRAME_MISSION",
    "Waypoints", "plan_geojson", "qgc_plan", "write_mission_files", "wpl_text",
]

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_LAND = 21
MAV_CMD_NAV_TAKEOFF = 22
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2  # a command without a position (RTL)
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
_QGC_FIRMWARE_PX4 = 12  # MAV_AUTOPILOT_PX4; ArduPilot reads the same items
_QGC_MULTIROTOR = 2  # MAV_TYPE_QUADROTOR


@dataclass(frozen=True)
class Waypoints:
    """The flown route, ready for the writers (every position [lon, lat] in degrees).

    home: (2,) the depot.
    route: (k, 2) the route's vertices after the depot, in flying order.
    stop_of: (k,) for each vertex the index of the stop it is, -1 for a detour vertex.
    hold_s: (m,) hover seconds per stop (in stop order).
    altitude: H, metres above home.
    returns: the route ends back over the depot (then RTL, else LAND at the end).
    stop_users: per stop, the names of the users it serves (covers directly).
    disks: per stop, the coverage disk as a closed ring of [lon, lat].
    zones: per zone, its rings (closed, [lon, lat]); zone_names: their names.
    """

    home: NDArray[np.float64]
    route: NDArray[np.float64]
    stop_of: NDArray[np.int64]
    hold_s: NDArray[np.float64]
    altitude: float
    returns: bool
    stop_users: tuple[tuple[str, ...], ...]
    disks: tuple[NDArray[np.float64], ...]
    zones: tuple[tuple[NDArray[np.float64], ...], ...]
    zone_names: tuple[str, ...]

    def items(self) -> list[tuple[int, int, list[float], float, float, float]]:
        """(command, frame, [p1, p2, p3, p4], lat, lon, alt) of every item after home."""
        lon0, lat0 = (float(v) for v in self.home)
        h = float(self.altitude)
        out = [(MAV_CMD_NAV_TAKEOFF, MAV_FRAME_GLOBAL_RELATIVE_ALT, [0.0, 0.0, 0.0, 0.0], lat0, lon0, h)]
        for (lon, lat), k in zip(self.route, self.stop_of, strict=True):
            hold = float(self.hold_s[k]) if k >= 0 else 0.0
            out.append((MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL_RELATIVE_ALT, [hold, 0.0, 0.0, 0.0], float(lat), float(lon), h))
        if self.returns:
            out.append((MAV_CMD_NAV_RETURN_TO_LAUNCH, MAV_FRAME_MISSION, [0.0] * 4, 0.0, 0.0, 0.0))
        else:
            lon, lat = (float(v) for v in self.route[-1])
            out.append((MAV_CMD_NAV_LAND, MAV_FRAME_GLOBAL_RELATIVE_ALT, [0.0] * 4, lat, lon, 0.0))
        return out


def wpl_text(w: Waypoints) -> str:
    """The ``QGC WPL 110`` file: a header line, then one tab-separated line per item:
    index, current, frame, command, p1..p4, latitude, longitude, altitude, autocontinue."""
    lon0, lat0 = (float(v) for v in w.home)
    lines = ["QGC WPL 110", f"0\t1\t{MAV_FRAME_GLOBAL}\t{MAV_CMD_NAV_WAYPOINT}\t0\t0\t0\t0\t{lat0:.10f}\t{lon0:.10f}\t0.000000\t1"]
    for k, (cmd, frame, p, lat, lon, alt) in enumerate(w.items(), start=1):
        ps = "\t".join(f"{v:.6f}" for v in p)
        lines.append(f"{k}\t0\t{frame}\t{cmd}\t{ps}\t{lat:.10f}\t{lon:.10f}\t{alt:.6f}\t1")
    return "\n".join(lines) + "\n"


def qgc_plan(w: Waypoints) -> dict[str, Any]:
    """The QGroundControl plan (``fileType`` "Plan"), as a JSON object."""
    lon0, lat0 = (float(v) for v in w.home)
    items = []
    for k, (cmd, frame, p, lat, lon, alt) in enumerate(w.items(), start=1):
        params: list[float | None] = [p[0], p[1], p[2], None if cmd == MAV_CMD_NAV_WAYPOINT else p[3], lat, lon, alt]
        items.append({
            "AMSLAltAboveTerrain": None, "Altitude": alt, "AltitudeMode": 1, "autoContinue": True,
            "command": cmd, "doJumpId": k, "frame": frame, "params": params, "type": "SimpleItem",
        })
    fence = [
        {"inclusion": False, "polygon": [[float(lat), float(lon)] for lon, lat in zone[0][:-1]], "version": 1}
        for zone in w.zones
    ]
    return {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": fence, "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": 15, "firmwareType": _QGC_FIRMWARE_PX4, "globalPlanAltitudeMode": 1,
            "hoverSpeed": 5, "items": items, "plannedHomePosition": [lat0, lon0, 0],
            "vehicleType": _QGC_MULTIROTOR, "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }


def plan_geojson(w: Waypoints, *, summary: dict[str, Any]) -> dict[str, Any]:
    """``plan.geojson``: the depot, the stops (order, hover seconds, users served), the flown
    route as a LineString (detours included), the coverage disks and the zones."""
    feats: list[dict[str, Any]] = [_point(w.home, {"role": "depot"})]
    where = np.flatnonzero(w.stop_of >= 0)
    for pos in where:
        k = int(w.stop_of[pos])
        users = list(w.stop_users[k])
        feats.append(_point(w.route[pos], {"role": "stop", "stop": k, "hover_s": float(w.hold_s[k]), "n_users": len(users), "users": users}))
    line = np.vstack([w.home[None, :], w.route])
    feats.append({"type": "Feature", "properties": {"role": "route", **summary},
                  "geometry": {"type": "LineString", "coordinates": line.tolist()}})
    for k, ring in enumerate(w.disks):
        feats.append({"type": "Feature", "properties": {"role": "coverage", "stop": k},
                      "geometry": {"type": "Polygon", "coordinates": [ring.tolist()]}})
    for zone, name in zip(w.zones, w.zone_names, strict=True):
        feats.append({"type": "Feature", "properties": {"role": "no-fly", "name": name},
                      "geometry": {"type": "Polygon", "coordinates": [r.tolist() for r in zone]}})
    return {"type": "FeatureCollection", "features": feats}


def _point(lonlat: NDArray[np.float64], props: dict[str, Any]) -> dict[str, Any]:
    return {"type": "Feature", "properties": props, "geometry": {"type": "Point", "coordinates": [float(lonlat[0]), float(lonlat[1])]}}


def write_mission_files(w: Waypoints, out_dir: str | os.PathLike[str], *, summary: dict[str, Any]) -> dict[str, str]:
    """Write ``mission.plan``, ``mission.waypoints`` and ``plan.geojson`` into ``out_dir``
    (created if need be), each atomically; returns name -> path."""
    os.makedirs(out_dir, exist_ok=True)
    paths = {
        "plan": os.path.join(out_dir, "mission.plan"),
        "waypoints": os.path.join(out_dir, "mission.waypoints"),
        "geojson": os.path.join(out_dir, "plan.geojson"),
    }
    atomic_write_text(paths["plan"], json.dumps(qgc_plan(w), indent=2, allow_nan=False) + "\n")
    atomic_write_text(paths["waypoints"], wpl_text(w))
    atomic_write_text(paths["geojson"], json.dumps(plan_geojson(w, summary=summary), allow_nan=False) + "\n")
    return paths
