"""bench.pareto: the fronts file, CSV, figures and the command line."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from bench import pareto
from disk_cover import Instance, save_instance, verify
from disk_cover.energy import ServiceDemand, mission


def tiny(path: Path, name: str = "tiny") -> Path:
    rng = np.random.default_rng(5)
    inst = Instance(users=rng.uniform(0, 1000, size=(10, 2)), radius=300.0,
                    pairs=[[0, 1], [2, 3]], region=[0, 0, 1000, 1000], name=name)
    out = path / f"{name}.json"
    save_instance(inst, out)
    return out


def test_main_writes_fronts_csv_and_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tiny(tmp_path)
    out = tmp_path / "out"
    code = pareto.main(["--instances", str(src), "--out", str(out), "--modes", "d2d",
                        "--time-limit", "10", "--hover-s", "5", "--rounds", "1",
                        "--extra-stops", "1", "--path-time-limit", "0.1"])
    assert code == 0
    records = json.loads((out / "fronts.json").read_text())
    assert [(r["instance"], r["mode"]) for r in records] == [("tiny", "d2d")]
    inst = Instance.from_dict(json.loads(src.read_text()))
    rec = records[0]
    assert rec["points"] and rec["points"][0]["n_stops"] == rec["min_stops"]
    for p in rec["points"]:
        stops = np.array(p["stops"])
        assert verify(inst, stops, d2d=True).all_served
        assert p["energy_kj"] == pytest.approx(mission(inst, stops, hover_s=5.0, d2d=True).energy_kj)
    assert set(rec["baselines"]) == {"kmeans", "strip"}
    rows = list(csv.DictReader((out / "fronts.csv").open()))
    assert len(rows) == len(rec["points"]) and rows[0]["mode"] == "d2d"
    assert (out / "tiny-d2d.png").stat().st_size > 1000
    text = capsys.readouterr().out
    assert "least energy" in text and "kmeans" in text and "maximum-range speed 18.30" in text


def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": 1, "users": []}')
    with pytest.raises(SystemExit) as exc:
        pareto.run(pareto.main, pareto.PROG, ["--instances", str(bad), "--out", str(tmp_path),
                                              "--hover-s", "-3"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--hover-s" in err[0]
    with pytest.raises(SystemExit) as exc:
        pareto.run(pareto.main, pareto.PROG, ["--instances", str(bad), "--out", str(tmp_path / "o"),
                                              "--modes", "d2d"])
    assert exc.value.code == 2 and not (tmp_path / "o").exists()  # refused before any work
    assert "users" in capsys.readouterr().err


def test_hover_flags() -> None:
    assert pareto.hover_from_args(None, 2.0) == ServiceDemand(bits=2e6)
    assert pareto.hover_from_args(7.0, None) == 7.0
    with pytest.raises(pareto.ParameterError):
        pareto.hover_from_args(7.0, 2.0)
