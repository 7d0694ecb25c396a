"""The sweep spec: a TOML file of instance generators with parameter grids, seeds, methods,
modes and time limits, checked once and expanded into tasks.

    [sweep]
    methods = ["milp-exact", "kmeans", "strip", "greedy"]   # names of bench.harness.methods.METHODS
    modes = ["strict", "d2d"]
    seeds = 20                # range(20); or a list of seeds, [0, 5, 7]
    time_limit = 60.0         # seconds per MILP
    path_time_limit = 2.0     # optional: seconds per OR-Tools / exact path (default plan_path's)

    [[instances]]             # one family of instances; as many as wanted
    name = "hppp"             # instance names are <name>[-<axis><value>...]-s<seed>
    generator = "paper_setting"           # hppp, thomas or paper_setting (disk_cover.instance.generate)
    params = { distribution = "hppp" }    # fixed keyword arguments of the generator
    grid = { n_pairs = [10, 20, 40] }     # axes: every combination is a grid point
    seeds = [0, 1]            # optional: this family's own seeds

A task is one (instance spec, method, mode): the generator, its keyword arguments and seed
(the instance is generated where the task runs, never shipped), one method, one mode and the
time limits. Its key is a stable hash of exactly those fields (plus the family's name, which
names the instance), so the same task in any later spec has the same key.
"""

from __future__ import annotations

import hashlib
import inspect
import itertools
import json
import math
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bench.harness.methods import METHODS
from disk_cover.errors import DiskCoverError, ParameterError, show_value
from disk_cover.instance import generate
from disk_cover.instance.model import Instance

__all__ = ["GENERATORS", "MODES", "Spec", "SpecError", "Task", "load_spec", "parse_spec"]

MODES = ("strict", "d2d")
GENERATORS: dict[str, Callable[..., Instance]] = {
    "hppp": generate.hppp,
    "thomas": generate.thomas,
    "paper_setting": generate.paper_setting,
}
KEY_VERSION = 1
"""Part of every task key: bump it when a row's meaning changes, so old stores are not mixed in."""


class SpecError(ParameterError):
    """A bad sweep spec: names the file, the key (TOML path) and the value."""

    def __init__(self, source: str, key: str, value: Any, reason: str) -> None:
        self.source = source
        self.name = key
        self.value = value
        self.reason = reason
        DiskCoverError.__init__(self, f"{source}: {key} = {show_value(value)}: {reason}")


