r"""No-fly zones in the plane: the allowed set, the candidate stop points the zones add, and
the users that no allowed point can serve.

The zones of an instance (``Instance.no_fly``) are disjoint closed polygons (holes allowed).
The *allowed plane* A is every point that does not lie deeper than
:data:`~disk_cover.instance.validate.ZONE_TOL` (1e-6 m) inside a zone: a zone's boundary is
allowed, its interior is not. Shapely does the geometry (a zone eroded by the tolerance is
the forbidden set); the checks of a returned plan are done by
:mod:`disk_cover.verify_zones`, which shares no code with this module.

The exact candidate family over A (:func:`allowed_candidates`) and the argument that it is
exact are in the docstring of :func:`allowed_candidates`; docs/geo.md repeats it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from disk_cover.cover.candidates import maximal_cells
from disk_cover.cover.units import units
from disk_cover.errors import InstanceError
from disk_cover.instance.model import Instance
from disk_cover.instance.validate import ZONE_TOL

__all__ = [
    "Zones",
    "allowed_candidates",
    "check_servable",
    "edge_points",
    "servable",
    "unservable_units",
    "zones_of",
]


@dataclass(frozen=True, eq=False)
class Zones:
    """The no-fly zones of an instance as shapely geometry.

    polygons: one shapely Polygon per zone, in the instance's order.
    forbidden: their union eroded by ``ZONE_TOL`` (prepared): a point is inside a zone when it
        lies in this set.
    boundary: the union of the zones' boundaries (prepared), for distances to it.
    vertices: (v, 2) every ring vertex (the closing duplicate dropped).
    starts, ends: (e, 2) the ring edges (``starts`` holds the same points as ``vertices``).
    """

    polygons: tuple[shapely.Polygon, ...]
    forbidden: shapely.Geometry
    boundary: shapely.Geometry
    vertices: NDArray[np.float64]
    starts: NDArray[np.float64]
    ends: NDArray[np.float64]

    def inside(self, points: NDArray[np.float64]) -> NDArray[np.bool_]:
        """(k,) whether each point lies inside a zone (deeper than the tolerance)."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if pts.shape[0] == 0:
            return np.zeros(0, dtype=bool)
        return np.asarray(shapely.contains_xy(self.forbidden, pts[:, 0], pts[:, 1]), dtype=bool)

    def clear(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_]:
        """(k,) whether each segment a_k b_k keeps out of every zone (it may run along or
        touch a boundary)."""
        a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
        b = np.asarray(b, dtype=np.float64).reshape(-1, 2)
        if a.shape[0] == 0:
            return np.zeros(0, dtype=bool)
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        return ~np.asarray(shapely.intersects(lines, self.forbidden), dtype=bool)


def zones_of(instance: Instance) -> Zones | None:
    """The instance's zones as :class:`Zones`, None when it has none."""
    if not instance.no_fly:
        return None
    polygons = tuple(shapely.Polygon(zone[0], zone[1:]) for zone in instance.no_fly)
    forbidden = shapely.union_all(polygons).buffer(-ZONE_TOL)
    shapely.prepare(forbidden)
    rings = [ring for zone in instance.no_fly for ring in zone]
    vertices = np.vstack([ring[:-1] for ring in rings])
    starts = np.vstack([ring[:-1] for ring in rings])
    ends = np.vstack([ring[1:] for ring in rings])
    boundary = shapely.union_all([p.boundary for p in polygons])
    shapely.prepare(boundary)
    return Zones(polygons, forbidden, boundary, vertices, starts, ends)


