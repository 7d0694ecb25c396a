"""The README keeps its promises: its two set-up commands are the ones CI runs, its Python
example runs, every ``python -m`` it names starts (``--help`` exits 0), every link it and
docs/ hold points at a file in the repository, and it stays under 10 KB."""

from __future__ import annotations

import contextlib
import importlib.util
import io
import re
import runpy
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")
MAIN = (
    "python3 -m venv .venv && .venv/bin/pip install -q -e . && "
    ".venv/bin/python -m bench.compare --instances data/*.json --jobs 2"
)
TESTS = 'python3 -m venv .venv && .venv/bin/pip install -q -e ".[test]" && .venv/bin/python -m pytest'
OURS = ("disk_cover", "heuristics", "bench")


def _blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.DOTALL)


def test_the_two_commands_are_the_readmes_and_ci_runs_the_second() -> None:
    commands = [line.strip() for block in _blocks("bash") for line in block.splitlines() if line.strip()]
    assert commands == [MAIN, TESTS]
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    runs = [line for line in ci if line and not line.startswith("#")]
    assert runs[-1] == TESTS, "the last thing .ci/run does must be the README's test command"
    assert "pytest" not in "\n".join(runs[:-1])


def test_the_readme_is_short() -> None:
    assert len(README.encode("utf-8")) < 10 * 1024


def test_the_python_example_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    (example,) = _blocks("python")
    assert len(example.strip().splitlines()) <= 15
    monkeypatch.chdir(ROOT)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(example, "README.md example", "exec"), {"__name__": "readme_example"})
    printed = out.getvalue().strip().splitlines()[-1]
    assert f"It prints `{printed}`." in README  # the README shows what it prints


MODULES = sorted(set(re.findall(r"python -m ([A-Za-z_][\w.]*)", README)))


def test_the_readme_names_its_command_line_tools() -> None:
    assert {"bench.compare", "disk_cover"} <= set(MODULES)


@pytest.mark.filterwarnings("ignore:.*found in sys.modules:RuntimeWarning")
@pytest.mark.parametrize("module", MODULES)
def test_every_python_m_starts(module: str, monkeypatch: pytest.MonkeyPatch) -> None:
    assert importlib.util.find_spec(module) is not None, module
    if module.split(".")[0] not in OURS:
        return  # pytest: installed by the test extra, which runs this
    monkeypatch.setattr(sys, "argv", [module, "--help"])
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit) as stop:
        runpy.run_module(module, run_name="__main__", alter_sys=False)
    assert stop.value.code in (0, None) and "usage" in out.getvalue().lower()


def _links(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8")
    return re.findall(r"\]\(([^)\s]+)\)", text)


PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_every_link_points_at_a_file_in_the_repository(page: Path) -> None:
    for link in _links(page):
        if link.startswith("#"):
            continue
        assert "://" not in link, f"{page.name}: {link} points outside the repository"
        target = (page.parent / link.split("#")[0]).resolve()
        assert target.is_relative_to(ROOT), f"{page.name}: {link} leaves the repository"
        assert target.exists(), f"{page.name}: {link} does not exist"


def test_the_readme_links_every_docs_page() -> None:
    linked = {(ROOT / link).resolve() for link in _links(ROOT / "README.md")}
    pages = {p.resolve() for p in (ROOT / "docs").glob("*.md")}
    pages |= {p.resolve() for p in (ROOT / "docs" / "bench").glob("*.md")}
    pages |= {p.resolve() for p in (ROOT / "docs" / "notes").glob("*.md")}
    missing = sorted(str(p.relative_to(ROOT)) for p in pages - linked)
    assert not missing, f"docs pages the README's index does not list: {missing}"
