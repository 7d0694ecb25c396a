"""The page: one self-contained HTML file, no network.

The figures are plotly JSON (``data`` and ``layout``) in one ``application/json`` script
block; plotly's own JavaScript, from the installed ``plotly`` package, is inlined gzip-packed
and base64-encoded (the 4.8 MB bundle packs to 1.9 MB, which leaves the 5 MB budget to the
run's data) and unpacked by the page's script (``page.js``) with the browser's
``DecompressionStream``, so nothing is fetched, from the network or from disk. The same
inputs give the same bytes (gzip without a timestamp, figures in a fixed order).
"""

from __future__ import annotations

import base64
import gzip
import html
import json
from functools import cache
from importlib import resources
from typing import Any

from bench.report.load import Run
from bench.report.sections import SECTIONS

__all__ = ["page_html", "plotly_packed"]


@cache
def plotly_packed() -> str:
    """plotly.js of the installed plotly package, gzipped (no timestamp) and base64-encoded."""
    from plotly.offline import get_plotlyjs

    raw = get_plotlyjs().encode("utf-8")
    return base64.b64encode(gzip.compress(raw, compresslevel=9, mtime=0)).decode("ascii")


def _asset(name: str) -> str:
    return resources.files("bench.report").joinpath(name).read_text(encoding="utf-8")


def _script_json(value: Any) -> str:
    """JSON safe inside a <script> element."""
    text = json.dumps(value, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/").replace("<!--", "<\\!--")


def _header(run: Run) -> str:
    meta = run.meta
    bits = []
    if meta.get("command"):
        bits.append(f"<code>{html.escape(str(meta['command']))}</code>")
    toolkit = meta.get("toolkit") or {}
    if isinstance(toolkit, dict) and toolkit:
        bits.append(f"toolkit {html.escape(str(toolkit.get('version', '')))} "
                    f"{html.escape(str(toolkit.get('commit', ''))[:12])}")
    if meta.get("start"):
        bits.append(f"{html.escape(str(meta['start']))} to {html.escape(str(meta.get('end', '')))}")
    machine = meta.get("machine") or {}
    if isinstance(machine, dict) and machine.get("cores"):
        mem = machine.get("memory_bytes")
        bits.append(f"{machine['cores']} cores" + (f", {mem / 2**30:.0f} GiB" if isinstance(mem, int | float) else ""))
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in run.notes)
    return (
        f"<h1>{html.escape(run.kind)} run: {html.escape(run.folder.resolve().name)}</h1>"
        + (f'<p class="meta">{" &middot; ".join(bits)}</p>' if bits else "")
        + (f'<ul class="notes">{notes}</ul>' if notes else "")
    )


def page_html(run: Run) -> str:
    """The whole page of ``run``."""
    figures: dict[str, dict[str, Any]] = {}
    parts, links = [], []
    for key, section in SECTIONS.items():
        body = section.render(run, figures)
        if body is None:
            continue
        links.append(f'<a href="#{key}">{html.escape(section.title)}</a>')
        parts.append(f'<section id="{key}"><h2>{html.escape(section.title)}</h2>{body}</section>')
    packed = plotly_packed() if figures else ""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(run.kind)} report: {html.escape(run.folder.resolve().name)}</title>"
        f"<style>{_asset('page.css')}</style></head><body>"
        + _header(run)
        + f"<nav>{''.join(links)}</nav>"
        + '<p id="page-error" hidden></p>'
        + "".join(parts)
        + "<footer><p>Written by <code>python -m disk_cover report</code> from the run's own "
        "files; opens offline (plotly's JavaScript is inside this file).</p></footer>"
        + f'<script id="report-data" type="application/json">{_script_json({"figures": figures})}</script>'
        + f'<script id="plotly-gz" type="application/octet-stream">{packed}</script>'
        + f"<script>{_asset('page.js')}</script></body></html>\n"
    )
