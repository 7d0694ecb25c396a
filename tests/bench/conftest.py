"""Fixtures of the bench tests: one small bench.compare run for the report's tests (made once)."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REPORT_INSTANCES = ("paper-hppp-pairs-s1-n30.json", "paper-hppp-pairs-radii300to400-s8-n40.json")


@pytest.fixture(scope="session")
def report_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A bench.compare run folder (results.json, plans/, run.json): the shortest trajectory
    and the paper's K-means on two committed instances of 30 and 40 users (one with per-user
    radii), both modes."""
    import bench.compare as compare

    out = tmp_path_factory.mktemp("report-run") / "run"
    files = [str(ROOT / "data" / f) for f in REPORT_INSTANCES]
    argv = ["--instances", *files, "--methods", "trajectory,kmeans", "--out", str(out), "--no-figures"]
    assert compare.main(argv) == 0
    return out
