"""bench.compare_kill's folder check: it accepts what a kill may leave (a torn last journal
line) and refuses what no kill can explain (a corrupt line before the end, a half PNG)."""

from __future__ import annotations

import json
from pathlib import Path

from bench.compare_kill import check_folder
from disk_cover.files import Journal


def test_the_check_tells_a_kill_from_corruption(tmp_path: Path) -> None:
    j = Journal(tmp_path / "results.jsonl")
    for i in range(3):
        j.append({"instance": f"i{i}"})
    j.close()
    (tmp_path / "results.json").write_text(json.dumps([{"instance": "i0"}]))
    assert check_folder(tmp_path) == ([], 0)
    with open(tmp_path / "results.jsonl", "ab") as fh:
        fh.write(b'{"row":{"instance":"i3"')  # a kill in the middle of an append
    assert check_folder(tmp_path) == ([], 0)
    lines = (tmp_path / "results.jsonl").read_bytes().split(b"\n")
    lines[1] = lines[1][:-3]  # a line before the end that no kill can have torn
    (tmp_path / "results.jsonl").write_bytes(b"\n".join(lines))
    problems, _ = check_folder(tmp_path)
    assert problems and problems[0].startswith("results.jsonl")
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "x.png").write_bytes(b"\x89PN")
    (tmp_path / ".x.png.123.tmp").write_bytes(b"")
    problems, temps = check_folder(tmp_path)
    assert any("x.png" in p for p in problems) and temps == 1
