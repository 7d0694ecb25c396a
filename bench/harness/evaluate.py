"""One instance's rows in bench.compare: every method in every mode, pathed, bounded, verified.

One :class:`Row` per (instance, method, mode); its fields are described on the class. The
ratios are named ratios, not gaps: ``disk_cover.result.relative_gap`` is the toolkit's one
gap, and these are defined otherwise (``path_ratio`` is not even against a proven bound).

Honest rows. A plan that :func:`disk_cover.verify` does not find serving every user is
reported INFEASIBLE (or INCOMPLETE when the method said so itself) with its ``unserved``
count; it is flown along its own order only (no refinement), it is never a reference (the
shortest path of ``path_ratio``), and it has no gap and enters no mean. A method that
raises gets a FAILED row with the error in its note; the other methods go on.
"""

from __future__ import annotations

import traceback
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from bench.harness.lower_bound import proven_length_bound, proven_lower_bound
from bench.harness.methods import METHODS, Cover, MethodSpec, as_cover, resolve, run_method
from bench.harness.paths import Pathed, best_path, own_path
from disk_cover.energy.mission import DEFAULT_HOVER, Hover, mission_columns
from disk_cover.errors import ParameterError
from disk_cover.files import inside, safe_name
from disk_cover.instance.model import Instance, load_instance
from disk_cover.planfile import PlanFile
from disk_cover.result import relative_gap
from disk_cover.status import Status
from disk_cover.verify import verify

__all__ = ["MODES", "Row", "Settings", "evaluate", "evaluate_instance", "evaluate_mode", "failed_rows", "ratio",
           "path_gap", "LENGTH_ATOL"]

MODES = ("strict", "d2d")
LENGTH_ATOL = 1e-6
"""Metres under which a path length counts as zero (every user within R of the origin: the
optimum is 0 and the planners return lengths of order 1e-9)."""


@dataclass
class Row:
    """One (instance, method, mode).

    instance, method, mode, users: what was run; users is the user count.
    stops: the SP count.
    lower_bound: the best proven lower bound on the SP count for the instance and mode (the
        exact MILP's bound, the packing and LP bounds with their certificates re-checked).
    sp_ratio: stops / lower_bound (1.0 at a proven optimum); None for an unverified plan.
    path_length, path_method: the toolkit's path (metres) through the method's SPs and which
        it is (own, nearest, ortools, exact, refined): the shortest that serves everyone,
        after moving the SPs by the SOCP refinement where that is shorter.
    path_ratio: path_length / the shortest path any verified plan of the instance and mode
        has (not a proven bound: 1.0 for the shortest); None for an unverified plan.
    path_lower_bound: the best proven lower bound (metres) on the length of any open
        trajectory from the origin that serves every user in the mode (re-derived from its
        certificate), computed whether or not the trajectory method ran.
    path_gap: :func:`path_gap` of path_length and path_lower_bound (0 for a zero-length
        optimum); None for an unverified plan.
    (path_length, energy_kj, mission_s and own_length are None in a FAILED row only.)
    energy_kj, mission_s: the mission along the toolkit's path (disk_cover.energy.mission:
        the rotary-wing model of Zeng, Xu and Zhang 2019 at the settings' speed and hover
        rule; defaults: the maximum-range speed, hover time from the default demand).
    own_length, own_energy_kj: the method's own path: its SPs in its own order, unrefined
        (the nearest-SP rule for SP sets that come without an order), and its mission.
    path_opt: the proven optimal open path through the method's SPs before refinement, where
        the exact path ran and proved it; else None.
    own_path_ratio: own_length / path_opt.
    runtime_s: the method's seconds, cover and paths.
    verified: True only if verify finds every user served in the mode by the reported SPs.
    unserved: how many users verify finds unserved by the method's SPs (0 when verified).
    status: the method's own Status; INFEASIBLE when verify rejects a plan that did not say
        INCOMPLETE; FAILED when the method raised.
    claimed_bound: a lower bound on the SP count that a method claims without a proof of
        this toolkit's (a third-party method's ``.bound``), or None.
    status_text: the status with what it proves, as the tables show it: ``OPTIMAL_GRID`` for
        the grid MILP (optimal over its grid only; its SP ratio against the proven bound
        can exceed 1), else the status's name.
    one_charge, sorties: with a battery (``Settings.battery_j``, ``--battery-kj``): whether
        the toolkit path flies on one charge (open, from the origin), and how many closed
        sorties from the depot it needs when split there in order
        (:func:`disk_cover.fleet.endurance`; None when a stop alone exceeds the battery).
    note: what proves the bound, a time limit hit, a grid-only optimum, an error.
    """

    instance: str
    method: str
    mode: str
    users: int
    stops: int
    lower_bound: int | None
    sp_ratio: float | None
    path_length: float | None
    path_method: str
    path_ratio: float | None
    path_lower_bound: float | None
    path_gap: float | None
    energy_kj: float | None
    mission_s: float | None
    own_length: float | None
    path_opt: float | None
    own_path_ratio: float | None
    runtime_s: float
    verified: bool
    status: Status
    note: str
    unserved: int = 0
    own_energy_kj: float | None = None
    claimed_bound: float | None = None
    status_text: str = ""
    one_charge: bool | None = None
    sorties: int | None = None

    def record(self) -> dict[str, Any]:
        """The row as plain JSON values (the status by name)."""
        out = asdict(self)
        out["status"] = self.status.name
        return out

    @classmethod
    def from_record(cls, record: Mapping[str, Any]) -> Row:
        return cls(**{**record, "status": Status[record["status"]]})


