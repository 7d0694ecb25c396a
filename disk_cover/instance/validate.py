"""The field checks of an instance: each raises InstanceError naming the source, the field
(with its index) and the value. Used by :class:`disk_cover.instance.model.Instance` on
construction (arrays) and by ``Instance.from_dict`` (parsed JSON)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InstanceError
from disk_cover.limits import MAX_ALTITUDE, MAX_COORDINATE, MAX_RADIUS, MAX_USERS, physical

__all__ = [
    "is_number", "plain", "number", "point_list", "vector", "user_array", "origin_array",
    "user_radii_array", "pairs_array", "region_array", "pair_list", "radii_list",
    "crs_string", "zone_list", "zones_tuple", "ZONE_TOL",
]

ZONE_TOL = 1e-6
"""Metres: a point is inside a no-fly zone when it lies deeper than this in its interior
(points computed on a zone's edge may sit a rounding error inside)."""


def is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def plain(value: Any) -> Any:
    """A numpy scalar as the Python number it holds; anything else unchanged."""
    return value.item() if isinstance(value, (np.floating, np.integer)) else value


def number(source: str, name: str, value: Any, *, positive: bool = False) -> float:
    if not is_number(value):
        raise InstanceError(source, name, value, "must be a number")
    if not math.isfinite(value):
        raise InstanceError(source, name, value, "must be finite")
    if positive and value <= 0:
        raise InstanceError(source, name, value, "must be > 0")
    cap = _CAPS.get(name.split("[")[0])
    if cap is not None:
        physical(source, name, float(value), cap[0], cap[1])
    return float(value)


_CAPS = {
    "radius": (MAX_RADIUS, "a radius"),
    "altitude": (MAX_ALTITUDE, "an altitude"),
    "origin": (MAX_COORDINATE, "a coordinate"),
    "region": (MAX_COORDINATE, "a coordinate"),
}


def _in_range(src: str, name: str, arr: NDArray[np.float64], cap: float, what: str) -> None:
    """Every entry of a finite array within +-cap (the first one beyond named)."""
    bad = ~(np.abs(arr) <= cap)
    if bad.any():
        idx = tuple(int(k) for k in np.argwhere(bad)[0])
        where = "".join(f"[{k}]" for k in idx)
        physical(src, f"{name}{where}", float(arr[idx]), cap, what)


def point_list(source: str, name: str, value: Any, width: int) -> NDArray[np.float64]:
    """A list of `width`-number lists as a float array, naming the first bad entry."""
    if not isinstance(value, list):
        raise InstanceError(
            source,
            name,
            value,
            f"must be a list of [{', '.join('xy'[:width])}] lists"
            if width == 2
            else "must be a list",
        )
    if len(value) > MAX_USERS:
        raise InstanceError(
            source, name, f"<{len(value)} entries>", f"more than the cap MAX_USERS = {MAX_USERS}"
        )
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != width:
            raise InstanceError(source, f"{name}[{i}]", row, f"must be a list of {width} numbers")
        for j, c in enumerate(row):
            if not is_number(c):
                raise InstanceError(source, f"{name}[{i}][{j}]", c, "must be a number")
    arr = np.array(value, dtype=np.float64).reshape(len(value), width)
    bad = ~np.isfinite(arr)
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        raise InstanceError(source, f"{name}[{i}][{j}]", value[i][j], "must be finite")
    return arr


def vector(source: str, name: str, value: Any, length: int) -> NDArray[np.float64]:
    if not isinstance(value, list) or len(value) != length:
        raise InstanceError(source, name, value, f"must be a list of {length} numbers")
    return np.array(
        [number(source, f"{name}[{i}]", v) for i, v in enumerate(value)], dtype=np.float64
    )


# ------------------------------------------------------------------ arrays (construction)
def user_array(src: str, value: Any) -> NDArray[np.float64]:
    """(n, 2) finite user positions within +-MAX_COORDINATE, 1 <= n <= MAX_USERS."""
    users = _floats(src, "users", value)
    if users.ndim != 2 or users.shape[1] != 2:
        raise InstanceError(src, "users", value, "must have shape (n, 2)")
    if users.shape[0] == 0:
        raise InstanceError(src, "users", [], "must hold at least one user")
    if users.shape[0] > MAX_USERS:
        raise InstanceError(
            src, "users", f"<{users.shape[0]} users>", f"more than the cap MAX_USERS = {MAX_USERS}"
        )
    if not np.isfinite(users).all():
        i, j = (int(k) for k in np.argwhere(~np.isfinite(users))[0])
        raise InstanceError(src, f"users[{i}][{j}]", float(users[i, j]), "must be finite")
    _in_range(src, "users", users, MAX_COORDINATE, "a coordinate")
    return users


def _floats(src: str, name: str, value: Any) -> NDArray[np.float64]:
    """``value`` as a float array; InstanceError when it is not numbers (or overflows)."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InstanceError(src, name, value, f"must be numbers ({exc})") from None


def origin_array(src: str, value: Any) -> NDArray[np.float64]:
    origin = _floats(src, "origin", value).reshape(-1)
    if origin.shape != (2,) or not np.isfinite(origin).all():
        raise InstanceError(src, "origin", value, "must be two finite numbers")
    _in_range(src, "origin", origin, MAX_COORDINATE, "a coordinate")
    return origin


def user_radii_array(src: str, value: Any, n: int) -> NDArray[np.float64]:
    """(n,) per-user radii, each finite, > 0 and at most MAX_RADIUS."""
    user_radii = _floats(src, "radii", value).reshape(-1)
    if user_radii.shape != (n,):
        raise InstanceError(src, "radii", value, f"must hold one radius per user ({n})")
    bad = ~(np.isfinite(user_radii) & (user_radii > 0))
    if bad.any():
        i = int(np.argmax(bad))
        raise InstanceError(src, f"radii[{i}]", float(user_radii[i]), "must be finite and > 0")
    _in_range(src, "radii", user_radii, MAX_RADIUS, "a radius")
    return user_radii


def pairs_array(src: str, value: Any, n: int) -> NDArray[np.int64]:
    """(p, 2) D2D pairs: indices in 0..n-1, no self-pair, each user in at most one pair."""
    try:
        pairs = np.asarray(value, dtype=np.int64)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InstanceError(src, "pairs", value, f"must be integer user indices ({exc})") from None
    if pairs.size == 0:
        pairs = np.zeros((0, 2), dtype=np.int64)
    if pairs.ndim != 2 or pairs.shape[1] != 2:
        raise InstanceError(src, "pairs", value, "must have shape (p, 2)")
    out = (pairs < 0) | (pairs >= n)
    if out.any():
        k, j = (int(v) for v in np.argwhere(out)[0])
        raise InstanceError(
            src, f"pairs[{k}][{j}]", int(pairs[k, j]), f"user index out of range 0..{n - 1}"
        )
    same = pairs[:, 0] == pairs[:, 1]
    if same.any():
        k = int(np.argmax(same))
        raise InstanceError(src, f"pairs[{k}]", pairs[k].tolist(), "a user cannot pair with itself")
    counts = np.bincount(pairs.reshape(-1), minlength=n)
    if (counts > 1).any():
        u = int(np.argmax(counts > 1))
        ks = np.nonzero((pairs == u).any(axis=1))[0][:2].tolist()
        raise InstanceError(
            src,
            f"pairs[{ks[1]}]",
            pairs[ks[1]].tolist(),
            f"user {u} is already in pairs[{ks[0]}]; each user is in at most one pair",
        )
    return pairs


def region_array(
    src: str, value: Any, users: NDArray[np.float64], origin: NDArray[np.float64]
) -> NDArray[np.float64]:
    """[xmin, ymin, xmax, ymax]: the given one, holding the origin and every user, or (None)
    the bounding box of the users and the origin."""
    if value is None:
        pts = np.vstack([users, origin])
        return np.concatenate([pts.min(axis=0), pts.max(axis=0)])
    region = _floats(src, "region", value).reshape(-1)
    if region.shape != (4,) or not np.isfinite(region).all():
        raise InstanceError(
            src, "region", value, "must be four finite numbers [xmin, ymin, xmax, ymax]"
        )
    _in_range(src, "region", region, MAX_COORDINATE, "a coordinate")
    if region[0] > region[2] or region[1] > region[3]:
        raise InstanceError(src, "region", region.tolist(), "needs xmin <= xmax and ymin <= ymax")
    if not (region[0] <= origin[0] <= region[2] and region[1] <= origin[1] <= region[3]):
        raise InstanceError(src, "origin", origin.tolist(), f"outside the region {region.tolist()}")
    outside = (
        (users[:, 0] < region[0])
        | (users[:, 0] > region[2])
        | (users[:, 1] < region[1])
        | (users[:, 1] > region[3])
    )
    if outside.any():
        i = int(np.argmax(outside))
        raise InstanceError(
            src, f"users[{i}]", users[i].tolist(), f"outside the region {region.tolist()}"
        )
    return region


# --------------------------------------------------------------------- parsed JSON lists
def pair_list(source: str, raw: Any) -> NDArray[np.int64]:
    """The JSON ``pairs``: a list of [i, j] integer lists."""
    if not isinstance(raw, list):
        raise InstanceError(source, "pairs", raw, "must be a list of [i, j] index pairs")
    for k, p in enumerate(raw):
        if not isinstance(p, list) or len(p) != 2:
            raise InstanceError(source, f"pairs[{k}]", p, "must be a list of two user indices")
        for j, v in enumerate(p):
            if not isinstance(v, int) or isinstance(v, bool):
                raise InstanceError(source, f"pairs[{k}][{j}]", v, "must be an integer user index")
    return np.array(raw, dtype=np.int64).reshape(len(raw), 2)


def radii_list(source: str, raw: Any, n: int) -> NDArray[np.float64]:
    """The JSON ``radii``: one number per user (positivity is checked on construction)."""
    if not isinstance(raw, list):
        raise InstanceError(source, "radii", raw, "must be a list of numbers, one per user")
    if len(raw) != n:
        raise InstanceError(
            source, "radii", f"<{len(raw)} values>", f"must hold one radius per user ({n})"
        )
    for i, v in enumerate(raw):
        if not is_number(v):
            raise InstanceError(source, f"radii[{i}]", v, "must be a number")
    return np.array(raw, dtype=np.float64)


# ------------------------------------------------------------- field missions (optional)
def crs_string(src: str, value: Any) -> str:
    """``crs``: a coordinate reference system pyproj knows, projected, in metres."""
    from pyproj import CRS
    from pyproj.exceptions import CRSError

    if not isinstance(value, str) or not value:
        raise InstanceError(src, "crs", value, "must be a CRS string such as 'EPSG:32633'")
    try:
        crs = CRS.from_user_input(value)
    except CRSError:
        raise InstanceError(src, "crs", value, "unknown coordinate reference system") from None
    units = {axis.unit_name for axis in crs.axis_info}
    if not crs.is_projected or units != {"metre"}:
        raise InstanceError(src, "crs", value, "must be a projected CRS in metres")
    return value


def zone_list(source: str, raw: Any) -> tuple[tuple[NDArray[np.float64], ...], ...]:
    """The JSON ``no_fly``: a list of polygons, each a list of rings of [x, y] lists."""
    if not isinstance(raw, list):
        raise InstanceError(source, "no_fly", raw, "must be a list of polygons (lists of rings)")
    zones = []
    for k, poly in enumerate(raw):
        if not isinstance(poly, list) or not poly:
            raise InstanceError(source, f"no_fly[{k}]", poly, "must be a non-empty list of rings")
        zones.append(tuple(point_list(source, f"no_fly[{k}][{r}]", ring, 2) for r, ring in enumerate(poly)))
    return tuple(zones)


def zones_tuple(src: str, value: Any, origin: NDArray[np.float64]) -> tuple[tuple[NDArray[np.float64], ...], ...]:
    """No-fly zones as read-only arrays: each a polygon of closed rings (at least 4 points,
    first == last, exterior first), valid (no self-intersection, holes inside), not
    holding the origin, and pairwise disjoint (overlapping zones are to be merged first, as
    :func:`disk_cover.geo.read_geojson` does: then "inside a zone" and "inside their union"
    are the same)."""
    import shapely
    from shapely.validation import explain_validity

    zones: list[tuple[NDArray[np.float64], ...]] = []
    shapes: list[shapely.Polygon] = []
    for k, poly in enumerate(value):
        rings = []
        for r, ring in enumerate(poly):
            arr = np.asarray(ring, dtype=np.float64)
            name = f"no_fly[{k}][{r}]"
            if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 4:
                raise InstanceError(src, name, ring, "a ring must be at least 4 [x, y] points")
            if not np.isfinite(arr).all():
                raise InstanceError(src, name, arr.tolist(), "must be finite")
            if not np.array_equal(arr[0], arr[-1]):
                raise InstanceError(src, name, [arr[0].tolist(), arr[-1].tolist()], "a ring must be closed (first point == last)")
            arr = arr.copy()
            arr.setflags(write=False)
            rings.append(arr)
        if not rings:
            raise InstanceError(src, f"no_fly[{k}]", [], "must hold at least its exterior ring")
        shape = shapely.Polygon(rings[0], rings[1:])
        if not shape.is_valid:
            raise InstanceError(src, f"no_fly[{k}]", rings[0][:3].tolist(), f"invalid polygon: {explain_validity(shape)}")
        if shape.area <= 0:
            raise InstanceError(src, f"no_fly[{k}]", rings[0][:3].tolist(), "a zone must have a positive area")
        if shape.buffer(-ZONE_TOL).contains(shapely.Point(origin)):
            raise InstanceError(src, "origin", origin.tolist(), f"inside no_fly[{k}]")
        for j, other in enumerate(shapes):
            if not shape.disjoint(other):
                raise InstanceError(src, f"no_fly[{k}]", rings[0][:3].tolist(), f"meets no_fly[{j}]; zones must be disjoint (merge them)")
        shapes.append(shape)
        zones.append(tuple(rings))
    return tuple(zones)
