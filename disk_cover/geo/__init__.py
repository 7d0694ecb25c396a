"""Field missions: users on a real map, no-fly zones, and mission files that QGroundControl,
Mission Planner, MAVProxy and ArduPilot / PX4 load (docs/geo.md).

``geojson``   :func:`read_geojson`: GeoJSON (RFC 7946) users, region, depot and zones,
              checked and projected to metres (UTM or a CRS given) -> :class:`GeoScenario`;
``reader``    one file's features checked (RFC 7946 structure, ranges, rings, validity);
``project``   the projection (pyproj);
``zones``     the allowed plane, the exact candidates it adds, the unservable users (shapely);
``legs``      shortest zone-avoiding legs over the visibility graph (networkx), the flown
              route of any stop sequence (:func:`detour_route`);
``mission``   :func:`plan_mission`: cover, path, refinement with the zones, checked;
``writers``   ``plan.geojson``, QGroundControl ``.plan`` and ``QGC WPL 110`` files;
``figure``    the picture of a mission.

The independent checks are :func:`disk_cover.verify` (no stop inside a zone) and
:func:`disk_cover.verify_zones.check_legs` (no leg across one).
"""

from disk_cover.geo.geojson import GeoScenario, read_geojson
from disk_cover.geo.legs import Legs, detour_route
from disk_cover.geo.mission import FieldMission, plan_mission, to_waypoints
from disk_cover.geo.writers import Waypoints, write_mission_files
from disk_cover.geo.zones import Zones, allowed_candidates, unservable_units, zones_of

__all__ = [
    "FieldMission",
    "GeoScenario",
    "Legs",
    "Waypoints",
    "Zones",
    "allowed_candidates",
    "detour_route",
    "plan_mission",
    "read_geojson",
    "to_waypoints",
    "unservable_units",
    "write_mission_files",
    "zones_of",
]