@dataclass(frozen=True)
class Settings:
    """What to run.

    methods: method names (of bench.harness.methods.METHODS, or ``NAME=MODULE:FUNCTION``; resolved
        when the settings are made, so an unknown name is refused before any work).
    modes: of MODES. time_limit: seconds per method (MILP, trajectory, K-means). The rest:
    the path time limit (None: plan_path's own), the figure folder (None: no figures), the
    plan folder (None: plans not written), the seed of the stochastic methods, the
    mission's speed (None: the maximum-range speed) and hover rule (seconds per stop, or a
    ServiceDemand), precomputed plans to score beside the methods (``plans``: (label,
    PlanFile) pairs; each runs on the instances it names, in its mode or every mode), and
    whether to prove a trajectory-length bound when the trajectory method does not run
    (``path_bound``; off only where no gap is reported, as in a sweep's per-method tasks),
    and a battery (``battery_j``, joules) to judge every plan's endurance against.
    """

    methods: tuple[str, ...] = tuple(METHODS)
    modes: tuple[str, ...] = MODES
    time_limit: float = 60.0
    path_time_limit: float | None = None
    figures: Path | None = None
    seed: int = 0
    speed: float | None = None
    hover: Hover = DEFAULT_HOVER
    plans_dir: Path | None = None
    plans: tuple[tuple[str, PlanFile], ...] = ()
    path_bound: bool = True
    battery_j: float | None = None
    specs: Mapping[str, MethodSpec] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        for m in self.modes:
            if m not in MODES:
                raise ParameterError("modes", m, f"unknown mode (known: {', '.join(MODES)})")
        specs = {}
        names = []
        for text in self.methods:
            spec = resolve(text, "methods")
            specs[spec.name] = spec
            names.append(spec.name)
        object.__setattr__(self, "methods", tuple(names))
        object.__setattr__(self, "specs", {**specs, **dict(self.specs)})


def ratio(value: float, ref: float | None) -> float | None:
    """value / ref, None without a positive reference."""
    if ref is None or ref <= 0:
        return None
    return float(value) / float(ref)


def path_gap(length: float, bound: float | None) -> float | None:
    """relative_gap(length, bound), with a length within LENGTH_ATOL of the bound (a zero
    optimum met by a 1e-9 m path) counting as gap 0."""
    if bound is not None and abs(length - bound) <= LENGTH_ATOL:
        return 0.0
    return relative_gap(length, bound)


def evaluate(path: str, settings: Settings) -> list[Row]:
    """All rows of one instance file (run in a worker process)."""
    from disk_cover.planfile import file_sha256

    instance = load_instance(path)
    ref = {"name": instance.name, "file": str(path), "sha256": file_sha256(path)}
    return evaluate_instance(instance, settings, ref=ref)


