"""Budgets: the caps on everything an input can inflate, in one place (docs/limits.md).

Each cap is checked where the input is read or the work is sized, before anything of that
size is allocated, and a refused input gets the toolkit's own error (InstanceError for a
file, ParameterError for an argument or a spec) that names the cap and the value. The caps
sit well above every instance the paper or the benchmarks use, and low enough that a small
hostile file cannot take more than about 1 GB or run past its time limit.

:func:`load_json` is the one JSON reader of the toolkit's inputs: a bounded read, a depth
check, integers and number literals of bounded length.
"""

from __future__ import annotations

import json
import os
from typing import Any

from disk_cover.errors import InstanceError, ParameterError

__all__ = [
    "MAX_USERS", "MAX_FILE_BYTES", "MAX_LINES", "MAX_JSON_DEPTH", "MAX_INT_DIGITS",
    "MAX_NUMBER_CHARS", "MAX_COORDINATE", "MAX_RADIUS", "MAX_ALTITUDE", "MAX_TASKS",
    "MAX_RESAMPLE_ROUNDS", "MAX_START_POINTS", "MAX_STOPS", "DEADLINE_OVERRUN_S",
    "load_json", "parse_json", "read_lines", "check_count", "physical",
]

# --------------------------------------------------------------------------- inputs
MAX_USERS = 5_000_000
"""Users per instance (files and generators alike)."""
MAX_FILE_BYTES = 512 * 2**20
"""Bytes per input file (JSON, CETSP, TSPLIB, TOML): 512 MiB holds 5 M users in JSON."""
MAX_LINES = MAX_USERS + 10_000
"""Lines per CETSP or TSPLIB file: one a target, plus headers and comments."""
MAX_JSON_DEPTH = 32
"""Nesting of JSON arrays and objects (an instance needs 3)."""
MAX_INT_DIGITS = 18
"""Digits of a JSON integer literal (every int64 index fits; larger values are not
physical for any field)."""
MAX_NUMBER_CHARS = 64
"""Characters of a JSON number literal with a fraction or exponent (a float64 needs 24)."""
MAX_COORDINATE = 1e7
"""|x| and |y| of users, origin and region, in metres (10 000 km: beyond any UAV mission;
the toolkit's tolerances are absolute metres, see docs/tolerance.md)."""
MAX_RADIUS = 1e7
"""Coverage radius, given or derived from a channel, in metres."""
MAX_ALTITUDE = 1e5
"""Altitude H in metres (100 km)."""

# ------------------------------------------------------------------------------ work
MAX_TASKS = 100_000
"""Tasks per sweep (instance specs x methods x modes x seeds), and seeds per family."""
MAX_RESAMPLE_ROUNDS = 1_000
"""Rounds of redrawing the points of a clustered generator that fell outside the region;
then ParameterError (sigma far larger than the region, say)."""
MAX_START_POINTS = 200_000
"""Lattice points of one hexagonal starting cover (cover/patterns.py) before they are
clipped to the users: (box diagonal / R)^2 bounds it, so R = 0.1 m over a 2 km square is
refused rather than given 8 GB."""
MAX_STOPS = 100_000
"""Stops one heuristic may emit (the strip baseline counts them before placing any)."""
DEADLINE_OVERRUN_S = 1.0
"""A time limit is kept within this many seconds (plus the time to load the instance and
to verify the answer): every long phase checks its deadline at least this often."""


def check_count(name: str, value: int, cap: int, what: str, cap_name: str) -> int:
    """``value`` when it is at most ``cap``; ParameterError naming both otherwise."""
    if value > cap:
        raise ParameterError(name, value, f"{what}: more than the cap {cap_name} = {cap}")
    return value


