"""The one instance format that every part of the toolkit shares.

An instance is a JSON object, in metres:

    {"schema": 1, "name": str, "users": [[x, y], ...], "radius": R, "altitude": H,
     "origin": [x, y], "region": [xmin, ymin, xmax, ymax], "pairs": [[i, j], ...],
     "radii": [r_0, ...], "channel": {...}, "crs": "EPSG:...",
     "no_fly": [[[[x, y], ...], ...], ...]}

Required: ``schema`` (1), ``users`` (at least one), and ``radius`` or ``channel`` (R_C* then
follows from eq. (4), see :mod:`disk_cover.instance.channel`) or ``radii``. Defaults: ``name`` the file
stem (or ``""``), ``altitude`` 100, ``origin`` [0, 0], ``region`` the bounding box of the users
and the origin (the paper's area S of eq. (9) is the region's area), no ``pairs``. ``pairs``
are D2D pairs, indices into ``users``, each user in at most one pair. ``radii`` gives every
user a coverage radius of its own (a per-user SNR threshold) and overrides ``radius``.
Optional, for field missions (:mod:`disk_cover.geo`): ``crs``, the coordinate reference
system the metres are in (a pyproj string such as ``"EPSG:32633"``), and ``no_fly``, the
no-fly zones: polygons, each a list of closed rings (exterior first, then holes) of [x, y]
points, as GeoJSON writes them; no stop may lie inside one and no leg may cross one
(:mod:`disk_cover.geo.zones`).
Duplicate users are legal. The JSON Schema is shipped as ``instance.schema.json``.

Choice (documented in the README): the default region also contains the origin, so that an
instance without a region is never rejected for its origin; an explicit region must contain
the origin and every user.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field, fields
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InstanceError
from disk_cover.files import atomic_write_text
from disk_cover.instance.channel import channel_radius
from disk_cover.instance.validate import (
    crs_string,
    number,
    origin_array,
    pair_list,
    pairs_array,
    plain,
    point_list,
    radii_list,
    region_array,
    user_array,
    user_radii_array,
    vector,
    zone_list,
    zones_tuple,
)
from disk_cover.limits import load_json
from disk_cover.result import readonly

__all__ = ["Instance", "load_instance", "save_instance", "SCHEMA_VERSION", "DEFAULT_ALTITUDE"]

SCHEMA_VERSION = 1
DEFAULT_ALTITUDE = 100.0
_KEYS = (
    "schema",
    "name",
    "users",
    "radius",
    "altitude",
    "origin",
    "region",
    "pairs",
    "radii",
    "channel",
    "crs",
    "no_fly",
)


def _check_header(source: str, data: Any) -> None:
    """A JSON object of known fields with the schema version this toolkit reads."""
    if not isinstance(data, dict):
        raise InstanceError(source, "<top>", data, "an instance must be a JSON object")
    for key in data:
        if key not in _KEYS:
            raise InstanceError(
                source, str(key), data[key], f"unknown field (known: {', '.join(_KEYS)})"
            )
    if "schema" not in data:
        raise InstanceError(source, "schema", None, f"missing required field (use {SCHEMA_VERSION})")
    schema = data["schema"]
    if not (isinstance(schema, int) and not isinstance(schema, bool)) or schema != SCHEMA_VERSION:
        raise InstanceError(
            source, "schema", schema, f"unknown schema version (this toolkit reads {SCHEMA_VERSION})"
        )


def _same_zones(a: tuple[tuple[NDArray[np.float64], ...], ...], b: tuple[tuple[NDArray[np.float64], ...], ...]) -> bool:
    return len(a) == len(b) and all(
        len(za) == len(zb) and all(np.array_equal(ra, rb) for ra, rb in zip(za, zb, strict=True))
        for za, zb in zip(a, b, strict=True)
    )


@dataclass(frozen=True, eq=False)
class Instance:
    """A validated instance: frozen, numpy arrays, metres.

    Attributes
    ----------
    users: (n, 2) float array, w_n.
    radius: the common coverage radius R_C* as given (or derived from ``channel``); None when
        only per-user ``user_radii`` are given.
    altitude: H.
    origin: (2,) the UAV's start.
    region: (4,) [xmin, ymin, xmax, ymax]; its area is S of eq. (9).
    pairs: (p, 2) int array of D2D pairs.
    user_radii: (n,) per-user radii as given, or None.
    channel: the channel parameters as given, or None.
    crs: the coordinate reference system of the metres (a pyproj string), or None.
    no_fly: the no-fly zones, each a tuple of closed rings ((k, 2) arrays, exterior first);
        () for none.
    name: a label.

    Use :attr:`radii` for the radius that applies to each user.
    """

    users: NDArray[np.float64]
    radius: float | None = None
    altitude: float = DEFAULT_ALTITUDE
    origin: NDArray[np.float64] = field(default_factory=lambda: np.zeros(2))
    region: NDArray[np.float64] | None = None
    pairs: NDArray[np.int64] = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))
    user_radii: NDArray[np.float64] | None = None
    channel: dict[str, float] | None = None
    crs: str | None = None
    no_fly: tuple[tuple[NDArray[np.float64], ...], ...] = ()
    name: str = ""
    source: str = field(default="<Instance>", compare=False, repr=False)

    def __post_init__(self) -> None:
        """Check every field (:mod:`disk_cover.instance.validate`) and freeze the arrays."""
        src = self.source
        users = user_array(src, self.users)
        n = users.shape[0]
        altitude = number(src, "altitude", plain(self.altitude), positive=True)
        origin = origin_array(src, self.origin)
        radius = self.radius
        if radius is not None:
            radius = number(src, "radius", plain(radius), positive=True)
        channel = self.channel
        if channel is not None:
            if not isinstance(channel, dict):
                raise InstanceError(src, "channel", channel, "must be an object")
            channel = dict(channel)
            derived = number(src, "radius", channel_radius(channel, altitude, src), positive=True)
            if radius is None:
                radius = derived
        user_radii = self.user_radii
        if user_radii is not None:
            user_radii = user_radii_array(src, user_radii, n)
        elif radius is None:
            raise InstanceError(src, "radius", None, "missing: give radius, channel or radii")
        pairs = pairs_array(src, self.pairs, n)
        region = region_array(src, self.region, users, origin)
        crs = None if self.crs is None else crs_string(src, self.crs)
        no_fly = zones_tuple(src, self.no_fly, origin) if len(self.no_fly) else ()
        set_ = object.__setattr__
        for name, arr in (
            ("users", users),
            ("origin", origin),
            ("region", region),
            ("pairs", pairs),
            ("user_radii", user_radii),
        ):
            # own read-only copy: callers' arrays cannot change the instance
            set_(self, name, None if arr is None else readonly(arr, arr.dtype))
        set_(self, "altitude", altitude)
        set_(self, "radius", radius)
        set_(self, "channel", channel)
        set_(self, "crs", crs)
        set_(self, "no_fly", no_fly)
        set_(self, "name", str(self.name))

    # ----------------------------------------------------------------- derived
    @property
    def n(self) -> int:
        """Number of users N."""
        return int(self.users.shape[0])

    @cached_property
    def radii(self) -> NDArray[np.float64]:
        """(n,) the coverage radius that applies to each user."""
        if self.user_radii is not None:
            return self.user_radii
        assert self.radius is not None
        out = np.full(self.n, self.radius)
        out.setflags(write=False)
        return out

    @cached_property
    def partner(self) -> NDArray[np.int64]:
        """(n,) the D2D partner of each user, -1 for an unpaired user."""
        out = np.full(self.n, -1, dtype=np.int64)
        out[self.pairs[:, 0]] = self.pairs[:, 1]
        out[self.pairs[:, 1]] = self.pairs[:, 0]
        out.setflags(write=False)
        return out

    @property
    def area(self) -> float:
        """S, the area of the region (eq. (9))."""
        r = self.region
        assert r is not None
        return float((r[2] - r[0]) * (r[3] - r[1]))

    @property
    def max_radius(self) -> float:
        return float(self.radii.max())

    # ----------------------------------------------------------- conversions
    @classmethod
    def from_dict(cls, data: Any, *, source: str = "<dict>", name: str = "") -> Instance:
        """Build an instance from a parsed JSON object, checking every field.

        Raises InstanceError naming ``source``, the field and the value.
        """
        _check_header(source, data)
        if "users" not in data:
            raise InstanceError(source, "users", None, "missing required field")
        users = point_list(source, "users", data["users"], 2)
        if users.shape[0] == 0:
            raise InstanceError(source, "users", [], "must hold at least one user")
        if not any(k in data for k in ("radius", "channel", "radii")):
            raise InstanceError(source, "radius", None, "missing: give radius, channel or radii")
        nm = data.get("name", name)
        if not isinstance(nm, str):
            raise InstanceError(source, "name", nm, "must be a string")
        radius = number(source, "radius", data["radius"], positive=True) if "radius" in data else None
        altitude = number(source, "altitude", data.get("altitude", DEFAULT_ALTITUDE), positive=True)
        origin = vector(source, "origin", data["origin"], 2) if "origin" in data else np.zeros(2)
        region = vector(source, "region", data["region"], 4) if "region" in data else None
        pairs = pair_list(source, data.get("pairs", []))
        radii = radii_list(source, data["radii"], users.shape[0]) if "radii" in data else None
        channel = data.get("channel")
        no_fly = zone_list(source, data["no_fly"]) if "no_fly" in data else ()
        return cls(
            users=users,
            radius=radius,
            altitude=altitude,
            origin=origin,
            region=region,
            pairs=pairs,
            user_radii=radii,
            channel=channel,
            crs=data.get("crs"),
            no_fly=no_fly,
            name=nm,
            source=source,
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of this instance; ``Instance.from_dict(i.to_dict()) == i``.

        A radius derived from ``channel`` is not written (the channel says it)."""
        assert self.region is not None
        out: dict[str, Any] = {
            "schema": SCHEMA_VERSION,
            "name": self.name,
            "users": self.users.tolist(),
        }
        if self.radius is not None and self.channel is None:
            out["radius"] = float(self.radius)
        out["altitude"] = float(self.altitude)
        out["origin"] = self.origin.tolist()
        out["region"] = self.region.tolist()
        out["pairs"] = self.pairs.tolist()
        if self.user_radii is not None:
            out["radii"] = self.user_radii.tolist()
        if self.channel is not None:
            out["channel"] = dict(self.channel)
        if self.crs is not None:
            out["crs"] = self.crs
        if self.no_fly:
            out["no_fly"] = [[ring.tolist() for ring in zone] for zone in self.no_fly]
        return out

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Instance):
            return NotImplemented
        for f in fields(self):
            if not f.compare:
                continue
            a, b = getattr(self, f.name), getattr(other, f.name)
            if f.name == "no_fly":
                if not _same_zones(a, b):
                    return False
            elif isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
                if a is None or b is None or a.shape != b.shape or not np.array_equal(a, b):
                    return False
            elif a != b:
                return False
        return True

    __hash__ = None  # type: ignore[assignment]

    def replace(self, **changes: Any) -> Instance:
        """A copy with some fields changed, validated again."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        if "users" in changes and "region" not in changes and self.region is not None:
            values["region"] = None
        values.update(changes)
        return Instance(**values)

    def __repr__(self) -> str:
        r = f"R={self.radius:g}" if self.radius is not None else "per-user radii"
        return f"Instance(name={self.name!r}, n={self.n}, pairs={len(self.pairs)}, {r}, H={self.altitude:g})"


def load_instance(path: str | os.PathLike[str]) -> Instance:
    """Read and validate an instance file within the caps of :mod:`disk_cover.limits`
    (:func:`~disk_cover.limits.load_json`). Raises InstanceError naming the file."""
    return Instance.from_dict(load_json(path), source=str(path), name=Path(path).stem)


def save_instance(instance: Instance, path: str | os.PathLike[str]) -> None:
    """Write an instance as JSON, atomically: the file is either the whole instance or
    untouched (a temporary file in the same folder is renamed over it)."""
    atomic_write_text(path, json.dumps(instance.to_dict(), allow_nan=False) + "\n")
