"""``python -m disk_cover report DIR [--out FILE]``: the interactive page of a run folder.

Reads what ``DIR`` holds (bench.compare's ``results.json``, ``plans/`` and ``run.json``;
bench.sweep's ``results.csv``; bench.pareto's ``fronts.json``) and writes one self-contained
HTML file that opens from disk with no network (:mod:`bench.report`). Exit status 0; 2 for a
folder with nothing to report, a bad file in it, or an ``--out`` that cannot be written (one
line on stderr).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from disk_cover.cli import ArgumentParser, run

PROG = "python -m disk_cover report"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from bench.report import REPORT_NAME, write_report
    from disk_cover.commands.common import check_out_file

    p = ArgumentParser(prog=prog, description="Write the interactive report page of a run folder.")
    p.add_argument("folder", metavar="DIR", help="a run folder of bench.compare, bench.sweep or bench.pareto")
    p.add_argument("--out", default=None, metavar="FILE",
                   help=f"the page to write, atomically (default DIR/{REPORT_NAME})")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = p.parse_args(argv)
    folder = Path(args.folder)
    out = Path(args.out) if args.out else folder / REPORT_NAME
    if folder.is_dir():
        check_out_file(str(out))
    path = write_report(folder, out)
    if not args.quiet:
        print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
