"""A run folder as the report reads it: the rows, the saved plans, the fronts, run.json.

What each kind of folder holds (any mix is read; at least one of the three row sources):

    results.json        bench.compare's rows (a JSON list of records, bench.harness.output.COLUMNS)
    plans/*.json        one plan file per (instance, method, mode) (disk_cover.planfile)
    run.json            the command, settings and instance files of the run
    results.csv         bench.sweep's finished rows (typed by bench.harness.store.SCHEMA), and each
                        task's spec (family, grid point, seed) from store/
    fronts.json         bench.pareto's fronts

Everything is checked here, once: a file that is not what its name says is an
:class:`~disk_cover.errors.InstanceError` naming the file, the field and the value. The
instances of the plans are loaded from the files that run.json (or the plan's own
``instance.file``) names, with their sha256 compared; an instance that cannot be found or
has changed is left out of the drawing and the page says why (``Run.notes``).
"""

from __future__ import annotations

import csv
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pyarrow as pa

from bench.harness.store import SCHEMA
from bench.report.planview import PlanView, read_plan
from disk_cover.errors import DiskCoverError, InstanceError, ParameterError
from disk_cover.instance.model import Instance, load_instance

__all__ = ["Run", "read_run", "read_rows_csv", "read_json"]

ROW_FILES = ("results.json", "results.csv", "fronts.json")


@dataclass(frozen=True)
class Run:
    """What a run folder holds.

    folder: the folder.
    kind: "compare" (results.json), "sweep" (results.csv) or "pareto" (fronts.json only).
    rows: the result rows (plain JSON values), as written.
    plans: the saved plans, sorted by (instance, mode, method).
    instances: by instance name, the instances the plans were made on (those found intact).
    extras: by instance name, the optional keys of the instance file the toolkit's loader
        does not hold (``no_fly``, ``routes``), as plain lists.
    fronts: bench.pareto's records.
    meta: run.json (empty when absent).
    notes: what the page must say about the reading (an instance not found, changed).
    """

    folder: Path
    kind: str
    rows: tuple[dict[str, Any], ...]
    plans: tuple[PlanView, ...] = ()
    instances: dict[str, Instance] = field(default_factory=dict)
    extras: dict[str, dict[str, Any]] = field(default_factory=dict)
    fronts: tuple[dict[str, Any], ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)
    notes: tuple[str, ...] = ()


def read_json(path: Path) -> Any:
    """The JSON value of ``path``; InstanceError (the file, ``<top>``) when it does not parse."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise InstanceError(str(path), "<top>", None, f"cannot read ({exc})") from None
    except json.JSONDecodeError as exc:
        raise InstanceError(str(path), "<top>", exc.doc[exc.pos : exc.pos + 20], f"not JSON: {exc.msg}") from None


def _rows_json(path: Path) -> tuple[dict[str, Any], ...]:
    data = read_json(path)
    if not isinstance(data, list):
        raise InstanceError(str(path), "<top>", type(data).__name__, "must be a list of row records")
    for i, r in enumerate(data):
        if not isinstance(r, dict):
            raise InstanceError(str(path), f"[{i}]", r, "each row must be a JSON object")
        for key in ("instance", "method", "mode"):
            if not isinstance(r.get(key), str):
                raise InstanceError(str(path), f"[{i}].{key}", r.get(key), "must be a string")
    return tuple(data)


def _literal(text: str) -> Any:
    """A cell of a column the store does not type: an int, a float, a flag, else the text."""
    for parse in (int, float):
        try:
            return parse(text)
        except ValueError:
            pass
    return {"True": True, "False": False}.get(text, text)


def _cell(text: str, kind: pa.DataType | None, where: str, source: str) -> Any:
    if text == "":
        return None
    if kind is None:
        return _literal(text)
    try:
        if pa.types.is_integer(kind):
            return int(text)
        if pa.types.is_floating(kind):
            return float(text)
    except ValueError:
        raise InstanceError(source, where, text, f"must be a {kind}") from None
    if pa.types.is_boolean(kind):
        if text not in ("True", "False"):
            raise InstanceError(source, where, text, "must be True or False")
        return text == "True"
    return text


def read_rows_csv(path: Path) -> tuple[dict[str, Any], ...]:
    """bench.sweep's results.csv, each cell typed by its store column (empty: None; a column
    the store does not hold: an int, float or flag when it reads as one)."""
    types = {f.name: f.type for f in SCHEMA}
    try:
        with open(path, encoding="utf-8", newline="") as fh:
            records = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InstanceError(str(path), "<top>", None, f"cannot read ({exc})") from None
    rows = []
    for i, rec in enumerate(records):
        for key in ("instance", "method", "mode"):
            if not rec.get(key):
                raise InstanceError(str(path), f"row {i + 1}.{key}", rec.get(key), "must not be empty")
        rows.append({k: _cell(v or "", types.get(k), f"row {i + 1}.{k}", str(path)) for k, v in rec.items()})
    return tuple(rows)


def sweep_rows(folder: Path) -> tuple[dict[str, Any], ...]:
    """A sweep's rows: results.csv as written; a results.csv without the tasks' spec
    (family, grid point, seed, ...: written before bench.sweep kept them there) gets it from
    each row's task in the store (``DIR/store``, by key)."""
    from bench.harness.store import SPEC_COLUMNS, Store

    rows = read_rows_csv(folder / "results.csv")
    if not rows or all(c in rows[0] for c in SPEC_COLUMNS):
        return rows
    keys = [r["key"] for r in rows if r.get("key")]
    spec = {r["key"]: r for r in Store(folder / "store").rows(keys)} if keys else {}
    return tuple({**r, **{c: spec[r["key"]][c] for c in SPEC_COLUMNS}} if r.get("key") in spec else r
                 for r in rows)


