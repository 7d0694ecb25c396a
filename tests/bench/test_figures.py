"""Smoke tests of the figures: one plan drawn into a PNG, and the case classifier."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bench.figures import case_of
from disk_cover import Instance
from disk_cover.errors import ParameterError
from disk_cover.instance.generate import paper_setting
from disk_cover.plan import AddedStop, Strategy, make_plan
from disk_cover.plot import save_plan_figure
from heuristics.kmeans import kmeans_plan

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_one_plan_figure_is_a_non_empty_png(tmp_path: Path) -> None:
    inst = paper_setting(seed=0)
    plan = kmeans_plan(inst, k=3, seed=0, d2d=True)
    assert plan.added  # the figure shows stars and both trajectories
    out = save_plan_figure(inst, plan, tmp_path / "k3.png")
    data = out.read_bytes()
    assert data[:8] == PNG_MAGIC and len(data) > 10_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k3.png"]  # no temporary left


def test_plan_figure_replaces_a_planted_link_and_makes_no_folder(tmp_path: Path) -> None:
    inst = paper_setting(seed=0)
    plan = kmeans_plan(inst, k=3, seed=0, d2d=False)
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    (tmp_path / "x.png").symlink_to(victim)
    save_plan_figure(inst, plan, tmp_path / "x.png")
    assert victim.read_text() == "keep"
    assert not (tmp_path / "x.png").is_symlink()
    assert (tmp_path / "x.png").read_bytes()[:8] == PNG_MAGIC
    with pytest.raises(ParameterError, match="folder does not exist"):
        save_plan_figure(inst, plan, tmp_path / "sub" / "k3.png")
    assert not (tmp_path / "sub").exists()


def test_case_of_names_the_papers_cases() -> None:
    users = np.array(
        [[100.0, 0.0], [100.0, 450.0], [1000.0, 0.0], [550.0, 300.0], [1000.0, 1500.0]]
    )
    region = np.array([0.0, 0.0, 2000.0, 2000.0])
    inst = Instance(users=users, radius=400.0, region=region, pairs=np.array([[0, 1]]))
    a, b = np.array([100.0, 0.0]), np.array([1000.0, 0.0])
    every = [[100.0, 0.0], [1000.0, 0.0], [550.0, 300.0], [1000.0, 1500.0], [100.0, 450.0]]
    assert case_of(make_plan(inst, method="t", d2d=False, initial_stops=every)) == "full"
    assert case_of(make_plan(inst, method="t", d2d=True, initial_stops=every[:4])) == "d2d"
    e = AddedStop(np.array([550.0, 0.0]), Strategy.E, 3, a, b)
    d = AddedStop(np.array([1000.0, 1100.0]), Strategy.D, 4, a, b)
    base = dict(method="t", d2d=True, initial_stops=every[:2])
    assert case_of(make_plan(inst, added=[e], **base)) == "on"  # type: ignore[arg-type]
    assert case_of(make_plan(inst, added=[e, d], **base)) == "off"  # type: ignore[arg-type]
