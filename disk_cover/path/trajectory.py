"""The shortest trajectory that serves every user: hover and fly-by service.

Users n = 1..N at w_n with radius r_n; the origin o; the trajectory is the polyline
o -> q_1 -> ... -> q_m (-> o when ``closed``), of length
    L(q) = sum_k ||q_{k+1} - q_k||   (q_0 = o, and q_{m+1} = o when closed).

hover (the paper's model)  users are served only while the UAV hovers at its stop points:
    every user n needs a stop with ||q_k - w_n|| <= r_n (d2d: it or its D2D partner).
    The points are free in the plane, not taken from a given cover.
flyby (the close-enough TSP, CETSP)  a user is served when the trajectory passes within its
    radius of it anywhere along a leg:  min_k dist(w_n, [q_k, q_{k+1}]) <= r_n  (d2d: it or
    its partner).

Both have the same optimal length. A hover trajectory is a fly-by trajectory (its stops lie
on it), so L*_flyby <= L*_hover. Conversely, a fly-by polyline meeting every disk becomes a
hover trajectory of no greater length: put a stop where it meets each disk (a vertex on a
straight leg adds no length), then fly straight between consecutive stops (the triangle
inequality). So one solver serves both: the shortest polyline from the origin (open or
closed) that meets at least one disk of every *group* (strict: the user's disk; d2d: a pair
is one group of its two users' disks, an unpaired user its own group), found by
:mod:`disk_cover.path.cetsp`; the service model (:mod:`disk_cover.service`) then places the
trajectory's points on it: for hover, the stops at the meeting points, merged
(:mod:`disk_cover.path.hover`); for flyby, the polyline's turning points. Every returned
trajectory is checked by :func:`disk_cover.verify_trajectory.check_trajectory`, which
shares no code with the solver.

``time_limit=None`` puts no time cap: a deterministic budget of kicks (restarts) applies, so
the same instance and seed give the same trajectory. A time limit can cut that budget short
(status TIME_LIMIT); with ``fill_time`` (opt-in) the search also spends the time the budget
leaves, up to ``FILL_SHARE`` of the limit (then the result depends on the machine's speed).
The bound: the branch-and-bound over visiting orders of
:mod:`disk_cover.path.length_bounds` (Coutinho et al., INFORMS J. Computing 2016), run for
``bound_nodes`` nodes with the search's length as incumbent; its bound is re-derived from its
certificate by ``check_length_bound``. When it finds a shorter trajectory, that one is
returned (checked like any other). OPTIMAL only when the proven bound meets the length.

Above ``coreset_above`` users (default :data:`disk_cover.path.coreset.CORESET_ABOVE`) the
search runs over a coreset of representative users grown by the users its route misses
(:mod:`disk_cover.path.coreset`); the bound is proven on the coreset's targets (fewer
targets cannot need a longer trajectory) and the trajectory is still checked on every user.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InternalError
from disk_cover.geometry import polyline
from disk_cover.instance.model import Instance
from disk_cover.params import check_flag, check_int, check_time_limit
from disk_cover.path.cetsp.search import search_route
from disk_cover.path.coreset import CORESET_ABOVE, grow_route
from disk_cover.path.length_bounds import ExactTrajectory, exact_trajectory
from disk_cover.path.targets import Targets, targets_of
from disk_cover.result import BOUND_RTOL, check_result, frozen_mapping, relative_gap
from disk_cover.service import service_model
from disk_cover.status import Status
from disk_cover.tolerance import length_slack
from disk_cover.verify_trajectory import check_trajectory

__all__ = ["TrajectoryResult", "shortest_trajectory"]


@dataclass(frozen=True)
class TrajectoryResult:
    """A trajectory from the origin, in the toolkit's result protocol.

    points: (m, 2) stop points (hover) or turning points (flyby) in visiting order, the
        origin not included.
    length: metres, o -> points (-> o when closed).
    bound: a proven lower bound on the optimal length, or None.
    status: OPTIMAL only when ``bound`` meets ``length``; TIME_LIMIT when the time limit cut
        the search short; FEASIBLE otherwise.
    gap: relative_gap(length, bound).
    runtime: seconds.
    stats: counts (rounds, SOCP solves, LKH calls, kicks, essential disks, ...).
    service, closed, d2d: what was solved.
    bound_method: how the bound was proven ("" without one).
    """

    points: NDArray[np.float64]
    length: float
    bound: float | None
    status: Status
    gap: float | None
    runtime: float
    stats: Mapping[str, Any] = field(default_factory=dict)
    service: str = "hover"
    closed: bool = False
    d2d: bool = False
    bound_method: str = ""

    @property
    def objective(self) -> float:
        return self.length


BOUND_NODES = 500
"""Default node budget of the branch-and-bound that proves the bound (deterministic: the
same instance gives the same bound; best-first expansions of about 1.3-5 SOCPs each, so
about 1-20 s per instance of ``data/``; was 200 when an expansion cost 5-9 SOCPs)."""
LATE_NODES = 20
"""The node budget when the time limit is used up by the search: a bound is still proven."""
LATE_SHARE = 0.05
LATE_SECONDS = 1.0
"""Under a time limit the branch-and-bound gets the time left; when that is at most
``LATE_SECONDS`` (the search used the limit up), ``LATE_SHARE`` of the limit plus
``LATE_SECONDS`` (then for at most ``LATE_NODES`` nodes), so the call ends within about
that much past the limit."""
BOUND_SHARE = 0.15
"""At coreset scale (``coreset_above``) the growth of the coreset must end by this share of
the time limit before it, leaving the branch-and-bound its time (at 10^6 users its 200 nodes
on a coreset of about 3 500 users take about 16-22 s; without the reserve a growth that
overran the limit left the bound only its late nodes, 88 s against a 60 s limit)."""
FILL_SHARE = 0.95
"""With ``fill_time``: the share of the time limit the search may fill (the rest is left
to the bound and the checks)."""
FILL_BOUND_SHARE = 0.85
"""With ``fill_time``: the share of the time left after the search that the branch-and-bound
may use (it has no node cap then); the rest is for re-checking its certificate, whose
leaves grow with its time (on concentricCircles2, 15 s of search left 3 469 leaves)."""


def _branch_and_bound(
    targets: Targets, length: float, *, closed: bool, deadline: float, nodes: int, late: float,
    fill: bool = False,
) -> ExactTrajectory | None:
    """The proven bound (and, when it finds one, a shorter trajectory) of the branch-and-bound
    over visiting orders, :func:`disk_cover.path.length_bounds.exact_trajectory`, started with
    the search's ``length`` as incumbent. Its bound is re-derived from its certificate by
    ``check_length_bound`` before it returns. None when ``nodes`` is 0. When the search used
    up the time limit, the bound still comes, from at most ``LATE_NODES`` nodes in at most
    ``late`` seconds (at least the root's bound). With ``fill`` (``fill_time`` under a time
    limit) the time left is the only cap while it is more than ``LATE_SECONDS``: the bound
    improves with the time given."""
    if nodes == 0:
        return None
    left = deadline - time.monotonic()
    limit = None if math.isinf(left) else left if left > LATE_SECONDS else late
    cap: int | None = nodes if left > 0 else min(nodes, LATE_NODES)
    if fill and limit is not None and left > LATE_SECONDS:
        cap, limit = None, FILL_BOUND_SHARE * left  # the rest: the certificate's check
    return exact_trajectory(
        targets.origin, targets.centres, targets.radii, groups=targets.group, closed=closed,
        time_limit=limit, node_limit=cap, upper=length,
    )  # fmt: skip


def _checked(
    instance: Instance, points: NDArray[np.float64], service: str, d2d: bool, closed: bool
) -> float:
    """The trajectory's length, after the independent check that it serves every user."""
    check = check_trajectory(instance, points, service=service, d2d=d2d, closed=closed)
    if not check.ok:
        raise InternalError(
            f"shortest_trajectory: {check.unserved.size} users unserved by the {service} "
            f"trajectory (first {check.unserved[:5].tolist()})"
        )
    return float(check.length)


