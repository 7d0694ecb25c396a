"""``python -m bench.compare --instances data/*.json`` (also ``python -m disk_cover compare``):
the toolkit's main job.

Per instance and coverage mode (strict: every user covered, (P1) as written; d2d: a user
whose D2D partner is covered is served), every method of :mod:`bench.harness.methods` (built-in, or
a user's own with ``--method NAME=MODULE:FUNCTION``) and every precomputed plan file
(``--plans``) makes a set of stop points (SPs); :mod:`bench.harness.paths` paths each from the
origin, :mod:`bench.harness.lower_bound` gives the proven bounds they are held against,
:mod:`bench.harness.evaluate` makes one :class:`Row` per (instance, method, mode),
:mod:`bench.harness.output` writes them and :mod:`bench.harness.guard` names the rows that must not pass.
This module is the command line.

Nothing is lost. Every flag, every instance file and every plan file is read and checked,
and the output folder tested for writing, before the first file is touched: a bad input is
one line on stderr, exit status 2, and the folder stays as it was. Then ``run.json`` says
what runs; each instance's rows are appended to ``results.jsonl`` (flushed, fsynced) and the
other results files rewritten as soon as the instance finishes; a method that raises gets
FAILED rows and an instance whose evaluation raises gets FAILED rows for all its methods,
and the others go on. Ctrl-C stops the run with one line saying what was kept.

Exit status: 0 when every plan is verified and the guard holds; 1 when a plan is
infeasible, a method failed, or a row fails the guard (rows written all the same: this is
what a user's CI runs); 2 for bad input; 130 when interrupted.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from bench.harness.evaluate import (
    MODES,
    Row,
    Settings,
    evaluate,
    evaluate_instance,
    failed_rows,
    plan_matches,
)
from bench.harness.executor import parallel_map
from bench.harness.guard import guard
from bench.harness.methods import BUILTIN, known_methods
from bench.harness.output import (
    check_writable,
    markdown_table,
    print_table,
    summary_markdown,
    summary_rows,
    write_results,
)
from disk_cover.cli import ArgumentParser, comma_list, run
from disk_cover.energy.mission import hover_from_args
from disk_cover.errors import ParameterError
from disk_cover.files import Journal, atomic_write_text, clean_stale
from disk_cover.instance.model import Instance, load_instance
from disk_cover.planfile import PlanFile, file_sha256, load_plan
from disk_cover.progress import Progress
from disk_cover.runinfo import RunInfo

__all__ = [
    "MODES",
    "Row",
    "Settings",
    "evaluate",
    "evaluate_instance",
    "guard",
    "main",
    "markdown_table",
    "summary_markdown",
    "summary_rows",
]

PROG = "python -m bench.compare"
DEFAULT_OUT = "results/compare"


def _parser(prog: str) -> ArgumentParser:
    p = ArgumentParser(
        prog=prog,
        description="Every method on every instance: SP counts against proven bounds, own and "
        "toolkit path lengths against the proven trajectory bound, energy; every plan verified.",
    )
    p.add_argument("--instances", nargs="+", required=True, metavar="FILE", help="instance JSON files")
    p.add_argument("--methods", type=comma_list("--methods"), default=None, metavar="A,B",
                   help=f"comma-separated built-in methods (default: all: {', '.join(BUILTIN)})")
    p.add_argument("--method", action="append", default=[], metavar="NAME[=MODULE:FUNCTION]",
                   help="a method to run, repeatable: a known name, or your own function "
                   "f(instance, *, d2d, seed, time_limit); with --method only the named methods run")
    p.add_argument("--plans", nargs="+", default=[], metavar="FILE_OR_DIR",
                   help="precomputed plan files (or folders of *.json plan files) to score beside the methods")
    p.add_argument("--modes", type=comma_list("--modes", MODES), default=list(MODES), metavar="A,B",
                   help="comma-separated, of: strict, d2d (default both)")
    p.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                   help="seconds per method run (MILP, trajectory, K-means; default 60)")
    p.add_argument("--path-time-limit", type=float, default=None, metavar="S",
                   help="seconds per OR-Tools and exact path (default: none; plan_path's deterministic budget)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="instances in parallel processes (default 1)")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default {DEFAULT_OUT}/)")
    p.add_argument("--no-figures", action="store_true", help="skip the per-instance figures")
    p.add_argument("--no-plans", action="store_true", help="do not write DIR/plans/")
    p.add_argument("--no-report", action="store_true", help="do not write DIR/report.html (the interactive page)")
    p.add_argument("--seed", type=int, default=0, help="seed of the stochastic methods (default 0)")
    p.add_argument("--speed", type=float, default=None, metavar="M_PER_S",
                   help="mission speed, m/s (default: the model's maximum-range speed, 18.3 m/s)")
    p.add_argument("--hover-s", type=float, default=None, metavar="S",
                   help="hover seconds per stop (default: from --demand-mbit)")
    p.add_argument("--demand-mbit", type=float, default=None, metavar="MBIT",
                   help="per-user demand, Mbit, served at the channel's rate (default 10 Mbit at 1 MHz)")
    p.add_argument("--battery-kj", type=float, default=None, metavar="KJ",
                   help="usable energy of one charge, kJ: each row then says whether its plan flies "
                   "on one charge and how many sorties it needs split at the depot (default: none)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p


def _method_names(args: Any) -> tuple[str, ...]:
    names = list(args.methods or [])
    if args.method:
        names += args.method
    elif not names:
        names = list(BUILTIN)
    for m in names:
        if "=" not in m and m not in known_methods():
            raise ParameterError("--method" if m in args.method else "--methods", m,
                                 f"unknown method (known: {', '.join(known_methods())})")
    return tuple(dict.fromkeys(names))


def _plan_files(paths: Sequence[str]) -> list[Path]:
    files: list[Path] = []
    for text in paths:
        p = Path(text)
        if p.is_dir():
            found = sorted(q for q in p.glob("*.json") if q.is_file())
            if not found:
                raise ParameterError("--plans", text, "a folder with no *.json plan files")
            files += found
        elif p.is_file():
            files.append(p)
        else:
            raise ParameterError("--plans", text, "no such file or folder")
    return files


def _load_plans(paths: Sequence[str], instances: Sequence[Instance]) -> tuple[tuple[str, PlanFile], ...]:
    """Each plan file with its row label (``plan:<method or file stem>``); a plan that names
    none of the run's instances is refused."""
    out = []
    for f in _plan_files(paths):
        plan = load_plan(f)
        if not any(plan_matches(plan, inst) for inst in instances):
            raise ParameterError("--plans", str(f), f"names instance {plan.instance.get('name')!r}, "
                                 "which is not among --instances")
        out.append((f"plan:{plan.method or f.stem}", plan))
    labels = [label for label, _ in out]
    dupes = sorted({x for x in labels if labels.count(x) > 1})
    if dupes:
        # two plans of one method (one per instance) share a label: fine unless they collide
        for label in dupes:
            plans = [p for lb, p in out if lb == label]
            keys = [(p.instance.get("name"), p.mode) for p in plans]
            if len(set(keys)) < len(keys):
                raise ParameterError("--plans", label, "two plan files for the same instance and mode")
    return tuple(out)


