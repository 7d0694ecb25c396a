"""``run.json``: what produced a run's files, written beside them by every command that
writes a results folder.

It holds the toolkit's version and git commit (when the code runs from a git checkout), the
Python and key package versions, the full command line and the settings (time limits,
seeds, jobs, ...), the machine's core count and memory, the start and end times (UTC, ISO
8601), and the instance files with their sha256. It is written at the start (``"end":
null``) and again at the end, atomically both times, so an interrupted run says so.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from disk_cover.files import atomic_write_text

__all__ = ["RunInfo", "PACKAGES"]

PACKAGES = ("numpy", "scipy", "highspy", "pulp", "ortools", "cvxpy", "clarabel", "elkai",
            "scikit-learn", "dask", "distributed", "pyarrow", "pyvrp", "pyproj", "shapely",
            "networkx", "plotly")


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def _version(name: str) -> str | None:
    try:
        return version(name)
    except PackageNotFoundError:
        return None


def _commit() -> str | None:
    root = Path(__file__).resolve().parents[1]
    try:
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                             text=True, timeout=5, check=False)
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    if out.returncode != 0:
        return None
    return out.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def _memory() -> int | None:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


class RunInfo:
    """The record of one run; :meth:`write` puts it in ``folder/run.json``."""

    def __init__(self, command: str, argv: Sequence[str] | None, settings: Mapping[str, Any],
                 instances: Sequence[Mapping[str, Any]] = ()) -> None:
        self.data: dict[str, Any] = {
            "command": command,
            "argv": list(sys.argv if argv is None else [sys.argv[0], *argv]),
            "settings": dict(settings),
            "toolkit": {"version": _version("uav-disk-cover"), "commit": _commit()},
            "python": platform.python_version(),
            "packages": {p: _version(p) for p in PACKAGES},
            "machine": {"cores": os.cpu_count(), "memory_bytes": _memory(),
                        "platform": platform.platform()},
            "start": _now(),
            "end": None,
            "exit": None,
            "instances": [dict(i) for i in instances],
        }

    def write(self, folder: Path) -> None:
        atomic_write_text(folder / "run.json", json.dumps(self.data, indent=1, default=str) + "\n")

    def finish(self, folder: Path, exit_status: int) -> None:
        self.data.update(end=_now(), exit=int(exit_status))
        self.write(folder)
