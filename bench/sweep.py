"""``python -m bench.sweep SPEC.toml [--scheduler ADDRESS] [--workers N] [--out DIR] [--resume]``:
benchmark sweeps on a Dask cluster.

The spec (:mod:`bench.sweep_spec`) names instance generators with parameter grids, seeds,
methods, modes and time limits; it is checked once, before anything runs. Each task is one
(instance spec, method, mode) and makes one row, with ``bench.compare``'s fields plus the
task's key; it runs on a worker, which generates the instance from its seed and calls
``bench.compare.evaluate_instance`` with that one method and mode.

Granularity. A row's ``lower_bound`` and ``path_ratio`` depend on every method of its
instance and mode, so a task stores what it alone knows and the sweep finishes those two
fields over the stored rows of the same (instance, mode) (:func:`finalize`): the lower bound
is the one the task with ``milp-exact`` proved (its MILP bound, or the packing and LP bounds
when those are higher, certificates re-checked), else the packing and LP bounds, which every
task derives from the instance alone; ``path_ratio`` is against the shortest path of the
group's rows. With every method of the group finished, the finished rows equal those of
``bench.compare`` on the same instance (a test checks it). Tasks stay per method so that a
long MILP and a fast heuristic are scheduled, stored and resumed apart; the price is that
every task of an instance re-derives the (cheap) packing and LP bounds.

The store (:mod:`bench.harness.store`): one Parquet file per finished task in ``DIR/store``, written
by this process as each task finishes, atomically; the temporary files a killed run left
(``.*.tmp``) are removed when the next run starts. Every file name is a task key (a hash)
or fixed; the default ``DIR`` is ``results/`` + :func:`~disk_cover.files.safe_name` of
``sweep-<spec stem>``. ``python -m bench.sweep_kill`` kills a sweep with SIGKILL 20 times and
checks that every file parses and ``--resume`` completes with no task lost or doubled. ``--resume`` skips the keys there, so a
sweep that is stopped and started again does every task exactly once; a worker lost
mid-task has its task rerun by the scheduler, and the row is stored once, when it arrives.
A task that raises is a failed row (status FAILED, its one-line error in ``note``); the
sweep goes on. At the end of every run, an interrupted or resumed one too,
``DIR/results.csv`` holds every row of the store, finished (``bench.compare``'s columns,
``key`` and the task's spec), and ``DIR/report.md`` with its figures and the page ``DIR/report.html`` summarise
them (:mod:`bench.report`; ``--no-report`` skips both).

Exit status: 0; 1 when a row failed, did not verify, or reported fewer SPs than its proven
bound (named on stderr); 2 for a bad spec or argument (one line); 130 on Ctrl-C.
"""

from __future__ import annotations

import csv
import io
import json
import os
import sys
import time
from collections import defaultdict
from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bench.compare import Row, Settings, evaluate_instance, guard
from bench.harness.executor import dask_client, one_line, run_unordered
from bench.harness.methods import METHODS
from bench.harness.output import COLUMNS
from bench.harness.store import SPEC_COLUMNS, Store
from bench.sweep_spec import MODES, Spec, Task, load_spec
from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import ParameterError
from disk_cover.files import atomic_write_text, clean_stale, safe_name

__all__ = ["FAILED", "finalize", "main", "run_sweep", "run_task", "write_results", "SweepCounts"]

PROG = "python -m bench.sweep"
FAILED = "FAILED"
CSV_COLUMNS = [*COLUMNS, "key", *SPEC_COLUMNS]


# ----------------------------------------------------------------------------- one task
def _spec_fields(task: Task) -> dict[str, Any]:
    return {
        "key": task.key,
        "family": task.family,
        "label": task.label,
        "generator": task.generator,
        "params": json.dumps(task.kwargs(), sort_keys=True),
        "seed": task.seed,
        "time_limit": task.time_limit,
        "path_time_limit": task.path_time_limit,
    }


def failed_row(task: Task, error: str, users: int | None = None) -> dict[str, Any]:
    """The row of a task that raised: status FAILED, the one-line error as its note."""
    row: dict[str, Any] = {c: None for c in COLUMNS}
    row.update(
        instance=task.instance_name,
        method=task.method,
        mode=task.mode,
        users=users,
        verified=False,
        status=FAILED,
        note=error,
    )
    return {**row, **_spec_fields(task)}


