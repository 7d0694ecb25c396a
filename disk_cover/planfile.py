"""Plan files: the stops of a plan, made here or elsewhere, in one versioned JSON format.

A plan file is a JSON object, in the metres of its instance's frame::

    {"schema": 1, "format": "uav-disk-cover-plan",
     "stops": [[x, y], ...],          # required: the stop points (SPs)
     "order": [i, ...],               # optional: the method's own visiting order, a
                                      #   permutation of range(len(stops)); absent: none
     "mode": "strict" | "d2d",        # optional: the coverage mode the plan is meant for
     "method": str,                   # optional: who made it
     "instance": {"name": str, "file": str, "sha256": str},   # optional, each key optional
     "service": "hover" | "flyby",    # optional (default hover)
     "refined": [[x, y], ...],        # optional: the toolkit-refined SPs in visiting order
     "hover_s": s | [s, ...],         # optional: hover seconds (one, or one per refined SP)
     "meta": {...}}                   # optional, free-form (status, bound, runtime, ...)

Only ``schema`` and ``stops`` are required, so a plan made in MATLAB is ``{"schema": 1,
"stops": [[...], ...]}``. Without ``order`` a plan has no path of its own: the toolkit paths
it (the nearest-SP rule for its "own" length, then its best path and refinement). Unknown
top-level keys are refused (a typo such as ``"stop"`` must not pass as an empty plan); put
anything else in ``meta``. ``bench.compare`` writes one such file per scored (instance,
method, mode) to ``DIR/plans/``, and ``python -m disk_cover score INSTANCE PLAN`` re-scores
it.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import InstanceError
from disk_cover.files import atomic_write_text
from disk_cover.instance.validate import is_number, point_list

__all__ = ["PLAN_SCHEMA", "PlanFile", "load_plan", "plan_from_dict", "plan_record", "save_plan",
           "file_sha256", "MAX_PLAN_STOPS"]

PLAN_SCHEMA = 1
FORMAT = "uav-disk-cover-plan"
MODES = ("strict", "d2d")
SERVICES = ("hover", "flyby")
MAX_PLAN_STOPS = 1_000_000
"""The most stops a plan file may hold (a plan is scored in memory: 10^6 stops is 16 MB)."""
_KEYS = ("schema", "format", "stops", "order", "mode", "method", "instance", "service",
         "refined", "hover_s", "meta")


@dataclass(frozen=True)
class PlanFile:
    """One plan as read from or written to a plan file (see the module's docstring).

    stops: (m, 2) SPs. order: the own visiting order, or None. mode, method, service: as in
    the file (None when absent; service defaults to "hover"). instance: the instance's name,
    file and sha256 as far as the file says. refined: (k, 2) refined SPs in visiting order,
    or None. hover_s: float, (k,) array or None. meta: free-form.
    """

    stops: NDArray[np.float64]
    order: NDArray[np.int64] | None = None
    mode: str | None = None
    method: str | None = None
    instance: Mapping[str, str] = field(default_factory=dict)
    service: str = "hover"
    refined: NDArray[np.float64] | None = None
    hover_s: float | NDArray[np.float64] | None = None
    meta: Mapping[str, Any] = field(default_factory=dict)

    @property
    def own_stops(self) -> NDArray[np.float64]:
        """The stops in the plan's own visiting order (as listed when it has none)."""
        return self.stops if self.order is None else self.stops[self.order]


def _order(source: str, value: Any, m: int) -> NDArray[np.int64]:
    if not isinstance(value, list) or len(value) != m:
        raise InstanceError(source, "order", value, f"must be a list of {m} stop indices")
    for i, v in enumerate(value):
        if not (isinstance(v, int) and not isinstance(v, bool)) or not 0 <= v < m:
            raise InstanceError(source, f"order[{i}]", v, f"must be an integer in [0, {m})")
    arr = np.asarray(value, dtype=np.int64)
    if np.unique(arr).size != m:
        dup = int(arr[np.flatnonzero(np.bincount(arr, minlength=m) > 1)[0]])
        raise InstanceError(source, "order", value, f"must be a permutation (stop {dup} twice)")
    return arr


def _choice(source: str, name: str, value: Any, known: tuple[str, ...]) -> str:
    if value not in known:
        raise InstanceError(source, name, value, f"must be one of {', '.join(known)}")
    return str(value)


def _stops(source: str, name: str, value: Any) -> NDArray[np.float64]:
    if isinstance(value, list) and len(value) > MAX_PLAN_STOPS:
        raise InstanceError(source, name, f"{len(value)} stops", f"at most {MAX_PLAN_STOPS}")
    return point_list(source, name, value, 2)


def _hover(source: str, value: Any) -> float | NDArray[np.float64]:
    if is_number(value):
        if not (math.isfinite(value) and value >= 0):
            raise InstanceError(source, "hover_s", value, "must be a number >= 0 (seconds)")
        return float(value)
    if not isinstance(value, list):
        raise InstanceError(source, "hover_s", value, "must be a number or a list of numbers")
    for i, v in enumerate(value):
        if not is_number(v) or not (math.isfinite(v) and v >= 0):
            raise InstanceError(source, f"hover_s[{i}]", v, "must be a number >= 0 (seconds)")
    return np.asarray(value, dtype=np.float64)


def _instance_ref(source: str, value: Any) -> dict[str, str]:
    if not isinstance(value, dict):
        raise InstanceError(source, "instance", value, "must be an object")
    for key, v in value.items():
        if key not in ("name", "file", "sha256") or not isinstance(v, str):
            raise InstanceError(source, f"instance.{key}", v,
                                "known keys: name, file, sha256, each a string")
    return dict(value)


def plan_from_dict(data: Any, *, source: str = "<dict>") -> PlanFile:
    """A PlanFile from parsed JSON; InstanceError naming ``source``, the field and the value."""
    if not isinstance(data, dict):
        raise InstanceError(source, "<top>", data, "a plan must be a JSON object")
    for key in data:
        if key not in _KEYS:
            raise InstanceError(source, str(key), data[key],
                                f"unknown field (known: {', '.join(_KEYS)}; free-form goes in meta)")
    if data.get("schema") != PLAN_SCHEMA:
        raise InstanceError(source, "schema", data.get("schema"), f"must be {PLAN_SCHEMA}")
    if "format" in data and data["format"] != FORMAT:
        raise InstanceError(source, "format", data["format"], f"must be {FORMAT!r}")
    if "stops" not in data:
        raise InstanceError(source, "stops", None, "missing required field")
    stops = _stops(source, "stops", data["stops"])
    meta = data.get("meta", {})
    if not isinstance(meta, dict):
        raise InstanceError(source, "meta", meta, "must be an object")
    return PlanFile(
        stops=stops,
        order=None if data.get("order") is None else _order(source, data["order"], len(stops)),
        mode=None if data.get("mode") is None else _choice(source, "mode", data["mode"], MODES),
        method=None if data.get("method") is None else str(data["method"]),
        instance=_instance_ref(source, data.get("instance", {})),
        service=_choice(source, "service", data.get("service", "hover"), SERVICES),
        refined=None if data.get("refined") is None else _stops(source, "refined", data["refined"]),
        hover_s=None if data.get("hover_s") is None else _hover(source, data["hover_s"]),
        meta=meta,
    )


def load_plan(path: str | os.PathLike[str]) -> PlanFile:
    """Read and validate a plan file; InstanceError naming the file, the field and the value."""
    from disk_cover.instance.model import parse_json_text

    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InstanceError(source, "<file>", source,
                            f"cannot read: {getattr(exc, 'strerror', None) or exc}") from None
    return plan_from_dict(parse_json_text(source, text), source=source)


def _points(a: NDArray[np.float64]) -> list[list[float]]:
    return [[float(x), float(y)] for x, y in np.asarray(a, dtype=np.float64).reshape(-1, 2)]


def plan_record(plan: PlanFile) -> dict[str, Any]:
    """The plan as the JSON object of the format (absent fields left out)."""
    out: dict[str, Any] = {"schema": PLAN_SCHEMA, "format": FORMAT, "stops": _points(plan.stops)}
    if plan.order is not None:
        out["order"] = [int(i) for i in plan.order]
    for key in ("mode", "method"):
        if getattr(plan, key) is not None:
            out[key] = getattr(plan, key)
    if plan.instance:
        out["instance"] = dict(plan.instance)
    out["service"] = plan.service
    if plan.refined is not None:
        out["refined"] = _points(plan.refined)
    if plan.hover_s is not None:
        h = plan.hover_s
        out["hover_s"] = float(h) if isinstance(h, float) else [float(v) for v in h]
    if plan.meta:
        out["meta"] = dict(plan.meta)
    return out


def save_plan(path: str | os.PathLike[str], plan: PlanFile) -> None:
    """Write ``plan`` atomically (the file is the whole plan or untouched)."""
    atomic_write_text(path, json.dumps(plan_record(plan), allow_nan=False) + "\n")


def file_sha256(path: str | os.PathLike[str]) -> str:
    """The sha256 of a file's bytes, hex."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()
