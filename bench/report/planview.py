"""One saved plan file, as the plan viewer draws it.

The plan file format (disk_cover's plan files; ``bench.compare`` writes one per
(instance, method, mode) to ``DIR/plans/<instance>__<method>__<mode>.json``):

    {"schema": 1, "stops": [[x, y], ...], "order": [i, ...], "mode": "strict" | "d2d",
     "method": str, "instance": {"name", "file", "sha256"}, "service": "hover" | "flyby",
     "refined": [[x, y], ...], "hover_s": [s, ...] or s, "meta": {...},
     "routes": [[[x, y], ...], ...], "no_fly": [[[x, y], ...], ...]}

``stops`` are the method's SPs; ``order`` its own visiting order (absent: as listed);
``refined`` the SPs the run flew and priced, in visiting order (absent: the stops in their
order); ``hover_s`` the hover seconds per flown stop (one number: every stop);
``routes`` a fleet's routes, one polyline per UAV, and ``no_fly`` polygons, both optional
and drawn when present. The instance, method and mode come from the file's fields, else
from its name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InstanceError

__all__ = ["PlanView", "read_plan", "points", "polylines"]


@dataclass(frozen=True)
class PlanView:
    """A plan file's content (see the module notes); arrays are (m, 2) float."""

    source: Path
    instance: str
    method: str
    mode: str
    stops: NDArray[np.float64]
    order: NDArray[np.int64]
    refined: NDArray[np.float64] | None = None
    hover_s: NDArray[np.float64] | None = None
    service: str = "hover"
    routes: tuple[NDArray[np.float64], ...] = ()
    no_fly: tuple[NDArray[np.float64], ...] = ()
    instance_file: str | None = None
    instance_sha256: str | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def own(self) -> NDArray[np.float64]:
        """The method's own trajectory: its stops in its own order."""
        return self.stops[self.order]

    @property
    def flown(self) -> NDArray[np.float64]:
        """The stops the run flew and priced, in visiting order."""
        return self.refined if self.refined is not None else self.own


def points(source: str, name: str, value: Any) -> NDArray[np.float64]:
    """An (m, 2) array of finite numbers, or InstanceError naming ``name``."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InstanceError(source, name, value, "must be a list of [x, y] numbers") from None
    if arr.size == 0:
        return np.zeros((0, 2))
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InstanceError(source, name, value, "must be a list of [x, y] numbers")
    if not np.isfinite(arr).all():
        i = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise InstanceError(source, f"{name}[{i}]", arr[i].tolist(), "must be finite")
    return arr


def polylines(source: str, name: str, value: Any) -> tuple[NDArray[np.float64], ...]:
    """A list of polylines (each a list of [x, y]), or InstanceError naming ``name``."""
    if value is None:
        return ()
    if not isinstance(value, list):
        raise InstanceError(source, name, value, "must be a list of lists of [x, y]")
    return tuple(points(source, f"{name}[{i}]", v) for i, v in enumerate(value))


def _order(source: str, value: Any, m: int) -> NDArray[np.int64]:
    if value is None:
        return np.arange(m, dtype=np.int64)
    if not isinstance(value, list) or sorted(value) != list(range(m)):
        raise InstanceError(source, "order", value, f"must be a permutation of range({m})")
    return np.asarray(value, dtype=np.int64)


def _hover(source: str, value: Any, m: int) -> NDArray[np.float64] | None:
    if value is None:
        return None
    arr = np.asarray(value, dtype=np.float64) if isinstance(value, list | int | float) else None
    if arr is not None and arr.ndim == 0:
        arr = np.full(m, float(arr))
    if arr is None or arr.shape != (m,) or not (np.isfinite(arr) & (arr >= 0)).all():
        raise InstanceError(source, "hover_s", value, f"must be a number >= 0 or {m} of them (one per flown stop)")
    return arr


def _dict(value: Any) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _names(path: Path, data: dict[str, Any]) -> tuple[str, str, str]:
    parts = path.stem.split("__")
    inst = _dict(data.get("instance"))
    name = inst.get("name") or (parts[0] if len(parts) == 3 else None)
    method = data.get("method") or (parts[1] if len(parts) == 3 else None)
    mode = data.get("mode") or (parts[2] if len(parts) == 3 else None)
    for key, value in (("instance.name", name), ("method", method), ("mode", mode)):
        if not isinstance(value, str) or not value:
            raise InstanceError(str(path), key, value, "missing (and the file is not named <instance>__<method>__<mode>.json)")
    return str(name), str(method), str(mode)


def read_plan(path: Path) -> PlanView:
    """One plan file, checked (see the module notes)."""
    import json

    source = str(path)
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InstanceError(source, "<top>", None, f"cannot read a plan file ({exc})") from None
    if not isinstance(data, dict):
        raise InstanceError(source, "<top>", data, "a plan file must be a JSON object")
    if data.get("schema") != 1:
        raise InstanceError(source, "schema", data.get("schema"), "must be 1")
    if "stops" not in data:
        raise InstanceError(source, "stops", None, "missing required field")
    stops = points(source, "stops", data["stops"])
    order = _order(source, data.get("order"), stops.shape[0])
    refined = None if data.get("refined") is None else points(source, "refined", data["refined"])
    flown = refined if refined is not None else stops
    inst = _dict(data.get("instance"))
    instance, method, mode = _names(Path(path), data)
    meta = _dict(data.get("meta"))
    return PlanView(
        source=Path(path),
        instance=instance,
        method=method,
        mode=mode,
        stops=stops,
        order=order,
        refined=refined,
        hover_s=_hover(source, data.get("hover_s"), flown.shape[0]),
        service=str(data.get("service") or "hover"),
        routes=polylines(source, "routes", data.get("routes")),
        no_fly=polylines(source, "no_fly", data.get("no_fly")),
        instance_file=inst.get("file") if isinstance(inst.get("file"), str) else None,
        instance_sha256=inst.get("sha256") if isinstance(inst.get("sha256"), str) else None,
        meta=meta,
    )