def _positive(name: str, value: float | None) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise ParameterError(name, value, "must be a number > 0")


def _settings(args: Any, plans: tuple[tuple[str, PlanFile], ...], out: Path) -> Settings:
    _positive("--time-limit (s)", args.time_limit)
    _positive("--path-time-limit (s)", args.path_time_limit)
    _positive("--speed (m/s)", args.speed)
    _positive("--battery-kj (kJ)", args.battery_kj)
    if args.jobs < 1:
        raise ParameterError("--jobs", args.jobs, "must be >= 1")
    return Settings(
        methods=_method_names(args), modes=tuple(args.modes), time_limit=float(args.time_limit),
        path_time_limit=args.path_time_limit,
        figures=None if args.no_figures else out / "figures", seed=args.seed, speed=args.speed,
        hover=hover_from_args(args.hover_s, args.demand_mbit),
        plans_dir=None if args.no_plans else out / "plans", plans=plans,
        battery_j=None if args.battery_kj is None else 1e3 * args.battery_kj,
    )


class Results:
    """The finished rows, by instance file, written out as each instance finishes."""

    def __init__(self, files: Sequence[str], instances: dict[str, Instance], out: Path,
                 settings: Settings) -> None:
        self.files, self.instances, self.out, self.settings = list(files), instances, out, settings
        self.by_file: dict[str, list[Row]] = {}
        self.crashed: list[str] = []
        for folder in (out, out / "figures", out / "plans"):
            clean_stale(folder)  # the temporary files of a killed run
        atomic_write_text(out / "results.jsonl", "")
        self.log = Journal(out / "results.jsonl")
        write_results([], out)

    def rows(self) -> list[Row]:
        return [r for f in self.files if f in self.by_file for r in self.by_file[f]]

    def done(self, path: str, rows: list[Row]) -> None:
        self.by_file[path] = rows
        for r in rows:
            self.log.append(r.record())
        write_results(self.rows(), self.out)

    def failed(self, path: str, error: str) -> None:
        """An instance whose evaluation raised: FAILED rows for each of its methods."""
        self.crashed.append(path)
        print(f"{PROG}: FAILED: {path}: {error}", file=sys.stderr)
        inst = self.instances[path]
        names = [*self.settings.methods, *(lb for lb, p in self.settings.plans if plan_matches(p, inst))]
        self.done(path, [failed_rows(inst, mode, name, error)
                         for mode in self.settings.modes for name in names])

    def kept(self) -> str:
        n = len(self.by_file)
        return (
            f"kept {len(self.rows())} rows of {n} finished instance{'s' * (n != 1)} "
            f"(of {len(self.files)}) in {self.out}/results.jsonl and results.json"
        )


