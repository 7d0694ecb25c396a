"""endurance: one charge, and the greedy in-order split against a dynamic programme."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from disk_cover import Instance
from disk_cover.energy.mission import mission
from disk_cover.energy.power import RotaryWing
from disk_cover.fleet import endurance

UAV = RotaryWing()
V, H = 10.0, 30.0


def _fewest_in_order(origin: np.ndarray, pts: np.ndarray, battery: float) -> int | None:
    """The fewest in-order sorties by a DP over split points (its own arithmetic)."""
    per_m, stop = UAV.power(V) / V, UAV.hover_power * H

    def cost(i: int, j: int) -> float:
        walk = np.vstack([origin, pts[i:j + 1], origin])
        return per_m * float(np.linalg.norm(np.diff(walk, axis=0), axis=1).sum()) + stop * (j - i + 1)

    m = pts.shape[0]
    best = [0] + [10**9] * m
    for j in range(1, m + 1):
        for i in range(j):
            if cost(i, j - 1) <= battery * (1 + 1e-12):
                best[j] = min(best[j], best[i] + 1)
    return None if best[m] >= 10**9 else best[m]


@given(st.lists(st.tuples(st.floats(-1500, 1500), st.floats(-1500, 1500)), min_size=1, max_size=8),
       st.floats(15e3, 120e3))
def test_the_greedy_split_is_the_fewest_in_order(points: list[tuple[float, float]], battery: float) -> None:
    pts = np.array(points)
    inst = Instance(users=pts, radius=100.0)
    e = endurance(inst, pts, battery_j=battery, speed=V, hover_s=H)
    assert e.sorties == _fewest_in_order(inst.origin, pts, battery)
    if e.sorties is not None:
        covered = [i for a, b in e.splits for i in range(a, b + 1)]
        assert covered == list(range(pts.shape[0]))


def test_one_charge_is_the_open_missions_energy() -> None:
    pts = np.array([[1000.0, 0.0], [1000.0, 1000.0]])
    inst = Instance(users=pts, radius=100.0)
    m = mission(inst, pts, speed=V, hover_s=H)
    assert endurance(inst, pts, battery_j=m.energy_j * 1.001, speed=V, hover_s=H).one_charge
    e = endurance(inst, pts, battery_j=m.energy_j * 0.999, speed=V, hover_s=H)
    assert not e.one_charge and e.energy_j == pytest.approx(m.energy_j)
    # closed: the two alone, 2 x 1000 m and 2 x 1414 m, fit; together 1000 + 1000 + 1414 m do not
    alone = UAV.power(V) / V * 2 * np.sqrt(2) * 1000 + UAV.hover_power * H
    e2 = endurance(inst, pts, battery_j=alone * 1.0001, speed=V, hover_s=H)
    assert e2.sorties == 2 and e2.splits == ((0, 0), (1, 1))


def test_a_stop_beyond_one_charge_makes_the_split_impossible() -> None:
    pts = np.array([[100.0, 0.0], [3000.0, 0.0]])
    inst = Instance(users=pts, radius=100.0)
    e = endurance(inst, pts, battery_j=20e3, speed=V, hover_s=H)
    assert e.sorties is None and e.unreachable == (1,) and not e.one_charge


def test_the_default_hover_is_the_per_user_demand_of_mission() -> None:
    pts = np.array([[500.0, 0.0]])
    inst = Instance(users=np.array([[500.0, 0.0], [550.0, 0.0]]), radius=100.0)
    m = mission(inst, pts)
    assert endurance(inst, pts, battery_j=1e6).energy_j == pytest.approx(m.energy_j)