def _bound_within(bound: float, length: float) -> float:
    """A proven bound above a verified length is a bug, beyond rounding (LENGTH_RTOL
    relative); within rounding it is the length."""
    if bound > length + length_slack(length):
        raise InternalError(f"shortest_trajectory: bound {bound} above the length {length}")
    return min(bound, length)


def _check_args(
    service: str,
    time_limit: float | None,
    seed: int,
    kicks: int | None,
    bound_nodes: int,
    fill_time: bool,
) -> None:
    service_model(service)
    check_time_limit("time_limit", time_limit)
    check_int("seed", seed, 0)
    if kicks is not None:
        check_int("kicks", kicks, 0)
    check_int("bound_nodes", bound_nodes, 0)
    check_flag("fill_time", fill_time)


def shortest_trajectory(
    instance: Instance,
    *,
    service: str = "hover",
    d2d: bool = False,
    closed: bool = False,
    time_limit: float | None = None,
    seed: int = 0,
    kicks: int | None = None,
    bound_nodes: int = BOUND_NODES,
    fill_time: bool = False,
    coreset_above: int | None = CORESET_ABOVE,
) -> TrajectoryResult:
    """The shortest trajectory found from the origin that serves every user.

    Parameters
    ----------
    instance: the users, radii, pairs and origin.
    service: the name of a service model (:mod:`disk_cover.service`): "hover" (stops, the
        default) or "flyby" (the CETSP), or one joined with ``register_service``.
    d2d: a user is also served through its D2D partner.
    closed: return to the origin.
    time_limit: seconds, or None for the deterministic budget only.
    seed: seeds LKH and the kicks.
    kicks: the budget of restarts (default: :func:`disk_cover.path.cetsp.search._budget`).
    bound_nodes: node budget of the branch-and-bound that proves the bound (0: no bound).
    fill_time: with a ``time_limit``, the search stops at ``FILL_SHARE`` of it (the rest is
        left to the bound, which then runs until the time limit with no node cap, so the
        bound improves with the time given) and spends what its work budget leaves of that on further starts
        (opt-in: the result then depends on the machine's speed; status TIME_LIMIT when the
        time ends the search). Not used by the coreset search (above ``coreset_above``).
    coreset_above: above this many users, search over a coreset grown by its violators
        (:mod:`disk_cover.path.coreset`; None: never).

    Examples
    --------
    >>> from disk_cover import Instance
    >>> inst = Instance(users=[[10.0, 0.0], [20.0, 0.0]], radius=1.0)
    >>> r = shortest_trajectory(inst, service="flyby", closed=True)
    >>> round(r.length, 6), r.status.name
    (38.0, 'FEASIBLE')
    """
    _check_args(service, time_limit, seed, kicks, bound_nodes, fill_time)
    if coreset_above is not None:
        check_int("coreset_above", coreset_above, 0)
    t0 = time.monotonic()
    deadline = t0 + time_limit if time_limit is not None else math.inf
    targets = targets_of(instance, d2d)
    if coreset_above is not None and instance.n > coreset_above:
        # at scale (disk_cover.path.coreset); a bound of the coreset's targets bounds all
        grow_by = deadline if time_limit is None else deadline - BOUND_SHARE * time_limit
        grown = grow_route(instance, targets, service=service, d2d=d2d, closed=closed,
                           seed=int(seed), kicks=kicks, deadline=grow_by)  # fmt: skip
        route, targets = grown.route, grown.targets
    else:
        fill = t0 + FILL_SHARE * time_limit if fill_time and time_limit is not None else None
        route = search_route(
            targets,
            closed=closed,
            seed=int(seed),
            kicks=kicks,
            deadline=deadline if fill is None else fill,
            fill_until=fill,
        )
    model = service_model(service)
    points = model.place(targets, polyline(targets.origin, route.points, closed), closed)
    length = _checked(instance, points, service, d2d, closed)
    late = 0.0 if time_limit is None else LATE_SHARE * time_limit + LATE_SECONDS
    exact = _branch_and_bound(targets, length, closed=closed, deadline=deadline,
                              nodes=bound_nodes, late=late,
                              fill=fill_time and time_limit is not None)  # fmt: skip
    bound, method = None, ""
    if exact is not None:
        if exact.points is not None and exact.length is not None and exact.length < length:
            found = model.place(targets, polyline(targets.origin, exact.points, closed), closed)
            # over a coreset, a shorter trajectory for its targets may miss other users
            if check_trajectory(instance, found, service=service, d2d=d2d, closed=closed).ok:
                points, length = found, _checked(instance, found, service, d2d, closed)
        bound, method = _bound_within(exact.lower.value, length), exact.lower.method
    if bound is not None and bound >= length * (1 - BOUND_RTOL):
        status = Status.OPTIMAL
    elif route.stats.get("stopped_by_time") or (exact and exact.stats.get("stopped_by_time")):
        status = Status.TIME_LIMIT
    else:
        status = Status.FEASIBLE
    check_result("shortest_trajectory", status, length, bound)
    stats = dict(route.stats, points=int(points.shape[0]), route_points=int(route.seq.size))
    points.setflags(write=False)
    return TrajectoryResult(
        points,
        length,
        bound,
        status,
        relative_gap(length, bound),
        time.monotonic() - t0,
        frozen_mapping(stats),
        service,
        bool(closed),
        bool(d2d),
        method,
    )
