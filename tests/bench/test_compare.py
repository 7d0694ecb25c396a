"""bench.compare end to end on the small data/ instances, and its guard."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bench.compare as compare
import bench.methods as methods
from disk_cover import load_instance
from disk_cover.status import Status

ROOT = Path(__file__).resolve().parents[2]


def small_files() -> list[Path]:
    files = [p for p in sorted((ROOT / "data").glob("*.json")) if load_instance(p).n <= 40]
    assert len(files) >= 4
    return files


def test_compare_on_small_instances(tmp_path: Path) -> None:
    files = small_files()
    out = tmp_path / "out"
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "bench.compare",
            "--instances",
            *map(str, files),
            "--out",
            str(out),
            "--jobs",
            "2",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    rows = json.loads((out / "results.json").read_text())
    assert len(rows) == len(files) * len(methods.METHODS) * 2
    assert (out / "results.csv").read_text().count("\n") == len(rows) + 1
    assert "| instance |" in (out / "results.md").read_text()
    summary = (out / "summary.md").read_text()
    assert summary.count("\n") == 2 + len(methods.METHODS) * 2 and "| milp-exact | d2d |" in summary
    assert len(list((out / "figures").glob("*.png"))) == len(files)
    for r in rows:
        assert r["verified"], r
        assert r["lower_bound"] is not None and r["stops"] >= r["lower_bound"], r
        assert r["path_gap"] >= -1e-9
        if r["path_opt"] is not None:
            assert r["own_length"] >= r["path_opt"] - 1e-6
    by = {(r["instance"], r["method"], r["mode"]): r for r in rows}
    for f in files:
        for mode in ("strict", "d2d"):
            exact = by[(f.stem, "milp-exact", mode)]
            assert exact["status"] == "OPTIMAL"
            assert exact["stops"] == exact["lower_bound"]  # a proven optimum meets its bound
            for m in methods.METHODS:
                assert by[(f.stem, m, mode)]["stops"] >= exact["stops"]
        assert (
            by[(f.stem, "milp-exact", "d2d")]["stops"]
            <= by[(f.stem, "milp-exact", "strict")]["stops"]
        )


def _lying_method(instance, d2d, time_limit, threads):  # type: ignore[no-untyped-def]
    # one SP at the origin: too few, and it serves almost nobody
    return methods.Cover(np.array([instance.origin]), True, Status.FEASIBLE, None, 0.0, "")


def test_guard_names_rows_below_bound_or_unverified(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(methods.METHODS, "greedy", _lying_method)
    f = small_files()[0]
    code = compare.main(
        [
            "--instances",
            str(f),
            "--methods",
            "milp-exact,greedy",
            "--modes",
            "strict",
            "--out",
            str(tmp_path),
            "--no-figures",
        ]
    )
    err = capsys.readouterr().err
    assert code == 1
    assert (
        f"{f.stem} greedy strict" in err
        and "below the proven lower bound" in err
        and "unserved" in err
    )
    rows = json.loads((tmp_path / "results.json").read_text())
    assert [r["verified"] for r in rows] == [True, False]


def test_guard_function() -> None:
    row = compare.Row(
        "i",
        "m",
        "strict",
        5,
        2,
        3,
        -1 / 3,
        10.0,
        "own",
        0.0,
        10.0,
        None,
        None,
        0.1,
        True,
        "FEASIBLE",
        "",
    )
    assert len(compare.guard([row])) == 1
    row.stops = 3
    assert compare.guard([row]) == []
    row.verified = False
    assert len(compare.guard([row])) == 1


def test_bad_options(tmp_path: Path) -> None:
    f = str(small_files()[0])
    for extra in (
        ["--methods", "magic"],
        ["--modes", "both"],
        ["--time-limit", "0"],
        ["--jobs", "0"],
    ):
        res = subprocess.run(
            [sys.executable, "-m", "bench.compare", "--instances", f, "--out", str(tmp_path), *extra],
            cwd=ROOT, capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        assert (
            res.returncode == 2
            and len(res.stderr.strip().splitlines()) == 1
            and "Traceback" not in res.stderr
        )
