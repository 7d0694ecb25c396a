"""``python -m bench.sweep_kill [SPEC] [--kills N] [--seed S] [--out DIR] [--workers W]``: kill
a sweep with SIGKILL at random moments, then check what it left.

The sweep (``python -m bench.sweep SPEC --out DIR/sweep``, default SPEC
``bench/sweeps/smoke.toml``) is started N times (default 20; the first without ``--resume``,
the others with it); each run is killed, with its whole process group (the Dask workers
too), a random delay (uniform in [MIN_DELAY, MIN_DELAY + SPAN] s, seeded) after it stored
its first row, so that the kills land while rows and the final tables are being written. After every kill, every file of the output folder must parse: each
Parquet file of the store (pyarrow), ``results.csv`` (csv, its keys unique), ``report.md``
(UTF-8), every PNG (its signature and matplotlib's reader); the temporary files a kill left
(``.*.tmp``) are counted, and must be gone after the next run starts. Then one last
``--resume`` runs to the end, and the store must hold exactly one row per task of the spec,
``results.csv`` every task once: no task lost, none doubled.

Prints one line per kill (delay, rows stored, temporaries left) and the totals. Exit 0 when
every check held, 1 otherwise. ``tests/bench/test_sweep_kill.py`` does 2 kills on a tiny spec.
"""

from __future__ import annotations

import csv
import os
import random
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pyarrow.parquet as pq

from bench.harness.store import Store
from bench.sweep_spec import load_spec
from disk_cover.cli import ArgumentParser, run
from disk_cover.files import TMP_SUFFIX

PROG = "python -m bench.sweep_kill"
MIN_DELAY = 0.0
"""Seconds after a run's first stored row before the earliest kill."""
SPAN = 8.0
"""The kill's delay after that first row is uniform in [MIN_DELAY, MIN_DELAY + SPAN]."""
MAX_WAIT = 600.0
"""Seconds a run may take to store its first row before the kill comes anyway."""
PNG = b"\x89PNG\r\n\x1a\n"


@dataclass
class KillReport:
    kills: int = 0
    temporaries_left: int = 0
    problems: list[str] = field(default_factory=list)
    stored: int = 0
    tasks: int = 0
    csv_rows: int = 0


def _sweep(spec: Path, out: Path, workers: int, resume: bool) -> subprocess.Popen[bytes]:
    argv = [sys.executable, "-m", "bench.sweep", str(spec), "--out", str(out),
            "--workers", str(workers)] + (["--resume"] if resume else [])
    return subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)


def check_folder(out: Path) -> tuple[list[str], int]:
    """(what does not parse, temporaries left) for every file under ``out``."""
    problems: list[str] = []
    temporaries = 0
    for path in sorted(p for p in out.rglob("*") if p.is_file() or p.is_symlink()):
        name = path.name
        try:
            if name.startswith(".") and name.endswith(TMP_SUFFIX):
                temporaries += 1
            elif name.endswith(".parquet"):
                pq.read_table(path)
            elif name == "results.csv":
                with open(path, newline="", encoding="utf-8") as fh:
                    rows = list(csv.DictReader(fh))
                keys = [r["key"] for r in rows]
                if len(set(keys)) != len(keys):
                    problems.append(f"{path}: a key twice")
            elif name.endswith(".png"):
                from matplotlib.image import imread

                if path.read_bytes()[:8] != PNG:
                    problems.append(f"{path}: not a PNG")
                imread(path)
            else:
                path.read_text(encoding="utf-8")
        except Exception as exc:  # any reader's failure is what this looks for
            problems.append(f"{path}: {type(exc).__name__}: {exc}")
    return problems, temporaries


