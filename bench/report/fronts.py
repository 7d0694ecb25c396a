"""The Pareto fronts of bench.pareto's ``fronts.json``: per (instance, mode), the SP count
against the trajectory length and against the mission energy, the front's points joined in
order, the dominated plans it tried in grey, and the baselines (the paper's K-means plan and
the strip plan, as they come) as crosses. Hover: the point's source, SPs, length, energy and
mission time, as written in the file. A baseline flown on the toolkit's path too
(``toolkit_length``, ``toolkit_energy_kj``) has a second, hollow cross."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["front_figure"]


def _point_text(p: Mapping[str, Any]) -> str:
    return (f"{p.get('source', '')}: {p['n_stops']} SPs, L = {p['length']:.1f} m, "
            f"E = {p['energy_kj']:.2f} kJ"
            + (f", T = {p['mission_s']:.1f} s" if isinstance(p.get("mission_s"), int | float) else ""))


def front_figure(rec: Mapping[str, Any]) -> dict[str, Any]:
    """The figure (plotly JSON) of one front record."""
    pts = rec["points"]
    data: list[dict[str, Any]] = []
    for axis, key in enumerate(("length", "energy_kj")):
        xa, ya = ("x", "y") if axis == 0 else ("x2", "y2")
        first = axis == 0
        tried = rec.get("tried") or []
        if tried and key == "length":
            data.append({"type": "scatter", "mode": "markers", "x": [t["length"] for t in tried],
                         "y": [t["n_stops"] for t in tried], "xaxis": xa, "yaxis": ya,
                         "name": "dominated plans", "marker": {"color": "#bbb", "size": 6},
                         "text": [f"{t.get('source', '')}: {t['n_stops']} SPs, L = {t['length']:.1f} m"
                                  for t in tried],
                         "hovertemplate": "%{text}<extra></extra>"})
        data.append({"type": "scatter", "mode": "lines+markers", "line": {"shape": "hv", "color": "#1f77b4"},
                     "x": [p[key] for p in pts], "y": [p["n_stops"] for p in pts],
                     "xaxis": xa, "yaxis": ya, "name": "front", "legendgroup": "front",
                     "showlegend": first, "marker": {"size": 9},
                     "text": [_point_text(p) for p in pts], "hovertemplate": "%{text}<extra></extra>"})
        for name, b in (rec.get("baselines") or {}).items():
            color = "#d62728" if name == "kmeans" else "#555"
            data.append({"type": "scatter", "mode": "markers+text", "x": [b[key]],
                         "y": [b["n_stops"]], "xaxis": xa, "yaxis": ya, "name": f"{name} (own path)",
                         "legendgroup": name, "showlegend": first, "text": [name],
                         "textposition": "top right", "marker": {"symbol": "x", "size": 11, "color": color},
                         "hovertemplate": _point_text({**b, "source": f"{name}, own path"}) + "<extra></extra>"})
            tk = b.get("toolkit_length") if key == "length" else b.get("toolkit_energy_kj")
            if isinstance(tk, int | float):
                data.append({"type": "scatter", "mode": "markers", "x": [tk], "y": [b["n_stops"]],
                             "xaxis": xa, "yaxis": ya, "name": f"{name} (toolkit path)",
                             "legendgroup": name, "showlegend": first,
                             "marker": {"symbol": "x-open", "size": 11, "color": color},
                             "hovertemplate": f"{name}, toolkit path: {b['n_stops']} SPs, "
                             f"L = {b.get('toolkit_length') or 0:.1f} m, "
                             f"E = {b.get('toolkit_energy_kj') or 0:.2f} kJ<extra></extra>"})
    title = (f"{rec.get('instance')} ({rec.get('mode')}): minimum SPs {rec.get('min_stops')} "
             f"({rec.get('min_stops_status')}), {len(pts)} front points")
    layout = {
        "title": {"text": title, "font": {"size": 14}},
        "height": 420,
        "hovermode": "closest",
        "margin": {"l": 50, "r": 20, "t": 60, "b": 50},
        "xaxis": {"domain": [0, 0.47], "title": {"text": "trajectory length L (m)"}},
        "yaxis": {"title": {"text": "stop points M"}},
        "xaxis2": {"domain": [0.53, 1], "anchor": "y2", "title": {"text": "mission energy (kJ)"}},
        "yaxis2": {"anchor": "x2", "matches": "y"},
        "plot_bgcolor": "white",
    }
    return {"data": data, "layout": layout}