# ---------------------------------------------------------------------------- files
def _read_bounded(path: str | os.PathLike[str]) -> bytes:
    source = str(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise InstanceError(
            source, "<file>", source, f"cannot read: {exc.strerror or exc}"
        ) from None
    if len(data) > MAX_FILE_BYTES:
        raise InstanceError(
            source, "<file>", f"more than {MAX_FILE_BYTES} bytes",
            f"larger than the cap MAX_FILE_BYTES = {MAX_FILE_BYTES}",
        )
    return data


def read_lines(path: str | os.PathLike[str]) -> list[str]:
    """The lines of a text file (UTF-8) of at most :data:`MAX_FILE_BYTES` bytes and
    :data:`MAX_LINES` lines, counted before any is split or parsed; InstanceError else."""
    source = str(path)
    data = _read_bounded(path)
    count = data.count(b"\n") + (0 if data.endswith(b"\n") or not data else 1)
    if count > MAX_LINES:
        raise InstanceError(
            source, "<file>", f"{count} lines", f"more lines than the cap MAX_LINES = {MAX_LINES}"
        )
    try:
        return data.decode("utf-8").splitlines()
    except UnicodeDecodeError as exc:
        raise InstanceError(source, "<file>", source, f"cannot read: {exc}") from None


class _Refused(Exception):
    def __init__(self, value: str, reason: str) -> None:
        self.value, self.reason = value, reason


def _int(text: str) -> int:
    digits = len(text.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        raise _Refused(
            f"{text[:12]}... ({digits} digits)",
            f"an integer of more digits than the cap MAX_INT_DIGITS = {MAX_INT_DIGITS}",
        )
    return int(text)


def _float(text: str) -> float:
    if len(text) > MAX_NUMBER_CHARS:
        raise _Refused(
            f"{text[:12]}... ({len(text)} characters)",
            f"a number literal longer than the cap MAX_NUMBER_CHARS = {MAX_NUMBER_CHARS}",
        )
    return float(text)


def _depth(data: Any) -> int:
    """The nesting depth of parsed JSON, without recursion."""
    deepest = 0
    stack: list[tuple[Any, int]] = [(data, 1)]
    while stack:
        item, d = stack.pop()
        if isinstance(item, list):
            children: Any = item
        elif isinstance(item, dict):
            children = item.values()
        else:
            continue
        deepest = max(deepest, d)
        if d >= MAX_JSON_DEPTH:
            return d + 1 if any(isinstance(c, (list, dict)) for c in children) else d
        stack.extend((c, d + 1) for c in children if isinstance(c, (list, dict)))
    return deepest


def load_json(path: str | os.PathLike[str]) -> Any:
    """Parse a JSON input file within the caps: at most :data:`MAX_FILE_BYTES` bytes,
    nesting at most :data:`MAX_JSON_DEPTH`, integers of at most :data:`MAX_INT_DIGITS`
    digits, other number literals of at most :data:`MAX_NUMBER_CHARS` characters (NaN and
    Infinity parse, and the field checks refuse them by name). InstanceError naming the
    file and what broke the cap otherwise."""
    source = str(path)
    data = _read_bounded(path)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InstanceError(source, "<file>", source, f"cannot read: {exc}") from None
    return parse_json(source, text)


def parse_json(source: str, text: str) -> Any:
    """:func:`load_json` of text already read (the caps on depth and numbers)."""
    if len(text) > MAX_FILE_BYTES:
        raise InstanceError(
            source, "<file>", f"{len(text)} characters",
            f"larger than the cap MAX_FILE_BYTES = {MAX_FILE_BYTES}",
        )
    try:
        parsed = json.loads(
            text, parse_int=_int, parse_float=_float
        )
    except _Refused as exc:
        raise InstanceError(source, "<json>", exc.value, exc.reason) from None
    except RecursionError:
        raise InstanceError(
            source, "<json>", "nesting deeper than the parser's recursion limit",
            f"deeper than the cap MAX_JSON_DEPTH = {MAX_JSON_DEPTH}",
        ) from None
    except json.JSONDecodeError as exc:
        raise InstanceError(
            source, "<json>", f"line {exc.lineno} column {exc.colno}", f"malformed JSON: {exc.msg}"
        ) from None
    depth = _depth(parsed)
    if depth > MAX_JSON_DEPTH:
        raise InstanceError(
            source, "<json>", f"nesting depth {depth}",
            f"deeper than the cap MAX_JSON_DEPTH = {MAX_JSON_DEPTH}",
        )
    return parsed


def physical(source: str, field: str, value: float, cap: float, what: str) -> float:
    """``value`` when ``|value| <= cap``; InstanceError naming the field, value and cap."""
    if not abs(value) <= cap:
        raise InstanceError(source, field, value, f"{what} beyond the physical range +-{cap:g} m")
    return value

