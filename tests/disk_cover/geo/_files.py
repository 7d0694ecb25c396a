"""Small GeoJSON scenarios written for the tests (coordinates made up here)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

LON, LAT = 11.60, 48.22  # near Munich
M_LAT = 1.0 / 111_320.0  # degrees of latitude per metre (about)
M_LON = M_LAT / np.cos(np.radians(LAT))


def point(lon: float, lat: float, **props: Any) -> dict[str, Any]:
    return {"type": "Feature", "properties": props, "geometry": {"type": "Point", "coordinates": [lon, lat]}}


def polygon(ring: list[list[float]], **props: Any) -> dict[str, Any]:
    return {"type": "Feature", "properties": props, "geometry": {"type": "Polygon", "coordinates": [ring]}}


def square(cx_m: float, cy_m: float, half_m: float) -> list[list[float]]:
    """A closed square ring, centre and half side in metres from (LON, LAT)."""
    c = [(-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)]
    return [[LON + (cx_m + sx * half_m) * M_LON, LAT + (cy_m + sy * half_m) * M_LAT] for sx, sy in c]


def users(n: int = 24, seed: int = 5) -> list[dict[str, Any]]:
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-900.0, 900.0, (n, 2))
    out = []
    for i, (x, y) in enumerate(xy):
        props: dict[str, Any] = {"name": f"u{i}"}
        if i < 8:
            props["pair"] = f"p{i // 2}"
        out.append(point(LON + x * M_LON, LAT + y * M_LAT, **props))
    return out


def collection(features: list[dict[str, Any]]) -> dict[str, Any]:
    return {"type": "FeatureCollection", "features": features}


def write(path: Path, obj: Any) -> str:
    path.write_text(json.dumps(obj))
    return str(path)


def scenario(tmp: Path) -> tuple[str, str]:
    """(users file, zones file): 24 users, a depot, two square zones."""
    u = write(tmp / "users.geojson", collection(users() + [point(LON - 1000 * M_LON, LAT, role="depot", name="base")]))
    z = write(tmp / "zones.geojson", collection([polygon(square(0.0, 0.0, 250.0), name="stadium"),
                                                polygon(square(500.0, -500.0, 150.0), name="airfield")]))
    return u, z
