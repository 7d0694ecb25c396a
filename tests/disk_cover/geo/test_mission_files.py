"""The mission files: pymavlink's waypoint loader reads the WPL file; the .plan round trip
lands within 0.1 m of every planned stop; plan.geojson holds what it says; the mission
command end to end."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from pymavlink import mavwp

from disk_cover import verify
from disk_cover.cli import run
from disk_cover.commands import mission as mission_command
from disk_cover.geo import (
    FieldMission,
    plan_mission,
    read_geojson,
    to_waypoints,
    write_mission_files,
)
from disk_cover.geo.writers import (
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
)
from disk_cover.verify_zones import check_legs
from tests.disk_cover.geo._files import scenario


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[FieldMission, dict[str, str]]:
    tmp = tmp_path_factory.mktemp("mission")
    users, zones = scenario(tmp)
    sc = read_geojson(users, zones_path=zones, radius=200.0)
    m = plan_mission(sc, d2d=True)
    paths = write_mission_files(to_waypoints(m), tmp / "out", summary={"stops": int(m.stops.shape[0])})
    return m, paths


def test_the_mission_is_checked(written: tuple[FieldMission, dict[str, str]]) -> None:
    m, _ = written
    inst = m.scenario.instance
    assert len(inst.no_fly) == 2 and inst.crs == "EPSG:32632"
    assert verify(inst, m.stops, d2d=True).all_served
    assert check_legs(inst, m.route).clear
    assert (m.stop_of < 0).sum() >= 2  # the depot, the return, detours


def test_pymavlink_loads_the_wpl_file(written: tuple[FieldMission, dict[str, str]]) -> None:
    m, paths = written
    loader = mavwp.MAVWPLoader()
    count = loader.load(paths["waypoints"])
    lines = Path(paths["waypoints"]).read_text().splitlines()
    assert lines[0] == "QGC WPL 110" and count == len(lines) - 1
    cmds = [loader.wp(i).command for i in range(count)]
    assert cmds[1] == MAV_CMD_NAV_TAKEOFF and cmds[-1] == MAV_CMD_NAV_RETURN_TO_LAUNCH
    stops = [loader.wp(i) for i in range(count) if loader.wp(i).command == MAV_CMD_NAV_WAYPOINT and loader.wp(i).param1 > 0]
    assert len(stops) == m.stops.shape[0]
    np.testing.assert_allclose([w.param1 for w in stops], m.hover_by_stop, rtol=1e-6)
    xy = m.scenario.projection.forward(np.array([[w.y, w.x] for w in stops]))
    assert np.hypot(*(xy - m.stops).T).max() < 0.1
    assert all(loader.wp(i).z == pytest.approx(100.0) for i in range(1, count - 1))


def test_plan_round_trip_within_a_decimetre(written: tuple[FieldMission, dict[str, str]]) -> None:
    m, paths = written
    plan = json.loads(Path(paths["plan"]).read_text())
    assert plan["fileType"] == "Plan"
    items = plan["mission"]["items"]
    proj = m.scenario.projection
    route = np.array([[it["params"][5], it["params"][4]] for it in items if it["command"] == MAV_CMD_NAV_WAYPOINT])
    back = proj.forward(route)  # QGC writes [lat, lon]
    assert np.hypot(*(back - m.route[1:]).T).max() < 0.1
    holds = np.array([it["params"][0] for it in items if it["command"] == MAV_CMD_NAV_WAYPOINT])
    stops = back[holds > 0]
    assert np.hypot(*(stops - m.stops).T).max() < 0.1
    home = proj.forward(np.array([plan["mission"]["plannedHomePosition"][1::-1]]))[0]
    assert np.hypot(*(home - m.scenario.instance.origin)) < 0.1
    fences = plan["geoFence"]["polygons"]
    assert len(fences) == 2 and not any(f["inclusion"] for f in fences)
    ring = proj.forward(np.array(fences[0]["polygon"])[:, ::-1])
    zone = m.scenario.instance.no_fly[0][0][:-1]
    assert np.hypot(*(ring - zone).T).max() < 0.1


def test_plan_geojson(written: tuple[FieldMission, dict[str, str]]) -> None:
    m, paths = written
    feats = json.loads(Path(paths["geojson"]).read_text())["features"]
    roles = [f["properties"]["role"] for f in feats]
    k = m.stops.shape[0]
    assert roles.count("stop") == k and roles.count("coverage") == k and roles.count("no-fly") == 2
    route = next(f for f in feats if f["properties"]["role"] == "route")
    assert len(route["geometry"]["coordinates"]) == m.route.shape[0]
    served = sum(f["properties"]["n_users"] for f in feats if f["properties"]["role"] == "stop")
    assert served == int(m.coverage.covered.sum())


def test_mission_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    users, zones = scenario(tmp_path)
    out = tmp_path / "cmd"
    code = run(mission_command.main, mission_command.PROG, [users, "--zones", zones, "--radius", "200", "--end", "last", "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 0 and "stops" in text and "energy" in text
    assert {p.name for p in out.iterdir()} == {"mission.plan", "mission.waypoints", "plan.geojson"}
    last = Path(out / "mission.waypoints").read_text().splitlines()[-1].split("\t")
    assert last[3] == "21"  # land at the last stop
