"""The report page in a real browser: Debian's chromium driven by Playwright (the browser of
the system, through ``executable_path``; playwright's own browser download is not used). The
page loads from file:// with no console error and no request but file: and data: URLs, the
table has one row per result row and its numbers are those of results.json, the filters and
sorting work, a legend click hides a method's traces and disks, hovering a stop shows the
users in its disk, and a screenshot is not blank."""

from __future__ import annotations

import io
import json
import re
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
INSTALL = "install Debian's chromium (apt-get install -y chromium; .ci/run does) and the test extra (playwright)"

pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists() or shutil.which("chromium") is None, reason=f"no {CHROMIUM}: {INSTALL}"
)


class Opened:
    """A page opened from file://, with what it logged and requested."""

    def __init__(self, page: Any, url: str) -> None:
        self.page, self.errors, self.requests = page, [], []
        page.on("console", lambda m: self.errors.append(m.text) if m.type in ("error", "warning") else None)
        page.on("pageerror", lambda e: self.errors.append(str(e)))
        page.on("request", lambda r: self.requests.append(r.url))
        page.goto(url)
        page.wait_for_function("window.report && (window.report.ready || window.report.error)", timeout=60_000)
        assert page.evaluate("window.report.error") is None


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    sync_api = pytest.importorskip("playwright.sync_api", reason=INSTALL)
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield b
        b.close()


@pytest.fixture(scope="module")
def opened(browser: Any, report_run: Path) -> Iterator[Opened]:
    from bench.report import write_report

    path = write_report(report_run)
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    yield Opened(page, path.resolve().as_uri())
    page.close()


def test_it_loads_with_no_error_and_no_network(opened: Opened) -> None:
    assert opened.errors == []
    assert opened.requests and all(u.startswith(("file://", "data:")) for u in opened.requests)
    assert opened.page.evaluate("typeof window.Plotly.newPlot") == "function"


def test_the_table_has_each_row_of_results_json_with_its_numbers(opened: Opened, report_run: Path) -> None:
    rows = json.loads((report_run / "results.json").read_text())
    cells = opened.page.evaluate(
        "Array.from(document.querySelectorAll('#rows tbody tr')).map(tr => "
        "Object.fromEntries(Array.from(tr.cells).map(td => [td.dataset.k, [JSON.parse(td.dataset.v), td.textContent]])))"
    )
    assert len(cells) == len(rows)
    for shown, row in zip(cells, rows, strict=True):
        for key, (value, text) in shown.items():
            assert value == row[key], (key, value, row[key])
            if isinstance(row[key], float) and key != "path_gap":
                assert float(text) == pytest.approx(row[key], abs=0.51 * 10 ** -len(text.split(".")[1]))


def test_filters_and_sorting(opened: Opened, report_run: Path) -> None:
    page = opened.page
    rows = json.loads((report_run / "results.json").read_text())
    page.select_option("select[data-filter=mode]", "d2d")
    page.select_option("select[data-filter=method]", "kmeans")
    visible = page.evaluate("Array.from(document.querySelectorAll('#rows tbody tr')).filter(tr => !tr.hidden)"
                            ".map(tr => [tr.dataset.mode, tr.dataset.method])")
    want = [[r["mode"], r["method"]] for r in rows if r["mode"] == "d2d" and r["method"] == "kmeans"]
    assert visible == want and len(want) == 2
    page.select_option("select[data-filter=mode]", "")
    page.select_option("select[data-filter=method]", "")
    page.click("#rows th[data-k=path_length]")
    lengths = page.evaluate("Array.from(document.querySelectorAll('#rows tbody tr td[data-k=path_length]'))"
                            ".map(td => JSON.parse(td.dataset.v))")
    assert lengths == sorted(r["path_length"] for r in rows)


def _group_visible(page: Any, fig: str, group: str) -> list[Any]:
    return page.evaluate(
        "([fig, g]) => { const gd = window.report.plots[fig]; return "
        "gd.data.filter(t => t.legendgroup === g).map(t => t.visible === undefined ? true : t.visible)"
        ".concat(gd.layout.shapes.filter(s => s.legendgroup === g).map(s => s.visible === undefined ? true : s.visible)); }",
        [fig, group],
    )


