"""WGS 84 longitude/latitude to metres and back: the UTM zone of the data, or a CRS given.

The UTM zone is the one of the midpoint of the data's longitudes (north or south by the
midpoint of its latitudes). UTM keeps the scale error under 0.1 % within a zone's 6 degrees
of longitude; data reaching more than :data:`UTM_MARGIN_DEG` beyond its zone, or beyond
UTM's latitudes (80 S to 84 N), is refused as too large for one zone: give a CRS instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pyproj import CRS, Transformer

__all__ = ["UTM_MARGIN_DEG", "Projection", "utm_zone", "zone_bounds"]

UTM_MARGIN_DEG = 1.0
"""Degrees of longitude the data may reach beyond its UTM zone's edges (scale error there
about 0.2 % at the equator)."""


def utm_zone(lon: float, lat: float) -> str:
    """The EPSG code of the UTM zone holding (lon, lat), WGS 84: ``"EPSG:326zz"`` (north)
    or ``"EPSG:327zz"`` (south)."""
    zone = min(int((lon + 180.0) // 6.0) + 1, 60)
    return f"EPSG:{(32600 if lat >= 0 else 32700) + zone}"


def zone_bounds(code: str) -> tuple[float, float]:
    """Longitudes (west, east) of a UTM zone's band, from its EPSG code."""
    zone = int(code[-2:])
    west = -180.0 + 6.0 * (zone - 1)
    return west, west + 6.0


@dataclass(frozen=True)
class Projection:
    """Forward (lon, lat) -> (x, y) metres and inverse, on ``crs`` (always x = east first)."""

    crs: str

    def __post_init__(self) -> None:
        target = CRS.from_user_input(self.crs)
        object.__setattr__(self, "_fwd", Transformer.from_crs("EPSG:4326", target, always_xy=True))
        object.__setattr__(self, "_inv", Transformer.from_crs(target, "EPSG:4326", always_xy=True))

    def forward(self, lonlat: NDArray[np.float64]) -> NDArray[np.float64]:
        """(k, 2) longitude, latitude in degrees -> (k, 2) metres."""
        ll = np.asarray(lonlat, dtype=np.float64).reshape(-1, 2)
        x, y = self._fwd.transform(ll[:, 0], ll[:, 1])  # type: ignore[attr-defined]
        return np.column_stack([x, y]).astype(np.float64)

    def inverse(self, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        """(k, 2) metres -> (k, 2) longitude, latitude in degrees."""
        pts = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        lon, lat = self._inv.transform(pts[:, 0], pts[:, 1])  # type: ignore[attr-defined]
        return np.column_stack([lon, lat]).astype(np.float64)
