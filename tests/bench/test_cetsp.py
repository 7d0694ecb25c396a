"""bench.cetsp: every tour is kept beside the table and can be re-checked from its file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bench.cetsp import TOUR_FORMAT, check_tour, main

TINY = """//x y z radius demand
10 0 0 1 1
30 0 0 1 1
20 5 0 1 1
//Depot is 0, 0, 0
"""


def _tiny(tmp_path: Path) -> Path:
    f = tmp_path / "tri.txt"
    f.write_text(TINY)
    return f


def test_tour_kept_and_rechecked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f, out = _tiny(tmp_path), tmp_path / "out"
    assert main(["--instances", str(f), "--out", str(out)]) == 0
    assert "proven optimal 1/1, median bound gap 0.00%" in capsys.readouterr().out
    tour_file = out / "tours" / "tri.json"
    tour = json.loads(tour_file.read_text())
    assert tour["format"] == TOUR_FORMAT and tour["depot"] == [0.0, 0.0] and tour["closed"]
    row = json.loads((out / "results.json").read_text())[0]
    assert row["tour"] == str(tour_file)
    # the length re-derived from the kept points (here by hand) is the table's
    pts = [[0.0, 0.0], *tour["points"], [0.0, 0.0]]
    by_hand = sum(((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5 for a, b in zip(pts[:-1], pts[1:], strict=True))
    assert by_hand == pytest.approx(row["length"], rel=1e-9)
    ok, length, name = check_tour(tour_file)
    assert ok and name == "tri" and length == pytest.approx(by_hand, rel=1e-9)
    capsys.readouterr()
    assert main(["--check-tours", str(tour_file)]) == 0
    assert "served=yes" in capsys.readouterr().out


def test_a_tour_that_misses_a_target_fails(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = _tiny(tmp_path)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": TOUR_FORMAT, "file": str(f), "depot": [0.0, 0.0],
                               "points": [[10.0, 0.0], [30.0, 0.0]]}))  # misses (20, 5)
    assert main(["--check-tours", str(bad)]) == 1
    assert "served=NO" in capsys.readouterr().out


def test_bad_tour_file_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "x.json"
    bad.write_text("{not json")
    assert main(["--check-tours", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "x.json" in err[0]
