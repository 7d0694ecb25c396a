"""A small reader of TSPLIB's symmetric TSP files with EUC_2D coordinates.

G. Reinelt, "TSPLIB - A Traveling Salesman Problem Library", ORSA Journal on Computing
3(4), 1991. Under EUC_2D the distance of cities i and j is nint(sqrt(dx^2 + dy^2)) with
nint(x) = floor(x + 0.5); published optima are lengths in that rounded metric.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.distance import cdist

from disk_cover.errors import InstanceError
from disk_cover.limits import read_lines

__all__ = ["TsplibInstance", "read_tsplib", "read_optima", "euc_2d_matrix", "tour_length"]


@dataclass(frozen=True)
class TsplibInstance:
    """name, and coords (n, 2) of the cities in file order (city k is row k-1)."""

    name: str
    coords: NDArray[np.float64]

    def matrix(self) -> NDArray[np.int64]:
        """The EUC_2D distance matrix."""
        return euc_2d_matrix(self.coords)


def euc_2d_matrix(coords: NDArray[np.float64]) -> NDArray[np.int64]:
    """nint(sqrt(dx^2 + dy^2)) for every pair of rows."""
    return np.floor(cdist(coords, coords) + 0.5).astype(np.int64)


def tour_length(matrix: NDArray[np.int64], tour: NDArray[np.int64]) -> int:
    """Length of the closed tour visiting the rows of ``matrix`` in the order ``tour``."""
    t = np.asarray(tour, dtype=np.int64)
    return int(matrix[t, np.roll(t, -1)].sum())


def read_tsplib(path: str | os.PathLike[str]) -> TsplibInstance:
    """Read a TSP file of EDGE_WEIGHT_TYPE EUC_2D; InstanceError naming the file, the
    field and the value on anything else."""
    source = str(path)
    lines = read_lines(path)  # at most MAX_LINES, counted before any is parsed
    header: dict[str, str] = {}
    coords: list[tuple[float, float]] = []
    in_coords = False
    for line in lines:
        text = line.strip()
        if not text or text == "EOF":
            continue
        if in_coords:
            parts = text.split()
            if len(parts) != 3:
                raise InstanceError(source, "NODE_COORD_SECTION", text, "needs 'index x y'")
            try:
                coords.append((float(parts[1]), float(parts[2])))
            except ValueError:
                raise InstanceError(source, "NODE_COORD_SECTION", text, "not numbers") from None
        elif text.startswith("NODE_COORD_SECTION"):
            in_coords = True
        elif ":" in text:
            key, value = text.split(":", 1)
            header[key.strip()] = value.strip()
    kind = header.get("EDGE_WEIGHT_TYPE")
    if kind != "EUC_2D":
        raise InstanceError(source, "EDGE_WEIGHT_TYPE", kind, "only EUC_2D is read")
    dim = header.get("DIMENSION", "")
    if not dim.isdigit() or int(dim) != len(coords):
        raise InstanceError(source, "DIMENSION", dim, f"does not match {len(coords)} coordinates")
    arr = np.asarray(coords, dtype=np.float64).reshape(-1, 2)
    return TsplibInstance(header.get("NAME", Path(path).stem), arr)


def read_optima(path: str | os.PathLike[str]) -> dict[str, int]:
    """Published optima from a markdown table with rows ``| name | cities | optimum |``
    (the format of ``tests/data/tsplib/README.md``)."""
    out: dict[str, int] = {}
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[1].isdigit() and cells[2].isdigit():
            out[cells[0]] = int(cells[2])
    return out