def _run(instance: Instance, name: str, d2d: bool, settings: Settings) -> Cover | str:
    """The method's Cover, or the one-line error it raised."""
    spec = settings.specs.get(name) or METHODS[name]
    METHODS.setdefault(name, spec)  # in a worker process: the spec came with the settings
    try:
        return run_method(name, instance, d2d, settings.time_limit, settings.seed)
    except Exception as exc:
        where = traceback.extract_tb(exc.__traceback__)[-1]
        return f"{type(exc).__name__}: {exc} (at {Path(where.filename).name}:{where.lineno})"


def _plan_cover(plan: PlanFile) -> Cover:
    status = Status.__members__.get(str(plan.meta.get("status", "")), Status.FEASIBLE)
    if status in (Status.INFEASIBLE, Status.FAILED):
        status = Status.FEASIBLE  # verify decides again
    return as_cover("plan", Cover(plan.own_stops, plan.order is not None, status, None, 0.0,
                                  str(plan.meta.get("note", ""))), 0.0)


def _plans_for(instance: Instance, mode: str, settings: Settings) -> list[tuple[str, PlanFile]]:
    return [(label, plan) for label, plan in settings.plans
            if plan_matches(plan, instance) and plan.mode in (None, mode)]


def plan_matches(plan: PlanFile, instance: Instance) -> bool:
    """Whether a plan file names ``instance`` (by its name; a plan that names none matches
    every instance)."""
    name = plan.instance.get("name")
    return name is None or name == instance.name


def evaluate_instance(instance: Instance, settings: Settings,
                      ref: Mapping[str, str] | None = None) -> list[Row]:
    """All rows of one instance: every method and plan in every mode, pathed, bounded and
    verified; the plans written to ``settings.plans_dir`` when given (naming the instance
    by ``ref``: its name, file and sha256)."""
    rows: list[Row] = []
    for mode in settings.modes:
        mode_rows, covers, pathed = evaluate_mode(instance, mode, settings)
        rows.extend(mode_rows)
        if settings.plans_dir is not None:
            from bench.harness.output import write_plans

            write_plans(settings.plans_dir, instance, mode, covers, pathed, mode_rows,
                        ref or {"name": instance.name}, settings.hover)
        if settings.figures is not None and mode == settings.modes[0]:
            _figure(instance, mode == "d2d", mode_rows, pathed, settings.figures)
    return rows


def evaluate_mode(instance: Instance, mode: str, settings: Settings) -> tuple[
        list[Row], dict[str, Cover | str], dict[str, tuple[Pathed, int]]]:
    """The rows of one (instance, mode), with each method's Cover (or its error) and path."""
    d2d = mode == "d2d"
    covers: dict[str, Cover | str] = {n: _run(instance, n, d2d, settings) for n in settings.methods}
    for label, plan in _plans_for(instance, mode, settings):
        covers[label] = _plan_cover(plan)
    pathed = {n: _path(instance, d2d, c, settings) for n, c in covers.items() if isinstance(c, Cover)}
    return _mode_rows(instance, mode, covers, pathed, settings), covers, pathed


def _path(instance: Instance, d2d: bool, cover: Cover, settings: Settings) -> tuple[Pathed, int]:
    """The toolkit's path of a verified SP set, or the own path of an unverified one; and
    the unserved count."""
    unserved = int(verify(instance, cover.stops, d2d=d2d).unserved.size)
    if unserved:
        return own_path(instance, cover), unserved
    return best_path(instance, d2d, cover, settings.path_time_limit), 0


def failed_rows(instance: Instance, mode: str, method: str, error: str) -> Row:
    """The row of a method (or a whole instance) that raised: FAILED, the error in the note."""
    return Row(instance.name, method, mode, instance.n, 0, None, None, None, "-", None, None,
               None, None, None, None, None, None, 0.0, False, Status.FAILED, error,
               unserved=instance.n, status_text=Status.FAILED.name)


