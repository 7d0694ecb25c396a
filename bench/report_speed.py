"""``python -m bench.report_speed [DIR ...] [--synthetic-sweep SPEC]``: how long the report
page takes to write and to open, and how large it is.

For each run folder: the seconds of :func:`bench.report.write_report` (best of
``--repeat``), the page's size, and the seconds from navigation to the page's figures drawn
(``window.report.ready``) in headless Chromium (Debian's ``/usr/bin/chromium`` through
Playwright; median and max of ``--repeat`` fresh pages), with the page's own marks and
the count of requests that were not file: or data: URLs (the page must make none). ``--synthetic-sweep SPEC`` first
writes a sweep folder of the spec's tasks (``results.csv`` and its store) under ``--out``
with made-up numbers (seeded), so a large sweep's page can be measured without running it:
the page's work depends on the row count, not on the numbers. ``--synthetic-compare
INSTANCE...`` likewise writes a bench.compare folder of every method in both modes on the
instances (each plan the greedy cover, real stops over the real users: the page's size and
work are those of a real run of the same shape). The load average is printed
beside the figures: timings on a busy machine are upper bounds.
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import ParameterError

PROG = "python -m bench.report_speed"
CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def synthetic_sweep(spec_path: str, out: Path, seed: int = 0) -> Path:
    """A sweep folder of every task of the spec, each row's numbers made up (seeded)."""
    from bench.harness.store import Store
    from bench.sweep import finalize, write_results
    from bench.sweep_spec import load_spec

    spec = load_spec(spec_path)
    rng = np.random.default_rng(seed)
    store = Store(out / "store")
    for task in spec.tasks:
        users = int(40 + 10 * rng.integers(0, 3))
        bound = int(rng.integers(4, 8))
        stops = bound + int(rng.integers(0, 4))
        length = float(rng.uniform(3000, 5000))
        store.put({
            "key": task.key, "family": task.family, "label": task.label, "generator": task.generator,
            "params": "{}", "seed": task.seed, "time_limit": task.time_limit,
            "path_time_limit": task.path_time_limit, "instance": task.instance_name,
            "method": task.method, "mode": task.mode, "users": users, "stops": stops,
            "lower_bound": bound, "sp_ratio": stops / bound, "path_length": length,
            "path_method": "refined", "path_ratio": 1.0, "path_lower_bound": 0.9 * length,
            "path_gap": 0.1, "energy_kj": length / 100, "mission_s": length / 18.3,
            "own_length": 1.1 * length, "path_opt": None, "own_path_ratio": None,
            "runtime_s": float(rng.uniform(0.1, 30)), "verified": True, "status": "FEASIBLE",
            "note": "synthetic",
        })
    write_results(finalize(store.rows()), out)
    return out


def synthetic_compare(files: Sequence[str], out: Path) -> Path:
    """A bench.compare-shaped folder of ``files``: every method of bench.harness.methods in
    both modes, each plan the instance's greedy cover (real stops over the real users, so
    the page draws and hovers as much as the main job's) in its nearest-SP order, each row's
    numbers made up; results.json, plans/ and run.json as bench.compare writes them."""
    import json

    from bench.harness.methods import METHODS
    from disk_cover.files import atomic_write_text
    from disk_cover.geometry import nearest_order
    from disk_cover.instance.model import load_instance
    from disk_cover.planfile import PlanFile, file_sha256, save_plan
    from heuristics import greedy_plan

    (out / "plans").mkdir(parents=True, exist_ok=True)
    rows, refs = [], []
    for f in files:
        inst = load_instance(f)
        ref = {"name": inst.name, "file": str(f), "sha256": file_sha256(f)}
        refs.append(ref)
        for mode in ("strict", "d2d"):
            stops = np.asarray(greedy_plan(inst, d2d=mode == "d2d").stops, dtype=np.float64)
            flown = stops[nearest_order(inst.origin, stops)]
            length = float(np.linalg.norm(np.diff(np.vstack([inst.origin, flown]), axis=0), axis=1).sum())
            for method in METHODS:
                save_plan(out / "plans" / f"{inst.name}__{method}__{mode}.json",
                          PlanFile(stops=stops, mode=mode, method=method, instance=ref,
                                   refined=flown, hover_s=10.0, meta={"synthetic": True}))
                rows.append({"instance": inst.name, "method": method, "mode": mode, "users": inst.n,
                             "stops": len(stops), "lower_bound": len(stops), "sp_ratio": 1.0,
                             "own_length": length, "path_length": length, "path_method": "nearest",
                             "path_gap": 0.0, "energy_kj": length / 100, "runtime_s": 1.0,
                             "unserved": 0, "verified": True, "status": "FEASIBLE", "note": "synthetic"})
    atomic_write_text(out / "results.json", json.dumps(rows, indent=1) + "\n")
    atomic_write_text(out / "run.json", json.dumps({"command": "bench.report_speed --synthetic-compare",
                                                    "instances": refs}, indent=1) + "\n")
    return out


def open_seconds(page_path: Path, repeat: int) -> tuple[list[float], int, list[dict[str, int]]]:
    """Per fresh page, the seconds from navigation to window.report.ready; the requests that
    were neither file: nor data: URLs; the page's own marks (ms to table, unpacked, plotly,
    drawn)."""
    from playwright.sync_api import sync_playwright

    times, foreign, marks = [], 0, []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        for _ in range(repeat):
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            urls: list[str] = []
            page.on("request", lambda r: urls.append(r.url))  # noqa: B023 (used before the next page)
            t0 = time.perf_counter()
            page.goto(page_path.resolve().as_uri())
            page.wait_for_function("window.report && (window.report.ready || window.report.error)", timeout=120_000)
            times.append(time.perf_counter() - t0)
            if page.evaluate("window.report.error"):
                raise RuntimeError(f"{page_path}: {page.evaluate('window.report.error')}")
            foreign += sum(not u.startswith(("file://", "data:")) for u in urls)
            marks.append(page.evaluate("window.report.ms"))
            page.close()
        browser.close()
    return times, foreign, marks