def edge_points(
    users: NDArray[np.float64], radii: NDArray[np.float64], zones: Zones
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    r"""The points where the circles ||x - w_u|| = r_u meet the zones' edges, (k, 2), and the
    user of each, (k,).

    Edge a -> b with unit direction e and length L, user w with radius r: the points
    a + t e with t = <e, w - a> +- sqrt(r^2 - ||w - a||^2 + <e, w - a>^2), 0 <= t <= L (a
    tangent edge gives its touching point twice). The users near an edge come from one
    KD-tree query per edge (the edges are few; the users are not looped over)."""
    out: list[NDArray[np.float64]] = []
    who: list[NDArray[np.int64]] = []
    if users.shape[0] == 0 or zones.starts.shape[0] == 0:
        return np.zeros((0, 2)), np.zeros(0, dtype=np.int64)
    tree = cKDTree(users)
    r_max = float(radii.max())
    for a, b in zip(zones.starts, zones.ends, strict=True):
        d = b - a
        length = float(np.hypot(d[0], d[1]))
        if length == 0.0:
            continue
        near = np.asarray(tree.query_ball_point((a + b) / 2.0, length / 2.0 + r_max), dtype=np.int64)
        if near.size == 0:
            continue
        e = d / length
        rel = users[near] - a
        proj = rel @ e
        disc = radii[near] ** 2 - np.einsum("ij,ij->i", rel, rel) + proj**2
        ok = disc >= 0.0
        root = np.sqrt(np.maximum(disc, 0.0))
        for t in (proj - root, proj + root):
            keep = ok & (t >= 0.0) & (t <= length)
            out.append(a + t[keep, None] * e)
            who.append(near[keep])
    if not out:
        return np.zeros((0, 2)), np.zeros(0, dtype=np.int64)
    return np.vstack(out), np.concatenate(who)


def allowed_candidates(instance: Instance, zones: Zones) -> NDArray[np.float64]:
    r"""The exact candidate family of (P1) over the allowed plane, (c, 2): every user
    location, the corners of the maximal cells of the users' disks
    (:func:`disk_cover.cover.candidates.maximal_cells`), the points where a user's circle
    meets a zone edge, and the zone vertices within some user's radius; of these only the
    allowed ones (not inside a zone).

    Notes
    -----
    Exactness: some optimal solution of (P1) restricted to the allowed plane A uses only
    these points. Take an optimal set of allowed stops and one stop s; let S be the users it
    covers and K = intersection over u in S of the disks D_u (compact, convex). Then
    F = K n A is non-empty (it holds s), and any point of F serves all of S.

    (a) F holds a point p of a zone's boundary. Walk along that boundary ring from p. If the
    walk meets a vertex of the ring while still in K, that vertex is in K and on a boundary
    (so allowed): a candidate in F. Otherwise the walk leaves K inside an edge: the last point
    in K lies on the boundary of K, that is on a circle C_u with u in S, and on the edge: a
    circle-edge point of the family, in K and allowed. (If the whole ring lies in K, its
    vertices are in F.)

    (b) F holds no boundary point. K is connected and meets no zone boundary, so it lies
    wholly inside one zone or wholly in A; it holds s, so K is in A. Add to S, one at a time,
    users whose disks meet the current cell until none does: the result S' contains S and
    its cell K' (inside K, so inside A) is maximal, so by the argument of ``maximal_cells``
    K' is a whole disk D_u (its centre w_u, a user location, serves S') or has a corner that
    ``maximal_cells`` keeps: a candidate in A serving S' and so S.

    Moving every stop to such a point keeps every user covered and the number of stops, so
    the set cover over this family has the optimum of (P1) over A; in d2d mode the same move
    keeps every covered user covered. Zone vertices farther than r_u from every user u cover
    nobody and are left out. (The test suite checks the optimum against a brute force over
    the whole family: users, every circle-circle point, circle-edge points, vertices.)

    Points on an edge are computed in floating point and may lie a rounding error inside a
    zone; "inside" means deeper than ``ZONE_TOL`` (1e-6 m), so they are kept.
    """
    users = np.asarray(instance.users)
    radii = np.asarray(instance.radii)
    on_edges, _ = edge_points(users, radii, zones)
    dist, _ = cKDTree(users).query(zones.vertices, k=1, distance_upper_bound=float(radii.max()) * (1 + 1e-9) + 1e-6)
    points = np.vstack([maximal_cells(users, radii)[0], on_edges, zones.vertices[np.isfinite(dist)]])
    return points[~zones.inside(points)]


def servable(instance: Instance, zones: Zones) -> NDArray[np.bool_]:
    """(n,) whether some allowed point lies within each user's radius.

    Exact: if D_u meets a zone boundary, the boundary point is allowed and serves u; if not,
    D_u lies wholly inside one zone or wholly in the allowed plane, and then w_u is allowed
    exactly when u is servable."""
    users = np.asarray(instance.users)
    to_boundary = np.asarray(shapely.distance(shapely.points(users), zones.boundary), dtype=np.float64)
    return (to_boundary <= np.asarray(instance.radii) + ZONE_TOL) | ~zones.inside(users)


def unservable_units(instance: Instance, zones: Zones, *, d2d: bool) -> NDArray[np.int64]:
    """Users (ascending) that no allowed stop can serve: strict mode, every user whose disk
    lies inside a zone; d2d mode, those users whose D2D partner is unservable too (a pair is
    served when one member is covered)."""
    ok = servable(instance, zones)
    if not d2d:
        return np.flatnonzero(~ok).astype(np.int64)
    unit_of, n_units = units(instance, True)
    unit_ok = np.zeros(n_units, dtype=bool)
    unit_ok[unit_of[ok]] = True
    return np.flatnonzero(~unit_ok[unit_of]).astype(np.int64)


def check_servable(instance: Instance, zones: Zones, *, d2d: bool, names: tuple[str, ...] | None = None) -> None:
    """Raise InstanceError naming the first user (and how many) that no allowed stop can serve.

    ``names``: the users' names, quoted in the message when given."""
    bad = unservable_units(instance, zones, d2d=d2d)
    if bad.size == 0:
        return
    i = int(bad[0])
    label = f" ({names[i]!r})" if names is not None else ""
    more = f"; {bad.size} users in all: {', '.join(str(int(k)) for k in bad[:10])}" if bad.size > 1 else ""
    raise InstanceError(
        instance.source, f"users[{i}]", instance.users[i].tolist(),
        f"unservable{label}: its disk lies inside a no-fly zone, no allowed stop can serve it{more}",
    )
