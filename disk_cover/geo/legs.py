r"""Flight legs around no-fly zones: the shortest path between two points that enters no zone.

Among polygonal obstacles, a shortest obstacle-avoiding path from p to q is a polyline whose
inner vertices are obstacle vertices (a path bending anywhere else can be shortened there),
so it is a shortest path in the *visibility graph*: nodes p, q and the zone vertices, an edge
between every two nodes whose segment enters no zone (it may run along an edge or touch a
vertex), weighted by its length. Shapely decides the visibility of all node pairs at once
(:meth:`disk_cover.geo.zones.Zones.clear`, vectorised); networkx runs Dijkstra from each
point. The choice of networkx over extremitypathfinder, with the figure, is in docs/geo.md
(``python -m bench.mission --legs``).

:class:`Legs` holds one graph over the zone vertices and a set of points (the origin and the
stops); :meth:`Legs.matrix` gives their pairwise flight distances for the path solvers
(``plan_path(..., legs=...)``), :meth:`Legs.route` the flown polyline of a visiting order.
:func:`detour_route` turns any stop sequence into its flown polyline (the fleet routes call
it).

Complexity: V zone vertices and P points give (V + P)^2 / 2 segment tests and P Dijkstra
runs on at most (V + P)^2 / 2 edges: a few hundred nodes take well under a second.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike, NDArray

from disk_cover.errors import ParameterError
from disk_cover.geo.zones import Zones, zones_of
from disk_cover.instance.model import Instance
from disk_cover.verify import as_stops

__all__ = ["Legs", "detour_route"]


class Legs:
    """Shortest zone-avoiding legs between the given points (the origin first, then the
    stops), over the visibility graph of the points and the zone vertices.

    ``zones`` None (no zones): every leg is the straight segment.
    Raises ParameterError naming a point that no zone-avoiding path reaches from the first
    one (it lies in a hole of a zone), or a point inside a zone.
    """

    def __init__(self, zones: Zones | None, points: ArrayLike) -> None:
        self.points = as_stops(points, "points")
        self.zones = zones
        p = self.points.shape[0]
        self._paths: dict[int, dict[int, list[int]]] = {}
        if zones is None or p == 0:
            diff = self.points[:, None, :] - self.points[None, :, :]
            self._dist = np.hypot(diff[..., 0], diff[..., 1])
            self.nodes = self.points
            return
        inside = zones.inside(self.points)
        if inside.any():
            k = int(np.argmax(inside))
            raise ParameterError(f"points[{k}]", self.points[k].tolist(), "inside a no-fly zone")
        verts = np.unique(zones.vertices, axis=0)
        self.nodes = np.vstack([self.points, verts])
        n = self.nodes.shape[0]
        i, j = np.triu_indices(n, k=1)
        a, b = self.nodes[i], self.nodes[j]
        ok = zones.clear(a, b)
        length = np.hypot(*(b - a).T)
        graph = nx.Graph()
        graph.add_nodes_from(range(n))
        graph.add_weighted_edges_from(zip(i[ok].tolist(), j[ok].tolist(), length[ok].tolist(), strict=True))
        self._dist = np.full((p, p), np.inf)
        for s in range(p):
            dist, paths = nx.single_source_dijkstra(graph, s)
            for t in range(p):
                if t in dist:
                    self._dist[s, t] = dist[t]
            self._paths[s] = {t: paths[t] for t in range(p) if t in paths}
        far = ~np.isfinite(self._dist[0])
        if far.any():
            k = int(np.argmax(far))
            raise ParameterError(
                f"points[{k}]", self.points[k].tolist(),
                "no path from the origin reaches it without crossing a no-fly zone",
            )

    def matrix(self) -> NDArray[np.float64]:
        """(P, P) the flight distance between every two points (symmetric)."""
        out = self._dist.copy()
        out.setflags(write=False)
        return out

    def leg(self, s: int, t: int) -> NDArray[np.float64]:
        """The flown polyline from point s to point t, both ends included, (k, 2)."""
        if s == t:
            return self.points[[s]]
        if self.zones is None:
            return self.points[[s, t]]
        return self.nodes[self._paths[s][t]]

    def route(self, order: ArrayLike, *, closed: bool = False) -> NDArray[np.float64]:
        """The flown polyline from point 0 through the points 1 + order[k] (stop indices, as
        ``PathResult.order`` gives them), back to point 0 when ``closed``."""
        seq = [0, *(int(k) + 1 for k in np.asarray(order, dtype=np.int64))]
        if closed:
            seq.append(0)
        parts = [self.points[[0]]]
        for s, t in zip(seq[:-1], seq[1:], strict=True):
            if s != t:
                parts.append(self.leg(s, t)[1:])
        return np.vstack(parts)


def detour_route(instance: Instance, waypoints: ArrayLike, *, closed: bool = False) -> NDArray[np.float64]:
    """The flown polyline through ``waypoints`` ((k, 2), in flying order: a UAV's start,
    then its stops) with every leg replaced by its shortest zone-avoiding path around the
    instance's no-fly zones (straight legs without zones); back to the first waypoint when
    ``closed``. Raises ParameterError for a waypoint inside a zone or unreachable."""
    pts = as_stops(waypoints, "waypoints")
    if pts.shape[0] == 0:
        return pts
    legs = Legs(zones_of(instance), pts)
    return legs.route(np.arange(pts.shape[0] - 1), closed=closed)