def _mode_rows(instance: Instance, mode: str, covers: Mapping[str, Cover | str],
               pathed: Mapping[str, tuple[Pathed, int]], settings: Settings) -> list[Row]:
    d2d = mode == "d2d"
    ok = {n: c for n, c in covers.items() if isinstance(c, Cover) and pathed[n][1] == 0}
    lower, why = proven_lower_bound(instance, d2d, ok)
    shortest = min((pathed[n][0].length for n in ok), default=None)
    # a bound is proven only where a gap is reported: for verified plans
    path_lb = (proven_length_bound(instance, d2d, ok, shortest) if settings.path_bound and ok else
               max((c.length_bound for c in ok.values() if c.length_bound is not None), default=None))
    rows = []
    for name, cover in covers.items():
        if not isinstance(cover, Cover):
            rows.append(failed_rows(instance, mode, name, cover))
            continue
        rows.append(_row(instance, mode, name, cover, pathed[name], lower, why, shortest,
                         path_lb, settings))
    return rows


def _row(instance: Instance, mode: str, name: str, cover: Cover, pathed: tuple[Pathed, int],
         lower: int | None, why: str, shortest: float | None, path_lb: float | None,
         settings: Settings) -> Row:
    d2d = mode == "d2d"
    p, unserved = pathed
    m = int(p.stops.shape[0])
    verified = unserved == 0
    energy = mission_columns(instance, p.stops, speed=settings.speed, hover_s=settings.hover, d2d=d2d)
    own = mission_columns(instance, p.own_stops, speed=settings.speed, hover_s=settings.hover, d2d=d2d)
    one_charge, sorties = None, None
    if settings.battery_j is not None and verified:
        from disk_cover.fleet import endurance

        e = endurance(instance, p.stops, battery_j=settings.battery_j, speed=settings.speed,
                      hover_s=settings.hover, d2d=d2d)
        one_charge, sorties = e.one_charge, e.sorties
    status = cover.status
    if not verified and status is not Status.INCOMPLETE:
        status = Status.INFEASIBLE
    notes = [cover.note, f"bound by {why}" if lower is not None else ""]
    if not verified:
        notes.append(f"{unserved} of {instance.n} users unserved")
    return Row(
        instance=instance.name, method=name, mode=mode, users=instance.n, stops=m,
        lower_bound=lower, sp_ratio=ratio(m, lower) if verified else None,
        path_length=p.length, path_method=p.method,
        path_ratio=ratio(p.length, shortest) if verified else None,
        path_lower_bound=path_lb, path_gap=path_gap(p.length, path_lb) if verified else None,
        energy_kj=energy["energy_kj"], mission_s=energy["mission_s"],
        own_length=p.own_length, path_opt=p.path_opt,
        own_path_ratio=ratio(p.own_length, p.path_opt), runtime_s=cover.runtime + p.runtime,
        verified=verified, status=status, note="; ".join(s for s in notes if s),
        unserved=unserved, own_energy_kj=own["energy_kj"],
        claimed_bound=cover.bound if cover.bound is not None and not cover.bound_proven else None,
        status_text=cover.status_text if cover.status_text and status is cover.status else status.name,
        one_charge=one_charge, sorties=sorties,
    )


def _figure(instance: Instance, d2d: bool, rows: Sequence[Row],
            pathed: Mapping[str, tuple[Pathed, int]], folder: Path) -> None:
    """The best plan of the instance in this mode (fewest SPs, then shortest path)."""
    from disk_cover.plan import make_plan
    from disk_cover.plot import save_plan_figure

    ok = [r for r in rows if r.verified]
    if not ok:
        return
    best = min(ok, key=lambda r: (r.stops, r.path_length))
    plan = make_plan(instance, method=best.method, d2d=d2d, initial_stops=pathed[best.method][0].stops)
    folder.mkdir(parents=True, exist_ok=True)
    save_plan_figure(
        instance,
        plan,
        inside(folder, f"{safe_name(instance.name)}.png"),
        title=f"{instance.name}: {best.method} ({best.mode}), {best.stops} SPs, L = {best.path_length:.1f} m",
    )


__all__ += ["plan_matches"]
