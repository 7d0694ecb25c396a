"""A third-party heuristic in ten lines: one stop per cell of a grid of side R * sqrt(2) over
the users (a square of that side fits in a disk of radius R), visited row by row.
Run it in the main job's table with
``python -m bench.compare --instances data/*.json --method grid=examples.my_heuristic:grid_cells``."""

import numpy as np


def grid_cells(instance, *, d2d, seed, time_limit):  # type: ignore[no-untyped-def]
    side = float(instance.radii.min()) * np.sqrt(2.0)
    cells = np.unique(np.floor(instance.users / side), axis=0)
    cells = cells[np.lexsort((cells[:, 0] * np.where(cells[:, 1] % 2, -1, 1), cells[:, 1]))]
    return type("Plan", (), {"stops": (cells + 0.5) * side, "order": np.arange(len(cells))})()
