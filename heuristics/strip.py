"""The "strip-based waypoints" benchmark of the paper's ref. [7] (section 4.2, Fig. 5).

The smallest axis-parallel rectangle containing the users is cut into strips of width
w <= ``width`` (default R, the paper's choice); the UAV flies along each strip's centre
line, back and forth, stopping at SPs spaced so that their disks cover the whole strip.

Geometry: a disk of radius R centred on the centre line of a strip of width w covers the
strip's full width over a length 2 sqrt(R^2 - (w/2)^2) of the centre line (the chord at
distance w/2 from the centre). So SPs on the centre line at spacing at most

    s = 2 sqrt(R^2 - (w/2)^2)          (= sqrt(3) R ~ 1.732 R for w = R)

cover the strip wherever it reaches, and the end SPs may sit s/2 in from the strip's ends
(the corner (end, edge) is then exactly R away). Per strip of length l: n_p = max(1,
ceil((l - s) / s) + 1) SPs, the two end ones s/2 from the ends and the rest evenly in
between (spacing (l - s) / (n_p - 1) <= s); a strip shorter than s gets one SP at its middle.
Every point of the rectangle, hence every user, is covered: strict coverage, proven by the
construction (and checked by ``verify``).

Choices: the number of strips is ceil(h / w) for the rectangle's side h across the strips,
and they share h evenly (each h / ceil(h / w) <= w wide, which only widens the spacing);
strips run along the rectangle's longer side (``orientation="auto"``; or "x", "y");
the back-and-forth path starts at whichever of the rectangle's four corners makes the
whole path from the origin shortest. With per-user radii the smallest radius is used.
"""

from __future__ import annotations

import math
import time
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import ParameterError
from disk_cover.geometry import path_length
from disk_cover.instance.model import Instance
from disk_cover.limits import MAX_STOPS, check_count
from disk_cover.plan import Plan, make_plan

__all__ = ["strip_plan", "strip_spacing"]

Orientation = Literal["auto", "x", "y"]


def strip_spacing(radius: float, width: float) -> float:
    """s = 2 sqrt(R^2 - (w/2)^2): the longest SP spacing along the centre line of a strip of
    width w for which disks of radius R cover the strip."""
    return 2.0 * math.sqrt(radius * radius - (width / 2.0) ** 2)


def _positions(lo: float, hi: float, s: float) -> NDArray[np.float64]:
    length = hi - lo
    if length <= s:
        return np.array([(lo + hi) / 2.0])
    count = math.ceil((length - s) / s - 1e-12) + 1
    return np.linspace(lo + s / 2.0, hi - s / 2.0, count)


def strip_plan(
    instance: Instance, *, width: float | None = None, orientation: Orientation = "auto"
) -> Plan:
    """The strip-based waypoints of [7]: strips of width ``width`` (default R) over the
    users' bounding rectangle, a back-and-forth path from the origin. Strict coverage.

    Returns a :class:`~heuristics.plan.Plan` with no added SPs (L_i = L_f); its ``params``
    hold the strip width used, the strip count, the SP spacing bound s and the start corner.
    ParameterError, before any SP is placed, when the SPs would be more than
    :data:`~disk_cover.limits.MAX_STOPS` (a radius tiny against the users' box).

    Notes
    -----
    O(n) for the rectangle plus O(number of SPs); the coverage of the rectangle follows
    from the spacing (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> from disk_cover import Instance
    >>> inst = Instance(users=np.array([[0.0, 0.0], [2000.0, 2000.0]]), radius=400.0)
    >>> plan = strip_plan(inst)
    >>> plan.n_stops, plan.params["n_strips"], round(plan.length, 1)
    (15, 5, 8535.9)
    """
    t0 = time.perf_counter()
    radius = float(instance.radii.min())
    w = radius if width is None else width
    if isinstance(w, bool) or not isinstance(w, (int, float)) or not (0 < w < 2 * radius):
        raise ParameterError("width", width, f"must be a number in (0, 2R) = (0, {2 * radius:g})")
    if orientation not in ("auto", "x", "y"):
        raise ParameterError("orientation", orientation, "must be 'auto', 'x' or 'y'")
    lo = instance.users.min(axis=0)
    hi = instance.users.max(axis=0)
    size = hi - lo
    along = (
        (0 if size[0] >= size[1] else 1)
        if orientation == "auto"
        else (0 if orientation == "x" else 1)
    )
    across = 1 - along
    h = float(size[across])
    n_strips = max(1, math.ceil(h / w - 1e-12))
    w_used = h / n_strips if h > 0 else w
    s = strip_spacing(radius, w_used)
    length = float(hi[along] - lo[along])
    per_strip = 1 if length <= s else math.ceil((length - s) / s - 1e-12) + 1
    check_count("stops", n_strips * per_strip, MAX_STOPS,
                f"the strip baseline would emit {n_strips} strips x {per_strip} SPs", "MAX_STOPS")
    centres = (
        lo[across] + (np.arange(n_strips) + 0.5) * (h / n_strips)
        if h > 0
        else np.array([lo[across]])
    )
    xs = _positions(float(lo[along]), float(hi[along]), s)
    best: tuple[float, NDArray[np.float64], str] | None = None
    for flip_across in (False, True):
        for flip_along in (False, True):
            rows = centres[::-1] if flip_across else centres
            pts = []
            for j, c in enumerate(rows):
                line = xs[::-1] if (j % 2 == 1) != flip_along else xs
                for x in line:
                    p = np.empty(2)
                    p[along], p[across] = x, c
                    pts.append(p)
            arr = np.array(pts)
            length = path_length(instance.origin, arr)
            corner = f"{'max' if flip_along else 'min'}-{'max' if flip_across else 'min'}"
            if best is None or length < best[0] - 1e-9:
                best = (length, arr, corner)
    assert best is not None
    _, stops, corner = best
    params = {
        "width": w,
        "width_used": w_used,
        "n_strips": n_strips,
        "spacing_bound": s,
        "sps_per_strip": int(xs.size),
        "along": "xy"[along],
        "start_corner": corner,
        "radius": radius,
    }
    return make_plan(
        instance,
        method="strip",
        d2d=False,
        initial_stops=stops,
        runtime=time.perf_counter() - t0,
        params=params,
    )
