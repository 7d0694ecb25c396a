"""Bad input at the command line: one line on stderr naming file, field and value; exit 2;
no traceback. Checked through both entry points that load instances, in-process (``main``
through ``disk_cover.cli.run``, as ``python -m`` calls it; tests/test_readme.py checks that
each ``python -m`` entry point starts)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import bench.compare
import disk_cover.commands.check
from disk_cover.cli import run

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


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of ``python -m disk_cover check ARGS`` or, when the first
    argument is "bench.compare", of ``python -m bench.compare ARGS[1:]``."""
    module = bench.compare if args[0] == "bench.compare" else disk_cover.commands.check
    argv = list(args[1:] if args[0] == "bench.compare" else args)
    try:
        code = run(module.main, module.PROG, argv)
    except SystemExit as stop:
        code = int(stop.code or 0)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize(("label", "text", "field"), CASES, ids=[c[0] for c in CASES])
def test_check_command(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], label: str, text: str, field: str
) -> None:
    bad = tmp_path / f"{label}.json"
    bad.write_text(text)
    code, _, err = _run(capsys, str(bad))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(bad) in lines[0] and f"'{field}'" in lines[0]
    assert "Traceback" not in err


def test_check_command_good_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = tmp_path / "good.json"
    good.write_text(json.dumps(GOOD))
    code, out, _ = _run(capsys, str(good))
    assert code == 0 and "2 users, 1 pairs" in out


def test_compare_refuses_a_bad_file_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**GOOD, "radius": -2}))
    good = tmp_path / "good.json"
    good.write_text(json.dumps(GOOD))
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / "results.json").write_text("[earlier rows]")
    before = {p.name: p.read_bytes() for p in out_dir.iterdir()}
    for files in ([str(good), str(bad)], [str(good), str(tmp_path / "typo.json")]):
        code, out, err = _run(capsys, "bench.compare", "--instances", *files, "--out", str(out_dir))
        assert code == 2
        lines = [line for line in err.strip().splitlines() if line.strip()]
        assert len(lines) == 1 and files[1] in lines[0] and "Traceback" not in err, err
        assert out == ""  # no work done
        assert {p.name: p.read_bytes() for p in out_dir.iterdir()} == before
    assert "'radius'" in _run(capsys, "bench.compare", "--instances", str(bad), "--out", str(out_dir))[2]
