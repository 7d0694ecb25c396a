"""disk_cover.files: safe names, confined paths, atomic writes that never follow a link, and
a journal whose lines a SIGKILL cannot tear (writers killed at random moments)."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from disk_cover.errors import InstanceError, ParameterError
from disk_cover.files import (
    NAME_LENGTH,
    Journal,
    atomic_write_text,
    clean_stale,
    inside,
    safe_name,
)

HOSTILE = [
    "../../escaped", "/etc/passwd", "..", ".", "", ".hidden", "a/b", "a\\b", "a\0b",
    "C:\\x", "Zürich", "ｅｓｃａｐｅｄ", "x" * 500, "name with spaces", "…", "-", "a..b",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_safe_name_is_a_plain_bounded_name(text: str, tmp_path: Path) -> None:
    name = safe_name(text)
    assert name and len(name) <= NAME_LENGTH
    assert name.isascii() and "/" not in name and "\\" not in name and "\0" not in name
    assert not name.startswith(".") and ".." not in name
    assert inside(tmp_path, name + ".png").parent == tmp_path


def test_safe_name_keeps_safe_names_and_separates_collisions() -> None:
    assert safe_name("paper-hppp-pairs-s2-n40") == "paper-hppp-pairs-s2-n40"
    assert safe_name("Zürich").startswith("Zurich-")
    names = {safe_name(t) for t in HOSTILE}
    assert len(names) == len(set(HOSTILE))  # distinct inputs, distinct names
    assert safe_name("a/b") != safe_name("a_b") != safe_name("a\\b")


@pytest.mark.parametrize("name", ["../x", "/tmp/x", "..", ".", "", "a/b", ".x.tmp", "a\\b"])
def test_inside_refuses_names_that_leave_the_folder(name: str, tmp_path: Path) -> None:
    with pytest.raises(ParameterError, match="file name"):
        inside(tmp_path, name)


def test_atomic_write_replaces_a_planted_link_not_its_target(tmp_path: Path) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    link = tmp_path / "out.json"
    link.symlink_to(victim)
    atomic_write_text(link, "new")
    assert victim.read_text() == "keep"
    assert not link.is_symlink() and link.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json", "victim.txt"]
    with pytest.raises(ParameterError, match="folder does not exist"):
        atomic_write_text(tmp_path / "missing" / "x.json", "x")


def test_clean_stale_removes_dead_writers_temporaries_only(tmp_path: Path) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    pid = int(dead.stdout)
    (tmp_path / f".a.json.{pid}.abc.tmp").write_text("torn")
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        (tmp_path / f".b.json.{live.pid}.abc.tmp").write_text("in progress")
        (tmp_path / "keep.tmp").write_text("not ours")
        (tmp_path / ".c.json.tmp").write_text("no pid: stale")
        removed = clean_stale(tmp_path)
    finally:
        live.kill()
        live.wait()
    assert removed == [".a.json." f"{pid}.abc.tmp", ".c.json.tmp"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [f".b.json.{live.pid}.abc.tmp", "keep.tmp"]


def test_journal_drops_a_torn_last_line_and_cuts_it_before_appending(tmp_path: Path) -> None:
    path = tmp_path / "rows.jsonl"
    with Journal(path, fsync=False) as j:
        for k in range(3):
            j.append({"k": k, "x": 0.1 * k})
    whole = path.read_bytes()
    for cut in (1, 5, len(whole.split(b"\n")[2]) - 1, len(whole.split(b"\n")[2])):
        path.write_bytes(whole[: len(whole) - 1 - cut] + (b"" if cut else b"\n"))
        assert [r["k"] for r in Journal(path).read()] == [0, 1]
    with Journal(path, fsync=False) as j:
        j.append({"k": 9})
    assert [r["k"] for r in Journal(path).read()] == [0, 1, 9]
    for line in path.read_text().splitlines():
        json.loads(line)  # plain JSON Lines
    lines = path.read_bytes().split(b"\n")
    lines[0] = lines[0].replace(b'"k":0', b'"k":7')
    path.write_bytes(b"\n".join(lines))
    with pytest.raises(InstanceError, match="line 1"):
        Journal(path).read()


def test_journal_refuses_a_planted_link(tmp_path: Path) -> None:
    victim = tmp_path / "victim"
    victim.write_text("")
    (tmp_path / "rows.jsonl").symlink_to(victim)
    with pytest.raises(ParameterError, match="symlink"):
        Journal(tmp_path / "rows.jsonl").append({"k": 1})
    assert victim.read_text() == ""


_WRITER = """
import sys
from disk_cover.files import Journal
j = Journal(sys.argv[1], fsync=False)
start = len(j.read())
print("ready", flush=True)
for k in range(start, start + 100000):
    j.append({"k": k, "pad": "x" * (k % 5000)})
"""


def test_journal_survives_sigkill_at_random_moments(tmp_path: Path) -> None:
    path = tmp_path / "rows.jsonl"
    rng = random.Random(26)
    for _ in range(3):
        proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(path)],
                                stdout=subprocess.PIPE, text=True)
        assert proc.stdout is not None and proc.stdout.readline() == "ready\n"
        time.sleep(rng.random() * 0.2)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        rows = Journal(path).read()
        assert [r["k"] for r in rows] == list(range(len(rows)))  # none lost, none doubled
    assert len(rows) > 0
