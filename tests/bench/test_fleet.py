"""bench.fleet: the exhaustive best split against brute force, and one paper case."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from bench.fleet import best_split, run_case
from disk_cover.energy.power import RotaryWing

UAV = RotaryWing()
V, H = 10.0, 30.0


def _brute(origin: np.ndarray, stops: np.ndarray, battery: float) -> int | None:
    """Every set partition, every order of every part."""
    per_m, hover = UAV.power(V) / V, UAV.hover_power * H

    def fits(part: tuple[int, ...]) -> bool:
        best = min(
            float(np.linalg.norm(np.diff(np.vstack([origin, stops[list(p)], origin]), axis=0), axis=1).sum())
            for p in itertools.permutations(part))
        return per_m * best + hover * len(part) <= battery * (1 + 1e-9)

    def partitions(items: list[int]):  # type: ignore[no-untyped-def]
        if not items:
            yield []
            return
        first, rest = items[0], items[1:]
        for p in partitions(rest):
            yield [(first,), *p]
            for i in range(len(p)):
                yield p[:i] + [(first, *p[i])] + p[i + 1:]

    counts = [len(p) for p in partitions(list(range(stops.shape[0]))) if all(map(fits, p))]
    return min(counts) if counts else None


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_best_split_is_the_brute_force_optimum(seed: int) -> None:
    rng = np.random.default_rng(seed)
    stops = rng.uniform(-1500, 1500, size=(6, 2))
    origin = np.zeros(2)
    far = float(np.linalg.norm(stops, axis=1).max())
    battery = UAV.power(V) / V * 2.6 * far + 2 * UAV.hover_power * H
    assert best_split(origin, stops, battery_j=battery, speed=V, hover_s=H) == _brute(origin, stops, battery)


def test_a_paper_case_meets_its_bound_and_the_split() -> None:
    case = {"name": "p", "source": ("paper", "hppp", 0), "d2d": True, "battery": ("x", 1.2),
            "label": "1.2x", "speed": V, "hover_s": H, "uavs": [2], "seed": 0,
            "time_limit": None, "split": True, "figure": None}
    row = run_case(case)
    assert row["check"] and row["makespan2_check"]
    assert row["fleet"] >= row["fleet_bound"] and row["fleet"] <= row["split"]
    assert row["makespan2_s"] >= row["makespan2_bound_s"]
