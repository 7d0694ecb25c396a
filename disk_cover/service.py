"""Service models: how a trajectory's points serve users, and how that is checked.

A service model says two things, each on one side of the solver / checker line:

``place``   (solver side) the points of the trajectory, origin excluded, for a fly-by
            polyline that meets a disk of every target group; flying through them must
            never be longer than the polyline. :func:`disk_cover.shortest_trajectory`
            finds the polyline once (the CETSP search) and asks the model for the points.
``served``  (checker side) which users a trajectory serves directly, from coordinates and
            nothing else; :func:`disk_cover.check_trajectory` applies the D2D rule (a user
            is also served when its partner is) after it. The built-in models call the
            independent checkers (:func:`disk_cover.verify`, the leg distances of
            :mod:`disk_cover.verify_trajectory`), which share no code with ``place``.
``route_serves``  True when the points placed on a polyline that serves every user
            serve every user too (fly-by: the points are the polyline's own turning
            points), so the coreset growth (:mod:`disk_cover.path.coreset`) need not check
            them a second time; False when they must be checked (hover).

The built-in models:

hover   the paper's model: a user is served only while the UAV hovers at a stop point
        within its radius. ``place``: :func:`disk_cover.path.hover.hover_stops`.
flyby   the close-enough TSP: a user is served when any leg passes within its radius.
        ``place``: the polyline's turning points.

A third model joins with :func:`register_service` (any object with the attributes of
:class:`ServiceModel`); every public ``service="..."`` keyword then accepts its name, and an
unknown name is refused with the list of known ones (:func:`service_model`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import ParameterError
from disk_cover.geometry import turning_points

if TYPE_CHECKING:  # annotations only: disk_cover.path imports this module
    from disk_cover.instance.model import Instance
    from disk_cover.path.targets import Targets

__all__ = [
    "ServiceModel", "Hover", "Flyby", "register_service", "service_model", "service_names",
]  # fmt: skip


@runtime_checkable
class ServiceModel(Protocol):
    """How points serve users (see the module doc)."""

    @property
    def name(self) -> str: ...

    @property
    def route_serves(self) -> bool: ...

    def place(self, targets: Targets, vertices: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
        """(m, 2) points, origin excluded, for the polyline ``vertices`` (origin first, and
        last when ``closed``) that meets a disk of every group of ``targets``."""
        ...

    def served(
        self, instance: Instance, points: NDArray[np.float64], vertices: NDArray[np.float64],
        tol: float,
    ) -> NDArray[np.bool_]:
        """(n,) which users the trajectory through ``points`` (``vertices``: with the
        origin) serves directly, each within its radius + ``tol``."""
        ...


@dataclass(frozen=True)
class Hover:
    """Users are served while the UAV hovers at a stop within their radius."""

    name: str = "hover"
    route_serves: bool = False

    def place(self, targets: Targets, vertices: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
        from disk_cover.path.hover import hover_stops

        return hover_stops(targets, vertices)

    def served(
        self, instance: Instance, points: NDArray[np.float64], vertices: NDArray[np.float64],
        tol: float,
    ) -> NDArray[np.bool_]:
        from disk_cover.verify import verify

        return np.array(verify(instance, points, d2d=False, tol=tol).served, dtype=bool)


@dataclass(frozen=True)
class Flyby:
    """Users are served when a leg passes within their radius (the close-enough TSP)."""

    name: str = "flyby"
    route_serves: bool = True

    def place(self, targets: Targets, vertices: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
        inner = vertices[1:-1] if closed else vertices[1:]
        return turning_points(targets.origin, inner, closed)

    def served(
        self, instance: Instance, points: NDArray[np.float64], vertices: NDArray[np.float64],
        tol: float,
    ) -> NDArray[np.bool_]:
        from disk_cover.verify_trajectory import served_by_legs

        return served_by_legs(instance.users, instance.radii + tol, vertices)


_MODELS: dict[str, ServiceModel] = {}


def register_service(model: ServiceModel) -> None:
    """Make ``model`` known by its name (a new name, or a replacement of the same name)."""
    if not isinstance(model, ServiceModel):
        raise ParameterError("model", model, "must have name, route_serves, place and served")
    if not isinstance(model.name, str) or not model.name:
        raise ParameterError("model.name", model.name, "must be a non-empty string")
    _MODELS[model.name] = model


def service_names() -> tuple[str, ...]:
    """The names of the known service models, in registration order."""
    return tuple(_MODELS)


def service_model(name: object) -> ServiceModel:
    """The model called ``name``; ParameterError (with the known names) otherwise."""
    if isinstance(name, str) and name in _MODELS:
        return _MODELS[name]
    raise ParameterError("service", name, f"unknown service model (known: {', '.join(_MODELS)})")


register_service(Hover())
register_service(Flyby())
