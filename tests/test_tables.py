"""The tables cannot drift: the README's main command is run here, and the deterministic
columns of its rows (SP counts, proven bounds, statuses, and the lengths of the rows that no
time limit cut) must equal the committed docs/results/compare/ files, and the README's
headline table must be the one those files render (``python -m bench.tables check``). A
change that moves an answer must move the tables in the same commit
(``python -m bench.tables write results/compare``)."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import bench.compare as compare
import bench.tables as tables

ROOT = Path(__file__).resolve().parents[1]


def test_the_main_job_reproduces_the_committed_tables(tmp_path: Path) -> None:
    files = sorted(str(p) for p in (ROOT / "data").glob("*.json"))
    out = tmp_path / "compare"
    with contextlib.redirect_stdout(io.StringIO()):
        code = compare.main(["--instances", *files, "--jobs", "2", "--out", str(out),
                             "--no-figures", "--quiet"])
    assert code == 0
    assert tables.check(out) == []
