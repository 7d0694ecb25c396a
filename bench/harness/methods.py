"""The plan methods: one public registry, one signature for built-in and third-party alike.

A method is a function::

    f(instance, *, d2d: bool, seed: int, time_limit: float | None) -> stops | object

returning either an (m, 2) array of stop points (SPs), or an object with ``.stops`` and
optionally ``.order`` (its own visiting order, a permutation of range(m)), ``.bound`` (a
lower bound on the SP count it claims), ``.status`` (a :class:`disk_cover.Status`) and
``.note``. A method only proposes: whether its SPs serve every user is decided afterwards
by :func:`disk_cover.verify`, and the proven bounds they are held against come from
:mod:`bench.harness.lower_bound`, never from a method. A bound claimed by a method other than the
built-in exact MILP and ``fast`` (whose bounds this toolkit proves) is shown as a claim and
checked, never used as a reference.

Methods join by name: :func:`register` in code, ``--method NAME=MODULE:FUNCTION`` at the
command line (:func:`resolve`), or an entry point in the group ``uav_disk_cover.methods``
of an installed package (``[project.entry-points."uav_disk_cover.methods"] mine =
"pkg.mod:func"``). An unknown name is refused with the list of known ones.
"""

from __future__ import annotations

import importlib
import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance
from disk_cover.status import Status

__all__ = ["Cover", "METHODS", "BUILTIN", "Method", "MethodSpec", "ENTRY_POINT_GROUP",
           "MAX_METHOD_STOPS", "as_cover", "grid_spacing_for", "known_methods", "register",
           "resolve", "run_method"]

ENTRY_POINT_GROUP = "uav_disk_cover.methods"
MAX_METHOD_STOPS = 200_000
"""The most SPs a method may return (bench.compare paths and refines every plan: beyond this
a plan is refused as FAILED rather than let the path search run without bound)."""


class Method(Protocol):
    def __call__(
        self, instance: Instance, *, d2d: bool, seed: int, time_limit: float | None
    ) -> Any: ...


@dataclass(frozen=True)
class Cover:
    """What one method returned for one (instance, mode), normalised.

    stops: (m, 2) SPs, in the method's own visiting order when ``own_order``.
    own_order: True when the method gave a visiting order (its own trajectory); False for
        bare SP sets (pathed by the bench; their "own" path is the nearest-SP rule).
    status: the method's own status (FEASIBLE when it said none).
    bound: a lower bound on the SP count: proven (``bound_proven``) for the built-in MILP
        and fast cover, else the method's claim, or None. The grid MILP's bound bounds the
        grid problem only and is never reported here.
    bound_proven: whether this toolkit proves ``bound``.
    runtime: seconds.
    note: anything worth a word in the table (a time limit hit, a bound of the grid only).
    length_bound: a proven lower bound (metres) on the length of any open trajectory from the
        origin that serves every user in this mode (the trajectory method's, re-derived from
        its certificate by ``check_length_bound``), or None.
    """

    stops: NDArray[np.float64]
    own_order: bool
    status: Status
    bound: float | None
    runtime: float
    note: str = ""
    length_bound: float | None = None
    bound_proven: bool = False


@dataclass(frozen=True)
class MethodSpec:
    """A registered method: its name, the function, where it came from (``builtin``,
    ``MODULE:FUNCTION`` or ``entry point pkg:func``) and whether its bound is proven here."""

    name: str
    func: Method
    origin: str
    proves_bound: bool = False


def _as_stops(name: str, value: Any) -> NDArray[np.float64]:
    arr = np.asarray(value, dtype=np.float64)
    if arr.size == 0:
        arr = arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ParameterError(f"method {name}", f"shape {arr.shape}", "must return (m, 2) stops")
    if arr.shape[0] > MAX_METHOD_STOPS:
        raise ParameterError(f"method {name}", f"{arr.shape[0]} stops", f"at most {MAX_METHOD_STOPS}")
    if not np.isfinite(arr).all():
        raise ParameterError(f"method {name}", "a NaN or infinite coordinate", "stops must be finite")
    return arr


def _as_order(name: str, value: Any, m: int) -> NDArray[np.int64]:
    order = np.asarray(value)
    if order.shape != (m,) or not np.issubdtype(order.dtype, np.integer) or (
        m and (np.sort(order) != np.arange(m)).any()
    ):
        raise ParameterError(f"method {name}", "its order", f"must be a permutation of range({m})")
    return order.astype(np.int64)


