"""The page's sections, in order: a registry of name -> Section. A section renders what it
finds in the run (HTML, with the figures it adds to ``figures``) or None when the run holds
nothing for it; a new section joins by one entry in SECTIONS."""

from __future__ import annotations

import html
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from bench.harness.methods import METHODS
from bench.report.fronts import front_figure
from bench.report.load import Run
from bench.report.sweep import sweep_figure
from bench.report.table import table_html
from bench.report.viewer import BESIDE, plan_figure
from bench.sweep_spec import MODES

__all__ = ["SECTIONS", "Section"]

Figures = dict[str, dict[str, Any]]


@dataclass(frozen=True)
class Section:
    """A titled part of the page: ``render(run, figures) -> HTML or None``."""

    title: str
    render: Callable[[Run, Figures], str | None]


def _plot(figures: Figures, key: str, fig: dict[str, Any]) -> str:
    figures[key] = fig
    return f'<div class="plot" id="{html.escape(key)}" data-fig="{html.escape(key)}"></div>'


def _summary(run: Run, figures: Figures) -> str | None:
    if not run.rows:
        return None
    source = "results.json" if run.kind == "compare" else "results.csv"
    return (
        f"<p>{len(run.rows)} rows of <code>{source}</code>, as written (click a heading to sort; "
        "the cell's exact value is its tooltip). SPs / bound: the SP count over the proven lower "
        "bound of the instance and mode; own path: the method's own trajectory; refined path: "
        "the path the run flew and priced; path gap: against the proven lower bound on any "
        "trajectory's length.</p>" + table_html(run.rows, sweep=run.kind == "sweep")
    )


def _sweep(run: Run, figures: Figures) -> str | None:
    if run.kind != "sweep" or not run.rows:
        return None
    modes = [m for m in MODES if any(r.get("mode") == m for r in run.rows)]
    return "".join(_plot(figures, f"sweep-{m}", sweep_figure(run.rows, m)) for m in modes)


def _plans(run: Run, figures: Figures) -> str | None:
    if not run.plans:
        return None
    rows = {(r["instance"], r["mode"], r["method"]): r for r in run.rows}
    order = {m: i for i, m in enumerate(METHODS)}
    by_instance: dict[str, dict[str, list[Any]]] = defaultdict(lambda: defaultdict(list))
    for p in run.plans:
        by_instance[p.instance][p.mode].append(p)
    parts = [
        "<p>Per instance and mode, every method's plan as the run saved it (<code>plans/</code>): "
        f"{' and '.join(BESIDE)} side by side when both ran; click a method in the legend to show "
        "or hide it, double-click to show it alone; hover a stop for the users in its disk and, "
        "in d2d mode, those it serves through their D2D partner (checked on the flown stops by "
        "<code>disk_cover.verify</code>), and its hover time; drag to zoom, double-click the "
        "plot to reset.</p>"
    ]
    for n, (name, modes) in enumerate(by_instance.items()):
        inst = run.instances.get(name)
        extras = run.extras.get(name, {})
        head = f"{html.escape(name)}" + (f" ({inst.n} users)" if inst is not None else "")
        plots = []
        for mode in sorted(modes, key=lambda m: MODES.index(m) if m in MODES else 9):
            plans = sorted(modes[mode], key=lambda p: (order.get(p.method, len(order)), p.method))
            by_method = {p.method: rows.get((name, mode, p.method), {}) for p in plans}
            fig = plan_figure(name, mode, plans, inst, extras, by_method)
            plots.append(_plot(figures, f"plan-{n}-{mode}", fig))
        parts.append(f'<details data-instance="{html.escape(name)}"{" open" if n == 0 else ""}>'
                     f"<summary>{head}</summary>{''.join(plots)}</details>")
    return "".join(parts)


def _fronts(run: Run, figures: Figures) -> str | None:
    if not run.fronts:
        return None
    parts = ["<p>bench.pareto's fronts (<code>fronts.json</code>): SP count against trajectory "
             "length and against mission energy; crosses: the paper's K-means plan and the strip "
             "plan as they come.</p>"]
    for n, rec in enumerate(run.fronts):
        parts.append(_plot(figures, f"front-{n}", front_figure(rec)))
    return "".join(parts)


SECTIONS: dict[str, Section] = {
    "summary": Section("Results", _summary),
    "sweep": Section("Sweep: SP ratio and runtime against the user count", _sweep),
    "plans": Section("Plans", _plans),
    "fronts": Section("Pareto fronts", _fronts),
}
"""Every section, in the page's order."""
