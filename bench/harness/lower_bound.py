"""The best proven lower bound on the SP count of one (instance, mode), for bench.compare.

Sources: the exact MILP's bound (valid for (P1): its candidates contain an optimum), the
packing bound and, up to LP_MAX_USERS users, the LP relaxation bound of
:mod:`disk_cover.cover.bounds`. A packing or LP bound counts only after its certificate is
re-derived from coordinates here (``check_packing``, ``check_lp_dual``).
"""

from __future__ import annotations

import math

from bench.harness.methods import Cover
from disk_cover.errors import InternalError
from disk_cover.instance.model import Instance

__all__ = ["LENGTH_BOUND_MAX_USERS", "LP_MAX_USERS", "proven_length_bound", "proven_lower_bound"]

LP_MAX_USERS = 300
"""The LP bound (and its certificate check over every exact candidate) runs up to this many
users; above, the MILP's own bound is the stronger one anyway."""


def proven_lower_bound(
    instance: Instance, d2d: bool, covers: dict[str, Cover]
) -> tuple[int | None, str]:
    """The best proven lower bound on the SP count, and what proves it ("milp", "packing",
    "lp"). Raises InternalError when a certificate does not check."""
    from disk_cover.cover import bounds

    best: int | None = None
    why = ""
    exact = covers.get("milp-exact")
    if exact is not None and exact.bound is not None and math.isfinite(exact.bound):
        best, why = int(math.ceil(exact.bound - 1e-6)), "milp"
    packing = bounds.packing_bound(instance, d2d=d2d)
    if not bounds.check_packing(instance, packing.users, d2d=d2d):
        raise InternalError(f"{instance.name}: the packing bound's certificate does not check")
    found = [(int(packing.users.shape[0]), "packing")]
    if instance.n <= LP_MAX_USERS:
        lp = bounds.lp_bound(instance, d2d=d2d)
        proven = bounds.check_lp_dual(instance, lp.rows, lp.y, d2d=d2d)
        if proven is None:
            raise InternalError(f"{instance.name}: the LP bound's certificate does not check")
        found.append((int(proven), "lp"))
    for value, name in found:
        if best is None or value > best:
            best, why = value, name
    return best, why


LENGTH_BOUND_MAX_USERS = 20_000
"""Without the trajectory method, the length bound is computed here up to this many users
(above, its essential groups and branch-and-bound would cost more than the run)."""


def proven_length_bound(
    instance: Instance, d2d: bool, covers: dict[str, Cover], upper: float | None
) -> float | None:
    """The best proven lower bound (metres) on any open covering trajectory from the origin:
    the trajectory method's when it ran, else ``length_lower_bound`` over the instance's
    targets (its certificate checked there) with the trajectory's deterministic node budget,
    pruned by ``upper`` (the shortest verified path). None above LENGTH_BOUND_MAX_USERS
    users without the trajectory method."""
    found = [c.length_bound for c in covers.values() if c.length_bound is not None]
    if found:
        return max(found)
    if instance.n > LENGTH_BOUND_MAX_USERS:
        return None
    from disk_cover.path.length_bounds import length_lower_bound
    from disk_cover.path.targets import targets_of
    from disk_cover.path.trajectory import BOUND_NODES

    t = targets_of(instance, d2d)
    lb = length_lower_bound(t.origin, t.centres, t.radii, groups=t.group, closed=False,
                            node_limit=BOUND_NODES, upper=upper)
    return float(lb.value)