def screenshot(page_path: Path, png: Path) -> None:
    """A PNG of the page's first figure (the first plan viewer, else the first figure)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        page = browser.new_page(viewport={"width": 1300, "height": 900})
        page.goto(page_path.resolve().as_uri())
        page.wait_for_function("window.report && (window.report.ready || window.report.error)", timeout=120_000)
        target = page.locator("details[open]").first if page.locator("details[open]").count() else page.locator(".plot").first
        target.screenshot(path=str(png))
        browser.close()


def measure(folder: Path, repeat: int, browser: bool) -> dict[str, Any]:
    from bench.report import read_run, write_report

    writes = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        path = write_report(folder)
        writes.append(time.perf_counter() - t0)
    rec: dict[str, Any] = {"folder": str(folder), "write_s": min(writes), "bytes": path.stat().st_size}
    run_ = read_run(folder)
    rec.update(rows=len(run_.rows), plans=len(run_.plans))
    if browser:
        times, foreign, marks = open_seconds(path, repeat)
        best = marks[times.index(statistics.median_low(times))]
        rec.update(open_median_s=statistics.median(times), open_max_s=max(times), foreign=foreign,
                   marks=best)
    return rec


def _parser() -> ArgumentParser:
    p = ArgumentParser(prog=PROG, description="Time and size of the report page.")
    p.add_argument("folders", nargs="*", metavar="DIR", help="run folders (space-separated)")
    p.add_argument("--synthetic-sweep", default=None, metavar="SPEC",
                   help="also measure a made-up sweep folder of this spec's tasks (e.g. bench/sweeps/paper.toml)")
    p.add_argument("--synthetic-compare", nargs="+", default=None, metavar="INSTANCE",
                   help="also measure a made-up bench.compare folder of these instances, every "
                   "method and mode (e.g. data/*.json: the main job's shape)")
    p.add_argument("--out", default="results/report_speed",
                   help="where the synthetic folders go (default results/report_speed/)")
    p.add_argument("--repeat", type=int, default=3, help="writes and opens per folder (default 3)")
    p.add_argument("--no-browser", action="store_true", help="skip the opening time (no chromium needed)")
    p.add_argument("--screenshot", default=None, metavar="PNG",
                   help="also save a screenshot of the first folder's first plan viewer (default: none)")
    return p


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    args = _parser().parse_args(argv)
    if args.repeat < 1:
        raise ParameterError("--repeat", args.repeat, "must be >= 1")
    folders = [Path(f) for f in args.folders]
    browser = not args.no_browser
    if browser and not CHROMIUM.exists():
        raise ParameterError("--no-browser", False, f"no {CHROMIUM}: apt-get install -y chromium, or pass --no-browser")
    if not folders and not args.synthetic_sweep and not args.synthetic_compare:
        raise ParameterError("DIR", None, "give run folders, --synthetic-sweep or --synthetic-compare")
    for f in folders:
        if not f.is_dir():
            raise ParameterError("DIR", str(f), "is not a folder")
    if args.screenshot:
        from disk_cover.commands.common import check_out_file

        if not browser:
            raise ParameterError("--screenshot", args.screenshot, "needs the browser (drop --no-browser)")
        check_out_file(args.screenshot, "--screenshot")
    if args.synthetic_sweep:
        from bench.harness.output import check_writable
        from bench.sweep_spec import load_spec

        stem = Path(args.synthetic_sweep).stem
        out = Path(args.out) / f"synthetic-{stem}"
        check_writable(out)
        n = len(load_spec(args.synthetic_sweep).tasks)
        folders.append(synthetic_sweep(args.synthetic_sweep, out))
        print(f"wrote {out}: a synthetic sweep of {n} tasks of {args.synthetic_sweep}")
    if args.synthetic_compare:
        from bench.harness.output import check_writable
        from disk_cover.cli import InstanceFiles

        files = InstanceFiles(PROG, args.synthetic_compare)
        good = [path for path, _ in files]
        if files.bad:
            raise ParameterError("--synthetic-compare", args.synthetic_compare, "a file is not an instance (above)")
        out = Path(args.out) / "synthetic-compare"
        check_writable(out)
        folders.append(synthetic_compare(good, out))
        print(f"wrote {out}: a synthetic bench.compare folder of {len(good)} instances")
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores")
    for f in folders:
        r = measure(f, args.repeat, browser)
        line = (f"{r['folder']}: {r['rows']} rows, {r['plans']} plans; write {r['write_s']:.2f} s "
                f"(best of {args.repeat}); {r['bytes'] / 1e6:.2f} MB")
        if browser:
            line += (f"; opens in {r['open_median_s']:.2f} s (median of {args.repeat}, max "
                     f"{r['open_max_s']:.2f} s; page marks {r['marks']} ms); "
                     f"{r['foreign']} requests off file:/data:")
        print(line, flush=True)
    if args.screenshot:
        screenshot(folders[0] / "report.html", Path(args.screenshot))
        print(f"wrote {args.screenshot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