def run_task(task: Task) -> dict[str, Any]:
    """One task's row (runs on a worker): generate the instance from its seed, run the
    method in the mode with bench.compare. A task that raises gives its failed row."""
    users = None
    try:
        instance = task.instance()
        users = instance.n
        settings = Settings(
            methods=(task.method,),
            modes=(task.mode,),
            time_limit=task.time_limit,
            path_time_limit=task.path_time_limit,
            seed=task.seed,
            path_bound=False,  # a task per method: the sweep reports no path gap
        )
        (row,) = evaluate_instance(instance, settings)
    except Exception as exc:
        return failed_row(task, one_line(exc), users)
    return {**row.record(), **_spec_fields(task)}


# ------------------------------------------------------------------------------ finish
def _bound_source(note: str | None) -> tuple[str, list[str]]:
    parts = [p for p in (note or "").split("; ") if p]
    why = [p for p in parts if p.startswith("bound by ")]
    return (why[-1] if why else ""), [p for p in parts if not p.startswith("bound by ")]


def _ratio(value: float | None, ref: float | None) -> float | None:
    if value is None or ref is None or ref <= 0:
        return None
    return value / ref


def finalize(rows: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The rows with lower_bound, sp_ratio, path_ratio and the note's 'bound by' finished over
    the finished rows of each (instance, mode) (see the module notes); failed rows as they
    are. Sorted by instance, mode and method (the methods in bench.compare's order)."""
    out = [dict(r) for r in rows]
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = defaultdict(list)
    for r in out:
        if r["status"] != FAILED:
            # the same instance and mode under other time limits is another group
            spec = (r.get("params"), r.get("time_limit"), r.get("path_time_limit"))
            groups[(r["instance"], r["mode"], *spec)].append(r)
    for group in groups.values():
        exact = [r for r in group if r["method"] == "milp-exact"]
        source = exact[0] if exact else max(group, key=lambda r: r["lower_bound"] or -1)
        lower = source["lower_bound"]
        why, _ = _bound_source(source["note"])
        shortest = min(r["path_length"] for r in group)
        for r in group:
            _, rest = _bound_source(r["note"])
            r["lower_bound"] = lower
            r["sp_ratio"] = _ratio(r["stops"], lower)
            r["path_ratio"] = _ratio(r["path_length"], shortest)
            r["note"] = "; ".join([*rest, why] if lower is not None and why else rest)
    order = {m: i for i, m in enumerate(METHODS)}
    return sorted(
        out,
        key=lambda r: (
            r.get("label") or "",
            r.get("seed") or 0,
            r["instance"],
            MODES.index(r["mode"]) if r["mode"] in MODES else 9,
            order.get(r["method"], 99),
        ),
    )


def write_results(rows: Sequence[Mapping[str, Any]], out: Path) -> Path:
    """DIR/results.csv: every finished row, bench.compare's columns, the key and the task's
    spec (family, label, generator, params, seed, time limits)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "results.csv", buf.getvalue())
    return out / "results.csv"


def offenders(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """Failed rows, and bench.compare's guard over the others."""
    bad = [
        f"{r['instance']} {r['method']} {r['mode']}: {r['note']}"
        for r in rows
        if r["status"] == FAILED
    ]
    ok = [Row.from_record({c: r[c] for c in COLUMNS}) for r in rows if r["status"] != FAILED]
    return bad + guard(ok)


# ------------------------------------------------------------------------------- a run
@dataclass
class SweepCounts:
    total: int
    skipped: int = 0
    done: int = 0
    failed: int = 0

    @property
    def remaining(self) -> int:
        return self.total - self.skipped - self.done - self.failed


def run_sweep(
    spec: Spec,
    client: Any,
    store: Store,
    *,
    resume: bool = False,
    retry_failed: bool = False,
    on_row: Callable[[dict[str, Any], SweepCounts], None] | None = None,
) -> SweepCounts:
    """Run the spec's tasks not yet in ``store`` on ``client``, storing each row as it
    arrives. Without ``resume`` the store must hold no row of this spec."""
    keys = {t.key for t in spec.tasks}
    have = store.keys() & keys
    if have and not resume:
        raise ParameterError(
            "--out",
            str(store.folder.parent),
            f"holds {len(have)} rows of this sweep: add --resume to go on with it, or choose another --out",
        )
    if retry_failed and have:
        have -= {r["key"] for r in store.rows(sorted(have)) if r["status"] == FAILED}
    todo = [t for t in spec.tasks if t.key not in have]
    counts = SweepCounts(total=len(spec.tasks), skipped=len(spec.tasks) - len(todo))
    with closing(run_unordered(client, run_task, todo)) as outcomes:
        for out in outcomes:
            ok = out.ok and out.result is not None
            row = out.result if ok else failed_row(out.item, out.error or "")
            assert row is not None
            store.put(row)
            if row["status"] == FAILED:
                counts.failed += 1
            else:
                counts.done += 1
            if on_row is not None:
                on_row(row, counts)
    return counts


def _progress_run(spec: Spec, client: Any, store: Store, args: Any) -> SweepCounts:
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    console = Console(stderr=True)
    with Progress(
        TextColumn("sweep"),
        BarColumn(),
        TextColumn("{task.fields[counts]}"),
        TimeElapsedColumn(),
        console=console,
        disable=not console.is_terminal,
    ) as progress:
        bar = progress.add_task("sweep", total=len(spec.tasks), counts="starting the workers")

        def show(row: dict[str, Any] | None, c: SweepCounts) -> None:
            text = f"{c.done} done, {c.failed} failed, {c.remaining} remaining" + (
                f" ({c.skipped} already stored)" if c.skipped else ""
            )
            progress.update(bar, completed=c.total - c.remaining, counts=text)

        return run_sweep(
            spec, client, store, resume=args.resume, retry_failed=args.retry_failed, on_row=show
        )


def finish(out: Path, *, report: bool = True) -> list[dict[str, Any]]:
    """results.csv (and the reports: report.md with its figures, report.html) from every row
    of the store."""
    rows = finalize(Store(out / "store").rows())
    write_results(rows, out)
    if report and rows:
        from bench.report import write_report
        from bench.report.sweep import write_markdown

        write_markdown(rows, out)
        write_report(out)
    return rows


# ------------------------------------------------------------------------ command line
def _parser() -> ArgumentParser:
    p = ArgumentParser(prog=PROG, description="Benchmark sweeps on a Dask cluster, resumable.")
    p.add_argument("spec", help="the sweep spec (TOML)")
    p.add_argument(
        "--scheduler",
        default=None,
        help="address of a running Dask scheduler (default: a local cluster)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=os.cpu_count() or 1,
        help="local worker processes (default: the core count)",
    )
    p.add_argument("--out", default=None, help="output folder (default results/sweep-<spec name>)")
    p.add_argument(
        "--resume", action="store_true", help="go on with the store in --out: skip its tasks"
    )
    p.add_argument(
        "--no-report", action="store_true", help="skip report.md and report.html (default: write both)"
    )
    p.add_argument(
        "--retry-failed",
        action="store_true",
        help="with --resume, run the failed rows' tasks again",
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.workers < 1:
        raise ParameterError("--workers", args.workers, "must be >= 1")
    spec = load_spec(args.spec)
    out = Path(args.out) if args.out else Path("results") / safe_name(f"sweep-{Path(args.spec).stem}")
    store = Store(out / "store")
    for folder in (out, store.folder):  # what a killed run left half-written
        clean_stale(folder)
    t0 = time.perf_counter()
    interrupted = False
    counts = SweepCounts(total=len(spec.tasks))
    try:
        with dask_client(args.scheduler, args.workers) as client:
            counts = _progress_run(spec, client, store, args)
    except KeyboardInterrupt:
        interrupted = True
    rows = finish(out, report=not args.no_report)
    wall = time.perf_counter() - t0
    if interrupted:
        mine = len(store.keys() & {t.key for t in spec.tasks})
        print(
            f"{PROG}: interrupted: {mine} of {len(spec.tasks)} tasks stored in {out}/store; "
            f"go on with --resume",
            file=sys.stderr,
        )
        return 130
    print(
        f"{len(spec.tasks)} tasks: {counts.done} done, {counts.failed} failed, "
        f"{counts.skipped} already stored; {wall:.1f} s wall; wrote {out}/results.csv ({len(rows)} rows)"
        + (f", {out}/report.md and report.html" if rows and not args.no_report else "")
    )
    bad = offenders([r for r in rows if r["key"] in {t.key for t in spec.tasks}])
    for line in bad:
        print(f"{PROG}: FAILED: {line}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
