"""GeoJSON input: the projection, and bad input at the mission command line, each one line
on stderr, exit status 2, naming the file, the feature index and the field."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from disk_cover import load_instance, save_instance
from disk_cover.cli import run
from disk_cover.commands import mission as mission_command
from disk_cover.geo import read_geojson
from tests.disk_cover.geo._files import (
    LAT,
    LON,
    M_LAT,
    M_LON,
    collection,
    point,
    polygon,
    square,
    users,
    write,
)

BOWTIE = [[LON, LAT], [LON + 0.01, LAT + 0.01], [LON + 0.01, LAT], [LON, LAT + 0.01], [LON, LAT]]
BIG = square(0.0, 0.0, 3000.0)

# (label, users features, zones features or None, extra flags, what the message names)
CASES = [
    ("latitude", [point(LON, 91.0)], None, [], ["features[0].geometry.coordinates[1]", "latitude"]),
    ("longitude", users(3) + [point(181.0, LAT)], None, [], ["features[3].geometry.coordinates[0]", "longitude"]),
    ("selfintersecting", users(3), [polygon(BOWTIE, name="bad")], [], ["features[0].geometry.coordinates", "Self-intersection"]),
    ("unservable", [point(LON, LAT, name="deep"), point(LON + 4000 * M_LON, LAT, name="out")], [polygon(BIG)],
     ["--radius", "100"], ["features[0].geometry.coordinates", "unservable", "'deep'"]),
    ("toolarge", [point(5.0, 48.0), point(15.0, 48.0)], None, [], ["features[1].geometry.coordinates", "too large for one UTM zone"]),
    ("mixed", users(3), [point(LON, LAT)], [], ["features[0].geometry.type", "mixed geometry types"]),
    ("linestring", users(3) + [{"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[LON, LAT], [LON, LAT + 0.01]]}}],
     None, [], ["features[3].geometry.type", "unsupported geometry type"]),
    ("unknown", users(2) + [{"type": "Feature", "properties": {}, "geometry": {"type": "Circle", "coordinates": [LON, LAT]}}],
     None, [], ["features[2].geometry.type", "unknown geometry type"]),
    ("polygonrole", users(2) + [polygon(square(0, 0, 10))], None, [], ["features[2].properties.role", "mixed geometry types"]),
    ("open ring", users(2), [polygon(square(0, 0, 10)[:-1] + [[LON, LAT]])], [], ["features[0].geometry.coordinates[0]", "closed"]),
    ("partner", [point(LON, LAT, name="a", partner="zz")], None, [], ["features[0].properties.partner"]),
    ("crs", users(2), None, ["--crs", "EPSG:4326"], ["--crs", "projected"]),
]


@pytest.mark.parametrize(("label", "feats", "zones", "flags", "names"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], label: str,
                                       feats: list, zones: list | None, flags: list[str], names: list[str]) -> None:
    args = [write(tmp_path / "users.geojson", collection(feats))]
    if zones is not None:
        args += ["--zones", write(tmp_path / "zones.geojson", collection(zones))]
    try:
        code = run(mission_command.main, mission_command.PROG, [*args, *flags, "--out", str(tmp_path / "out")])
    except SystemExit as stop:
        code = int(stop.code or 0)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert "Traceback" not in err
    for name in names:
        assert name in lines[0], lines[0]
    assert not (tmp_path / "out" / "mission.plan").exists()


def test_projection_and_instance_round_trip(tmp_path: Path) -> None:
    feats = users(10) + [polygon(square(0.0, 0.0, 1200.0), role="region")]
    sc = read_geojson(write(tmp_path / "u.geojson", collection(feats)), zones_path=write(
        tmp_path / "z.geojson", collection([polygon(square(0, 0, 50)), polygon(square(30, 30, 50))])))
    inst = sc.instance
    assert inst.crs == "EPSG:32632" and inst.radius == pytest.approx(430.1, abs=0.1)
    assert len(inst.no_fly) == 1 and sc.zone_names == ("zone 0+zone 1",)  # overlapping zones merged
    # metres: user 0 is where its offsets put it, relative to another user
    ll = np.array([f["geometry"]["coordinates"] for f in feats[:10]])
    d = np.hypot(*(inst.users[1] - inst.users[0]))
    want = np.hypot((ll[1, 0] - ll[0, 0]) / M_LON, (ll[1, 1] - ll[0, 1]) / M_LAT)
    assert d == pytest.approx(want, rel=2e-3)  # UTM scale and the spherical approximation
    back = sc.projection.inverse(sc.projection.forward(ll))
    assert np.abs(back - ll).max() < 1e-9
    save_instance(inst, tmp_path / "inst.json")
    again = load_instance(tmp_path / "inst.json")
    assert again.crs == inst.crs and again.no_fly[0][0].tolist() == inst.no_fly[0][0].tolist()
    assert again.replace(name=inst.name) == inst.replace(name=inst.name)