def test_a_legend_click_hides_a_method(opened: Opened) -> None:
    page = opened.page
    assert all(v is True for v in _group_visible(page, "plan-0-strict", "kmeans"))
    item = page.locator("#plan-0-strict .legend .traces").filter(has_text=re.compile(r"^kmeans$"))
    item.locator(".legendtoggle").click()
    page.wait_for_function(
        "() => window.report.plots['plan-0-strict'].data.filter(t => t.legendgroup === 'kmeans')"
        ".every(t => t.visible === 'legendonly')", timeout=10_000)
    hidden = _group_visible(page, "plan-0-strict", "kmeans")
    assert len(hidden) > 4 and all(v == "legendonly" for v in hidden)  # traces and disks
    assert all(v is True for v in _group_visible(page, "plan-0-strict", "trajectory"))
    item.locator(".legendtoggle").click()
    page.wait_for_function(
        "() => window.report.plots['plan-0-strict'].data.filter(t => t.legendgroup === 'kmeans')"
        ".every(t => t.visible === true)", timeout=10_000)


def test_hovering_a_stop_shows_its_users(opened: Opened, report_run: Path) -> None:
    from disk_cover.instance.model import load_instance
    from tests.bench.test_report import in_disks

    page = opened.page
    fig = "plan-0-strict"
    page.locator(f"#{fig}").scroll_into_view_if_needed()
    name = page.evaluate("document.querySelector('details[open]').dataset.instance")
    plan = json.loads((report_run / "plans" / f"{name}__kmeans__strict.json").read_text())
    inst = load_instance(plan["instance"]["file"])
    flown = np.asarray(plan["refined"])
    want = in_disks(inst.users, inst.radii, flown)
    k = int(np.argmax([len(w) for w in want]))
    x, y = page.evaluate(
        "([fig, k]) => { const gd = window.report.plots[fig]; const fl = gd._fullLayout;"
        " const t = gd._fullData.find(t => t.meta === 'stops' && t.legendgroup === 'kmeans');"
        " const xa = fl[t.xaxis.replace('x', 'xaxis')], ya = fl[t.yaxis.replace('y', 'yaxis')];"
        " const r = gd.getBoundingClientRect();"
        " return [r.left + xa._offset + xa.l2p(t.x[k]), r.top + ya._offset + ya.l2p(t.y[k])]; }",
        [fig, k],
    )
    page.mouse.move(x, y)
    hover = page.locator(f"#{fig} .hoverlayer .hovertext")
    hover.wait_for(timeout=10_000)
    text = hover.text_content() or ""
    assert f"kmeans stop {k} (visit {k + 1} of {len(flown)})" in text
    assert f"covers {len(want[k])} users: " + ", ".join(map(str, want[k][:24])) in text
    assert f"hover time {plan['hover_s'][k]:.1f} s" in text


def test_a_screenshot_is_not_blank(opened: Opened) -> None:
    from PIL import Image

    shot = opened.page.locator("#plan-0-d2d").screenshot()
    pixels = np.asarray(Image.open(io.BytesIO(shot)).convert("RGB"), dtype=np.float64)
    assert pixels.shape[0] > 300 and pixels.shape[1] > 600
    assert pixels.std() > 10 and len(np.unique(pixels.reshape(-1, 3), axis=0)) > 50


def test_a_sweep_page_draws_its_curves(browser: Any, report_run: Path, tmp_path: Path) -> None:
    from bench.report import write_report
    from tests.bench.test_report import sweep_folder

    rows = sweep_folder(report_run, tmp_path)
    page = browser.new_page()
    try:
        opened = Opened(page, write_report(tmp_path).resolve().as_uri())
        assert opened.errors == []
        assert page.evaluate("document.querySelectorAll('#rows tbody tr').length") == len(rows)
        assert set(page.evaluate("Object.keys(window.report.plots)")) == {"sweep-strict", "sweep-d2d"}
        assert page.evaluate("window.report.plots['sweep-strict'].querySelectorAll('.scatterlayer .trace').length") >= 6
    finally:
        page.close()
