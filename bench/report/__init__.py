"""Reports of a run folder: ``DIR/report.html``, one interactive self-contained page, and the
sweep's ``DIR/report.md`` with its static figures (:mod:`bench.report.sweep`).

:func:`write_report` reads whatever the folder holds (:mod:`bench.report.load`: bench.compare's
``results.json``, ``plans/`` and ``run.json``; bench.sweep's ``results.csv``; bench.pareto's
``fronts.json``) and writes the page (:mod:`bench.report.page`), whose sections are the
registry :data:`bench.report.sections.SECTIONS`: the summary table (sortable, filtered by mode
and method), the sweep's curves, the plan viewer (:mod:`bench.report.viewer`) and the Pareto
fronts (:mod:`bench.report.fronts`). The page reports what the run computed and verified:
the numbers are those of the files; the only thing derived is which users each drawn stop
serves, by :func:`disk_cover.verify`.

``bench.compare``, ``bench.sweep`` and ``bench.pareto`` call :func:`write_report` at their end
(``--no-report`` skips it); ``python -m disk_cover report DIR`` writes it for any folder.
"""

from __future__ import annotations

from pathlib import Path

from bench.report.load import Run, read_run
from bench.report.page import page_html
from disk_cover.files import atomic_write_text

__all__ = ["Run", "read_run", "write_report", "REPORT_NAME"]

REPORT_NAME = "report.html"


def write_report(folder: Path, out: Path | None = None) -> Path:
    """Write the page of the run in ``folder`` to ``out`` (default ``folder/report.html``),
    atomically; return its path. A folder with nothing to report, or a file in it that is
    not what its name says, raises the toolkit's own error naming it."""
    run = read_run(Path(folder))
    target = Path(out) if out is not None else Path(folder) / REPORT_NAME
    atomic_write_text(target, page_html(run))
    return target
