"""Users, the service region, the depot and no-fly zones from GeoJSON (RFC 7946), projected
to the toolkit's instance in metres: :func:`read_geojson` -> :class:`GeoScenario`.

The file is a FeatureCollection in WGS 84 longitude/latitude. Each feature's role is its
``properties.role``:

==========  ======================  =====================================================
role        geometry                meaning
==========  ======================  =====================================================
``user``    Point (the default)     a ground user; properties ``name`` (else the feature
                                    ``id``), ``partner`` (the name of its D2D partner) or
                                    ``pair`` (an id two users share), ``radius`` (metres)
``depot``   Point                   the take-off point (at most one)
``region``  Polygon / MultiPolygon  the service area (at most one); the instance's region
                                    is its bounding box in metres
``no-fly``  Polygon / MultiPolygon  an exclusion zone (the default in a zones file)
==========  ======================  =====================================================

Checked, each failure an :class:`~disk_cover.errors.InstanceError` naming the file, the
feature index and the field: the FeatureCollection and Feature structure, positions of two
or three finite numbers with longitude in [-180, 180] and latitude in [-90, 90], rings of at
least four positions with the first equal to the last, polygons that do not intersect
themselves (shapely's validity), known geometry types (Point, Polygon, MultiPolygon; the
other RFC 7946 types are refused, as is a geometry that does not fit its role, e.g. a Point
in a zones file), users inside the region, partners that exist. Winding order is not
enforced (RFC 7946 says parsers should not reject it).

Projection (:mod:`disk_cover.geo.project`): the UTM zone of the data, or ``crs`` (a projected
CRS in metres). Overlapping zones are merged (their union), so the instance's zones are
disjoint. RFC 7946 draws an edge as a straight line in longitude/latitude, which is curved
in the projected plane (by 7 cm over an east-west edge of 1.8 km at 48 N, 30 cm over 3.7 km,
2.2 m over 9 km): every polygon edge is first cut, in longitude/latitude, into pieces of at
most :data:`DENSIFY_M` (100 m, bending by under 1 mm), whose ends are projected.
Without a depot the take-off point is the user nearest the centre of the users' bounding
box among those not inside a zone; a depot outside the region widens the instance's region
to hold it (the UAV may take off outside the service area).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from numpy.typing import NDArray

from disk_cover.errors import InstanceError
from disk_cover.geo.project import UTM_MARGIN_DEG, Projection, utm_zone, zone_bounds
from disk_cover.geo.reader import FeatureReader
from disk_cover.instance.model import DEFAULT_ALTITUDE, Instance
from disk_cover.instance.validate import ZONE_TOL, crs_string

__all__ = ["DEFAULT_CHANNEL", "GeoScenario", "read_geojson"]

DEFAULT_CHANNEL = {"snr_ref_db": 70.0, "snr_threshold_db": 17.1}
"""The paper's channel (gamma_0^U = 70 dB, gamma_th = 17.1 dB, free space): R_C* follows
from eq. (4) at the altitude when no radius is given (430 m at H = 100 m)."""

DENSIFY_M = 100.0
"""Metres: the longest piece of a polygon edge projected as a straight segment."""



@dataclass(frozen=True, eq=False)
class GeoScenario:
    """A field scenario: the instance in metres and what ties it to the map.

    instance: users, radius, altitude, origin (the depot), region, pairs, ``crs`` and
        ``no_fly`` (merged, disjoint zones in metres).
    names: each user's name (``properties.name``, else the feature id, else ``user <k>``).
    features: each user's feature index in the users file.
    zone_names: each zone's name (the names of the features merged into it, joined by +).
    projection: lon/lat <-> metres on ``instance.crs``.
    depot_given: whether the file had a depot.
    """

    instance: Instance
    names: tuple[str, ...]
    features: tuple[int, ...]
    zone_names: tuple[str, ...]
    projection: Projection
    depot_given: bool


def _choose_crs(readers: list[FeatureReader], crs: str | None) -> str:
    if crs is not None:
        return crs_string("--crs", crs)
    where: list[tuple[str, str, list[float]]] = []
    for rd in readers:
        where += [(rd.source, f"features[{i}].geometry.coordinates", p) for i, p, _ in rd.users]
        where += [(rd.source, f"features[{i}].geometry.coordinates", p) for i, p in rd.depots]
        for i, polys in rd.regions:
            where += [(rd.source, f"features[{i}].geometry.coordinates", p) for poly in polys for ring in poly for p in ring]
        for i, _, polys in rd.zones:
            where += [(rd.source, f"features[{i}].geometry.coordinates", p) for poly in polys for ring in poly for p in ring]
    lon = np.array([w[2][0] for w in where])
    lat = np.array([w[2][1] for w in where])
    code = utm_zone(float((lon.min() + lon.max()) / 2), float((lat.min() + lat.max()) / 2))
    west, east = zone_bounds(code)
    off = np.maximum(west - UTM_MARGIN_DEG - lon, lon - east - UTM_MARGIN_DEG)
    off = np.maximum(off, np.maximum(lat - 84.0, -80.0 - lat))
    if (off > 0).any():
        k = int(np.argmax(off))
        src, field, pos = where[k]
        raise InstanceError(
            src, field, pos,
            f"too large for one UTM zone: {code} covers longitudes {west:g} to {east:g} "
            f"(+-{UTM_MARGIN_DEG:g}) and latitudes -80 to 84; give a CRS (--crs EPSG:...)",
        )
    return code


def read_geojson(
    users_path: str | os.PathLike[str],
    *,
    zones_path: str | os.PathLike[str] | None = None,
    radius: float | None = None,
    altitude: float = DEFAULT_ALTITUDE,
    crs: str | None = None,
) -> GeoScenario:
    """Read the users file (and a zones file), check every feature, project to metres.

    radius: R in metres; None: the channel model's radius at ``altitude``
    (:data:`DEFAULT_CHANNEL`). A user's ``radius`` property overrides it for that user.
    crs: a projected CRS in metres (``"EPSG:..."``); None: the UTM zone of the data.
    Raises InstanceError naming the file, the feature index and the field."""
    main = FeatureReader(users_path, zones_only=False)
    readers = [main] + ([FeatureReader(zones_path, zones_only=True)] if zones_path is not None else [])
    src = main.source
    if not main.users:
        raise InstanceError(src, "features", "<no Point users>", "must hold at least one user (a Point feature)")
    if len(main.depots) > 1:
        raise InstanceError(src, f"features[{main.depots[1][0]}].properties.role", "depot", "at most one depot")
    if len(main.regions) > 1:
        raise InstanceError(src, f"features[{main.regions[1][0]}].properties.role", "region", "at most one region")
    code = _choose_crs(readers, crs)
    proj = Projection(code)

    features = tuple(i for i, _, _ in main.users)
    names = tuple(str(p.get("name", fid)) for (_, _, p), fid in zip(main.users, main.user_ids, strict=True))
    seen: dict[str, int] = {}
    for k, nm in enumerate(names):
        if nm in seen:
            raise InstanceError(src, f"features[{features[k]}].properties.name", nm, f"the name of user features[{features[seen[nm]]}] too; names must be unique")
        seen[nm] = k
    users = proj.forward(np.array([p for _, p, _ in main.users]))
    pairs = _pairs(src, main, names, features, seen)
    radii = _radii(src, main, features, radius)

    zones_ll = [(src_rd.source, i, nm, polys) for src_rd in readers for i, nm, polys in src_rd.zones]
    polygons: list[shapely.Polygon] = []
    labels: list[str] = []
    for _, _, nm, polys in zones_ll:
        for poly in polys:
            rings = [_project_ring(proj, ring) for ring in poly]
            polygons.append(shapely.Polygon(rings[0], rings[1:]))
            labels.append(nm)
    no_fly, zone_names = _merge(polygons, labels)

    region = None
    if main.regions:
        i, polys = main.regions[0]
        shape = shapely.union_all([shapely.Polygon(_project_ring(proj, p[0]), [_project_ring(proj, h) for h in p[1:]]) for p in polys])
        outside = ~shapely.covers(shape.buffer(ZONE_TOL), shapely.points(users))
        if outside.any():
            k = int(np.argmax(outside))
            raise InstanceError(src, f"features[{features[k]}].geometry.coordinates", main.users[k][1], f"user {names[k]!r} outside the region (features[{i}])")
        region = np.array(shape.bounds, dtype=np.float64)

    depot_given = bool(main.depots)
    if depot_given:
        origin = proj.forward(np.array([main.depots[0][1]]))[0]
        if region is not None and not (region[0] <= origin[0] <= region[2] and region[1] <= origin[1] <= region[3]):
            region = np.array([min(region[0], origin[0]), min(region[1], origin[1]), max(region[2], origin[0]), max(region[3], origin[1])])
        for shape, nm in zip(no_fly, zone_names, strict=True):
            if shape.buffer(-ZONE_TOL).contains(shapely.Point(origin)):
                raise InstanceError(src, f"features[{main.depots[0][0]}].geometry.coordinates", main.depots[0][1], f"the depot is inside the no-fly zone {nm!r}")
    else:
        origin = _default_origin(users, no_fly)
    channel = None if radius is not None else dict(DEFAULT_CHANNEL)
    inst = Instance(
        users=users,
        radius=radius,
        altitude=altitude,
        origin=origin,
        region=region,
        pairs=pairs,
        user_radii=radii,
        channel=channel,
        crs=code,
        no_fly=tuple(_rings(z) for z in no_fly),
        name=Path(users_path).stem,
        source=src,
    )
    return GeoScenario(inst, names, features, tuple(zone_names), proj, depot_given)


def _project_ring(proj: Projection, ring: list[list[float]]) -> NDArray[np.float64]:
    """A closed lon/lat ring in metres, each edge cut in lon/lat into pieces of at most
    ``DENSIFY_M`` metres (measured on the projected ends) first."""
    ll = np.asarray(ring, dtype=np.float64)
    xy = proj.forward(ll)
    pieces = np.maximum(np.ceil(np.hypot(*np.diff(xy, axis=0).T) / DENSIFY_M), 1).astype(np.int64)
    parts = [ll[:1]]
    for k, count in enumerate(pieces):
        t = (np.arange(1, count + 1) / count)[:, None]
        parts.append(ll[k] + t * (ll[k + 1] - ll[k]))
    out = proj.forward(np.vstack(parts))
    out[-1] = out[0]  # closed exactly
    return out


def _pairs(src: str, rd: FeatureReader, names: tuple[str, ...], features: tuple[int, ...], index: dict[str, int]) -> NDArray[np.int64]:
    partner = [-1] * len(names)
    by_pair: dict[str, list[int]] = {}
    for k, (i, _, props) in enumerate(rd.users):
        if "partner" in props:
            other = str(props["partner"])
            if other not in index:
                raise InstanceError(src, f"features[{i}].properties.partner", props["partner"], "no user has this name")
            j = index[other]
            if j == k:
                raise InstanceError(src, f"features[{i}].properties.partner", props["partner"], "a user cannot pair with itself")
            for a, b in ((k, j), (j, k)):
                if partner[a] not in (-1, b):
                    raise InstanceError(src, f"features[{features[a]}].properties.partner", names[b], f"user {names[a]!r} already pairs with {names[partner[a]]!r}")
                partner[a] = b
        if "pair" in props:
            by_pair.setdefault(str(props["pair"]), []).append(k)
    for pid, members in by_pair.items():
        if len(members) != 2:
            raise InstanceError(src, f"features[{features[members[0]]}].properties.pair", pid, f"a pair id names exactly two users ({len(members)} have it)")
        a, b = members
        for x, y in ((a, b), (b, a)):
            if partner[x] not in (-1, y):
                raise InstanceError(src, f"features[{features[x]}].properties.pair", pid, f"user {names[x]!r} already pairs with {names[partner[x]]!r}")
            partner[x] = y
    pairs = [(k, j) for k, j in enumerate(partner) if j > k]
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def _radii(src: str, rd: FeatureReader, features: tuple[int, ...], radius: float | None) -> NDArray[np.float64] | None:
    own = [props.get("radius") for _, _, props in rd.users]
    if all(r is None for r in own):
        return None
    if radius is None:
        raise InstanceError(src, "radius", None, "users with a radius property need --radius for the others (or every user's own)")
    out = np.full(len(own), float(radius))
    for k, r in enumerate(own):
        if r is None:
            continue
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not math.isfinite(r) or r <= 0:
            raise InstanceError(src, f"features[{features[k]}].properties.radius", r, "must be a number of metres > 0")
        out[k] = float(r)
    return out


def _merge(polygons: list[shapely.Polygon], labels: list[str]) -> tuple[list[shapely.Polygon], list[str]]:
    """The union of the zones as disjoint polygons (in a fixed order: by their first
    source polygon), each named by the zones merged into it."""
    if not polygons:
        return [], []
    union = shapely.union_all(polygons)
    parts = list(union.geoms) if hasattr(union, "geoms") else [union]
    keyed = []
    for part in parts:
        part = shapely.geometry.polygon.orient(part, 1.0)
        members = [k for k, p in enumerate(polygons) if part.intersects(p)]
        keyed.append((members[0], part, "+".join(dict.fromkeys(labels[k] for k in members))))
    keyed.sort(key=lambda t: t[0])
    return [p for _, p, _ in keyed], [nm for _, _, nm in keyed]


def _rings(poly: shapely.Polygon) -> tuple[NDArray[np.float64], ...]:
    return (np.asarray(poly.exterior.coords, dtype=np.float64),) + tuple(
        np.asarray(h.coords, dtype=np.float64) for h in poly.interiors
    )


def _default_origin(users: NDArray[np.float64], zones: list[shapely.Polygon]) -> NDArray[np.float64]:
    centre = (users.min(axis=0) + users.max(axis=0)) / 2.0
    ok = np.ones(users.shape[0], dtype=bool)
    for z in zones:
        ok &= ~shapely.contains_xy(z.buffer(-ZONE_TOL), users[:, 0], users[:, 1])
    cand = np.flatnonzero(ok) if ok.any() else np.arange(users.shape[0])
    d = np.hypot(*(users[cand] - centre).T)
    return users[cand[int(np.argmin(d))]].copy()
