"""Shared fixtures. Tests never read ../shared: what they need is committed under tests/data."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"


@pytest.fixture
def data_files() -> list[Path]:
    files = sorted(DATA.glob("*.json"))
    assert len(files) >= 12, "the committed data/ set is missing"
    return files
