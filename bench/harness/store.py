"""The sweep's results store: a Parquet dataset (pyarrow), one file per finished task.

``DIR/store/<key>.parquet`` holds the row of the task whose key is ``<key>``. A file is
written under a temporary name in the same folder (``.<key>.<pid>.tmp``) and renamed over
its final name (``os.replace``, atomic on POSIX), so a reader sees a task's whole row or no
file at all: nothing half-written is ever read back, whatever stops the writer. The keys in
the store are the file names, so asking which tasks are done needs no file opened.

The columns are those of ``bench.compare`` (``COLUMNS``), the task key, and the task's spec
(family, label, generator, params as JSON, seed, time limits) for the report.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

__all__ = ["SCHEMA", "Store", "SPEC_COLUMNS"]

SCHEMA = pa.schema(
    [
        ("instance", pa.string()),
        ("method", pa.string()),
        ("mode", pa.string()),
        ("users", pa.int64()),
        ("stops", pa.int64()),
        ("lower_bound", pa.int64()),
        ("sp_ratio", pa.float64()),
        ("path_length", pa.float64()),
        ("path_method", pa.string()),
        ("path_ratio", pa.float64()),
        ("path_lower_bound", pa.float64()),
        ("path_gap", pa.float64()),
        ("energy_kj", pa.float64()),
        ("mission_s", pa.float64()),
        ("own_length", pa.float64()),
        ("path_opt", pa.float64()),
        ("own_path_ratio", pa.float64()),
        ("runtime_s", pa.float64()),
        ("verified", pa.bool_()),
        ("status", pa.string()),
        ("note", pa.string()),
        ("unserved", pa.int64()),
        ("own_energy_kj", pa.float64()),
        ("claimed_bound", pa.float64()),
        ("status_text", pa.string()),
        ("one_charge", pa.bool_()),
        ("sorties", pa.int64()),
        ("key", pa.string()),
        ("family", pa.string()),
        ("label", pa.string()),
        ("generator", pa.string()),
        ("params", pa.string()),
        ("seed", pa.int64()),
        ("time_limit", pa.float64()),
        ("path_time_limit", pa.float64()),
    ]
)
SPEC_COLUMNS = ("family", "label", "generator", "params", "seed", "time_limit", "path_time_limit")


class Store:
    """One task's row per Parquet file under ``folder`` (created on first use)."""

    def __init__(self, folder: str | os.PathLike[str]) -> None:
        self.folder = Path(folder)

    def keys(self) -> set[str]:
        if not self.folder.is_dir():
            return set()
        return {p.stem for p in self.folder.glob("*.parquet")}

    def put(self, row: Mapping[str, Any]) -> None:
        """Write one row (a mapping with every SCHEMA column) as ``<key>.parquet``,
        atomically; a row already stored under that key is replaced."""
        key = str(row["key"])
        if not key or any(c in key for c in "/\\."):
            raise ValueError(f"bad task key {key!r}")
        self.folder.mkdir(parents=True, exist_ok=True)
        table = pa.Table.from_pylist([{c: row.get(c) for c in SCHEMA.names}], schema=SCHEMA)
        tmp = self.folder / f".{key}.{os.getpid()}.tmp"
        try:
            pq.write_table(table, tmp)
            os.replace(tmp, self.folder / f"{key}.parquet")
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise

    def rows(self, keys: Sequence[str] | None = None) -> list[dict[str, Any]]:
        """Every stored row (or those of ``keys``), in key order."""
        names = sorted(self.keys() if keys is None else set(keys) & self.keys())
        if not names:
            return []
        tables = [pq.read_table(self.folder / f"{k}.parquet", schema=SCHEMA) for k in names]
        return pa.concat_tables(tables).to_pylist()
