"""Boustrophedon (lawnmower) starts of the CETSP search: parallel lines that stab the disks.

On dense fields of equal disks (Mennell's *bubbles* sets: disks of radius r on a grid of
pitch r) the best tours are straight sweeps, each line passing within r of three rows of
centres at once; a local search from points (centres, hitting sets) rarely finds them,
because turning a zig-zag into a straight line changes the whole route at once. This start
builds the sweep directly. For a direction u (angle theta) and its normal n, a line
{x : n.x = y} meets disk i iff y lies in the interval

    I_i = [n.c_i - r_i, n.c_i + r_i],

so the fewest parallel lines meeting every disk are a minimum stabbing of the intervals I_i,
which the greedy rule solves exactly (sort by right end; a line at the right end of the first
interval not yet stabbed; repeat; Gupta, Lee and Leung 1979 / the interval point cover).
Each disk gets the visit point of its line nearest its centre (c_i + (y - n.c_i) n, within
r_i of c_i), LKH-3 orders the points (points of one line are collinear, so the tour runs
along the lines and turns at their ends) and the search settles the route (descend, drop the
visits another leg serves, repair). Only a start: where the disks do not form a field, the
search's other starts do better, and the filling phase keeps the shortest.

*Rings* (:func:`ring_visits`): the same stabbing per sector around a centre o (the depot).
The plane is cut into four sectors by the diagonals of the centres' bounding box about o
(disk i is in the top sector when |u_y| / s_y >= |u_x| / s_x and u_y >= 0, u = c_i - o,
s = max_i |u| per axis; bottom, right and left alike), each sector s has its outward
normal n_s in {(0, 1), (0, -1), (1, 0), (-1, 0)}, and its disks' intervals
[n_s.c_i - r_i, n_s.c_i + r_i] are stabbed by the greedy rule from the inside out (or, with
``inward``, from the outside in: the normal reversed). The k-th lines of the four sectors
form the k-th nested rectangle about o. On a field with a hole around the depot (Mennell's
bubbles sets) the best tours are such rings (Lei & Hao's published bubbles9 tour runs on
three nested rectangles, x = 50 / 150, y = 45 / 155 and so on, which the inside-out
stabbing gives exactly), where parallel sweeps must cross the hole. The side the stabbing
starts from decides where the slack of a sector lies (which is why both are tried).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np
from numpy.typing import NDArray

from disk_cover.path.targets import Targets

__all__ = [
    "RING_MARGIN",
    "SWEEP_STARTS",
    "pick_sweep",
    "ring_visits",
    "strip_visits",
    "sweep_starts",
]


def _stab(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
    """The fewest points meeting every interval [lo_i, hi_i] (greedy by right end, exact).
    One numpy pass per line (a line count of about the square root of the disks)."""
    lines: list[float] = []
    todo = np.ones(lo.size, dtype=bool)
    while todo.any():
        y = float(hi[todo].min())
        lines.append(y)
        todo &= lo > y
    return np.asarray(lines, dtype=np.float64)


def _shift(
    y: NDArray[np.float64], r: NDArray[np.float64], lines: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Signed moves along the normal from each level y_i to its nearest line, within r_i."""
    k = np.clip(np.searchsorted(lines, y), 1, max(lines.size - 1, 1))
    below = lines[np.clip(k - 1, 0, lines.size - 1)]
    above = lines[np.clip(k, 0, lines.size - 1)]
    line = np.where(np.abs(y - below) <= np.abs(above - y), below, above)
    return np.clip(line - y, -r, r)


