"""``python -m bench.compare --instances data/*.json``: the toolkit's main job.

Foundation version: loads every instance and prints a table of what it holds. A bad
instance file gives a one-line error on stderr; the other instances are still reported,
and the exit status is 2.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from rich.console import Console
from rich.table import Table

from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import DiskCoverError
from disk_cover.instance import Instance, load_instance

PROG = "python -m bench.compare"


def _parser() -> ArgumentParser:
    p = ArgumentParser(prog=PROG, description="Compare methods on instances.")
    p.add_argument("--instances", nargs="+", required=True, help="instance JSON files")
    p.add_argument("--out", default="results", help="output folder (default results/)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    loaded: list[Instance] = []
    bad = 0
    for path in args.instances:
        try:
            loaded.append(load_instance(path))
        except DiskCoverError as exc:
            print(f"{PROG}: error: {exc}", file=sys.stderr)
            bad += 1
    table = Table(title="instances")
    for col in ("instance", "users", "pairs", "radius", "altitude", "area_km2"):
        table.add_column(col)
    for inst in loaded:
        radius = (
            f"{inst.radius:g}"
            if inst.user_radii is None and inst.radius
            else f"{inst.radii.min():.0f}-{inst.radii.max():.0f}"
        )
        table.add_row(
            inst.name,
            str(inst.n),
            str(len(inst.pairs)),
            radius,
            f"{inst.altitude:g}",
            f"{inst.area / 1e6:.2f}",
        )
    Console().print(table)
    return 2 if bad else 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
