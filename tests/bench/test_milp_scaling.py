"""The scaling benchmark on sizes small enough for a test: its table and per-seed summary."""

from __future__ import annotations

import pytest

from bench.milp_scaling import main
from disk_cover.cli import run


def test_two_seeds_give_a_row_each_and_a_summary(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["--sizes", "100", "--seeds", "1", "2", "--modes", "strict",
                 "--time-limit", "30", "--naive-time-limit", "30"])
    out = capsys.readouterr().out
    assert code == 0
    rows = [line for line in out.splitlines() if line.startswith("| ") and "OPTIMAL" in line]
    assert [r.split(" | ")[1] for r in rows] == ["1", "2"]  # the seed column
    # each solve is proven and the naive formulation finds the same optimum
    for r in rows:
        cells = [c.strip() for c in r.strip("|").split("|")]
        assert cells[9] == "OPTIMAL" and cells[6] == cells[7] == cells[13]
    assert "- n ~ 100, strict: OPTIMAL in 2 of 2" in out


def test_bad_time_limit_is_one_line_and_status_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        run(main, "python -m bench.milp_scaling", ["--time-limit", "0"])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--time-limit" in err[0]