def as_cover(name: str, output: Any, runtime: float, *, proves_bound: bool = False) -> Cover:
    """Normalise a method's output; ParameterError (the method's name) when malformed."""
    if isinstance(output, Cover):
        return output
    if hasattr(output, "stops"):
        stops = _as_stops(name, output.stops)
        order = getattr(output, "order", None)
        own = order is not None
        if own:
            stops = stops[_as_order(name, order, stops.shape[0])]
        bound = getattr(output, "bound", None)
        if bound is not None and not (isinstance(bound, (int, float)) and math.isfinite(bound)):
            raise ParameterError(f"method {name}", bound, "its bound must be a finite number")
        status = getattr(output, "status", Status.FEASIBLE)
        status = status if isinstance(status, Status) else Status.FEASIBLE
        note = str(getattr(output, "note", "") or "")
        return Cover(stops, own, status, None if bound is None else float(bound), runtime, note,
                     bound_proven=proves_bound and bound is not None)
    return Cover(_as_stops(name, output), False, Status.FEASIBLE, None, runtime)


def grid_spacing_for(instance: Instance) -> float:
    """The grid MILP's spacing in the comparison: R / 4 of the smallest radius (a 2 km square
    with R = 400 m gives a 21 x 21 grid)."""
    return float(instance.radii.min()) / 4.0


# --------------------------------------------------------------------------- built-ins
def _milp(candidates: str) -> Method:
    def milp(instance: Instance, *, d2d: bool, seed: int, time_limit: float | None) -> Cover:
        from disk_cover.cover.milp import solve_milp

        spacing = grid_spacing_for(instance) if candidates == "grid" else None
        res = solve_milp(instance, candidates=candidates, grid_spacing=spacing, d2d=d2d,
                         time_limit=time_limit)
        bound = float(res.bound) if res.bound_scope == "P1" and res.bound is not None else None
        note = "" if candidates == "exact" else f"grid {spacing:g} m; OPTIMAL for the grid only"
        if res.status is Status.TIME_LIMIT:
            note = (note + "; " if note else "") + "time limit"
        stops = np.asarray(res.stops, dtype=np.float64).reshape(-1, 2)
        return Cover(stops, False, res.status, bound, res.runtime, note,
                     bound_proven=bound is not None)

    return milp


def kmeans(instance: Instance, *, d2d: bool, seed: int, time_limit: float | None) -> Cover:
    """The paper's K-means plan (heuristics.kmeans_plan), its own trajectory."""
    import heuristics

    t0 = time.perf_counter()
    plan = heuristics.kmeans_plan(instance, d2d=d2d, seed=seed, time_limit=time_limit)
    return _from_plan(plan, t0)


def strip(instance: Instance, *, d2d: bool, seed: int, time_limit: float | None) -> Cover:
    """The strip-based waypoints of the paper's benchmark [7] (a strict cover in both modes)."""
    import heuristics

    t0 = time.perf_counter()
    return _from_plan(heuristics.strip_plan(instance), t0, "strict cover" if d2d else "")


def greedy(instance: Instance, *, d2d: bool, seed: int, time_limit: float | None) -> Cover:
    """Greedy set cover with the nearest-next path (heuristics.greedy_plan)."""
    import heuristics

    t0 = time.perf_counter()
    return _from_plan(heuristics.greedy_plan(instance, d2d=d2d), t0)


def _from_plan(plan: Any, t0: float, note: str = "") -> Cover:
    """A heuristic's Plan (its stops in its own order) as a Cover, timed from ``t0``."""
    if plan.params.get("cut_by_time"):
        note = f"time limit at K = {plan.params['K']}"
    return Cover(np.asarray(plan.stops, dtype=np.float64), True, plan.status, None,
                 time.perf_counter() - t0, note)


def fast(instance: Instance, *, d2d: bool, seed: int, time_limit: float | None) -> Cover:
    """disk_cover.fast_cover: a verified cover with its proven bound."""
    from disk_cover.cover.fast import fast_cover

    res = fast_cover(instance, d2d=d2d, time_limit=time_limit, seed=seed)
    note = "time limit" if res.status is Status.TIME_LIMIT else ""
    return Cover(np.asarray(res.stops, dtype=np.float64), False, res.status, float(res.bound),
                 res.runtime, note, bound_proven=True)


