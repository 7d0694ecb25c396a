"""``python -m bench.tables write|check RUN``: the committed tables of the main job, made by
the command they quote and checked against it, so that they cannot drift.

``write RUN`` copies a ``bench.compare`` run's ``results.csv``, ``results.md``,
``summary.md`` and ``run.json`` to ``docs/results/compare/`` and rewrites the README's
headline table (between the markers ``<!-- compare-summary: begin -->`` and ``<!--
compare-summary: end -->``) from them, naming the commit that made them.

``check RUN`` compares the deterministic columns of RUN's ``results.json`` with the committed
``docs/results/compare/results.csv``: per row the SP count, proven SP bound, status and
verification, and the own and toolkit path lengths and the trajectory bound, of every row
that no time limit cut on either side (status TIME_LIMIT or "time limit" in the note: those
depend on the machine's speed; see :func:`row_differences`); and that the README's table is
the one ``write`` renders from the committed files. A change that moves an answer must move the tables in the
same commit: a test runs the main job and this check in CI (tests/test_tables.py).
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import ParameterError
from disk_cover.files import atomic_write_text

__all__ = ["DOCS", "check", "headline", "main", "write"]

PROG = "python -m bench.tables"
ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "results" / "compare"
README = ROOT / "README.md"
BEGIN, END = "<!-- compare-summary: begin -->", "<!-- compare-summary: end -->"
COMMAND = "python -m bench.compare --instances data/*.json --jobs 2"
FILES = ("results.csv", "results.md", "summary.md", "run.json")
EXACT = ("stops", "lower_bound", "status", "verified")
LENGTHS = ("own_length", "path_length", "path_lower_bound")
RTOL = 1e-6


def _rows(path: Path) -> list[dict[str, Any]]:
    if path.suffix == ".json":
        return list(json.loads(path.read_text()))
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _text(value: Any) -> str:
    return "" if value is None else str(value)


def _float(value: Any) -> float | None:
    return None if value in (None, "", "None") else float(value)


def _timed_out(row: Mapping[str, Any]) -> bool:
    return row["status"] == "TIME_LIMIT" or "time limit" in _text(row.get("note"))


def _key(row: Mapping[str, Any]) -> tuple[str, str, str]:
    return (row["instance"], row["method"], row["mode"])


def _same_length(a: Any, b: Any) -> bool:
    x, y = _float(a), _float(b)
    if x is None or y is None:
        return x is y
    return math.isclose(x, y, rel_tol=RTOL, abs_tol=1e-6)


def row_differences(run: Sequence[Mapping[str, Any]], committed: Sequence[Mapping[str, Any]]) -> list[str]:
    """One line per deterministic cell that differs (or row that is missing on one side).

    A row that a time limit cut (on either side) is compared by its key only: its stops,
    status and lengths depend on the machine's speed. So are the SP bounds of an (instance,
    mode) whose exact MILP was cut, and the trajectory bound of one whose trajectory was."""
    new, old = {_key(r): r for r in run}, {_key(r): r for r in committed}
    out = [f"{' '.join(k)}: only in the committed table" for k in old.keys() - new.keys()]
    out += [f"{' '.join(k)}: not in the committed table" for k in new.keys() - old.keys()]
    cut = {(r["instance"], r["mode"], r["method"]) for r in (*run, *committed) if _timed_out(r)}
    for k in sorted(new.keys() & old.keys()):
        a, b = new[k], old[k]
        group = (k[0], k[2])
        if (*group, k[1]) in cut:
            continue
        for col in EXACT:
            if col == "lower_bound" and (*group, "milp-exact") in cut:
                continue
            if _text(a[col]) != _text(b[col]):
                out.append(f"{' '.join(k)}: {col} {_text(b[col])!r} committed, {_text(a[col])!r} now")
        for col in LENGTHS:
            if col == "path_lower_bound" and (*group, "trajectory") in cut:
                continue
            if not _same_length(a[col], b[col]):
                out.append(f"{' '.join(k)}: {col} {b[col]} committed, {a[col]} now")
    return out


def headline(rows: Sequence[Mapping[str, Any]], commit: str | None) -> str:
    """The README's table: per (method, mode) over the verified rows, from the row files."""
    from bench.harness.evaluate import Row
    from bench.harness.output import summary_rows

    parsed = [Row.from_record({k: _parse(k, v) for k, v in r.items()}) for r in rows]

    def f(v: float | None, fmt: str) -> str:
        return "-" if v is None else format(v, fmt)

    lines = ["| method | mode | mean SPs | SPs / LB (max) | own path m | toolkit path m | path gap | kJ | s |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for s in summary_rows(parsed):
        lines.append(
            f"| {s['method']} | {s['mode']} | {f(s['mean_stops'], '.1f')} | "
            f"{f(s['mean_sp_ratio'], '.3f')} ({f(s['max_sp_ratio'], '.3f')}) | "
            f"{f(s['mean_own_length'], '.0f')} | {f(s['mean_path_length'], '.0f')} | "
            f"{f(None if s['mean_path_gap'] is None else 100 * s['mean_path_gap'], '.2f')}% | "
            f"{f(s['mean_energy_kj'], '.1f')} | {f(s['mean_runtime_s'], '.1f')} |")
    made = f"at commit {commit[:7]}{'-dirty' if commit.endswith('-dirty') else ''}" if commit else "at an uncommitted tree"
    lines.append("")
    lines.append(f"`{COMMAND}` {made} ([files](docs/results/compare/), `python -m bench.tables write`).")
    return "\n".join(lines)


_INT = ("users", "stops", "lower_bound", "unserved")
_FLOAT = ("sp_ratio", "path_length", "path_ratio", "path_lower_bound", "path_gap", "energy_kj",
          "mission_s", "own_length", "path_opt", "own_path_ratio", "runtime_s", "own_energy_kj",
          "claimed_bound")


def _parse(key: str, value: Any) -> Any:
    if not isinstance(value, str):
        return value
    if key in _INT:
        return None if value in ("", "None") else int(value)
    if key in _FLOAT:
        return _float(value)
    if key == "verified":
        return value == "True"
    return value


def _readme_block(text: str) -> str:
    if BEGIN not in text or END not in text:
        raise ParameterError("README.md", "markers", f"needs {BEGIN} ... {END}")
    return text.split(BEGIN, 1)[1].split(END, 1)[0].strip("\n")


def _commit(docs: Path) -> str | None:
    info = json.loads((docs / "run.json").read_text())
    return info.get("toolkit", {}).get("commit")


def write(run_dir: Path, docs: Path = DOCS, readme: Path = README) -> None:
    for name in FILES:
        if not (run_dir / name).is_file():
            raise ParameterError("RUN", str(run_dir), f"has no {name}: not a bench.compare run")
    docs.mkdir(parents=True, exist_ok=True)
    for name in FILES:
        shutil.copyfile(run_dir / name, docs / f".{name}.tmp")
        (docs / f".{name}.tmp").replace(docs / name)
    text = readme.read_text()
    _readme_block(text)
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    block = headline(_rows(docs / "results.csv"), _commit(docs))
    atomic_write_text(readme, f"{head}{BEGIN}\n{block}\n{END}{tail}")


def check(run_dir: Path, docs: Path = DOCS, readme: Path = README) -> list[str]:
    """Every difference, one line each; [] when the committed tables stand."""
    out = row_differences(_rows(run_dir / "results.json"), _rows(docs / "results.csv"))
    want = headline(_rows(docs / "results.csv"), _commit(docs))
    if _readme_block(readme.read_text()) != want:
        out.append("README.md: the headline table is not the one docs/results/compare/ renders "
                   "(run python -m bench.tables write)")
    return out


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="Write or check the committed tables of the main job.")
    p.add_argument("action", choices=("write", "check"), help="write: copy a run's files and the "
                   "README table; check: compare a run with them")
    p.add_argument("run", metavar="RUN", help="a bench.compare output folder (results/compare)")
    args = p.parse_args(argv)
    run_dir = Path(args.run)
    if not (run_dir / "results.json").is_file():
        raise ParameterError("RUN", args.run, "has no results.json: not a bench.compare run")
    if args.action == "write":
        write(run_dir)
        print(f"wrote {DOCS.relative_to(ROOT)}/ and the README's table")
        return 0
    diffs = check(run_dir)
    for line in diffs:
        print(line, file=sys.stderr)
    print(f"{len(diffs)} difference(s) against {DOCS.relative_to(ROOT)}/")
    return 1 if diffs else 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
