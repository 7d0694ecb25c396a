"""``python -m bench.trajectory_tolerance [--count N] [--seed S] [--kicks K]``: exact_trajectory
and shortest_trajectory on N random small instances (3 to 8 targets), checked against the one
tolerance policy (:mod:`disk_cover.tolerance`).

Instance k of seed S: ``3 + k % 6`` disks, centres uniform in [0, 50]^2 m and radii uniform
in [1, 6] m for k % 8 < 4, else distinct centres of the 10 m lattice of [0, 50]^2 with radius
2 m; instance 0 is the issue's repro (5 targets of radius 2 m, open; InternalError before
the one policy); origin (0, 0), open when k is even and closed when odd;
shortest_trajectory serves them fly-by when k % 4 < 2, by hovering otherwise. Per instance, every check is done
by code that did not compute the answer:

- no exception at all (an InternalError is a broken self-check; any other is a bug too);
- each trajectory serves every target (:func:`disk_cover.verify_trajectory.check_trajectory`,
  verify's tolerance) and its length is the polyline's (:func:`disk_cover.geometry.path_length`)
  within LENGTH_RTOL;
- every OPTIMAL has bound >= length (1 - LENGTH_RTOL), no bound exceeds its own length or
  the other method's length by more than LENGTH_RTOL (both are lower bounds on the fly-by
  optimum, and a hover trajectory is a fly-by one);
- when both are OPTIMAL fly-by, their lengths agree within LENGTH_RTOL.

Prints the counts (instances, OPTIMAL of each, exceptions, violations) and the largest relative
OPTIMAL gap seen. ``tests/disk_cover/test_tolerance.py`` runs the first few dozen.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from disk_cover.cli import ArgumentParser, run
from disk_cover.geometry import path_length
from disk_cover.instance.model import Instance
from disk_cover.path.length_bounds import exact_trajectory
from disk_cover.path.trajectory import shortest_trajectory
from disk_cover.status import Status
from disk_cover.tolerance import LENGTH_RTOL, length_slack
from disk_cover.verify_trajectory import check_trajectory

PROG = "python -m bench.trajectory_tolerance"


@dataclass
class Tally:
    instances: int = 0
    exact_optimal: int = 0
    shortest_optimal: int = 0
    both_optimal_flyby: int = 0
    max_optimal_gap: float = 0.0
    errors: list[str] = field(default_factory=list)
    violations: list[str] = field(default_factory=list)


def instance(seed: int, k: int) -> tuple[np.ndarray, np.ndarray, bool, str]:
    """Centres, radii, closed, service of instance k of ``seed``: uniform centres and radii
    for k % 8 < 4, else distinct centres on the 10 m lattice of [0, 50]^2 with one radius of
    2 m (aligned, tied configurations like the issue's repro, where float bounds and lengths
    meet only within rounding)."""
    if k == 0:  # the repro (InternalError before the one policy)
        centres = np.array([[10.0, 30.0], [20.0, 10.0], [30.0, 10.0], [30.0, 20.0], [40.0, 40.0]])
        return centres, np.full(5, 2.0), False, "flyby"
    rng = np.random.default_rng([seed, k])
    m = 3 + k % 6
    closed, service = k % 2 == 1, ("flyby" if k % 4 < 2 else "hover")
    if k % 8 < 4:
        return rng.uniform(0.0, 50.0, size=(m, 2)), rng.uniform(1.0, 6.0, size=m), closed, service
    cells = rng.choice(36, size=m, replace=False)
    centres = np.column_stack([cells // 6, cells % 6]).astype(np.float64) * 10.0
    return centres, np.full(m, 2.0), closed, service


def _length(points: np.ndarray, closed: bool) -> float:
    return path_length(np.zeros(2), points, closed=closed) if points.size else 0.0


def check_one(seed: int, k: int, tally: Tally, *, kicks: int | None) -> None:
    centres, radii, closed, service = instance(seed, k)
    tag = f"seed {seed} instance {k} ({centres.shape[0]} targets, {'closed' if closed else 'open'}, {service})"
    tally.instances += 1
    inst = Instance(users=centres, user_radii=radii, origin=np.zeros(2))
    try:
        e = exact_trajectory(np.zeros(2), centres, radii, closed=closed)
        s = shortest_trajectory(inst, service=service, closed=closed, kicks=kicks)
    except Exception as exc:  # every exception counts: none is expected on valid input
        tally.errors.append(f"{tag}: {type(exc).__name__}: {exc}")
        return
    bad = tally.violations.append
    for name, points, length, bound, status, serv in (
        ("exact", e.points, e.length, e.lower.value, e.status, "flyby"),
        ("shortest", s.points, s.length, s.bound, s.status, service),
    ):
        if points is None or length is None:
            bad(f"{tag}: {name} returned no trajectory")
            continue
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if not check_trajectory(inst, pts, service=serv, closed=closed).ok:
            bad(f"{tag}: {name}'s trajectory misses a target")
        if abs(_length(pts, closed) - length) > length_slack(length):
            bad(f"{tag}: {name}'s length {length} is not its polyline's {_length(pts, closed)}")
        if bound is not None and bound > length + length_slack(length):
            bad(f"{tag}: {name}'s bound {bound} above its length {length}")
        if status is Status.OPTIMAL:
            if bound is None or bound < length - length_slack(length):
                bad(f"{tag}: {name} OPTIMAL with bound {bound} below length {length}")
            else:
                tally.max_optimal_gap = max(tally.max_optimal_gap, (length - bound) / max(length, 1.0))
    if e.length is None:
        return
    if e.status is Status.OPTIMAL:
        tally.exact_optimal += 1
    if s.status is Status.OPTIMAL:
        tally.shortest_optimal += 1
    if e.lower.value > s.length + length_slack(s.length):
        bad(f"{tag}: exact's bound {e.lower.value} above shortest's length {s.length}")
    if service == "flyby":
        if s.bound is not None and s.bound > e.length + length_slack(e.length):
            bad(f"{tag}: shortest's bound {s.bound} above exact's length {e.length}")
        if e.status is Status.OPTIMAL and s.status is Status.OPTIMAL:
            tally.both_optimal_flyby += 1
            if abs(e.length - s.length) > length_slack(max(e.length, s.length)):
                bad(f"{tag}: both OPTIMAL, lengths {e.length} and {s.length}")


def run_all(count: int, seed: int, kicks: int | None) -> Tally:
    tally = Tally()
    for k in range(count):
        check_one(seed, k, tally, kicks=kicks)
    return tally


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="exact and shortest trajectories against the tolerance policy.")
    p.add_argument("--count", type=int, default=500, help="instances (default 500)")
    p.add_argument("--seed", type=int, default=0, help="seed of the instances (default 0)")
    p.add_argument("--kicks", type=int, default=1,
                   help="shortest_trajectory's restarts (default 1: a weaker route, so the "
                        "branch-and-bound improves it more often; -1: its own default budget)")
    args = p.parse_args(argv)
    if args.count < 1:
        p.error("--count must be >= 1")
    t0 = time.perf_counter()
    tally = run_all(args.count, args.seed, None if args.kicks < 0 else args.kicks)
    for line in tally.errors + tally.violations:
        print(line)
    print(f"{tally.instances} instances (seed {args.seed}, kicks {args.kicks}), "
          f"{time.perf_counter() - t0:.0f} s: exact OPTIMAL {tally.exact_optimal}, "
          f"shortest OPTIMAL {tally.shortest_optimal}, both OPTIMAL fly-by {tally.both_optimal_flyby}; "
          f"exceptions {len(tally.errors)}, violations {len(tally.violations)}; "
          f"largest OPTIMAL relative gap {tally.max_optimal_gap:.2e} (LENGTH_RTOL {LENGTH_RTOL:g})")
    return 0 if not (tally.errors or tally.violations) else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
