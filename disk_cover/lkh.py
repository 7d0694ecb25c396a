"""The one adapter between LKH-3 (Helsgaun's Lin-Kernighan heuristic, bundled by ``elkai``)
and the toolkit.

Every LKH call goes through :func:`lkh_tour`: a TSPLIB problem text and the LKH parameters
in, a tour of the node indices 0..n-1 out. The toolkit calls elkai's *private* entry point
``elkai._elkai.solve_problem(params, problem)``, because elkai's public API (``elkai 2``:
``DistanceMatrix.solve_tsp(runs)``, ``Coordinates2D``) cannot set LKH's SEED, MAX_TRIALS,
INITIAL_PERIOD or CANDIDATE_SET_TYPE, which the CETSP search depends on for its speed and
its reproducibility (:mod:`disk_cover.path.cetsp.order`). A private name may change in any
release, so this module is the only place that touches it, and checks it:

- the entry point must exist and be callable, else :class:`~disk_cover.errors.InternalError`
  naming the installed elkai version and what is missing;
- the answer must be a tour: a permutation of 1..n (LKH's numbering) for the problem's
  DIMENSION n, else InternalError with what came back.

``tests/disk_cover/test_lkh.py`` solves a problem with a known optimal tour through this
adapter, so a change of elkai's interface fails the tests loudly rather than the search
quietly. The pinned range is ``elkai>=2.0,<3`` (pyproject.toml).
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable
from typing import Any

from disk_cover.errors import InternalError

__all__ = ["lkh_tour", "elkai_version"]

ENTRY_MODULE = "elkai._elkai"
ENTRY_NAME = "solve_problem"


def elkai_version() -> str:
    """The installed elkai's version ("not installed" when it is missing)."""
    try:
        return importlib.metadata.version("elkai")
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def _entry() -> Callable[[str, str], Any]:
    """elkai's ``_elkai.solve_problem``, checked to exist (InternalError otherwise)."""
    try:
        module = importlib.import_module(ENTRY_MODULE)
    except ImportError as exc:
        raise InternalError(
            f"LKH adapter: cannot import {ENTRY_MODULE} (elkai {elkai_version()}): {exc}"
        ) from exc
    fn = getattr(module, ENTRY_NAME, None)
    if not callable(fn):
        raise InternalError(
            f"LKH adapter: {ENTRY_MODULE}.{ENTRY_NAME} is missing in elkai {elkai_version()}; "
            "the interface this toolkit was written for (elkai>=2.0,<3) has changed"
        )
    return fn


def lkh_tour(
    problem: str, dimension: int, *, runs: int, seed: int, trials: int, extra: str = ""
) -> list[int]:
    """LKH's tour for the TSPLIB ``problem`` text of ``dimension`` nodes, as node indices
    0..dimension-1 in tour order (starting wherever LKH starts).

    runs, trials: LKH's RUNS and MAX_TRIALS; seed: LKH's SEED is ``seed + 1`` (LKH needs a
    positive seed), so the same problem and seed give the same tour; extra: further
    parameter lines (``"KEY = value\\n"``)."""
    params = (
        f"RUNS = {runs}\nSEED = {seed + 1}\nMAX_TRIALS = {trials}\n{extra}PROBLEM_FILE = :stdin:\n"
    )
    raw = _entry()(params, problem)
    try:
        tour = [int(i) - 1 for i in raw]
    except (TypeError, ValueError) as exc:
        raise InternalError(
            f"LKH adapter: elkai {elkai_version()} returned {type(raw).__name__}, not a list "
            f"of node numbers"
        ) from exc
    if sorted(tour) != list(range(dimension)):
        raise InternalError(
            f"LKH adapter: elkai {elkai_version()} returned {len(tour)} nodes, not a tour of "
            f"the {dimension} nodes 1..{dimension} (first {[i + 1 for i in tour[:5]]})"
        )
    return tour
