"""A sweep killed with SIGKILL (its whole process group) twice at random moments: every file
it left parses, and --resume completes with every task stored once (bench.sweep_kill does
20 kills of the smoke sweep)."""

from __future__ import annotations

from pathlib import Path

from bench.sweep_kill import kill_and_resume

SPEC = """
[sweep]
methods = ["greedy", "strip"]
modes = ["strict"]
seeds = 2
time_limit = 5.0
path_time_limit = 0.5

[[instances]]
name = "tiny"
generator = "hppp"
params = { pairs = true, density = 5e-6 }
"""


def test_two_kills_then_resume_lose_and_double_nothing(tmp_path: Path) -> None:
    spec = tmp_path / "tiny.toml"
    spec.write_text(SPEC)
    rep = kill_and_resume(spec, tmp_path / "out", kills=2, seed=1, workers=1,
                          min_delay=0.0, span=2.0, echo=False)
    assert rep.problems == []
    assert rep.tasks == 4 and rep.stored == 4 and rep.csv_rows == 4
