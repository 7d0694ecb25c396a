"""docs/own-heuristic.md as a user follows it: the ten-line heuristic of examples/ joins the
main job's table with --method, and its saved plans re-score identically with ``score``."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

import bench.compare as compare
from disk_cover.commands.score import score

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "own-heuristic.md").read_text()
EXAMPLE = ROOT / "examples" / "my_heuristic.py"
INSTANCE = ROOT / "data" / "paper-hppp-pairs-s2-n40.json"
SAME = ("stops", "lower_bound", "sp_ratio", "own_length", "path_length", "path_method",
        "path_lower_bound", "path_gap", "energy_kj", "own_energy_kj", "verified", "unserved")


def test_the_example_is_ten_lines_and_the_docs_quote_it() -> None:
    code = [line for line in EXAMPLE.read_text().split('"""')[-1].splitlines() if line.strip()]
    assert len(code) <= 10  # after its docstring
    assert f"```python\n{EXAMPLE.read_text()}```" in DOC  # the docs show the file itself
    assert re.search(r"--method grid=examples\.my_heuristic:grid_cells", DOC)


def test_a_third_party_heuristic_joins_the_table_and_rescores(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(ROOT)  # as the docs run it: the module from the current folder
    out = tmp_path / "run"
    code = compare.main(["--instances", str(INSTANCE), "--method", "grid=examples.my_heuristic:grid_cells",
                         "--method", "milp-exact", "--method", "trajectory", "--out", str(out), "--no-figures"])
    assert code == 0, capsys.readouterr().err
    rows = {(r["method"], r["mode"]): r for r in json.loads((out / "results.json").read_text())}
    assert {m for m, _ in rows} == {"grid", "milp-exact", "trajectory"}
    for mode in ("strict", "d2d"):
        grid = rows[("grid", mode)]
        assert grid["verified"] and grid["sp_ratio"] >= 1.0 and grid["path_gap"] is not None
        assert grid["own_length"] > grid["path_length"] > 0 and grid["energy_kj"] > 0
        assert grid["path_lower_bound"] == rows[("trajectory", mode)]["path_lower_bound"]
        for method in ("grid", "milp-exact"):
            plan = out / "plans" / f"{INSTANCE.stem}__{method}__{mode}.json"
            again = score(str(INSTANCE), str(plan))
            assert {k: again[k] for k in SAME} == {k: rows[(method, mode)][k] for k in SAME}
    run = json.loads((out / "run.json").read_text())
    assert run["settings"]["methods"]["grid"] == "examples.my_heuristic:grid_cells"
    assert run["exit"] == 0 and run["instances"][0]["sha256"]


def test_unknown_methods_are_refused_with_the_known_ones(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    from disk_cover.cli import run

    for argv in (["--method", "gredy"], ["--methods", "gredy"], ["--method", "x=examples.nope:f"],
                 ["--method", "x=examples.my_heuristic:nope"]):
        with pytest.raises(SystemExit) as stop:
            run(compare.main, compare.PROG, ["--instances", str(INSTANCE), "--out", str(tmp_path / "o"), *argv])
        err = capsys.readouterr().err
        assert stop.value.code == 2 and len(err.strip().splitlines()) == 1, err
        assert "known: milp-exact" in err or "cannot import" in err or "has no" in err
        assert not (tmp_path / "o").exists()
