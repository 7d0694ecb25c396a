"""One GeoJSON file's features, checked (RFC 7946 structure, positions, rings, polygon
validity, geometry types and roles): :class:`FeatureReader`. The roles and checks are listed
in :mod:`disk_cover.geo.geojson`; every failure is an InstanceError naming the file, the
feature index and the field."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import shapely
from shapely.validation import explain_validity

from disk_cover.errors import InstanceError

__all__ = ["FeatureReader", "KNOWN_TYPES"]

POINT_ROLES = ("user", "depot")
POLYGON_ROLES = ("region", "no-fly")
KNOWN_TYPES = ("Point", "Polygon", "MultiPolygon")
OTHER_RFC_TYPES = ("MultiPoint", "LineString", "MultiLineString", "GeometryCollection")


class FeatureReader:
    """One file's features, checked; positions gathered in lon/lat (``users``, ``depots``,
    ``regions``, ``zones``, each with its feature index)."""

    def __init__(self, path: str | os.PathLike[str], *, zones_only: bool) -> None:
        self.source = str(path)
        self.zones_only = zones_only
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise InstanceError(self.source, "<file>", self.source, f"cannot read: {getattr(exc, 'strerror', None) or exc}") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InstanceError(self.source, "<json>", f"line {exc.lineno} column {exc.colno}", f"malformed JSON: {exc.msg}") from None
        if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
            got = data.get("type") if isinstance(data, dict) else data
            raise InstanceError(self.source, "type", got, "must be a GeoJSON FeatureCollection")
        feats = data.get("features")
        if not isinstance(feats, list):
            raise InstanceError(self.source, "features", feats, "must be a list of Features")
        self.users: list[tuple[int, list[float], dict[str, Any]]] = []
        self.user_ids: list[str] = []
        self.depots: list[tuple[int, list[float]]] = []
        self.regions: list[tuple[int, list[list[list[list[float]]]]]] = []
        self.zones: list[tuple[int, str, list[list[list[list[float]]]]]] = []
        for i, feat in enumerate(feats):
            self.feature(i, feat)

    def fail(self, field: str, value: Any, reason: str) -> InstanceError:
        return InstanceError(self.source, field, value, reason)

    def feature(self, i: int, feat: Any) -> None:
        at = f"features[{i}]"
        if not isinstance(feat, dict) or feat.get("type") != "Feature":
            raise self.fail(f"{at}.type", feat.get("type") if isinstance(feat, dict) else feat, "must be a Feature")
        props = feat.get("properties")
        if props is None:
            props = {}
        if not isinstance(props, dict):
            raise self.fail(f"{at}.properties", props, "must be an object or null")
        geom = feat.get("geometry")
        if not isinstance(geom, dict):
            raise self.fail(f"{at}.geometry", geom, "must be a geometry object")
        kind = geom.get("type")
        if kind not in KNOWN_TYPES:
            why = "unsupported geometry type" if kind in OTHER_RFC_TYPES else "unknown geometry type"
            raise self.fail(f"{at}.geometry.type", kind, f"{why} (known: {', '.join(KNOWN_TYPES)})")
        coords = geom.get("coordinates")
        default = ("no-fly" if self.zones_only else None) if kind != "Point" else ("no-fly" if self.zones_only else "user")
        role = props.get("role", default)
        if kind == "Point":
            if role not in POINT_ROLES:
                why = "a zones file holds polygons only" if self.zones_only else f"a Point's role is one of {', '.join(POINT_ROLES)}"
                raise self.fail(f"{at}.geometry.type", kind, f"mixed geometry types: {why} (role {role!r})")
            pos = self.position(f"{at}.geometry.coordinates", coords)
            if role == "user":
                fid = feat.get("id")
                self.user_ids.append(str(fid) if fid is not None else f"user {len(self.users)}")
                self.users.append((i, pos, props))
            else:
                self.depots.append((i, pos))
            return
        if role not in POLYGON_ROLES or (self.zones_only and role != "no-fly"):
            allowed = ("no-fly",) if self.zones_only else POLYGON_ROLES
            raise self.fail(f"{at}.properties.role", role, f"mixed geometry types: a {kind}'s role is one of {', '.join(allowed)}")
        polys: list[Any] = [coords]
        if kind == "MultiPolygon":
            if not isinstance(coords, list) or not coords:
                raise self.fail(f"{at}.geometry.coordinates", coords, "a MultiPolygon is a non-empty list of polygons")
            polys = coords
        checked = []
        for k, poly in enumerate(polys):
            field = f"{at}.geometry.coordinates" + ("" if kind == "Polygon" else f"[{k}]")
            checked.append(self.polygon(field, poly))
        if role == "region":
            self.regions.append((i, checked))
        else:
            name = props.get("name", feat.get("id", f"zone {i}"))
            self.zones.append((i, str(name), checked))

    def position(self, field: str, value: Any) -> list[float]:
        if not isinstance(value, list) or len(value) not in (2, 3):
            raise self.fail(field, value, "a position is [longitude, latitude] (or with altitude)")
        for j, c in enumerate(value):
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
                raise self.fail(f"{field}[{j}]", c, "must be a finite number")
        lon, lat = float(value[0]), float(value[1])
        if not -180.0 <= lon <= 180.0:
            raise self.fail(f"{field}[0]", lon, "longitude outside [-180, 180]")
        if not -90.0 <= lat <= 90.0:
            raise self.fail(f"{field}[1]", lat, "latitude outside [-90, 90]")
        return [lon, lat]

    def polygon(self, field: str, value: Any) -> list[list[list[float]]]:
        if not isinstance(value, list) or not value:
            raise self.fail(field, value, "a Polygon is a non-empty list of linear rings")
        rings = []
        for r, ring in enumerate(value):
            if not isinstance(ring, list) or len(ring) < 4:
                raise self.fail(f"{field}[{r}]", ring, "a linear ring has at least 4 positions")
            pts = [self.position(f"{field}[{r}][{j}]", p) for j, p in enumerate(ring)]
            if pts[0] != pts[-1]:
                raise self.fail(f"{field}[{r}]", [pts[0], pts[-1]], "a linear ring must be closed (first position == last)")
            rings.append(pts)
        shape = shapely.Polygon(rings[0], rings[1:])
        if not shape.is_valid:
            raise self.fail(field, rings[0][:3], f"invalid polygon: {explain_validity(shape)}")
        return rings
