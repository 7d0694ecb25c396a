"""The sweep's summary and curves, from the finished rows (:func:`bench.sweep.finalize`):
``DIR/report.md`` with its static figures (PNG), and the page's interactive curves.

Per (family, method, mode) over the finished rows: the row count and failures, the mean SP
count, the mean and max SP ratio (stops / the proven lower bound of the instance and mode),
the mean path ratio (path length / the shortest path any method found for the instance and
mode), the mean of the method's own trajectory length, the mean runtime, and whether every
row verified. The figures, one panel per mode: the SP ratio against the user count, and the
runtime against the user count on log-log axes; one line per method (and family, when the
sweep has several), through the mean over seeds at each grid point, with the band from the
smallest to the largest seed's value.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from bench.harness.methods import METHODS
from bench.harness.output import table_cell
from bench.report.style import color_of
from bench.sweep_spec import MODES
from disk_cover.files import atomic_save_figure, atomic_write_text

__all__ = ["series", "summary", "summary_markdown", "sweep_figure", "write_markdown"]

FAILED = "FAILED"


def _ratio(value: float | None, ref: float | None) -> float | None:
    if value is None or ref is None or ref <= 0:
        return None
    return float(value) / float(ref)


def _path_ratio(r: Mapping[str, Any]) -> float | None:
    """path length / the shortest of its instance and mode (the finished path_ratio)."""
    return None if r["path_ratio"] is None else float(r["path_ratio"])


def _order(key: tuple[str, str, str]) -> tuple[str, int, int]:
    family, method, mode = key
    m = list(METHODS).index(method) if method in METHODS else 99
    return family, MODES.index(mode) if mode in MODES else 9, m


def summary(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One record per (family, method, mode); see the module notes."""
    groups: dict[tuple[str, str, str], list[Mapping[str, Any]]] = defaultdict(list)
    for r in rows:
        groups[(r.get("family") or "", r["method"], r["mode"])].append(r)
    out = []
    for key in sorted(groups, key=_order):
        rs = groups[key]
        ok = [r for r in rs if r["status"] != FAILED]
        sp = [x for r in ok if (x := _ratio(r["stops"], r["lower_bound"])) is not None]
        path = [x for r in ok if (x := _path_ratio(r)) is not None]

        def mean(values: Sequence[float]) -> float | None:
            return float(np.mean(values)) if values else None

        out.append(
            {
                "family": key[0],
                "method": key[1],
                "mode": key[2],
                "rows": len(rs),
                "failed": len(rs) - len(ok),
                "mean_stops": mean([r["stops"] for r in ok]),
                "mean_sp_ratio": mean(sp),
                "max_sp_ratio": float(np.max(sp)) if sp else None,
                "mean_path_ratio": mean(path),
                "mean_own_length": mean([r["own_length"] for r in ok]),
                "mean_runtime_s": mean([r["runtime_s"] for r in ok]),
                "all_verified": bool(ok) and all(r["verified"] for r in ok),
            }
        )
    return out


def _number(value: float, key: str) -> str:
    if "ratio" in key:
        return f"{value:.3f}"
    if key == "mean_stops":
        return f"{value:.2f}"
    return f"{value:.2f}" if key.endswith("_s") else f"{value:.1f}"


def _fmt(value: Any, key: str) -> str:
    return table_cell(value, key, _number)


def summary_markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    summ = summary(rows)
    cols = list(summ[0]) if summ else []
    head = "| " + " | ".join(cols) + " |\n| " + " | ".join("---" for _ in cols) + " |\n"
    return head + "".join("| " + " | ".join(_fmt(s[c], c) for c in cols) + " |\n" for s in summ)


def series(
    rows: Sequence[Mapping[str, Any]], value: str
) -> dict[tuple[str, str, str], tuple[list[float], list[float], list[float], list[float]]]:
    """Per (mode, method, family): x (mean users), mean, min and max of ``value`` over
    seeds at each grid point (label), sorted by x."""
    points: dict[tuple[str, str, str], dict[str, list[tuple[float, float]]]] = defaultdict(
        lambda: defaultdict(list)
    )
    for r in rows:
        if r["status"] == FAILED:
            continue
        if value == "sp_ratio":
            y = _ratio(r["stops"], r["lower_bound"])
        elif value == "path_ratio":
            y = _path_ratio(r)
        else:
            y = r[value]
        if y is not None:
            points[(r["mode"], r["method"], r.get("family") or "")][r.get("label") or ""].append(
                (float(r["users"]), float(y))
            )
    out = {}
    for key, by_label in points.items():
        stats = sorted(
            (
                float(np.mean([u for u, _ in v])),
                float(np.mean([y for _, y in v])),
                float(np.min([y for _, y in v])),
                float(np.max([y for _, y in v])),
            )
            for v in by_label.values()
        )
        out[key] = tuple(list(col) for col in zip(*stats, strict=True))
    return out  # type: ignore[return-value]


