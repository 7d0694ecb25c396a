"""Independent answers for instances with no-fly zones, sharing no code with the toolkit:
the candidate family of the exactness argument (docs/geo.md) built with plain math, the
zone test by the even-odd rule, and the fewest stops by enumeration; and the shortest
zone-avoiding distances by Dijkstra over a visibility graph built with plain math."""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np

TOL = 1e-6


def star_polygon(rng: np.random.Generator, centre: tuple[float, float], r_lo: float, r_hi: float, k: int) -> np.ndarray:
    """A simple (star-shaped) polygon: k vertices at jittered angles around the centre (every
    gap below pi), closed ring."""
    angles = (np.arange(k) + rng.uniform(0.0, 0.8, k)) * (2.0 * np.pi / k)
    radii = rng.uniform(r_lo, r_hi, k)
    ring = np.column_stack([centre[0] + radii * np.cos(angles), centre[1] + radii * np.sin(angles)])
    return np.vstack([ring, ring[:1]])


def _seg_dist(p: tuple[float, float], a: np.ndarray, b: np.ndarray) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    len2 = dx * dx + dy * dy
    t = 0.0 if len2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2))
    return math.hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1])


def inside(p: tuple[float, float], rings: list[np.ndarray]) -> bool:
    """Even-odd inside one zone (its rings) and farther than TOL from its boundary."""
    odd = False
    near = math.inf
    for ring in rings:
        for a, b in zip(ring[:-1], ring[1:], strict=True):
            if (a[1] > p[1]) != (b[1] > p[1]):
                x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
                if x > p[0]:
                    odd = not odd
            near = min(near, _seg_dist(p, a, b))
    return odd and near > TOL


def family(users: np.ndarray, radii: np.ndarray, zones: list[list[np.ndarray]]) -> list[tuple[float, float]]:
    """Users, circle-circle points, circle-edge points and zone vertices (plain math)."""
    pts = [(float(x), float(y)) for x, y in users]
    n = len(users)
    for i, j in itertools.combinations(range(n), 2):
        (x0, y0), (x1, y1), r0, r1 = users[i], users[j], radii[i], radii[j]
        d = math.hypot(x1 - x0, y1 - y0)
        if d == 0 or d > r0 + r1 or d < abs(r0 - r1):
            continue
        a = (d * d + r0 * r0 - r1 * r1) / (2 * d)
        h = math.sqrt(max(r0 * r0 - a * a, 0.0))
        mx, my = x0 + a * (x1 - x0) / d, y0 + a * (y1 - y0) / d
        pts += [(mx - h * (y1 - y0) / d, my + h * (x1 - x0) / d), (mx + h * (y1 - y0) / d, my - h * (x1 - x0) / d)]
    for zone in zones:
        for ring in zone:
            for a, b in zip(ring[:-1], ring[1:], strict=True):
                pts.append((float(a[0]), float(a[1])))
                dx, dy = b[0] - a[0], b[1] - a[1]
                for (wx, wy), r in zip(users, radii, strict=True):
                    # |a + t (b - a) - w|^2 = r^2
                    fx, fy = a[0] - wx, a[1] - wy
                    qa, qb, qc = dx * dx + dy * dy, 2 * (fx * dx + fy * dy), fx * fx + fy * fy - r * r
                    disc = qb * qb - 4 * qa * qc
                    if disc < 0:
                        continue
                    for t in ((-qb - math.sqrt(disc)) / (2 * qa), (-qb + math.sqrt(disc)) / (2 * qa)):
                        if 0 <= t <= 1:
                            pts.append((a[0] + t * dx, a[1] + t * dy))
    return pts


def fewest_stops(users: np.ndarray, radii: np.ndarray, zones: list[list[np.ndarray]], points: list[tuple[float, float]], partner: np.ndarray | None = None) -> int | None:
    """The fewest allowed points of ``points`` serving every user (None: impossible)."""
    n = len(users)
    masks = set()
    for p in points:
        if any(inside(p, z) for z in zones):
            continue
        m = 0
        for u in range(n):
            if math.hypot(p[0] - users[u][0], p[1] - users[u][1]) <= radii[u] + TOL:
                m |= 1 << u
        if m:
            masks.add(m)
    maximal = [m for m in masks if not any(o != m and o & m == m for o in masks)]

    def served(cov: int) -> bool:
        for u in range(n):
            if cov >> u & 1:
                continue
            if partner is None or partner[u] < 0 or not cov >> int(partner[u]) & 1:
                return False
        return True

    for k in range(1, n + 1):
        for combo in itertools.combinations(maximal, k):
            cov = 0
            for m in combo:
                cov |= m
            if served(cov):
                return k
    return None


def _crosses(p: np.ndarray, q: np.ndarray, zones: list[list[np.ndarray]]) -> bool:
    """Whether the segment p q passes inside a zone: cut it where it meets an edge (and at the
    ends of the edges projected on it), test the middle of every piece."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    len2 = dx * dx + dy * dy
    for z in zones:
        cuts = [0.0, 1.0]
        for ring in z:
            for a, b in zip(ring[:-1], ring[1:], strict=True):
                ex, ey = b[0] - a[0], b[1] - a[1]
                den = dx * ey - dy * ex
                wx, wy = a[0] - p[0], a[1] - p[1]
                if abs(den) > 1e-12:
                    t, u = (wx * ey - wy * ex) / den, (wx * dy - wy * dx) / den
                    if 0 <= t <= 1 and -1e-12 <= u <= 1 + 1e-12:
                        cuts.append(t)
                if len2 > 0:
                    for c in (a, b):
                        cuts.append(min(1.0, max(0.0, ((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / len2)))
        cuts.sort()
        for t0, t1 in zip(cuts[:-1], cuts[1:], strict=True):
            t = (t0 + t1) / 2
            if inside((p[0] + t * dx, p[1] + t * dy), z):
                return True
    return False


def shortest(points: np.ndarray, zones: list[list[np.ndarray]]) -> np.ndarray:
    """(P, P) shortest zone-avoiding distances among ``points``: Dijkstra (heapq) over the
    points and every zone vertex, edges where the segment stays out (:func:`_crosses`)."""
    verts = [v for z in zones for ring in z for v in ring[:-1]]
    nodes = [np.asarray(p, dtype=float) for p in points] + [np.asarray(v, dtype=float) for v in verts]
    n = len(nodes)
    adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for i, j in itertools.combinations(range(n), 2):
        if not _crosses(nodes[i], nodes[j], zones):
            d = float(np.hypot(*(nodes[i] - nodes[j])))
            adj[i].append((j, d))
            adj[j].append((i, d))
    out = np.full((len(points), len(points)), np.inf)
    for s in range(len(points)):
        dist = [math.inf] * n
        dist[s] = 0.0
        heap = [(0.0, s)]
        while heap:
            d, u = heapq.heappop(heap)
            if d > dist[u]:
                continue
            for v, w in adj[u]:
                if d + w < dist[v]:
                    dist[v] = d + w
                    heapq.heappush(heap, (d + w, v))
        out[s] = dist[: len(points)]
    return out