def trajectory(instance: Instance, *, d2d: bool, seed: int, time_limit: float | None) -> Cover:
    """The shortest hover trajectory (open) of disk_cover.shortest_trajectory, its stops in
    visiting order, with its proven length bound."""
    from disk_cover.path.trajectory import shortest_trajectory

    res = shortest_trajectory(instance, service="hover", d2d=d2d, closed=False,
                              time_limit=time_limit, seed=seed)
    note = "time limit" if res.status is Status.TIME_LIMIT else ""
    stops = np.asarray(res.points, dtype=np.float64)
    return Cover(stops, True, res.status, None, res.runtime, note, length_bound=res.bound)


BUILTIN: dict[str, MethodSpec] = {
    spec.name: spec
    for spec in (
        MethodSpec("milp-exact", _milp("exact"), "builtin", True),
        MethodSpec("milp-grid", _milp("grid"), "builtin"),
        MethodSpec("kmeans", kmeans, "builtin"),
        MethodSpec("strip", strip, "builtin"),
        MethodSpec("greedy", greedy, "builtin"),
        MethodSpec("fast", fast, "builtin", True),
        MethodSpec("trajectory", trajectory, "builtin"),
    )
}
"""The built-in methods, in the table's order."""

METHODS: dict[str, MethodSpec] = dict(BUILTIN)
"""Every method known in this process: the built-ins and what :func:`register` added."""

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}$")


def register(name: str, func: Method, *, origin: str = "register") -> MethodSpec:
    """Add a method under ``name`` (letters, digits, ``_ . + -``; not a built-in's name)."""
    if not _NAME.match(name):
        raise ParameterError("method name", name, "letters, digits and _ . + - only, at most 64")
    if name in BUILTIN:
        raise ParameterError("method name", name, "is a built-in method's name")
    if not callable(func):
        raise ParameterError(f"method {name}", func, "must be callable")
    spec = MethodSpec(name, func, origin)
    METHODS[name] = spec
    return spec


def _entry_points() -> dict[str, str]:
    return {ep.name: ep.value for ep in entry_points(group=ENTRY_POINT_GROUP)}


def known_methods() -> list[str]:
    """Every name :func:`resolve` accepts without ``=``: registered and installed."""
    return [*METHODS, *(n for n in _entry_points() if n not in METHODS)]


def _load_target(option: str, target: str) -> Callable[..., Any]:
    module_name, sep, attr = target.partition(":")
    if not sep or not module_name or not attr:
        raise ParameterError(option, target, "must be MODULE:FUNCTION")
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # an import error of the user's module is bad input here
        raise ParameterError(option, target, f"cannot import {module_name}: "
                             f"{type(exc).__name__}: {exc}") from None
    func = module
    for part in attr.split("."):
        func = getattr(func, part, None)  # type: ignore[assignment]
        if func is None:
            raise ParameterError(option, target, f"{module_name} has no {attr}")
    if not callable(func):
        raise ParameterError(option, target, "is not callable")
    return func


def resolve(text: str, option: str = "--method") -> MethodSpec:
    """``NAME`` (a known method) or ``NAME=MODULE:FUNCTION`` (imported and registered)."""
    name, sep, target = text.partition("=")
    name = name.strip()
    if sep:
        func = _load_target(option, target.strip())
        if name in METHODS and METHODS[name].origin == target.strip():
            return METHODS[name]
        return register(name, func, origin=target.strip())
    if name in METHODS:
        return METHODS[name]
    installed = _entry_points()
    if name in installed:
        return register(name, _load_target(option, installed[name]),
                        origin=f"entry point {installed[name]}")
    raise ParameterError(option, text, f"unknown method (known: {', '.join(known_methods())}; "
                         "or NAME=MODULE:FUNCTION)")


def run_method(name: str, instance: Instance, d2d: bool, time_limit: float | None,
               seed: int = 0) -> Cover:
    """Run the method ``name`` and normalise what it returns (its runtime measured here when
    the method does not give one)."""
    spec = METHODS[name]
    t0 = time.perf_counter()
    out = spec.func(instance, d2d=d2d, seed=seed, time_limit=time_limit)
    return as_cover(name, out, time.perf_counter() - t0, proves_bound=spec.proves_bound)
