"""The summary table: one row per result row, as written in the run's results file.

Each cell shows the value rounded for reading and carries the value itself, as written in
the results file, in ``data-v`` (JSON); the page's script sorts by it and filters the rows
by mode and method. Nothing is recomputed: a column missing from the results is left out.
"""

from __future__ import annotations

import html
import json
from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["COLUMNS", "SWEEP_COLUMNS", "cell_text", "table_html"]

COLUMNS: dict[str, str] = {
    "instance": "instance",
    "method": "method",
    "mode": "mode",
    "users": "users",
    "stops": "SPs",
    "lower_bound": "SP bound",
    "sp_ratio": "SPs / bound",
    "own_length": "own path (m)",
    "path_length": "refined path (m)",
    "path_method": "path by",
    "path_gap": "path gap",
    "energy_kj": "energy (kJ)",
    "runtime_s": "runtime (s)",
    "feasible": "feasible",
    "unserved": "unserved",
    "verified": "verified",
    "status": "status",
}
"""Shown columns: key in the results -> heading."""

SWEEP_COLUMNS: dict[str, str] = {"family": "family", "label": "grid point", "seed": "seed"}
"""Shown before the others for a sweep's rows."""

DIGITS = {"sp_ratio": 3, "own_length": 1, "path_length": 1, "energy_kj": 2, "runtime_s": 2}
"""Decimals shown per float column; path_gap is shown in per cent with 2 decimals."""


def cell_text(key: str, value: Any) -> str:
    """The value as the table shows it."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "NO"
    if isinstance(value, float):
        if key == "path_gap":
            return f"{100 * value:.2f}%"
        return f"{value:.{DIGITS.get(key, 3)}f}"
    if isinstance(value, list):
        return str(len(value))
    return str(value)


def columns_of(rows: Sequence[Mapping[str, Any]], sweep: bool) -> dict[str, str]:
    """The shown columns that some row holds."""
    wanted = {**(SWEEP_COLUMNS if sweep else {}), **COLUMNS}
    return {k: v for k, v in wanted.items() if any(k in r for r in rows)}


def _row(r: Mapping[str, Any], cols: Mapping[str, str], index: int) -> str:
    cells = []
    for key in cols:
        v = r.get(key)
        numeric = isinstance(v, int | float) and not isinstance(v, bool)
        cls = ' class="num"' if numeric else ""
        bad = (key == "verified" and v is False) or (key == "status" and v == "FAILED")
        cls = ' class="bad"' if bad else cls
        cells.append(
            f'<td data-k="{key}" data-v="{html.escape(json.dumps(v, allow_nan=False))}"{cls}>'
            f"{html.escape(cell_text(key, v))}</td>"
        )
    return (
        f'<tr data-i="{index}" data-mode="{html.escape(str(r.get("mode")))}" '
        f'data-method="{html.escape(str(r.get("method")))}">' + "".join(cells) + "</tr>"
    )


def _select(name: str, values: Sequence[str]) -> str:
    opts = "".join(f'<option value="{html.escape(v)}">{html.escape(v)}</option>' for v in values)
    return f'<label>{name} <select data-filter="{name}"><option value="">all</option>{opts}</select></label>'


def table_html(rows: Sequence[Mapping[str, Any]], *, sweep: bool = False) -> str:
    """The filters and the table (headings sort on click)."""
    cols = columns_of(rows, sweep)
    modes = sorted({str(r.get("mode")) for r in rows})
    methods = list(dict.fromkeys(str(r.get("method")) for r in rows))
    head = "".join(
        f'<th data-k="{k}" title="sort by {html.escape(v)}">{html.escape(v)}</th>' for k, v in cols.items()
    )
    body = "".join(_row(r, cols, i) for i, r in enumerate(rows))
    return (
        '<div class="filters">' + _select("mode", modes) + _select("method", methods)
        + ' <span id="shown"></span></div>'
        + f'<div class="scroll"><table id="rows" class="sortable"><thead><tr>{head}</tr></thead>'
        + f"<tbody>{body}</tbody></table></div>"
    )