def kill_and_resume(spec: Path, out: Path, *, kills: int, seed: int, workers: int,
                    min_delay: float = MIN_DELAY, span: float = SPAN,
                    echo: bool = True) -> KillReport:
    rng = random.Random(seed)
    rep = KillReport()
    tasks = {t.key for t in load_spec(spec).tasks}
    rep.tasks = len(tasks)
    for k in range(kills):
        delay = min_delay + rng.random() * span
        proc = _sweep(spec, out, workers, resume=k > 0)
        t0 = time.perf_counter()
        before = len(Store(out / "store").keys())
        # the kill lands while rows are being stored: after this run's first row (or its
        # end, or MAX_WAIT), plus the random delay
        while (proc.poll() is None and len(Store(out / "store").keys()) == before
               and time.perf_counter() - t0 < MAX_WAIT):
            time.sleep(0.05)
        t1 = time.perf_counter()
        while proc.poll() is None and time.perf_counter() - t1 < delay:
            time.sleep(0.05)
        delay = time.perf_counter() - t0
        finished = proc.poll() is not None
        if not finished:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
        if finished and proc.returncode not in (0, 1):
            rep.problems.append(f"run {k}: exit {proc.returncode} before the kill: {err[-300:]}")
        rep.kills += not finished
        problems, temporaries = check_folder(out)
        rep.problems += [f"after kill {k}: {p}" for p in problems]
        rep.temporaries_left += temporaries
        stored = len(Store(out / "store").keys() & tasks)
        if echo:
            print(f"kill {k + 1:2d}: {delay:5.1f} s after the start{' (run had ended)' if finished else ''}, "
                  f"{stored} of {len(tasks)} tasks stored, {temporaries} temporaries left, "
                  f"{len(problems)} files that do not parse", flush=True)
    final = _sweep(spec, out, workers, resume=True)
    _, err_bytes = final.communicate()
    if final.returncode not in (0, 1):
        rep.problems.append(f"final --resume: exit {final.returncode}: {err_bytes.decode()[-300:]}")
    problems, temporaries = check_folder(out)
    rep.problems += [f"after the final run: {p}" for p in problems]
    if temporaries:
        rep.problems.append(f"after the final run: {temporaries} temporaries left")
    store = Store(out / "store")
    keys = store.keys()
    rep.stored = len(keys & tasks)
    if keys != tasks:
        rep.problems.append(f"store: {len(tasks - keys)} tasks lost, {len(keys - tasks)} unknown keys")
    with open(out / "results.csv", newline="", encoding="utf-8") as fh:
        csv_keys = [r["key"] for r in csv.DictReader(fh)]
    rep.csv_rows = len(csv_keys)
    if sorted(csv_keys) != sorted(tasks):
        rep.problems.append(f"results.csv: {len(csv_keys)} rows for {len(tasks)} tasks "
                            f"({len(set(csv_keys))} distinct)")
    return rep


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="SIGKILL a sweep at random moments, then check it.")
    p.add_argument("spec", nargs="?", default="bench/sweeps/smoke.toml",
                   help="the sweep spec (default bench/sweeps/smoke.toml)")
    p.add_argument("--kills", type=int, default=20, help="runs killed (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of the kill delays (default 0)")
    p.add_argument("--workers", type=int, default=2, help="Dask workers per run (default 2)")
    p.add_argument("--out", default="results/sweep_kill",
                   help="folder; the sweep writes DIR/sweep, emptied first (default results/sweep_kill)")
    args = p.parse_args(argv)
    if args.kills < 1:
        p.error("--kills must be >= 1")
    spec = Path(args.spec)
    load_spec(spec)  # a bad spec: one line, exit 2, before anything is written
    out = Path(args.out) / "sweep"
    if out.exists():
        import shutil

        shutil.rmtree(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rep = kill_and_resume(spec, out, kills=args.kills, seed=args.seed, workers=args.workers)
    for line in rep.problems:
        print(f"PROBLEM: {line}")
    print(f"{rep.kills} kills of {args.kills} runs, {rep.temporaries_left} temporaries seen after "
          f"kills (none after the final run: {'no' if any('temporaries' in x for x in rep.problems) else 'yes'}); "
          f"final --resume: {rep.stored} of {rep.tasks} tasks stored, results.csv {rep.csv_rows} rows; "
          f"{len(rep.problems)} problems; {time.perf_counter() - t0:.0f} s")
    return 0 if not rep.problems else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
