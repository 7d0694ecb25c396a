"""The paper's K-means trajectory planning (section 3.2, Figs. 2 and 3).

Step 1  K initial cluster centres, pairwise at least d_gamma = sqrt(S / K) apart (eq. 9).
Step 2  K-means (scikit-learn's ``KMeans`` from those centres, ``n_init=1``) gives the
        initial SPs; the initial trajectory is the minimum path selection (nearest next SP)
        from the origin through them, of length L_i.
Step 3  ``verify`` the initial SPs. In d2d mode an uncovered user whose D2D partner is
        covered needs nothing (strategy 1).
Step 4  For every user still unserved, a new SP (:func:`new_stop_for`) on or near the
        trajectory segment AB assigned to it (:func:`add_stop_points`; both in
        :mod:`heuristics.added_stops`):
          strategy 2: dist(user, AB) <= R: the foot E of the perpendicular from the user on
                      AB; the trajectory is unchanged;
          strategy 3: otherwise C (on the line from the user to B) and D (on the
                      perpendicular from the user to AB), both at distance R from the
                      user; keep the one with the shorter AC + CB or AD + DB; when B is the
                      last SP, F instead.
Step 5  The final trajectory: the minimum path selection again, from the origin through all
        SPs (length L_f).

With ``k=None`` K is swept upward from 3, as the paper does, until the initial SPs alone
serve everyone; every K's plan is kept (:func:`kmeans_sweep`) and the best returned.

Choices where the paper leaves room (each is a parameter; the README lists them too):

* d_gamma rule (``init_tries``, ``init_relax``): centres are users, drawn by a seeded
  random scan that accepts a user when it is at least d_gamma from every centre accepted
  so far. When a scan ends with fewer than K centres another random scan is tried, up to
  ``init_tries`` scans; then d_gamma is relaxed to ``init_relax * d_gamma`` and the scans
  start again. The d_gamma finally met is in ``plan.params["d_gamma_used"]``.
* Which trajectory the segments AB come from (``segments``): ``"initial"`` (default; the
  paper's step 4 relates the uncovered users to the initial SPs) uses the segments of the
  initial trajectory throughout; ``"current"`` uses the trajectory as updated by every SP
  added so far (E splits AB in AE, EB; C or D splits it in AC, CB; F appends BF).
* Whether the origin's leg counts as a segment (``origin_leg``, default True: the UAV flies
  it, so an SP on it leaves the trajectory unchanged just as one between two SPs does;
  A is then the origin).
* Which segment AB serves a user: the nearest segment of that trajectory (Euclidean distance
  from the user to the closed segment; ties to the earlier segment).
* In what order unserved users are handled (``user_order``): ``"distance"`` (default;
  Fig. 2 treats DU_3, nearer AB, first) handles next the unserved user nearest the
  trajectory; ``"index"`` by user index. Coverage is re-checked after every added SP, so a
  user that a new SP covers (or, in d2d mode, whose partner it covers) adds nothing.
* E is the point of segment AB nearest the user: the foot of the perpendicular, or an end
  of AB when the foot falls outside the segment (the decision "within R of AB" uses the
  distance to the segment). D is on the perpendicular from the user to the line AB, as
  drawn in Fig. 2, even when its foot falls outside the segment (then C often wins); if
  the user lies on the line AB itself, D is taken towards the nearest point of AB. Ties
  between C and D go to D.
* F: when B is the last SP of the trajectory, the point at distance R from the user on the
  line from the user to B (the nearest point to B that covers the user), visited after B.
  It is where C would be, but the UAV flies on from B to it instead of detouring through
  it between A and B, so no comparison is needed.
* Per-user radii: the radius of the user being handled.
* The final path (``final_path``): ``"nearest"`` (default, step 5) rebuilds the minimum
  path selection through all SPs; ``"insert"`` keeps the initial trajectory and inserts
  every added SP into its segment where it lengthens the trajectory least (so E's leave
  L_f = L_i), F's after the last SP.
* The sweep (``k=None``): K = 3, 4, ... up to ``k_max`` (and at most the number of
  distinct users); it stops at the first K whose initial SPs alone serve everyone in the
  plan's mode, or at ``k_max`` if none does. The best plan is the one that serves
  everyone with the fewest SPs, then the shortest L_f, then the smaller K.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from sklearn.cluster import KMeans

from disk_cover.errors import ParameterError
from disk_cover.geometry import nearest_order
from disk_cover.instance.model import Instance
from disk_cover.params import check_int, check_time_limit
from disk_cover.plan import Plan, make_plan
from heuristics.added_stops import Segments, UserOrder, add_stop_points, new_stop_for

__all__ = [
    "KMeansOptions",
    "kmeans_plan",
    "kmeans_sweep",
    "initial_centres",
    "initial_stops",
    "add_stop_points",
    "new_stop_for",
    "d_gamma",
]

FinalPath = Literal["nearest", "insert"]

K_MIN = 3
"""The paper's sweep starts at K = 3."""


