"""The README's two set-up commands are the ones CI and users run."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_ci_runs_the_readme_test_command() -> None:
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()
    command = ci[-1].strip()
    assert "pytest" in command
    assert command in (ROOT / "README.md").read_text(), "README and .ci/run disagree on the test command"


def test_readme_shows_the_main_command() -> None:
    text = (ROOT / "README.md").read_text()
    assert "python -m bench.compare --instances data/*.json" in text
