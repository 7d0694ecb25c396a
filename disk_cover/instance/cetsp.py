"""A reader of Mennell's close-enough TSP files, and a converter to the JSON format.

B. W. Mennell, "Heuristics for solving three routing problems: close-enough traveling
salesman problem, close-enough vehicle routing problem, sequence-dependent team orienteering
problem", PhD thesis, University of Maryland, 2009; the files as distributed with Coutinho
et al., "A branch-and-bound algorithm for the close-enough traveling salesman problem",
INFORMS Journal on Computing, 2016.

Format: one target a line, ``x y z radius demand`` (numbers separated by blanks); lines
starting with ``//`` are comments; one comment gives the depot, ``Depot is x, y, z`` or
``Depot: x, y, z`` (the last such line wins). z and demand are ignored (the 2D sets); the
depot becomes the origin; each target becomes a user with its own radius.

A radius of 0 (a point the tour must pass through; pcb442rdmRad has 28, rat195rdmRad 2)
becomes :data:`POINT_RADIUS` = 1e-9, since an :class:`Instance` holds radii > 0: a route
through the point meets that disk, and a route within 1e-9 of it is within every checker's
tolerance (1e-6) anyway.

``python -m disk_cover.instance.cetsp FILE --out X.json`` writes the JSON instance
(atomically); a bad file gives one line on stderr and exit status 2.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from disk_cover.errors import InstanceError
from disk_cover.instance.model import Instance, save_instance
from disk_cover.limits import read_lines

__all__ = ["read_cetsp", "POINT_RADIUS", "main"]

POINT_RADIUS = 1e-9
_DEPOT = re.compile(r"^depot\s*(?:is|:)\s*(.*)$", re.IGNORECASE)


def _numbers(source: str, where: str, text: str, count: int) -> list[float]:
    parts = text.replace(",", " ").split()
    if len(parts) < count:
        raise InstanceError(source, where, text, f"needs {count} numbers")
    out = []
    for k, part in enumerate(parts[:count]):
        try:
            v = float(part)
        except ValueError:
            raise InstanceError(source, f"{where} field {k + 1}", part, "not a number") from None
        if not np.isfinite(v):
            raise InstanceError(source, f"{where} field {k + 1}", part, "must be finite")
        out.append(v)
    return out


def _parse(source: str, lines: list[str]) -> tuple[list[list[float]], list[float] | None]:
    rows: list[list[float]] = []
    depot: list[float] | None = None
    for no, line in enumerate(lines, start=1):
        text = line.strip()
        if not text:
            continue
        if text.startswith("//"):
            m = _DEPOT.match(text[2:].strip())
            if m:
                depot = _numbers(source, f"line {no} (depot)", m.group(1), 2)
            continue
        row = _numbers(source, f"line {no}", text, 4)
        if row[3] < 0:
            raise InstanceError(source, f"line {no} field 4 (radius)", row[3], "must be >= 0")
        rows.append(row)
    return rows, depot


def read_cetsp(path: str | os.PathLike[str]) -> Instance:
    """Read a Mennell CETSP file as an :class:`Instance` (origin = depot, per-user radii);
    InstanceError naming the file, the line and field, and the value."""
    source = str(path)
    lines = read_lines(path)  # at most MAX_LINES, counted before any is parsed
    rows, depot = _parse(source, lines)
    if not rows:
        raise InstanceError(source, "<targets>", 0, "no target lines (x y z radius demand)")
    if depot is None:
        raise InstanceError(
            source, "<depot>", None, "no '//Depot is x, y, z' or '//Depot: x, y, z' comment"
        )
    arr = np.asarray(rows, dtype=np.float64)[:, :4]
    radii = np.where(arr[:, 3] > 0, arr[:, 3], POINT_RADIUS)
    return Instance(
        users=arr[:, :2],
        user_radii=radii,
        origin=np.asarray(depot, dtype=np.float64),
        name=Path(source).stem,
        source=source,
    )


def main(argv: Sequence[str] | None = None) -> int:
    from disk_cover.cli import ArgumentParser

    p = ArgumentParser(
        prog="python -m disk_cover.instance.cetsp",
        description="Convert a Mennell CETSP file to the toolkit's JSON instance format.",
    )
    p.add_argument("file")
    p.add_argument("--out", required=True, help="the JSON file to write")
    args = p.parse_args(argv)
    inst = read_cetsp(args.file)
    save_instance(inst, args.out)
    print(f"{args.out}: {inst.n} users, origin {inst.origin.tolist()}")
    return 0


if __name__ == "__main__":
    from disk_cover.cli import run

    raise SystemExit(run(main, "python -m disk_cover.instance.cetsp"))
