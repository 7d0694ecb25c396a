"""Bad input at the command line: one line on stderr naming file, field and value; exit 2;
no traceback. Checked through both entry points that load instances."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GOOD = {"schema": 1, "users": [[10.0, 10.0], [20.0, 30.0]], "radius": 50.0, "pairs": [[0, 1]]}

CASES = [
    ("malformed", "{not json", "<json>"),
    ("missing", json.dumps({"schema": 1, "radius": 4}), "users"),
    ("wrongtype", json.dumps({**GOOD, "radius": "big"}), "radius"),
    ("nan", '{"schema": 1, "users": [[NaN, 1.0]], "radius": 5}', "users[0][0]"),
    ("negradius", json.dumps({**GOOD, "radius": -1}), "radius"),
    ("badpair", json.dumps({**GOOD, "pairs": [[0, 7]]}), "pairs[0][1]"),
    (
        "twopairs",
        json.dumps({**GOOD, "users": GOOD["users"] * 2, "pairs": [[0, 1], [1, 2]]}),
        "pairs[1]",
    ),
    ("empty", json.dumps({**GOOD, "users": [], "pairs": []}), "users"),
    ("schema", json.dumps({**GOOD, "schema": 9}), "schema"),
    ("origin", json.dumps({**GOOD, "region": [0, 0, 100, 100], "origin": [500, 5]}), "origin"),
]


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=300
    )


@pytest.mark.parametrize(("label", "text", "field"), CASES, ids=[c[0] for c in CASES])
def test_check_command(tmp_path: Path, label: str, text: str, field: str) -> None:
    bad = tmp_path / f"{label}.json"
    bad.write_text(text)
    res = _run("-m", "disk_cover", str(bad))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert str(bad) in lines[0] and f"'{field}'" in lines[0]
    assert "Traceback" not in res.stderr


def test_check_command_good_file(tmp_path: Path) -> None:
    good = tmp_path / "good.json"
    good.write_text(json.dumps(GOOD))
    res = _run("-m", "disk_cover", str(good))
    assert res.returncode == 0 and "2 users, 1 pairs" in res.stdout


def test_compare_reports_bad_file_and_goes_on(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**GOOD, "radius": -2}))
    good = tmp_path / "good.json"
    good.write_text(json.dumps(GOOD))
    res = _run(
        "-m", "bench.compare", "--instances", str(bad), str(good), "--out", str(tmp_path / "out")
    )
    assert res.returncode == 2
    err = [line for line in res.stderr.strip().splitlines() if line.strip()]
    assert len(err) == 1 and str(bad) in err[0] and "'radius'" in err[0] and "-2" in err[0]
    assert "Traceback" not in res.stderr
    assert "good" in res.stdout