def d_gamma(area: float, k: int) -> float:
    """Eq. (9): d_gamma = sqrt(S / K), the least distance between initial centres."""
    return float(np.sqrt(area / k))


# ------------------------------------------------------------------ steps 1-2
def initial_centres(
    users: NDArray[np.float64],
    k: int,
    min_distance: float,
    *,
    seed: int | np.random.Generator = 0,
    tries: int = 20,
    relax: float = 0.9,
) -> tuple[NDArray[np.float64], float]:
    """Step 1: K users pairwise at least ``min_distance`` (d_gamma) apart.

    A random scan of the users (seeded) accepts each user that is at least the distance
    from every centre accepted so far. When a scan ends with fewer than K centres, another
    random scan is tried, ``tries`` scans in all; then the distance is relaxed to
    ``relax`` times itself and the scans start again. Returns the (k, 2) centres and the
    distance finally met. Needs K <= the number of distinct users (then a small enough
    distance always succeeds). O(tries k n) per level, vectorised over users.
    """
    rng = np.random.default_rng(seed)
    n = users.shape[0]
    dist = float(min_distance)
    while True:
        for _ in range(tries):
            perm = rng.permutation(n)
            pts = users[perm]
            mind = np.full(n, np.inf)
            taken = np.zeros(n, dtype=bool)  # users at a chosen centre's very coordinates
            chosen: list[int] = []
            for _j in range(k):
                # at distance 0 (the last level) any user off the chosen centres will do,
                # even one whose distance to them underflows to 0
                ok = np.flatnonzero(mind >= dist if dist > 0 else ~taken)
                if ok.size == 0:
                    break
                i = int(ok[0])
                chosen.append(i)
                mind = np.minimum(mind, np.linalg.norm(pts - pts[i], axis=1))
                taken |= (pts == pts[i]).all(axis=1)
            if len(chosen) == k:
                return pts[chosen].copy(), dist
        if dist == 0:  # cannot happen when k <= the distinct users; a guard against loops
            raise ParameterError("k", k, "more initial centres than distinct users")
        # below 1e-9 m go straight to 0, so that distinct users however close are accepted
        dist = dist * relax if dist * relax >= 1e-9 else 0.0


def _distinct_users(instance: Instance) -> int:
    return int(np.unique(instance.users, axis=0).shape[0])


