"""Proven lower bounds on the length of a covering trajectory, and proven optimal ones.

The problem: from the origin w_0, a polyline through points q_1..q_m (open, or closed back
to w_0) that meets at least one disk of every target group (see
:mod:`disk_cover.path.targets`); minimise its length. Hover service (every group within
its radius of some stop) and fly-by service (of some point of a leg) have the same optimum,
since a stop can be added on a leg at no cost, so the bounds hold for both.

``length_lower_bound``  the largest of three certified bounds:
    ``disjoint-disks``    an exact path / tour over far-apart groups with gap weights
                          (:mod:`disk_cover.path.disjoint`), milliseconds;
    ``one-tree``          the Held-Karp 1-tree bound over a larger subset with the same gap
                          weights (:mod:`disk_cover.path.disjoint`), about a second, only
                          where the gaps are large (small disks far apart);
    ``branch-and-bound``  the least leaf bound of a branch-and-bound over visiting orders
                          with fixed-order SOCPs (:mod:`disk_cover.path.bnb`), within the
                          time or node limit.
``check_length_bound``  the independent checker (:mod:`disk_cover.path.length_check`).
``exact_trajectory``    the branch-and-bound's best trajectory with its bound; OPTIMAL
                        when the bound meets the length within 1e-6 (relative).
``hover_stops``         hover stops on a fly-by polyline at no extra length
                        (:mod:`disk_cover.path.hover`).

Both searches run on the essential groups only (groups that another group's service or
the origin already serves are left out; their service follows, and the checker re-derives
every bound without relying on it).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.errors import InternalError, ParameterError
from disk_cover.path.bnb import SearchOutcome, branch_and_bound
from disk_cover.path.disjoint import disjoint_disk_bound, one_tree_bound
from disk_cover.path.hover import hover_stops as stabbing_stops
from disk_cover.path.length_check import check_length_bound
from disk_cover.path.targets import Targets, as_targets, essential_groups
from disk_cover.result import check_result, relative_gap
from disk_cover.status import Status
from disk_cover.tolerance import LENGTH_RTOL

__all__ = ["LengthBound", "ExactTrajectory", "length_lower_bound", "exact_trajectory", "hover_stops",
           "check_length_bound", "OPTIMAL_RTOL"]

#: The relative gap under which a trajectory is reported OPTIMAL.
OPTIMAL_RTOL = LENGTH_RTOL


@dataclass(frozen=True)
class LengthBound:
    """A proven lower bound on the covering trajectory's length.

    value: metres. method: ``"disjoint-disks"``, ``"branch-and-bound"`` or ``"trivial"``.
    certificate: what :func:`check_length_bound` re-derives the value from.
    runtime: seconds. stats: counts (groups, essential, subset size, nodes, SOCPs, ...).
    """

    value: float
    method: str
    certificate: Mapping[str, Any]
    runtime: float
    stats: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ExactTrajectory:
    """The branch-and-bound's trajectory, in the result protocol.

    points: (m, 2) the visit points in order (origin not included; fly-by vertices, each a
        point of one target disk), or None when nothing shorter than ``upper`` was found.
    stops: the hover stops on the same polyline (:func:`hover_stops`), None with ``points``.
    length: metres (None with ``points``). bound: the proven lower bound (LengthBound).
    status: OPTIMAL when the bound meets the length within 1e-6 relative and the search
        completed; FEASIBLE when it completed without beating ``upper``; TIME_LIMIT when the
        time or node limit cut it short.
    """

    points: NDArray[np.float64] | None
    stops: NDArray[np.float64] | None
    length: float | None
    lower: LengthBound
    status: Status
    runtime: float
    stats: Mapping[str, Any] = field(default_factory=dict)

    @property
    def objective(self) -> float | None:
        return self.length

    @property
    def bound(self) -> float:
        return self.lower.value

    @property
    def gap(self) -> float | None:
        return relative_gap(self.length, self.bound)


def _check_limits(time_limit: float | None, node_limit: int | None, upper: float | None) -> None:
    if time_limit is not None and not (time_limit >= 0 and math.isfinite(time_limit)):
        raise ParameterError("time_limit", time_limit, "must be a finite number >= 0 or None")
    if node_limit is not None and (not isinstance(node_limit, int) or node_limit < 0):
        raise ParameterError("node_limit", node_limit, "must be an integer >= 0 or None")
    if upper is not None and not (upper >= 0 and math.isfinite(upper)):
        raise ParameterError("upper", upper, "must be a finite number >= 0 or None")


def _tree_bound(t: Targets, out: SearchOutcome, runtime: float, stats: dict[str, Any]) -> LengthBound:
    cert = {
        "internal": [(list(s), int(t.labels[g])) for s, g in out.internal],
        "leaves": [(list(leaf.sequence), leaf.duals) for leaf in out.leaves],
    }
    return LengthBound(max(0.0, out.bound), "branch-and-bound", cert, runtime, stats)


def _disjoint(t: Targets, ess: NDArray[np.int64], closed: bool, seed: int, stats: dict[str, Any]) -> LengthBound:
    start = time.perf_counter()
    value, subset = disjoint_disk_bound(t, ess, closed=closed, seed=seed)
    cert = {"subset": [int(t.labels[g]) for g in subset]}
    return LengthBound(value, "disjoint-disks", cert, time.perf_counter() - start,
                       {**stats, "subset": int(subset.size)})


#: The 1-tree bound is tried only when the plain 1-tree of a subset reaches this share of
#: the known trajectory's length (elsewhere the gaps are mostly 0, as with the paper's radii).
ONE_TREE_SHARE = 0.3


#: Under a time limit the 1-tree bound stops its steps after this share of it.
ONE_TREE_TIME_SHARE = 0.25


def _one_tree(t: Targets, ess: NDArray[np.int64], closed: bool, upper: float | None,
              stats: dict[str, Any], time_limit: float | None = None) -> LengthBound:
    start = time.perf_counter()
    if upper is None or upper <= 0:
        return LengthBound(0.0, "trivial", {}, 0.0, stats)
    stop_at = math.inf if time_limit is None else start + ONE_TREE_TIME_SHARE * time_limit
    value, subset, pi = one_tree_bound(t, ess, closed=closed, upper=upper, share=ONE_TREE_SHARE,
                                       stop_at=stop_at)
    if subset.size == 0:
        return LengthBound(0.0, "trivial", {}, time.perf_counter() - start, stats)
    cert = {"subset": [int(t.labels[g]) for g in subset], "penalties": pi.tolist()}
    return LengthBound(max(0.0, value), "one-tree", cert, time.perf_counter() - start,
                       {**stats, "subset": int(subset.size)})


def _verified(t: Targets, bound: LengthBound, groups: ArrayLike | None, closed: bool) -> LengthBound:
    check_length_bound(t.origin, t.centres, t.radii, bound, groups=groups, closed=closed)
    return bound


def length_lower_bound(
    origin: ArrayLike, centres: ArrayLike, radii: ArrayLike, *, groups: ArrayLike | None = None,
    closed: bool = False, time_limit: float | None = None, node_limit: int | None = None,
    upper: float | None = None, seed: int = 0,
) -> LengthBound:
    """A proven lower bound on every covering trajectory's length, checked before return.

    The disjoint-disk bound always; the 1-tree bound when ``upper`` is given (its
    subgradient's target); the branch-and-bound too unless both limits are 0, to
    completion when no limit is given (which can take long beyond ~20 essential groups:
    give ``time_limit`` or, for a deterministic cut, ``node_limit``). The largest is
    returned, with its certificate; ``stats`` has both values. ``upper``: the length of
    a known covering trajectory, to prune with (the bound then stops near it).
    """
    _check_limits(time_limit, node_limit, upper)
    start = time.perf_counter()
    t = as_targets(origin, centres, radii, groups)
    ess = essential_groups(t)
    stats: dict[str, Any] = {"groups": t.n_groups, "essential": int(ess.size)}
    disjoint = _verified(t, _disjoint(t, ess, closed, seed, stats), groups, closed)
    best = disjoint
    stats["disjoint_value"] = disjoint.value
    ot = _verified(t, _one_tree(t, ess, closed, upper, stats, time_limit), groups, closed)
    stats["one_tree_value"] = ot.value
    if ot.value > best.value:
        best = ot
    if not (time_limit == 0 or node_limit == 0):
        out = branch_and_bound(t, ess, closed=closed, time_limit=time_limit, node_limit=node_limit,
                               upper=upper)
        stats.update(bnb_value=max(0.0, out.bound), bnb_complete=out.complete, **{
            k: out.stats[k] for k in ("nodes", "socps", "leaves", "open")})
        tree = _verified(t, _tree_bound(t, out, time.perf_counter() - start, stats), groups, closed)
        if tree.value > best.value:
            best = tree
    return LengthBound(best.value, best.method, best.certificate, time.perf_counter() - start,
                       {**stats, "method": best.method})


def _serves_all(t: Targets, points: NDArray[np.float64], closed: bool) -> bool:
    """Independent of the search: every group has a disk within reach of some leg."""
    o = t.origin.reshape(1, 2)
    path = np.vstack([o, points, o] if closed else [o, points])
    seg_a, seg_b = path[:-1], path[1:]
    if seg_a.shape[0] == 0:
        seg_a, seg_b = path, path
    ab = seg_b - seg_a
    ap = t.centres[:, None, :] - seg_a[None, :, :]
    den = np.where((ab**2).sum(axis=1) > 0, (ab**2).sum(axis=1), 1.0)
    s = np.clip((ap * ab[None]).sum(axis=2) / den[None], 0.0, 1.0)
    dist = np.sqrt(((ap - s[:, :, None] * ab[None]) ** 2).sum(axis=2)).min(axis=1)
    scale = max(1.0, float(np.abs(path).max()), float(np.abs(t.centres).max()))
    hit = dist <= t.radii + 1e-7 * scale
    served = np.zeros(t.n_groups, dtype=bool)
    served[t.group[hit]] = True
    return bool(served.all())


def hover_stops(
    origin: ArrayLike, points: ArrayLike, centres: ArrayLike, radii: ArrayLike, *,
    groups: ArrayLike | None = None, closed: bool = False,
) -> NDArray[np.float64]:
    """Hover stops on the fly-by polyline origin -> ``points`` (-> origin when closed).

    The stops of :func:`disk_cover.path.hover.hover_stops` (interval stabbing along the
    polyline: each group gets a stop where the polyline meets one of its disks, merged),
    in order along it, so flying through them is never longer than the polyline.
    """
    t = as_targets(origin, centres, radii, groups)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    o = t.origin.reshape(1, 2)
    return stabbing_stops(t, np.vstack([o, pts, o] if closed else [o, pts]))


def exact_trajectory(
    origin: ArrayLike, centres: ArrayLike, radii: ArrayLike, *, groups: ArrayLike | None = None,
    closed: bool = False, time_limit: float | None = None, node_limit: int | None = None,
    upper: float | None = None,
) -> ExactTrajectory:
    """The shortest covering trajectory by branch-and-bound, with its proven bound (the
    larger of the tree's and, with ``upper``, the 1-tree bound's; the latter's time is
    taken from ``time_limit``).

    ``upper``: the length of a known covering trajectory (a heuristic's), used to prune;
    when the search proves that nothing is shorter than it, ``points`` is None and the
    caller's trajectory is the one the bound certifies. The trajectory is checked to serve
    every group, and the bound by :func:`check_length_bound`, before return.
    """
    _check_limits(time_limit, node_limit, upper)
    start = time.perf_counter()
    t = as_targets(origin, centres, radii, groups)
    ess = essential_groups(t)
    ot = _verified(t, _one_tree(t, ess, closed, upper, {}, time_limit), groups, closed)
    if time_limit is not None:
        time_limit = max(0.0, time_limit - ot.runtime)
    out = branch_and_bound(t, ess, closed=closed, time_limit=time_limit, node_limit=node_limit, upper=upper)
    stats: dict[str, Any] = {"groups": t.n_groups, "essential": int(ess.size), **out.stats,
                             "one_tree_value": ot.value, "one_tree_runtime": ot.runtime}
    lower = _verified(t, _tree_bound(t, out, time.perf_counter() - start, stats), groups, closed)
    if ot.value > lower.value:
        lower = LengthBound(ot.value, ot.method, ot.certificate, lower.runtime, {**stats, **ot.stats})
    if out.points is not None and not _serves_all(t, out.points, closed):
        raise InternalError("exact_trajectory: the trajectory misses a target group")
    if not out.complete:
        status = Status.TIME_LIMIT
    elif out.length is not None and lower.value >= out.length * (1 - OPTIMAL_RTOL):
        status = Status.OPTIMAL
    else:
        status = Status.FEASIBLE
    check_result("exact_trajectory", status, out.length, lower.value)
    stops = None
    if out.points is not None:
        stops = hover_stops(t.origin, out.points, t.centres, t.radii, groups=t.group, closed=closed)
    return ExactTrajectory(out.points, stops, out.length, lower, status, time.perf_counter() - start, stats)