def _on_lines(
    c: NDArray[np.float64], r: NDArray[np.float64], n: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Each centre moved along ``n`` onto the nearest of the fewest lines normal to ``n``
    that stab all the disks (stabbed from the side ``n`` points away from)."""
    y = c @ n
    lines = _stab(y - r, y + r)
    return c + _shift(y, r, lines)[:, None] * n[None, :]


def strip_visits(
    t: Targets, keep: NDArray[np.int64], theta: float
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """(disks, points): every disk of ``keep`` with its point on the nearest of the fewest
    lines of direction ``theta`` (radians) that stab all of them (unordered)."""
    n = np.array([-np.sin(theta), np.cos(theta)])
    return keep.astype(np.int64), _on_lines(t.centres[keep], t.radii[keep], n)


SECTOR_NORMALS = np.array([[0.0, 1.0], [0.0, -1.0], [1.0, 0.0], [-1.0, 0.0]])
"""Outward normals of the ring sectors: top, bottom, right, left."""


def ring_visits(
    t: Targets, keep: NDArray[np.int64], inward: bool = False
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """(disks, points): every disk of ``keep`` with its point on the nearest line of its
    sector's stabbing (nested rectangles about the depot, see the module docstring),
    stabbed from the inside out, or from the outside in with ``inward`` (unordered)."""
    c, r = t.centres[keep], t.radii[keep]
    u = c - t.origin
    s = np.maximum(np.abs(u).max(axis=0, initial=0.0), 1e-12)
    ax, ay = np.abs(u[:, 0]) / s[0], np.abs(u[:, 1]) / s[1]
    sector = np.where(ay >= ax, np.where(u[:, 1] >= 0, 0, 1), np.where(u[:, 0] >= 0, 2, 3))
    pts = c.copy()
    for k, n in enumerate(SECTOR_NORMALS * (-1.0 if inward else 1.0)):
        m = sector == k
        if m.any():
            pts[m] = _on_lines(c[m], r[m], n)
    return keep.astype(np.int64), pts


SWEEP_STARTS: tuple[tuple[str, float, int], ...] = (
    ("ring", 0.0, 4),
    ("ring", 1.0, 5),
    ("strip", 0.0, 0),
    ("strip", 0.5 * np.pi, 1),
    ("strip", np.pi, 2),
    ("strip", 1.5 * np.pi, 3),
)
"""The sweep starts in the order they are tried, (kind, parameter, key): rings stabbed
from the inside out and from the outside in, then parallel strips of directions 0, 90, 180
and 270 degrees (the stabbing runs from the side the normal points away from, so opposite
directions place the lines differently). The key seeds the start's LKH run (the strips
keep the keys 0-3 they had before the rings were added, so their routes are unchanged)."""


def sweep_starts(
    t: Targets, keep: NDArray[np.int64]
) -> Iterator[tuple[int, NDArray[np.int64], NDArray[np.float64]]]:
    """The (key, disks, points) of each start of ``SWEEP_STARTS``, built lazily (a caller
    out of time stops drawing)."""
    for kind, value, key in SWEEP_STARTS:
        if kind == "ring":
            yield (key, *ring_visits(t, keep, inward=bool(value)))
        else:
            yield (key, *strip_visits(t, keep, value))


RING_MARGIN = 0.01
"""A ring replaces the shortest of the first start and the strips only when its climb is
this much shorter: a ring 0.8 % shorter than the first start led concentricCircles5's kicks
to 641.0 instead of 636.2; on bubbles7 (a ring 0.4 % shorter) the 60 s run ended at 1615.2
that way and at 1606.9 with the margin (notes/2026-12-15-cetsp-bubbles.md)."""


def pick_sweep(first: float, climbed: Sequence[float], margin: float = RING_MARGIN) -> int:
    """The index in ``climbed`` (the climbed lengths of the first ``len(climbed)`` starts
    of ``SWEEP_STARTS``, in order) of the route the search goes on from, or -1 for the first
    start (of length ``first``): the shortest of the first start and the strips, unless the
    shortest ring is shorter than that by more than ``margin``. Ties keep the earlier."""
    best, won = first, -1
    ring, ring_won = float("inf"), -1
    for i, length in enumerate(climbed):
        if SWEEP_STARTS[i][0] == "ring":
            if length < ring * (1 - 1e-9):
                ring, ring_won = length, i
        elif length < best * (1 - 1e-9):
            best, won = length, i
    return ring_won if ring < best * (1 - margin) else won
