"""Fixtures of the bench tests: one small run folder for the report's tests (made once)."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def report_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A bench.compare run folder (results.json, plans/, run.json): the shortest trajectory
    and the paper's K-means on two committed 30- and 40-user instances, both modes."""
    from tests.bench.report_run import make_run

    return make_run(tmp_path_factory.mktemp("report-run"))