def _figure(
    rows: Sequence[Mapping[str, Any]], value: str, ylabel: str, loglog: bool, path: Path
) -> Path:
    from matplotlib.figure import Figure

    lines = series(rows, value)
    modes = [m for m in MODES if any(k[0] == m for k in lines)]
    families = {k[2] for k in lines}
    fig = Figure(figsize=(6.0 * max(1, len(modes)), 4.5))
    for i, mode in enumerate(modes):
        ax = fig.add_subplot(1, len(modes), i + 1)
        keys = sorted(
            (k for k in lines if k[0] == mode), key=lambda k: (k[2], _order((k[2], k[1], k[0])))
        )
        for key in keys:
            x, mean, lo, hi = lines[key]
            label = key[1] if len(families) == 1 else f"{key[1]} ({key[2]})"
            (line,) = ax.plot(x, mean, marker="o", label=label)
            ax.fill_between(x, lo, hi, alpha=0.15, color=line.get_color())
        if loglog:
            ax.set_xscale("log")
            ax.set_yscale("log")
        ax.set_xlabel("users (mean over seeds)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{mode} mode: mean over seeds, band min..max")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return atomic_save_figure(fig, path, dpi=110)


def write_markdown(rows: Sequence[Mapping[str, Any]], out: Path, *, command: str = "") -> Path:
    """DIR/report.md, DIR/sp_ratio.png and DIR/runtime.png (the static figures, from the same
    :func:`series` as the page's)."""
    out.mkdir(parents=True, exist_ok=True)
    figs = [
        _figure(rows, "sp_ratio", "SPs / proven lower bound", False, out / "sp_ratio.png"),
        _figure(rows, "runtime_s", "runtime (s)", True, out / "runtime.png"),
    ]
    ok = sum(r["status"] != FAILED for r in rows)
    text = (
        (f"<!-- made by `{command}` -->\n\n" if command else "")
        + f"# Sweep report\n\n{len(rows)} rows ({ok} finished, {len(rows) - ok} failed), "
        f"{len({r['instance'] for r in rows})} instances.\n\n"
        "Per family, method and mode: SP ratio = stops / the proven lower bound of the instance "
        "and mode; path ratio = path length / the shortest path any method found for it; "
        "own length = the method's own trajectory (the nearest-SP rule for the MILP covers).\n\n"
        + summary_markdown(rows)
        + "\n"
        + "".join(f"![{p.stem}]({p.name})\n\n" for p in figs)
    )
    atomic_write_text(out / "report.md", text)
    return out / "report.md"


def sweep_figure(rows: Sequence[Mapping[str, Any]], mode: str) -> dict[str, Any]:
    """The page's curves of one mode (plotly JSON): the SP ratio against the user count and
    the runtime against it (log-log), one line per method (and family) through the mean over
    seeds, with the band from the smallest to the largest seed's value."""
    data: list[dict[str, Any]] = []
    for panel, (value, xa, ya) in enumerate((("sp_ratio", "x", "y"), ("runtime_s", "x2", "y2"))):
        lines = series(rows, value)
        families = {k[2] for k in lines}
        keys = sorted((k for k in lines if k[0] == mode), key=lambda k: (k[2], _order((k[2], k[1], k[0]))))
        for key in keys:
            x, mean, lo, hi = lines[key]
            name = key[1] if len(families) == 1 else f"{key[1]} ({key[2]})"
            color = color_of(key[1])
            common = {"xaxis": xa, "yaxis": ya, "legendgroup": name, "type": "scatter"}
            data.append({**common, "x": x, "y": lo, "mode": "lines", "line": {"width": 0, "color": color},
                         "showlegend": False, "hoverinfo": "skip", "name": f"{name} min"})
            data.append({**common, "x": x, "y": hi, "mode": "lines", "line": {"width": 0, "color": color},
                         "fill": "tonexty", "fillcolor": color + "26", "showlegend": False,
                         "hoverinfo": "skip", "name": f"{name} max"})
            data.append({**common, "x": x, "y": mean, "mode": "lines+markers", "name": name,
                         "line": {"color": color}, "showlegend": panel == 0,
                         "customdata": [[a, b] for a, b in zip(lo, hi, strict=True)],
                         "hovertemplate": f"{name}: %{{x:.0f}} users, mean %{{y:.4g}} "
                         "(min %{customdata[0]:.4g}, max %{customdata[1]:.4g})<extra></extra>"})
    layout = {
        "title": {"text": f"{mode} mode: mean over seeds, band min..max", "font": {"size": 14}},
        "height": 420, "hovermode": "closest", "plot_bgcolor": "white",
        "margin": {"l": 60, "r": 20, "t": 60, "b": 50},
        "xaxis": {"domain": [0, 0.46], "title": {"text": "users (mean over seeds)"}},
        "yaxis": {"title": {"text": "SPs / proven lower bound"}},
        "xaxis2": {"domain": [0.56, 1], "anchor": "y2", "type": "log", "title": {"text": "users (mean over seeds)"}},
        "yaxis2": {"anchor": "x2", "type": "log", "title": {"text": "runtime (s)"}},
    }
    return {"data": data, "layout": layout}
