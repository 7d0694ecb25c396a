"""``python -m bench.geo_example --out data/geo``: the worked example of docs/geo.md, made
here from a seed (coordinates chosen for this toolkit, copied from no data set).

Munich North (Oberschleißheim, Hochbrück, Fröttmaning, Freimann; about 7 x 5 km): 420
ground users in clusters around the settlements and scattered over the district, half of
them in D2D pairs, a depot at Fröttmaning, the district as the region, and two no-fly zones
drawn by hand around the Schleißheim airfield and the Allianz Arena stadium (approximate
outlines for a research scenario, not survey data and not for real flights). Writes
``munich-north-users.geojson`` and ``munich-north-zones.geojson``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from bench.harness.output import check_writable
from disk_cover.cli import ArgumentParser, run
from disk_cover.files import atomic_write_text

PROG = "python -m bench.geo_example"
SEED = 23
REGION = (11.545, 48.203, 11.640, 48.252)  # lon_min, lat_min, lon_max, lat_max
DEPOT = (11.5905, 48.2142)  # Fröttmaning
# (lon, lat, spread in degrees of latitude, users)
CLUSTERS = (
    (11.5625, 48.2490, 0.0030, 80),  # Oberschleißheim
    (11.6250, 48.2460, 0.0025, 60),  # Hochbrück
    (11.6050, 48.2080, 0.0030, 70),  # Freimann
    (11.5880, 48.2200, 0.0020, 40),  # Fröttmaning
    (11.6245, 48.2188, 0.0012, 30),  # around and in the stadium
)
SCATTERED = 140
AIRFIELD = [  # Schleißheim airfield, runway 07/25 and aprons, lon/lat
    [11.5480, 48.2372], [11.5560, 48.2355], [11.5725, 48.2383], [11.5738, 48.2418],
    [11.5650, 48.2440], [11.5530, 48.2428], [11.5480, 48.2372],
]


def _octagon(lon: float, lat: float, radius_m: float) -> list[list[float]]:
    """A regular octagon around (lon, lat), counter-clockwise, closed."""
    k = np.arange(9) % 8
    a = np.pi / 8 + k * np.pi / 4
    dlat = radius_m / 111_320.0 * np.sin(a)
    dlon = radius_m / (111_320.0 * np.cos(np.radians(lat))) * np.cos(a)
    return [[round(lon + x, 7), round(lat + y, 7)] for x, y in zip(dlon, dlat, strict=True)]


def users(rng: np.random.Generator) -> np.ndarray:
    """(n, 2) lon/lat of the users, clipped to the region."""
    parts = []
    for lon, lat, spread, count in CLUSTERS:
        d = rng.normal(size=(count, 2)) * spread
        d[:, 0] /= np.cos(np.radians(lat))
        parts.append(np.column_stack([lon + d[:, 0], lat + d[:, 1]]))
    lo, hi = np.array(REGION[:2]), np.array(REGION[2:])
    parts.append(lo + rng.random((SCATTERED, 2)) * (hi - lo))
    pts = np.vstack(parts)
    return np.clip(pts, lo + 1e-4, hi - 1e-4)


def example(seed: int = SEED) -> tuple[dict[str, object], dict[str, object]]:
    """The users file and the zones file, as GeoJSON objects."""
    rng = np.random.default_rng(seed)
    pts = users(rng)
    n = pts.shape[0]
    paired = rng.permutation(n)[: n // 2]
    pair_of = {int(u): f"p{k // 2}" for k, u in enumerate(paired[: 2 * (paired.size // 2)])}
    feats: list[dict[str, object]] = []
    for i, (lon, lat) in enumerate(pts):
        props: dict[str, object] = {"name": f"u{i:03d}"}
        if i in pair_of:
            props["pair"] = pair_of[i]
        feats.append({"type": "Feature", "properties": props,
                      "geometry": {"type": "Point", "coordinates": [round(float(lon), 7), round(float(lat), 7)]}})
    x0, y0, x1, y1 = REGION
    feats.append({"type": "Feature", "properties": {"role": "region", "name": "Munich North"},
                  "geometry": {"type": "Polygon", "coordinates": [[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]]}})
    feats.append({"type": "Feature", "properties": {"role": "depot", "name": "Fröttmaning"},
                  "geometry": {"type": "Point", "coordinates": list(DEPOT)}})
    zones: dict[str, object] = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"role": "no-fly", "name": "Schleißheim airfield"},
         "geometry": {"type": "Polygon", "coordinates": [AIRFIELD]}},
        {"type": "Feature", "properties": {"role": "no-fly", "name": "Allianz Arena"},
         "geometry": {"type": "Polygon", "coordinates": [_octagon(11.6247, 48.2188, 350.0)]}},
    ]}
    return {"type": "FeatureCollection", "features": feats}, zones


def main(argv: Sequence[str] | None = None) -> int:
    p = ArgumentParser(prog=PROG, description="Write the worked example of docs/geo.md.")
    p.add_argument("--out", default="data/geo", help="folder for the two GeoJSON files (default data/geo)")
    p.add_argument("--seed", type=int, default=SEED, help=f"random seed (default {SEED})")
    args = p.parse_args(argv)
    out = Path(args.out)
    check_writable(out)
    u, z = example(args.seed)
    for name, obj in (("munich-north-users.geojson", u), ("munich-north-zones.geojson", z)):
        atomic_write_text(out / name, json.dumps(obj, ensure_ascii=False, indent=1) + "\n")
        print(f"wrote {out / name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
