"""What the pipeline's commands share: the mode flags, the output-file check made before any
work, and writing a plan file with the instance it belongs to."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

from disk_cover.errors import ParameterError
from disk_cover.instance.model import Instance, load_instance
from disk_cover.planfile import PlanFile, file_sha256, save_plan

__all__ = ["add_mode", "add_out_file", "check_out_file", "instance_ref", "load", "positive", "write_plan"]


def add_mode(p: argparse.ArgumentParser) -> None:
    p.add_argument("--d2d", action="store_true",
                   help="D2D mode: a user whose partner is covered is served (default: strict)")


def add_out_file(p: argparse.ArgumentParser, what: str, required: bool = False) -> None:
    p.add_argument("--out", required=required, default=None, metavar="FILE",
                   help=f"write {what} here (JSON, atomically){'' if required else '; default: print only'}")


def check_out_file(path: str | None, option: str = "--out") -> None:
    """Refuse, before any work, an output file that cannot be written: its folder must exist
    and be writable, and the path must not be a folder."""
    if path is None:
        return
    p = Path(path)
    if p.is_dir():
        raise ParameterError(option, path, "is a folder, not a file")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise ParameterError(option, path, f"its folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise ParameterError(option, path, "cannot write there (permission denied)")


def positive(name: str, value: float | None) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise ParameterError(name, value, "must be a number > 0")


def load(path: str) -> tuple[Instance, dict[str, str]]:
    """The instance and its reference for plan files (name, file, sha256)."""
    inst = load_instance(path)
    return inst, {"name": inst.name, "file": str(path), "sha256": file_sha256(path)}


def instance_ref(path: str, inst: Instance) -> dict[str, str]:
    return {"name": inst.name, "file": str(path), "sha256": file_sha256(path)}


def write_plan(path: str | None, plan: PlanFile) -> None:
    if path is not None:
        save_plan(path, plan)
        print(f"wrote {path}")


def status_line(what: str, result: Any) -> str:
    bound = "" if getattr(result, "bound", None) is None else f", proven bound {result.bound:g}"
    return f"{what}: {result.objective:g}{bound}, {result.status.name}, {result.runtime:.2f} s"
