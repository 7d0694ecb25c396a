"""``python -m disk_cover COMMAND ...`` (console script ``disk-cover``): the toolkit's one
command line.

Every command is a module with ``main(argv: Sequence[str] | None = None, prog: str = ...)
-> int`` that parses its own flags with :class:`disk_cover.cli.ArgumentParser`. The registry
below maps each command name to that module and a one-line help; a new command joins by
adding one line here (nothing else dispatches on names). Conventions shared by every command
(:mod:`disk_cover.cli`): lists of names or numbers are comma-separated (``--modes
strict,d2d``), lists of files are space-separated (``--instances data/*.json``); every flag
has help with its unit and default; every command that writes files takes ``--out PATH``
and checks it before any work; ``--quiet`` silences progress; a bad input is one line on
stderr and exit status 2.
"""

from __future__ import annotations

import importlib
import inspect
import sys
from collections.abc import Sequence

from disk_cover.cli import EXIT_BAD_INPUT, run
from disk_cover.cli import report as report_error  # not `report`: the report command's module

__all__ = ["COMMANDS", "PROG", "main"]

PROG = "python -m disk_cover"

COMMANDS: dict[str, tuple[str, str]] = {
    "check": ("disk_cover.commands.check", "check instance files and say what each holds"),
    "generate": ("disk_cover.instance.generate", "seeded instance generators (dataset, hppp, ...)"),
    "convert": ("disk_cover.commands.convert", "CETSP or TSPLIB files to the instance format"),
    "cover": ("disk_cover.commands.cover", "a cover of one instance: exact (solve_milp) or fast"),
    "path": ("disk_cover.commands.path", "an open path from the origin through a plan's stops"),
    "trajectory": ("disk_cover.commands.trajectory", "the shortest trajectory, with its proven bound"),
    "plan": ("disk_cover.commands.plan", "cover, path, refinement and energy: a plan file"),
    "score": ("disk_cover.commands.score", "verify a plan file and hold it against proven bounds"),
    "energy": ("disk_cover.commands.energy", "the mission energy of a plan file"),
    "mission": ("disk_cover.commands.mission", "a field mission from GeoJSON users and no-fly zones: QGC .plan, WPL, GeoJSON"),
    "fleet": ("disk_cover.commands.fleet", "routes on one charge each: fewest UAVs or least makespan"),
    "compare": ("bench.compare", "the main job: every method on every instance, proven bounds"),
    "sweep": ("bench.sweep", "a benchmark sweep from a TOML spec on Dask (resumable)"),
    "pareto": ("bench.pareto", "SP count / length / energy fronts"),
    "scale": ("bench.scale", "fast_cover and solve_milp at 10^5 to 10^6 users"),
    "cetsp": ("bench.cetsp", "fly-by tours on CETSP sets against best-known lengths"),
    "report": ("disk_cover.commands.report", "the interactive page of a run folder (report.html)"),
    "kmeans-scale": ("bench.kmeans_scale", "the paper's K-means (K swept) at 10^4 to 10^6 users"),
}
"""Every command: name -> (module, one-line help), in the order ``--help`` lists them."""


def _usage() -> str:
    width = max(map(len, COMMANDS))
    lines = [f"usage: {PROG} COMMAND [ARGS...]   ({PROG} COMMAND --help for its flags)", "", "commands:"]
    lines += [f"  {name:<{width}}  {text}" for name, (_, text) in COMMANDS.items()]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help"):
        try:
            print(_usage(), flush=True)
        except BrokenPipeError:
            _quiet_pipe()
        return 0 if args else EXIT_BAD_INPUT
    name, rest = args[0], args[1:]
    if name not in COMMANDS:
        report_error(PROG, f"unknown command {name!r} (known: {', '.join(COMMANDS)})")
        return EXIT_BAD_INPUT
    module = importlib.import_module(COMMANDS[name][0])
    prog = f"{PROG} {name}"
    takes_prog = "prog" in inspect.signature(module.main).parameters
    return run(lambda a: module.main(a, prog=prog) if takes_prog else module.main(a), prog, rest)


def entry() -> None:
    """The console script ``disk-cover``."""
    raise SystemExit(main())


def _quiet_pipe() -> None:
    """A reader that closed the pipe early (``| head``) ends the output, not with a traceback."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
