"""bench.compare's outputs: the results files, the summary and the terminal table.

Files in the output folder, each written atomically:

    results.jsonl   one row per line, appended as each instance finishes by
                    :class:`disk_cover.files.Journal` (each line ``{"row": ..., "crc32": ...}``,
                    whole or absent after a kill), so an interrupted or failing run keeps
                    every finished row; the other files are made from it
    results.json    every finished row (rewritten after each instance)
    results.csv     the same, CSV
    results.md      the same, a Markdown table
    summary.md      per (method, mode) means, over the verified rows only
    plans/          one plan file (disk_cover.planfile) per (instance, method, mode)
    run.json        what produced the run (disk_cover.runinfo)

File names made from input (instance and method names) go through
:func:`disk_cover.files.safe_name` and :func:`disk_cover.files.inside`, so that no name can
put a file outside the folder.
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from bench.harness.evaluate import Row
from bench.harness.guard import offences
from bench.harness.methods import METHODS
from disk_cover.errors import ParameterError
from disk_cover.files import atomic_write_text, inside, safe_name, write_json_csv

__all__ = [
    "COLUMNS",
    "FILES",
        "check_writable",
    "markdown_table",
    "print_table",
    "summary_markdown",
    "summary_rows",
    "write_results",
]

COLUMNS = [
    "instance", "method", "mode", "users", "stops", "lower_bound", "sp_ratio", "path_length",
    "path_method", "path_ratio", "path_lower_bound", "path_gap", "energy_kj", "mission_s",
    "own_length", "path_opt", "own_path_ratio", "runtime_s",
    "verified", "status", "note", "unserved", "own_energy_kj", "claimed_bound", "status_text",
    "one_charge", "sorties",
]  # fmt: skip
FILES = ("results.jsonl", "results.json", "results.csv", "results.md", "summary.md")
SUMMARY_COLUMNS = [
    "method", "mode", "instances", "verified", "mean_stops", "mean_sp_ratio", "max_sp_ratio",
    "mean_own_length", "mean_path_length", "mean_path_ratio", "mean_path_gap", "mean_energy_kj",
    "mean_runtime_s", "all_verified",
]  # fmt: skip


def check_writable(folder: Path, option: str = "--out") -> None:
    """Raise ParameterError naming ``option`` unless files can be written in ``folder``; a
    missing folder must be creatable (its nearest existing parent writable). Nothing is left
    behind: an existing folder gets a probe file that is removed, a missing one is not made."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ParameterError(option, str(folder), "is not a folder")
    if not folder.exists():
        parent = folder.parent
        while not parent.exists() and parent != parent.parent:
            parent = parent.parent
        if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
            raise ParameterError(option, str(folder), f"cannot create it ({parent} is not a writable folder)")
        return
    try:
        fd, probe = tempfile.mkstemp(prefix=".probe.", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ParameterError(option, str(folder), f"cannot write there ({exc.strerror or exc})") from None


def table_cell(value: Any, key: str, number: Callable[[float, str], str]) -> str:
    """A Markdown cell: "-" for None, yes / NO for a flag, ``number(value, key)`` for a float."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "NO"
    if isinstance(value, float):
        return number(value, key)
    return str(value)


def _number(value: float, key: str) -> str:
    if key.endswith("ratio"):
        return f"{value:.3f}"
    if key.endswith("gap"):
        return f"{100 * value:.2f}%"
    return f"{value:.1f}" if key != "runtime_s" else f"{value:.2f}"


def _fmt(value: Any, key: str) -> str:
    return table_cell(value, key, _number)


def _table(records: Sequence[dict[str, Any]], columns: Sequence[str]) -> str:
    head = "| " + " | ".join(columns) + " |\n| " + " | ".join("---" for _ in columns) + " |\n"
    return head + "".join(
        "| " + " | ".join(_fmt(rec[c], c) for c in columns) + " |\n" for rec in records
    )


def markdown_table(rows: Sequence[Row], columns: Sequence[str] = COLUMNS) -> str:
    return _table([r.record() for r in rows], columns)


def _mean(values: Sequence[float | None]) -> float | None:
    """The mean of the values that are there (None for none)."""
    present = [v for v in values if v is not None]
    return float(np.mean(present)) if present else None


def summary_rows(rows: Sequence[Row]) -> list[dict[str, Any]]:
    """Per (method, mode): instances, verified rows, and over the verified rows only (an
    unverified plan enters no mean): mean SPs, mean and max SP ratio, mean own and toolkit
    path lengths, mean path ratio and gap, mean energy and seconds; and whether every row
    verified."""
    order = list(METHODS)
    keys = sorted(
        {(r.method, r.mode) for r in rows},
        key=lambda k: (order.index(k[0]) if k[0] in order else len(order), k[0], k[1]),
    )
    out = []
    for method, mode in keys:
        every = [r for r in rows if r.method == method and r.mode == mode]
        rs = [r for r in every if r.verified]
        sp = [r.sp_ratio for r in rs if r.sp_ratio is not None]
        out.append(
            {
                "method": method,
                "mode": mode,
                "instances": len(every),
                "verified": len(rs),
                "mean_stops": _mean([r.stops for r in rs]),
                "mean_sp_ratio": _mean(sp),
                "max_sp_ratio": float(np.max(sp)) if sp else None,
                "mean_own_length": _mean([r.own_length for r in rs]),
                "mean_path_length": _mean([r.path_length for r in rs]),
                "mean_path_ratio": _mean([r.path_ratio for r in rs if r.path_ratio is not None]),
                "mean_path_gap": _mean([r.path_gap for r in rs if r.path_gap is not None]),
                "mean_energy_kj": _mean([r.energy_kj for r in rs]),
                "mean_runtime_s": _mean([r.runtime_s for r in rs]),
                "all_verified": len(rs) == len(every),
            }
        )
    return out


def summary_markdown(rows: Sequence[Row]) -> str:
    return _table(summary_rows(rows), SUMMARY_COLUMNS)


def write_results(rows: Sequence[Row], out: Path) -> None:
    """results.json, .csv, .md and summary.md of ``rows``, each written atomically."""
    write_json_csv(out, [r.record() for r in rows], COLUMNS)
    atomic_write_text(out / "results.md", markdown_table(rows))
    atomic_write_text(out / "summary.md", summary_markdown(rows))


SHOWN = {
    "instance": "instance", "method": "method", "mode": "mode", "users": "n", "stops": "SPs",
    "lower_bound": "LB", "sp_ratio": "SPs/LB", "own_length": "own m", "path_length": "toolkit m",
    "path_method": "path by",
    "path_ratio": "path/best", "path_gap": "path gap", "energy_kj": "kJ",
    "runtime_s": "s", "verified": "ok",
    "status_text": "status",
}  # fmt: skip
LEFT = ("instance", "method", "mode", "path_method", "status_text")


def print_table(rows: Sequence[Row], out: Path) -> None:
    """The terminal table: the main columns (every column is in the files)."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"bench.compare (all columns: {out}/results.md)")
    for key, head in SHOWN.items():
        table.add_column(
            head, no_wrap=key in ("instance", "method"), justify="left" if key in LEFT else "right"
        )
    bad = {id(r) for r, _ in offences(rows)}
    for i, r in enumerate(rows):
        nxt = rows[i + 1] if i + 1 < len(rows) else None
        rec = r.record()
        table.add_row(
            *(_fmt(rec[k], k) for k in SHOWN),
            style="bold red" if id(r) in bad else None,
            end_section=nxt is not None and (nxt.instance, nxt.mode) != (r.instance, r.mode),
        )
    # piped to a file or another program, rich would squeeze the table into 80 columns
    Console(width=None if sys.stdout.isatty() else 240).print(table)



def plan_file_name(instance: str, method: str, mode: str) -> str:
    """``<instance>__<method>__<mode>.json``, each part a :func:`disk_cover.files.safe_name`."""
    return f"{safe_name(instance)}__{safe_name(method)}__{safe_name(mode)}.json"


def write_plans(folder: Path, instance: Any, mode: str, covers: Mapping[str, Any],
                pathed: Mapping[str, Any], rows: Sequence[Row], ref: Mapping[str, str],
                hover: Any) -> None:
    """One plan file per row of one (instance, mode) in ``folder``: the method's SPs in its
    own order (``order`` when it has one), the toolkit's path in ``refined``, the hover
    seconds per stop of that path, and the row's figures in ``meta``."""
    from disk_cover.planfile import save_plan

    folder.mkdir(parents=True, exist_ok=True)
    for row in rows:
        if row.method in pathed:  # a FAILED row has nothing to save
            plan = plan_of(instance, mode, row, covers[row.method], pathed[row.method][0], ref, hover)
            save_plan(inside(folder, plan_file_name(row.instance, row.method, mode)), plan)


def plan_of(instance: Any, mode: str, row: Row, cover: Any, path: Any, ref: Mapping[str, str],
            hover: Any) -> Any:
    """The plan file of one row: the method's SPs in its own order (``order`` when it has
    one), the toolkit's path in ``refined`` with its hover seconds per stop, and the row's
    figures in ``meta``."""
    from disk_cover.energy.mission import hover_times
    from disk_cover.planfile import PlanFile

    stops = np.asarray(cover.stops, dtype=np.float64)
    return PlanFile(
        stops=stops,
        order=np.arange(stops.shape[0], dtype=np.int64) if cover.own_order else None,
        mode=mode, method=row.method, instance=dict(ref),
        refined=np.asarray(path.stops, dtype=np.float64),
        hover_s=hover_times(instance, path.stops, hover, d2d=mode == "d2d"),
        meta={k: v for k, v in row.record().items() if k not in ("instance", "method", "mode")},
    )