def _fronts(path: Path) -> tuple[dict[str, Any], ...]:
    data = read_json(path)
    if not isinstance(data, list):
        raise InstanceError(str(path), "<top>", type(data).__name__, "must be a list of fronts")
    for i, rec in enumerate(data):
        if not isinstance(rec, dict) or not isinstance(rec.get("points"), list):
            raise InstanceError(str(path), f"[{i}].points", rec, "each front must hold a list of points")
        for j, p in enumerate(rec["points"]):
            for key in ("n_stops", "length", "energy_kj"):
                if not isinstance(p, dict) or not isinstance(p.get(key), int | float):
                    raise InstanceError(str(path), f"[{i}].points[{j}].{key}", p, "must be a number")
    return tuple(data)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _instance_files(folder: Path, meta: dict[str, Any], plans: tuple[PlanView, ...]) -> dict[str, dict[str, Any]]:
    """By instance name: {"file", "sha256"} from run.json, else from the plans."""
    out: dict[str, dict[str, Any]] = {}
    for p in plans:
        if p.instance_file:
            out.setdefault(p.instance, {"file": p.instance_file, "sha256": p.instance_sha256})
    for rec in meta.get("instances") or []:
        if isinstance(rec, dict) and isinstance(rec.get("name"), str) and isinstance(rec.get("file"), str):
            out[rec["name"]] = {"file": rec["file"], "sha256": rec.get("sha256")}
    return out


def _find(folder: Path, name: str) -> Path | None:
    """An instance file named relative to the folder the command ran in: tried from here,
    from the run folder and from its ancestors (a run in results/NAME of the project)."""
    for base in (Path.cwd(), folder, *folder.resolve().parents):
        p = Path(name) if Path(name).is_absolute() else base / name
        if p.is_file():
            return p
    return None


def _instances(folder: Path, meta: dict[str, Any], plans: tuple[PlanView, ...]) -> tuple[
    dict[str, Instance], dict[str, dict[str, Any]], list[str]
]:
    instances: dict[str, Instance] = {}
    extras: dict[str, dict[str, Any]] = {}
    notes: list[str] = []
    wanted = {p.instance for p in plans}
    files = _instance_files(folder, meta, plans)
    for name in sorted(wanted - set(files)):
        notes.append(f"{name}: no instance file named in run.json or the plans: its users are not drawn")
    for name, rec in sorted(files.items()):
        if name not in wanted:
            continue
        path = _find(folder, rec["file"])
        if path is None:
            notes.append(f"{name}: instance file {rec['file']} not found: its users are not drawn")
            continue
        if rec.get("sha256") and _sha256(path) != rec["sha256"]:
            notes.append(f"{name}: {path} has changed since the run (sha256): its users are not drawn")
            continue
        raw = read_json(path)
        extras[name] = {k: raw[k] for k in ("no_fly", "routes") if isinstance(raw, dict) and k in raw}
        try:
            instances[name] = load_instance(path)
        except DiskCoverError as exc:
            notes.append(f"{name}: {exc}: its users are not drawn")
    return instances, extras, notes


def read_run(folder: Path) -> Run:
    """Everything the report draws from ``folder`` (see the module notes)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ParameterError("DIR", str(folder), "is not a folder")
    if not any((folder / f).is_file() for f in ROW_FILES):
        raise ParameterError("DIR", str(folder), f"holds none of {', '.join(ROW_FILES)}")
    meta = read_json(folder / "run.json") if (folder / "run.json").is_file() else {}
    if not isinstance(meta, dict):
        raise InstanceError(str(folder / "run.json"), "<top>", meta, "must be a JSON object")
    plan_dir = folder / "plans"
    plans = tuple(
        sorted(
            (read_plan(p) for p in sorted(plan_dir.glob("*.json"))) if plan_dir.is_dir() else (),
            key=lambda p: (p.instance, p.mode, p.method),
        )
    )
    if (folder / "results.json").is_file():
        kind, rows = "compare", _rows_json(folder / "results.json")
    elif (folder / "results.csv").is_file():
        kind, rows = "sweep", sweep_rows(folder)
    else:
        kind, rows = "pareto", ()
    fronts = _fronts(folder / "fronts.json") if (folder / "fronts.json").is_file() else ()
    instances, extras, notes = _instances(folder, meta, plans)
    return Run(folder, kind, rows, plans, instances, extras, fronts, meta, tuple(notes))