def initial_stops(
    instance: Instance,
    k: int,
    *,
    seed: int = 0,
    init_tries: int = 20,
    init_relax: float = 0.9,
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Steps 1 and 2: the initial centres and the K-means cluster centres from them.

    Returns (initial SPs (k, 2), initial centres (k, 2), the d_gamma met). K-means is
    scikit-learn's ``KMeans(init=centres, n_init=1)`` (Lloyd's iterations to convergence
    on the SSE of eq. (7)).
    """
    centres, met = initial_centres(
        instance.users,
        k,
        d_gamma(instance.area, k) if instance.area > 0 else 0.0,
        seed=np.random.default_rng([seed, k]),
        tries=init_tries,
        relax=init_relax,
    )
    km = KMeans(n_clusters=k, init=centres, n_init=1, random_state=seed).fit(instance.users)
    return np.asarray(km.cluster_centers_, dtype=np.float64), centres, met


# ------------------------------------------------------------------ plans
@dataclass(frozen=True, kw_only=True)
class KMeansOptions:
    """The parameters of :func:`kmeans_plan`, validated once (scikit-learn style: stored
    as given, keyword-only). See :func:`kmeans_plan` for their meaning.

    >>> KMeansOptions(k=5, d2d=True).final_path
    'nearest'
    """

    k: int | None = None
    d2d: bool = False
    seed: int = 0
    k_max: int = 60
    segments: Segments = "initial"
    origin_leg: bool = True
    user_order: UserOrder = "distance"
    final_path: FinalPath = "nearest"
    init_tries: int = 20
    init_relax: float = 0.9
    time_limit: float | None = None

    def __post_init__(self) -> None:
        check_time_limit("time_limit", self.time_limit)
        if self.k is not None:
            check_int("k", self.k, 1)
        check_int("k_max", self.k_max, 1)
        check_int("init_tries", self.init_tries, 1)
        for name, value, allowed in (
            ("segments", self.segments, ("initial", "current")),
            ("user_order", self.user_order, ("distance", "index")),
            ("final_path", self.final_path, ("nearest", "insert")),
        ):
            if value not in allowed:
                raise ParameterError(name, value, f"must be one of {', '.join(map(repr, allowed))}")
        relax = self.init_relax
        if isinstance(relax, bool) or not (isinstance(relax, (int, float)) and 0 < relax < 1):
            raise ParameterError("init_relax", relax, "must be a number in (0, 1)")

    def step4(self) -> dict[str, Any]:
        """The keyword arguments of :func:`add_stop_points`."""
        return {
            "d2d": self.d2d,
            "segments": self.segments,
            "origin_leg": self.origin_leg,
            "user_order": self.user_order,
        }


def _plan_for_k(instance: Instance, k: int, opts: KMeansOptions, deadline: float | None) -> Plan:
    t0 = time.perf_counter()
    sps, centres, met = initial_stops(
        instance, k, seed=opts.seed, init_tries=opts.init_tries, init_relax=opts.init_relax
    )
    iorder = nearest_order(instance.origin, sps)
    added, inserted = add_stop_points(instance, sps, iorder, deadline=deadline, **opts.step4())
    if opts.final_path == "nearest":
        everything = np.vstack([sps, np.array([a.point for a in added])]) if added else sps
        forder = nearest_order(instance.origin, everything)
    else:
        forder = np.asarray(inserted, dtype=np.int64)
    params = {
        "K": k,
        "d_gamma": d_gamma(instance.area, k),
        "d_gamma_used": met,
        "seed": opts.seed,
        "segments": opts.segments,
        "origin_leg": opts.origin_leg,
        "user_order": opts.user_order,
        "final_path": opts.final_path,
        "initial_centres": centres.tolist(),
        "time_limit": opts.time_limit,
        "cut_by_time": deadline is not None and time.perf_counter() > deadline,
    }
    return make_plan(
        instance,
        method="kmeans",
        d2d=opts.d2d,
        initial_stops=sps,
        initial_order=iorder,
        added=added,
        final_order=forder,
        runtime=time.perf_counter() - t0,
        params=params,
    )


def _best(plans: Sequence[Plan]) -> Plan:
    return min(plans, key=lambda p: (not p.all_served, p.n_stops, p.length, p.params["K"]))


def kmeans_sweep(
    instance: Instance, options: KMeansOptions | None = None, **changes: Any
) -> tuple[Plan, ...]:
    """The paper's sweep: one plan for each K = 3, 4, ... until the initial SPs alone serve
    every user in the plan's mode (that K included), or K = ``k_max``, or K = the number
    of distinct users. ``options`` (default :class:`KMeansOptions`()), with ``changes``
    (any of its fields, e.g. ``k_max=3``) applied; its ``k`` is ignored."""
    opts = replace(options or KMeansOptions(), **changes)
    deadline = None if opts.time_limit is None else time.perf_counter() + opts.time_limit
    top = min(opts.k_max, _distinct_users(instance))
    plans: list[Plan] = []
    for k in range(min(K_MIN, top), top + 1):
        plan = _plan_for_k(instance, k, opts, deadline)
        plans.append(plan)
        if plan.initial_coverage.all_served or plan.params["cut_by_time"]:
            break
    return tuple(plans)


def kmeans_plan(
    instance: Instance,
    *,
    k: int | None = None,
    d2d: bool = False,
    seed: int = 0,
    k_max: int = 60,
    segments: Segments = "initial",
    origin_leg: bool = True,
    user_order: UserOrder = "distance",
    final_path: FinalPath = "nearest",
    init_tries: int = 20,
    init_relax: float = 0.9,
    time_limit: float | None = None,
    options: KMeansOptions | None = None,
) -> Plan:
    """The paper's K-means trajectory planning (section 3.2): steps 1 to 5.

    Parameters
    ----------
    instance: the users, their radii, pairs, the origin and the region (area S).
    k: the number K of initial cluster centres; None sweeps K from 3 (see
        :func:`kmeans_sweep`) and returns the best plan, with every K's plan in
        ``plan.sweep``.
    d2d: the coverage mode; False (default, as everywhere in the toolkit) asks every
        user to be covered directly; True (the paper's relaxation) lets a user be served
        by its covered D2D partner (strategy 1).
    seed: seeds the draw of the initial centres (and scikit-learn's ``random_state``).
    k_max: the largest K of the sweep.
    segments, origin_leg, user_order, final_path: the step 4 and 5 choices listed in
        this module's docstring.
    init_tries, init_relax: the fallback of the d_gamma rule (module docstring).
    time_limit: seconds for the whole plan (None, the default: no limit). The sweep tries no
        further K once it has passed, and step 4 stops adding SPs at it: a plan cut short
        leaves users unserved and says so (status INCOMPLETE, ``params["cut_by_time"]``).
        Step 4 places about one SP per uncovered patch, which grows with the density: at
        10^5 uniform users the sweep adds 91 602 SPs over K = 3..16 (29 541 at K = 3).
    options: all of the above as one :class:`KMeansOptions`; when given, the other
        keyword arguments are ignored.

    Returns a :class:`~disk_cover.plan.Plan` whose coverage comes from ``verify``; its
    ``params`` hold K, d_gamma (eq. 9), the d_gamma met, the initial centres and the
    choices; after a sweep its ``runtime`` is the whole sweep's.

    Notes
    -----
    A heuristic: no bound on the SP count (``plan.bound`` is None). Step 4 serves every
    user it handles, so the plan serves everyone; ``verify`` checks it. Cost per K: one
    K-means (O(n K) per iteration), O(n s) once for the users' nearest segments (s
    segments), and per added SP a KD-tree question shared by 64 users and an insertion in its
    segment's chain (:func:`add_stop_points`); the final order is a KD-tree walk. Each C or D
    disk holds its user on its far edge and mostly overlaps what is already covered, so the
    SPs are many: at 10^5 uniform users in the paper's square the whole sweep (K = 3..16,
    91 602 SPs added) takes 31 s strict and 15 s d2d on the shared 2-core machine at load
    average 5, 58 s and 36 s at 16 (15-17 and 10 CPU seconds; ``python -m
    bench.kmeans_scale``, docs/heuristics.md).

    Examples
    --------
    >>> import numpy as np
    >>> from disk_cover import Instance
    >>> inst = Instance(users=np.array([[100.0, 100], [1900, 1900], [1900, 100]]),
    ...                 radius=400.0, region=[0, 0, 2000, 2000])
    >>> plan = kmeans_plan(inst, k=3)
    >>> plan.n_stops, plan.status.name
    (3, 'FEASIBLE')
    """
    opts = options or KMeansOptions(
        k=k,
        d2d=d2d,
        seed=seed,
        k_max=k_max,
        segments=segments,
        origin_leg=origin_leg,
        user_order=user_order,
        final_path=final_path,
        init_tries=init_tries,
        init_relax=init_relax,
        time_limit=time_limit,
    )
    if opts.k is not None:
        if opts.k > _distinct_users(instance):
            raise ParameterError(
                "k", opts.k, f"more clusters than distinct users ({_distinct_users(instance)})"
            )
        deadline = None if opts.time_limit is None else time.perf_counter() + opts.time_limit
        return _plan_for_k(instance, int(opts.k), opts, deadline)
    t0 = time.perf_counter()
    plans = kmeans_sweep(instance, opts)
    best = _best(plans)
    return replace(best, sweep=plans, runtime=time.perf_counter() - t0)
