"""Service models (disk_cover.service): the registry, the refusal of unknown names, and a
third model joining in one place."""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import disk_cover.service as service
from disk_cover import Instance, ParameterError, check_trajectory, shortest_trajectory
from disk_cover.service import Flyby, Hover, register_service, service_model, service_names

ROOT = Path(__file__).resolve().parents[2]


def test_the_built_in_models() -> None:
    assert service_names()[:2] == ("hover", "flyby")
    assert isinstance(service_model("hover"), Hover) and isinstance(service_model("flyby"), Flyby)
    assert not service_model("hover").route_serves and service_model("flyby").route_serves


@pytest.mark.parametrize("bad", ["walk", "", None, 3])
def test_an_unknown_name_is_refused_with_the_known_ones(bad: object) -> None:
    with pytest.raises(ParameterError, match="known: hover, flyby"):
        service_model(bad)
    inst = Instance(users=[[10.0, 0.0]], radius=1.0)
    with pytest.raises(ParameterError, match="service"):
        check_trajectory(inst, [[10.0, 0.0]], service=bad)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="service"):
        shortest_trajectory(inst, service=bad)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Reach(Hover):
    """A third model for the test: hover stops, but a user is served by a stop within twice
    its radius (a stronger antenna) - its own check, its own name."""

    name: str = "reach2"

    def served(self, instance, points, vertices, tol):  # type: ignore[no-untyped-def]
        if points.shape[0] == 0:
            return np.zeros(instance.n, dtype=bool)
        d = np.linalg.norm(instance.users[:, None, :] - points[None], axis=2).min(axis=1)
        return d <= 2 * instance.radii + tol


def test_a_third_model_joins_in_one_place(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(service, "_MODELS", dict(service._MODELS))  # restore after the test
    with pytest.raises(ParameterError):
        register_service(object())  # type: ignore[arg-type]
    register_service(Reach())
    assert service_names() == ("hover", "flyby", "reach2")
    inst = Instance(users=[[10.0, 0.0], [20.0, 0.0]], radius=1.0)
    res = shortest_trajectory(inst, service="reach2", bound_nodes=0, kicks=2)
    assert res.service == "reach2"
    assert check_trajectory(inst, res.points, service="reach2").ok
    far = [[10.0, 1.5], [20.0, 1.5]]  # 1.5 m off: served in reach2, not when hovering
    assert check_trajectory(inst, far, service="reach2").ok
    assert not check_trajectory(inst, far, service="hover").ok


def test_no_module_branches_on_a_service_name() -> None:
    """The names live in the registry: no ``== "hover"`` / ``in ("hover", ...)`` elsewhere in
    the library and the harness (a benchmark script may name the model it measures)."""
    names = set(service_names())
    hits = []
    for pkg in ("disk_cover", "heuristics", "bench/harness"):
        for path in (ROOT / pkg).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.Compare):
                    parts = [node.left, *node.comparators]
                    consts = [c for p in parts for c in ast.walk(p) if isinstance(c, ast.Constant)]
                    if any(c.value in names for c in consts if isinstance(c.value, str)):
                        hits.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert hits == []
