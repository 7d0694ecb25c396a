"""``python -m bench.compare_kill [--kills N] [--seed S] [--out DIR]``: kill ``bench.compare``
with SIGKILL at random moments, then check what it left.

``python -m bench.compare --instances data/paper-*.json --methods greedy,kmeans,fast --out
DIR/run`` (figures and plans on, the report off) is started N times (default 20) in its own
process group and killed, workers included, a random delay (uniform in [MIN_DELAY, MAX_DELAY]
s, seeded) after it started. After every kill every file of the output folder must parse:
``results.jsonl`` through :class:`disk_cover.files.Journal` (a torn last line is allowed and
dropped; a corrupt line before it is not), ``results.json`` and ``run.json`` (JSON),
``results.csv`` (CSV, its rows those of ``results.json``), ``results.md`` and ``summary.md``
(UTF-8), every plan (:func:`disk_cover.planfile.load_plan`) and every figure (the PNG
signature). Temporary files a kill left (``.*.tmp``) are counted; the next run removes them
when it starts. Then a last run goes to the end and must exit 0 with every row.

Prints one line per kill and the totals; exit 0 when every check held, 1 otherwise.
"""

from __future__ import annotations

import csv
import json
import os
import random
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from disk_cover.cli import ArgumentParser, run
from disk_cover.files import Journal

PROG = "python -m bench.compare_kill"
MIN_DELAY, MAX_DELAY = 1.5, 12.0
PNG = b"\x89PNG\r\n\x1a\n"


def _start(instances: Sequence[str], out: Path) -> subprocess.Popen[bytes]:
    argv = [sys.executable, "-m", "bench.compare", "--instances", *instances, "--methods",
            "greedy,kmeans,fast", "--out", str(out), "--no-report", "--quiet"]
    return subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def check_folder(out: Path) -> tuple[list[str], int]:
    """(problems, temporaries) of a results folder after a kill."""
    from disk_cover.planfile import load_plan

    problems: list[str] = []
    temps = sum(1 for p in out.rglob(".*.tmp"))
    if not out.exists():
        return problems, temps
    try:
        journal = Journal(out / "results.jsonl").read()
    except Exception as exc:  # a corrupt line before the end
        problems.append(f"results.jsonl: {exc}")
        journal = []
    rows = None
    for name in ("results.json", "run.json"):
        if (out / name).exists():
            try:
                data = json.loads((out / name).read_text())
                rows = data if name == "results.json" else rows
            except ValueError as exc:
                problems.append(f"{name}: {exc}")
    if (out / "results.csv").exists():
        with open(out / "results.csv", newline="") as fh:
            got = list(csv.DictReader(fh))
        if rows is not None and len(got) != len(rows):
            problems.append(f"results.csv: {len(got)} rows, results.json {len(rows)}")
    if rows is not None and len(rows) > len(journal):
        problems.append(f"results.json has {len(rows)} rows, the journal {len(journal)}")
    for name in ("results.md", "summary.md"):
        if (out / name).exists():
            (out / name).read_text(encoding="utf-8")
    for plan in sorted((out / "plans").glob("*.json")) if (out / "plans").exists() else []:
        try:
            load_plan(plan)
        except Exception as exc:
            problems.append(f"{plan.name}: {exc}")
    for fig in sorted((out / "figures").glob("*.png")) if (out / "figures").exists() else []:
        if fig.read_bytes()[:8] != PNG:
            problems.append(f"{fig.name}: not a whole PNG")
    return problems, temps


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="SIGKILL bench.compare at random moments; check its files.")
    p.add_argument("--kills", type=int, default=20, help="how many kills (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of the kill delays (default 0)")
    p.add_argument("--out", default="results/compare_kill", metavar="DIR",
                   help="working folder (default results/compare_kill/)")
    p.add_argument("--instances", nargs="+", default=None, metavar="FILE",
                   help="instance files (default data/paper-*.json)")
    args = p.parse_args(argv)
    instances = args.instances or sorted(str(f) for f in Path("data").glob("paper-*.json"))
    out = Path(args.out) / "run"
    rng = random.Random(args.seed)
    bad = 0
    for k in range(args.kills):
        proc = _start(instances, out)
        delay = rng.uniform(MIN_DELAY, MAX_DELAY)
        time.sleep(delay)
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        problems, temps = check_folder(out)
        bad += len(problems)
        rows = len(Journal(out / "results.jsonl").read()) if (out / "results.jsonl").exists() else 0
        print(f"kill {k + 1}: after {delay:.1f} s, {rows} rows in the journal, {temps} temporaries, "
              f"{len(problems)} problems{': ' + '; '.join(problems) if problems else ''}", flush=True)
    proc = _start(instances, out)
    code = proc.wait()
    problems, temps = check_folder(out)
    rows = json.loads((out / "results.json").read_text())
    want = len(instances) * 3 * 2
    ok = code == 0 and not problems and temps == 0 and len(rows) == want
    print(f"last run: exit {code}, {len(rows)} rows of {want}, {temps} temporaries, {len(problems)} problems; "
          f"{bad} problems after {args.kills} kills")
    return 0 if ok and bad == 0 else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
