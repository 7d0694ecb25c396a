"""``python -m disk_cover fleet``: a checked plan, its files, one-line errors with status 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from disk_cover import Instance, save_instance
from disk_cover.commands import main


@pytest.fixture
def far_pair(tmp_path: Path) -> Path:
    path = tmp_path / "two.json"
    save_instance(Instance(users=np.array([[2000.0, 0.0], [0.0, 2000.0]]), radius=400.0), path)
    return path


def test_fleet_prints_routes_and_writes_the_plan(far_pair: Path, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    out, fig = tmp_path / "plan.json", tmp_path / "routes.png"
    code = main(["fleet", str(far_pair), "--battery-kj", "60", "--speed", "10",
                 "--out", str(out), "--figure", str(fig)])
    text = capsys.readouterr().out
    assert code == 0 and "2 routes (bound 2)" in text and "check ok" in text
    plan = json.loads(out.read_text())
    assert len(plan["routes"]) == 2 and plan["check_ok"] and fig.stat().st_size > 0


def test_an_unreachable_user_is_one_line_and_status_2(far_pair: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["fleet", str(far_pair), "--battery-kj", "10", "--speed", "10"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1
    assert "user 0 is 2000.0 m from the depot and needs" in err


@pytest.mark.parametrize("args", [["--battery-kj", "40", "--mode", "fast"],
                                  ["--battery-kj", "40", "--objective", "makespan"],
                                  ["--battery-kj", "-3"]])
def test_bad_flags_are_one_line_and_status_2(far_pair: Path, args: list[str],
                                            capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["fleet", str(far_pair), *args])
    assert exc.value.code == 2 and capsys.readouterr().err.count("\n") == 1


def test_an_unwritable_out_is_refused_before_any_work(far_pair: Path, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(SystemExit) as exc:
        main(["fleet", str(far_pair), "--battery-kj", "40", "--out", str(blocker / "x" / "p.json")])
    assert exc.value.code == 2 and "--out" in capsys.readouterr().err
