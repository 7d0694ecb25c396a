"""A small run folder for the report's tests: bench.compare's rows of ``data/`` instances and
their plan files, written the way bench.compare writes them (``results.json``, ``plans/``,
``run.json``; the plan file format of disk_cover's plan files)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from bench.evaluate import Settings, evaluate_instance
from bench.methods import run_method
from bench.output import write_results
from bench.paths import best_path
from disk_cover.energy.mission import DEFAULT_HOVER, hover_times
from disk_cover.instance.model import load_instance

ROOT = Path(__file__).resolve().parents[2]
TINY = ("paper-hppp-pairs-s1-n30.json", "paper-hppp-pairs-radii300to400-s8-n40.json")


def plan_record(file: Path, method: str, mode: str, time_limit: float = 20.0) -> dict[str, Any]:
    """The plan file of one (instance, method, mode), as bench.compare saves it."""
    inst = load_instance(file)
    d2d = mode == "d2d"
    cover = run_method(method, inst, d2d, time_limit, None, 0)
    pathed = best_path(inst, d2d, cover, None)
    rec: dict[str, Any] = {
        "schema": 1,
        "format": "uav-disk-cover-plan",
        "stops": cover.stops.tolist(),
        "mode": mode,
        "method": method,
        "instance": {"name": inst.name, "file": str(file),
                     "sha256": hashlib.sha256(file.read_bytes()).hexdigest()},
        "service": "hover",
        "refined": pathed.stops.tolist(),
        "hover_s": hover_times(inst, pathed.stops, DEFAULT_HOVER, d2d=d2d).tolist(),
        "meta": {"status": cover.status.name},
    }
    return rec


def make_run(out: Path, methods: tuple[str, ...] = ("trajectory", "kmeans"),
             files: tuple[str, ...] = TINY) -> Path:
    """results.json, plans/ and run.json of ``methods`` on ``files`` (names in data/)."""
    paths = [ROOT / "data" / f for f in files]
    settings = Settings(methods, ("strict", "d2d"), 20.0, None, None, None)
    rows = [r for p in paths for r in evaluate_instance(load_instance(p), settings)]
    write_results(rows, out)
    (out / "plans").mkdir(parents=True, exist_ok=True)
    for p in paths:
        name = load_instance(p).name
        for method in methods:
            for mode in ("strict", "d2d"):
                rec = plan_record(p, method, mode)
                (out / "plans" / f"{name}__{method}__{mode}.json").write_text(json.dumps(rec))
    run = {"command": "report_run.make_run", "instances": [
        {"file": str(p), "name": load_instance(p).name,
         "sha256": hashlib.sha256(p.read_bytes()).hexdigest()} for p in paths]}
    (out / "run.json").write_text(json.dumps(run))
    return out