def _in_pool(files: Sequence[str], settings: Settings, jobs: int, res: Results,
             tick: Callable[[str], None]) -> None:
    """The instances on a local Dask cluster of ``jobs`` worker processes (bench.harness.executor,
    the one parallel runner of the bench: fresh worker processes, so no solver state is
    inherited by fork)."""
    for out in parallel_map(evaluate, files, settings, workers=jobs):
        if out.ok and out.result is not None:
            res.done(out.item, out.result)
        else:
            res.failed(out.item, str(out.error))
        tick(out.item)


def _in_order(files: Sequence[str], settings: Settings, res: Results, tick: Callable[[str], None]) -> None:
    for p in files:
        try:
            rows = evaluate(p, settings)
        except Exception as exc:
            res.failed(p, f"{type(exc).__name__}: {exc}")
        else:
            res.done(p, rows)
        tick(p)


def _load_all(paths: Sequence[str]) -> dict[str, Instance]:
    """Every instance file, all checked before any work: the first bad one is the error."""
    out: dict[str, Instance] = {}
    for path in dict.fromkeys(paths):
        out[path] = load_instance(path)
    return out


def _settings_record(args: Any, settings: Settings) -> dict[str, Any]:
    return {"methods": {n: settings.specs[n].origin for n in settings.methods},
            "modes": list(settings.modes), "time_limit": settings.time_limit,
            "path_time_limit": settings.path_time_limit, "jobs": args.jobs, "seed": settings.seed,
            "speed": settings.speed, "hover": repr(settings.hover),
            "plans": [lb for lb, _ in settings.plans], "figures": settings.figures is not None,
            "battery_j": settings.battery_j}


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    args = _parser(prog).parse_args(argv)
    out = Path(args.out)
    check_writable(out)
    instances = _load_all(args.instances)
    settings = _settings(args, _load_plans(args.plans, list(instances.values())), out)
    # every input is good: from here on the folder is written
    out.mkdir(parents=True, exist_ok=True)
    good = list(instances)
    info = RunInfo("compare", argv, _settings_record(args, settings),
                   [{"file": f, "name": i.name, "sha256": file_sha256(f)} for f, i in instances.items()])
    info.write(out)
    res = Results(good, instances, out, settings)
    try:
        with Progress("instances", len(good), quiet=args.quiet) as progress:
            if args.jobs > 1 and len(good) > 1:
                _in_pool(good, settings, args.jobs, res, progress.done)
            else:
                _in_order(good, settings, res, progress.done)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted: {res.kept()}", file=sys.stderr)
        info.finish(out, 130)
        return 130
    rows = res.rows()
    print_table(rows, out)
    print(summary_markdown(rows))
    print(f"wrote {out}/results.jsonl, results.json, results.csv, results.md, summary.md, run.json"
          + ("" if settings.plans_dir is None else ", plans/")
          + ("" if settings.figures is None else ", figures/"))
    offenders = guard(rows)
    for line in offenders:
        print(f"{prog}: GUARD: {line}", file=sys.stderr)
    code = 1 if offenders or res.crashed else 0
    info.finish(out, code)
    if not args.no_report and rows:
        from bench.report import write_report

        print(f"wrote {write_report(out)} (open it in a browser; it needs no network)")
    return code


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))

