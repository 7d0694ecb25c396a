"""One saved plan file, as the plan viewer draws it.

A plan file is read by :func:`disk_cover.planfile.plan_from_dict` (the toolkit's one reader;
the format is in docs/formats.md), after the two optional drawing keys that other parts of
the toolkit may add are taken out and checked here: ``routes``, a fleet's routes, one
polyline ``[[x, y], ...]`` per UAV, and ``no_fly``, polygons ``[[x, y], ...]``. The plan's
own path is its stops in its own ``order`` (absent: none, and ``own`` is None: the run stood
the nearest-SP rule in for it); the flown path is ``refined`` (absent: the own path, or the
stops as listed). The instance, method and mode come from the file's fields, else from its
name, ``<instance>__<method>__<mode>.json`` as bench.compare writes it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InstanceError
from disk_cover.instance.validate import point_list
from disk_cover.planfile import PlanFile, plan_from_dict

__all__ = ["DRAWING_KEYS", "PlanView", "read_plan", "polylines"]

DRAWING_KEYS = ("routes", "no_fly")
"""Optional plan-file keys the viewer draws when present."""


@dataclass(frozen=True)
class PlanView:
    """A plan file's content (see the module notes); arrays are (m, 2) float."""

    source: Path
    instance: str
    method: str
    mode: str
    plan: PlanFile
    hover_s: NDArray[np.float64] | None = None
    routes: tuple[NDArray[np.float64], ...] = ()
    no_fly: tuple[NDArray[np.float64], ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def service(self) -> str:
        return self.plan.service

    @property
    def own(self) -> NDArray[np.float64] | None:
        """The plan's own path: its stops in its own order, or None when it has none."""
        return None if self.plan.order is None else self.plan.own_stops

    @property
    def flown(self) -> NDArray[np.float64]:
        """The stops the run flew and priced, in visiting order."""
        return self.plan.refined if self.plan.refined is not None else self.plan.own_stops

    @property
    def instance_file(self) -> str | None:
        return self.plan.instance.get("file")

    @property
    def instance_sha256(self) -> str | None:
        return self.plan.instance.get("sha256")


def polylines(source: str, name: str, value: Any) -> tuple[NDArray[np.float64], ...]:
    """A list of polylines (each a list of [x, y]), or InstanceError naming ``name``."""
    if value is None:
        return ()
    if not isinstance(value, list):
        raise InstanceError(source, name, value, "must be a list of lists of [x, y]")
    return tuple(point_list(source, f"{name}[{i}]", v, 2) for i, v in enumerate(value))


def _hover(source: str, plan: PlanFile, m: int) -> NDArray[np.float64] | None:
    if plan.hover_s is None:
        return None
    arr = np.broadcast_to(np.asarray(plan.hover_s, dtype=np.float64), (m,)) if np.ndim(plan.hover_s) == 0 else np.asarray(plan.hover_s)
    if arr.shape != (m,):
        raise InstanceError(source, "hover_s", f"{arr.size} values", f"must be one number or {m} (one per flown stop)")
    return np.asarray(arr, dtype=np.float64)


def _dict(value: Any) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _names(path: Path, plan: PlanFile) -> tuple[str, str, str]:
    parts = path.stem.split("__")
    named = len(parts) == 3
    name = plan.instance.get("name") or (parts[0] if named else None)
    method = plan.method or (parts[1] if named else None)
    mode = plan.mode or (parts[2] if named else None)
    for key, value in (("instance.name", name), ("method", method), ("mode", mode)):
        if not isinstance(value, str) or not value:
            raise InstanceError(str(path), key, value, "missing (and the file is not named <instance>__<method>__<mode>.json)")
    return str(name), str(method), str(mode)


def read_plan(path: Path) -> PlanView:
    """One plan file, checked (see the module notes)."""
    from bench.report.load import read_json

    source = str(path)
    data = read_json(Path(path))
    drawing = {k: data.pop(k) for k in DRAWING_KEYS if isinstance(data, dict) and k in data}
    plan = plan_from_dict(data, source=source)
    instance, method, mode = _names(Path(path), plan)
    flown = plan.refined if plan.refined is not None else plan.stops
    return PlanView(
        source=Path(path),
        instance=instance,
        method=method,
        mode=mode,
        plan=plan,
        hover_s=_hover(source, plan, flown.shape[0]),
        routes=polylines(source, "routes", drawing.get("routes")),
        no_fly=polylines(source, "no_fly", drawing.get("no_fly")),
        meta=dict(plan.meta),
    )