@dataclass(frozen=True)
class Task:
    """One (instance spec, method, mode). ``params`` are the generator's keyword arguments
    as sorted (name, JSON text) pairs, so the task is hashable and its key stable."""

    family: str
    label: str
    generator: str
    params: tuple[tuple[str, str], ...]
    seed: int
    method: str
    mode: str
    time_limit: float
    path_time_limit: float | None

    @property
    def instance_name(self) -> str:
        return f"{self.label}-s{self.seed}"

    def kwargs(self) -> dict[str, Any]:
        return {k: json.loads(v) for k, v in self.params}

    def spec(self) -> dict[str, Any]:
        """What the key hashes: every field that decides the row."""
        return {
            "version": KEY_VERSION,
            "family": self.family,
            "label": self.label,
            "generator": self.generator,
            "params": self.kwargs(),
            "seed": self.seed,
            "method": self.method,
            "mode": self.mode,
            "time_limit": self.time_limit,
            "path_time_limit": self.path_time_limit,
        }

    @property
    def key(self) -> str:
        text = json.dumps(self.spec(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]

    def instance(self) -> Instance:
        """Generate the instance from its seed (on the worker)."""
        make = GENERATORS[self.generator]
        return make(**self.kwargs(), seed=self.seed, name=self.instance_name)


@dataclass(frozen=True)
class Spec:
    source: str
    tasks: tuple[Task, ...]
    methods: tuple[str, ...]
    modes: tuple[str, ...]


def load_spec(path: str | Path) -> Spec:
    """Read and check a spec file (SpecError on anything wrong, naming file, key, value)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise SpecError(str(p), "<file>", str(p), exc.strerror or "cannot be read") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(str(p), "<toml>", str(p), f"not valid TOML ({exc})") from None
    return parse_spec(data, source=str(p))


def _names(source: str, key: str, value: Any, known: Sequence[str]) -> tuple[str, ...]:
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise SpecError(source, key, value, "must be a non-empty list of names")
    for v in value:
        if v not in known:
            raise SpecError(source, key, v, f"unknown (known: {', '.join(known)})")
    if len(set(value)) != len(value):
        raise SpecError(source, key, value, "names a value twice")
    return tuple(value)


def _seeds(source: str, key: str, value: Any) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise SpecError(source, key, value, "a seed count must be >= 1")
        return tuple(range(value))
    if (
        not isinstance(value, list)
        or not value
        or not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in value)
    ):
        raise SpecError(source, key, value, "must be a count >= 1 or a list of integers >= 0")
    if len(set(value)) != len(value):
        raise SpecError(source, key, value, "names a seed twice")
    return tuple(value)


def _seconds(source: str, key: str, value: Any, *, optional: bool) -> float | None:
    if value is None and optional:
        return None
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or value <= 0
    ):
        raise SpecError(source, key, value, "must be a number > 0 (seconds)")
    return float(value)


def _table(source: str, key: str, value: Any, allowed: Sequence[str]) -> Mapping[str, Any]:
    if not isinstance(value, dict):
        raise SpecError(source, key, value, "must be a table")
    for k in value:
        if k not in allowed:
            raise SpecError(
                source, f"{key}.{k}", value[k], f"unknown key (known: {', '.join(allowed)})"
            )
    return value


def parse_spec(data: Mapping[str, Any], *, source: str = "<spec>") -> Spec:
    """Check a parsed spec and expand it into its tasks (in spec order)."""
    top = _table(source, "<top>", dict(data), ("sweep", "instances"))
    sweep = _table(
        source,
        "sweep",
        top.get("sweep", {}),
        ("methods", "modes", "seeds", "time_limit", "path_time_limit"),
    )
    methods = _names(source, "sweep.methods", sweep.get("methods"), list(METHODS))
    modes = _names(source, "sweep.modes", sweep.get("modes", list(MODES)), MODES)
    seeds = _seeds(source, "sweep.seeds", sweep.get("seeds", 1))
    time_limit = _seconds(source, "sweep.time_limit", sweep.get("time_limit", 60.0), optional=False)
    assert time_limit is not None
    path_limit = _seconds(
        source, "sweep.path_time_limit", sweep.get("path_time_limit"), optional=True
    )
    families = top.get("instances")
    if not isinstance(families, list) or not families:
        raise SpecError(source, "instances", families, "needs at least one [[instances]] table")
    tasks: list[Task] = []
    labels: set[str] = set()
    for i, fam in enumerate(families):
        key = f"instances[{i}]"
        fam = _table(source, key, fam, ("name", "generator", "params", "grid", "seeds"))
        own = _seeds(source, f"{key}.seeds", fam["seeds"]) if "seeds" in fam else seeds
        for label, generator, kwargs in _family(source, key, fam, own[0]):
            if label in labels:
                raise SpecError(
                    source, f"{key}.name", fam.get("name"), "repeats another family's instances"
                )
            labels.add(label)
            params = tuple(sorted((k, json.dumps(v, sort_keys=True)) for k, v in kwargs.items()))
            for seed in own:
                for mode in modes:
                    for method in methods:
                        tasks.append(
                            Task(
                                str(fam["name"]),
                                label,
                                generator,
                                params,
                                seed,
                                method,
                                mode,
                                time_limit,
                                path_limit,
                            )
                        )
    return Spec(source, tuple(tasks), methods, modes)


def _family(
    source: str, key: str, fam: Mapping[str, Any], first: int
) -> list[tuple[str, str, dict[str, Any]]]:
    """The grid points of one family: (label, generator, keyword arguments), each checked by
    generating its first seed's instance (the generator's own checks name the bad value)."""
    name = fam.get("name")
    if not isinstance(name, str) or not name or any(c in name for c in "/\\ "):
        raise SpecError(
            source, f"{key}.name", name, "must be a non-empty name without spaces or slashes"
        )
    generator = fam.get("generator")
    if generator not in GENERATORS:
        raise SpecError(
            source, f"{key}.generator", generator, f"unknown (known: {', '.join(GENERATORS)})"
        )
    sig = inspect.signature(GENERATORS[generator])
    allowed = [p for p in sig.parameters if p not in ("seed", "name")]
    params = _table(source, f"{key}.params", fam.get("params", {}), allowed)
    grid = _table(source, f"{key}.grid", fam.get("grid", {}), allowed)
    for k, axis in grid.items():
        if k in params:
            raise SpecError(source, f"{key}.grid.{k}", axis, "is also in params")
        if not isinstance(axis, list) or not axis:
            raise SpecError(source, f"{key}.grid.{k}", axis, "must be a non-empty list of values")
    for p in sig.parameters.values():
        required = p.default is inspect.Parameter.empty and p.name != "seed"
        if required and p.name not in params and p.name not in grid:
            raise SpecError(source, f"{key}.params.{p.name}", None, f"is required by {generator}")
    out = []
    axes = list(grid)
    for values in itertools.product(*(grid[a] for a in axes)):
        kwargs = {**params, **dict(zip(axes, values, strict=True))}
        label = name + "".join(f"-{a}{_label_value(v)}" for a, v in zip(axes, values, strict=True))
        try:
            GENERATORS[generator](**kwargs, seed=first)
        except ParameterError as exc:
            where = f"{key}.grid.{exc.name}" if exc.name in grid else f"{key}.params.{exc.name}"
            raise SpecError(source, where, exc.value, exc.reason) from None
        except TypeError as exc:
            raise SpecError(
                source, f"{key}.params", kwargs, f"rejected by {generator}: {exc}"
            ) from None
        out.append((label, str(generator), kwargs))
    return out


def _label_value(v: Any) -> str:
    text = json.dumps(v) if not isinstance(v, str) else v
    return "".join(c for c in text if c.isalnum() or c in ".+-_e")
