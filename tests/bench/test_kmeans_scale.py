"""bench.kmeans_scale: the K-means row is verified by code that did not compute it, the files
are written, bad input is one line and exit 2 before any work."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bench import kmeans_scale
from disk_cover import verify
from disk_cover.cli import run
from disk_cover.instance.generate import large
from heuristics.kmeans import kmeans_plan


def test_plan_case_reports_the_plan_verify_checks() -> None:
    row = kmeans_scale.plan_case("hppp", 600, 2, True, 0, None)
    plan = kmeans_plan(large("hppp", 600, seed=2, pairs=True), d2d=True, seed=0)
    assert row["verified"] and row["status"] == "FEASIBLE"
    assert (row["stops"], row["K"], row["length"]) == (plan.n_stops, plan.params["K"], plan.length)
    assert row["added"] == sum(len(p.added) for p in plan.sweep) and row["sweep"] == len(plan.sweep)
    assert row["peak_mb"] > 10 and row["seconds"] > 0


def test_a_plan_cut_by_its_time_limit_is_reported_unverified() -> None:
    row = kmeans_scale.plan_case("hppp", 3_000, 1, False, 0, 1e-9)
    inst = large("hppp", 3_000, seed=1, pairs=True)
    assert row["status"] == "INCOMPLETE" and not row["verified"]
    assert not verify(inst, kmeans_plan(inst, time_limit=1e-9).stops).all_served


def test_main_writes_the_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ks"
    code = kmeans_scale.main(
        ["--n", "300", "--modes", "strict", "--seed", "5", "--out", str(out), "--quiet"]
    )
    assert code == 0
    rows = json.loads((out / "results.json").read_text())
    assert [r["mode"] for r in rows] == ["strict"] and rows[0]["verified"] is True
    assert (out / "results.csv").exists() and "| hppp |" in (out / "results.md").read_text()
    assert "| hppp |" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--modes", "strict,fast"], "--modes"),
        (["--n", "10,x"], "--n"),
        (["--n", "0"], "--n"),
        (["--time-limit", "-1"], "--time-limit"),
        (["--process", "grid"], "--process"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], word: str
) -> None:
    out = tmp_path / "untouched"
    with pytest.raises(SystemExit) as exc:
        run(kmeans_scale.main, kmeans_scale.PROG, [*argv, "--out", str(out)])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert word in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out.exists()


def test_unwritable_out_is_refused_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An --out below a plain file (unwritable even for root) at a size that would take hours."""
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    with pytest.raises(SystemExit) as exc:
        run(kmeans_scale.main, kmeans_scale.PROG, ["--n", "10000000", "--out", str(blocker / "x")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--out" in err and len(err.strip().splitlines()) == 1
    assert blocker.read_text() == "x"
