"""disk_cover.limits: each cap refuses its hostile input with the cap's name and the value,
before the work it would inflate (issue 26); inputs under the caps still work."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest

import disk_cover.limits as limits
from bench.sweep_spec import SpecError, parse_spec
from disk_cover import Instance, verify
from disk_cover.cover.fast import fast_cover
from disk_cover.cover.patterns import hex_cover, start_cover
from disk_cover.errors import InstanceError, ParameterError
from disk_cover.instance.cetsp import read_cetsp
from disk_cover.instance.generate import paper_setting
from disk_cover.limits import load_json
from heuristics.strip import strip_plan


def _spec(seeds: object, grid: dict[str, object] | None = None) -> dict[str, object]:
    fam: dict[str, object] = {"name": "h", "generator": "hppp", "params": {"pairs": True}}
    fam["grid"] = grid or {"density": [1e-5]}
    return {"sweep": {"methods": ["greedy"], "modes": ["strict"], "seeds": seeds},
            "instances": [fam]}


def test_a_billion_seeds_are_refused_before_any_task_is_built() -> None:
    t0 = time.perf_counter()
    with pytest.raises(SpecError, match="MAX_TASKS"):
        parse_spec(_spec(10**9))
    with pytest.raises(SpecError, match="MAX_TASKS"):  # grid points x seeds over the cap
        parse_spec(_spec(1000, {"density": [1e-5 * (1 + k) for k in range(200)]}))
    assert time.perf_counter() - t0 < 5.0
    assert len(parse_spec(_spec(2)).tasks) == 2


def test_clustered_resampling_ends_with_an_error_naming_sigma() -> None:
    with pytest.raises(ParameterError, match="MAX_RESAMPLE_ROUNDS") as info:
        paper_setting(distribution="clustered", sigma=1e12, seed=0)
    assert info.value.name == "sigma"
    assert paper_setting(distribution="clustered", sigma=150.0, seed=0).n == 40


def _grid_users(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 2000, size=(n, 2)).astype(float)


def test_strip_refuses_more_stops_than_the_cap_before_placing_any() -> None:
    inst = Instance(users=_grid_users(1600), radius=1.0)
    with pytest.raises(ParameterError, match="MAX_STOPS"):
        strip_plan(inst)
    assert strip_plan(inst.replace(radius=100.0)).n_stops < limits.MAX_STOPS


@pytest.mark.parametrize("radius", [0.01, 0.1, 1.0])
def test_tiny_radii_skip_the_lattice_and_cover_within_the_limit(radius: float) -> None:
    users = _grid_users(1600)
    assert hex_cover(users, radius) is None
    start, kind = start_cover(users, radius)
    assert kind == "users" and start.shape[0] == np.unique(users, axis=0).shape[0]
    inst = Instance(users=users, radius=radius)
    res = fast_cover(inst, time_limit=2.0)
    assert verify(inst, res.stops).all_served and res.objective >= res.bound
    assert hex_cover(users, 100.0) is not None


def test_cetsp_lines_are_counted_before_parsing(tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "t.cetsp"
    path.write_text("//Depot is 0, 0, 0\n" + "1 1 0 1 1\n" * 20)
    assert read_cetsp(path).n == 20
    monkeypatch.setattr(limits, "MAX_LINES", 10)
    with pytest.raises(InstanceError, match="MAX_LINES"):
        read_cetsp(path)


def test_json_depth_and_size(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "x.json"
    path.write_text("[" * (limits.MAX_JSON_DEPTH + 1) + "]" * (limits.MAX_JSON_DEPTH + 1))
    with pytest.raises(InstanceError, match="MAX_JSON_DEPTH"):
        load_json(path)
    path.write_text("[" * limits.MAX_JSON_DEPTH + "]" * limits.MAX_JSON_DEPTH)
    load_json(path)
    path.write_text(json.dumps({"users": [[1, 2]] * 100}))
    assert len(load_json(path)["users"]) == 100
    monkeypatch.setattr(limits, "MAX_FILE_BYTES", 100)
    with pytest.raises(InstanceError, match="MAX_FILE_BYTES"):
        load_json(path)
