"""The instance's optional ``crs`` and ``no_fly`` fields: the schema, the checks, and files
of today's schema unchanged."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import jsonschema
import pytest

from disk_cover import Instance, InstanceError, load_instance, solve_milp

ZONE = [[[100.0, -50.0], [300.0, -50.0], [300.0, 50.0], [100.0, 50.0], [100.0, -50.0]]]
BASE = {"schema": 1, "users": [[0.0, 0.0], [200.0, 0.0], [400.0, 0.0]], "radius": 120.0, "origin": [-200.0, 0.0]}
ROOT = Path(__file__).resolve().parents[3]


def _schema() -> dict:
    return json.loads(resources.files("disk_cover.instance").joinpath("instance.schema.json").read_text())


def test_schema_and_loader_accept_the_new_fields() -> None:
    data = {**BASE, "crs": "EPSG:32632", "no_fly": [ZONE]}
    jsonschema.validate(data, _schema())
    inst = Instance.from_dict(data)
    assert inst.crs == "EPSG:32632" and len(inst.no_fly) == 1 and not inst.no_fly[0][0].flags.writeable
    assert Instance.from_dict(inst.to_dict()) == inst
    assert "no_fly" not in Instance.from_dict(BASE).to_dict()  # absent fields stay absent


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"no_fly": [[[[0, 0], [1, 0], [1, 1], [0, 1]]]]}, "no_fly[0][0]"),  # not closed
        ({"no_fly": [[[[0, 0], [1, 1], [1, 0], [0, 1], [0, 0]]]]}, "no_fly[0]"),  # bow-tie
        ({"no_fly": [ZONE, [[[150.0, 0.0], [350.0, 0.0], [350.0, 90.0], [150.0, 0.0]]]]}, "no_fly[1]"),  # overlap
        ({"no_fly": [[[[-250.0, -10.0], [-150.0, -10.0], [-150.0, 10.0], [-250.0, 10.0], [-250.0, -10.0]]]]}, "origin"),
        ({"no_fly": [[[[0, 0], [1, 0], [0, 0]]]]}, "no_fly[0][0]"),  # too few points
        ({"no_fly": "zone"}, "no_fly"),
        ({"crs": "EPSG:4326"}, "crs"),  # not projected
        ({"crs": "EPSG:99999999"}, "crs"),
    ],
)
def test_bad_zone_or_crs_names_the_field(change: dict, field: str) -> None:
    with pytest.raises(InstanceError) as err:
        Instance.from_dict({**BASE, **change})
    assert err.value.field == field


def test_todays_files_load_the_same(tmp_path: Path) -> None:
    """A committed instance file: no zone fields appear, and the cover is the same with an
    empty zone list as without."""
    path = ROOT / "data" / "paper-hppp-pairs-s2-n40.json"
    inst = load_instance(path)
    assert inst.crs is None and inst.no_fly == ()
    assert set(inst.to_dict()) <= set(json.loads(path.read_text())) | {"name", "altitude", "origin", "region", "pairs"}
    a, b = solve_milp(inst, d2d=True), solve_milp(inst.replace(no_fly=()), d2d=True)
    assert a.objective == b.objective and (a.stops == b.stops).all()
