"""Seeded instance generators: HPPP users, Thomas-clustered users, D2D pairs, the paper's
setting, and the committed ``data/`` set.

Every generator takes ``seed`` and uses its own ``numpy.random.Generator``; the same seed
gives the same instance, bit for bit.

The point processes (HPPP, Thomas, D2D pairs) are in :mod:`disk_cover.instance.processes`
and re-exported here.

Command line::

    python -m disk_cover.instance.generate hppp --density 1e-5 --seed 0 --pairs --out users.json
    python -m disk_cover.instance.generate thomas --parent-density 1e-6 --mean-offspring 20 --sigma 100 --seed 0 --out c.json
    python -m disk_cover.instance.generate paper --n-pairs 20 --distribution clustered --seed 3 --out p.json
    python -m disk_cover.instance.generate dataset --out data/
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import ParameterError
from disk_cover.instance.model import DEFAULT_ALTITUDE, Instance, save_instance
from disk_cover.instance.processes import (
    MAX_USERS,
    PAPER_ALTITUDE,
    PAPER_RADIUS,
    PAPER_REGION,
    add_pairs,
    as_region,
    expected_count,
    finish_instance,
    hppp,
    in_region,
    positive,
    thomas,
    thomas_points,
    uniform_points,
)

__all__ = [
    "hppp",
    "thomas",
    "paper_setting",
    "add_pairs",
    "dataset",
    "large",
    "PAPER_REGION",
    "PAPER_RADIUS",
    "PAPER_ALTITUDE",
    "MAX_USERS",
]


def paper_setting(
    *,
    seed: int = 0,
    n_pairs: int = 20,
    distribution: str = "hppp",
    pairs: bool = True,
    clusters: int = 4,
    sigma: float = 150.0,
    radii: tuple[float, float] | None = None,
    name: str = "",
) -> Instance:
    """The paper's simulation setting (section 4): a 2 km x 2 km square, H = 100 m,
    R = 400 m, the UAV starting at the corner (0, 0), ``n_pairs`` D2D pairs.

    A fixed number of pairs (the paper's figures show a fixed, small count). ``distribution``
    "hppp" places the heads uniformly (an HPPP conditioned on its count); "clustered" places
    them Gaussian (``sigma``) around ``clusters`` uniform centres, redrawn inside the region.
    With ``pairs=False``, ``n_pairs`` users and no pairs.
    """
    if isinstance(n_pairs, bool) or not isinstance(n_pairs, int) or n_pairs < 1:
        raise ParameterError("n_pairs", n_pairs, "must be an integer >= 1")
    expected_count("n_pairs", 2.0 * n_pairs)
    reg = as_region(PAPER_REGION)
    rng = np.random.default_rng(seed)
    if distribution == "hppp":
        heads = uniform_points(rng, n_pairs, reg)
    elif distribution == "clustered":
        if isinstance(clusters, bool) or not isinstance(clusters, int) or clusters < 1:
            raise ParameterError("clusters", clusters, "must be an integer >= 1")
        sd = positive("sigma", sigma)
        centres = uniform_points(rng, clusters, reg)
        heads = np.empty((n_pairs, 2))
        todo = np.arange(n_pairs)
        which = rng.integers(0, clusters, size=n_pairs)
        while todo.size:
            cand = centres[which[todo]] + rng.normal(0.0, sd, size=(todo.size, 2))
            inside = in_region(cand, reg)
            heads[todo[inside]] = cand[inside]
            todo = todo[~inside]
    else:
        raise ParameterError("distribution", distribution, "must be 'hppp' or 'clustered'")
    if pairs:
        users, pr = add_pairs(heads, reg, rng)
    else:
        users, pr = heads, None
    return finish_instance(
        users,
        pr,
        reg,
        rng,
        radius=PAPER_RADIUS,
        altitude=PAPER_ALTITUDE,
        origin=(0.0, 0.0),
        radii=radii,
        name=name,
    )


LARGE_PROCESSES = ("hppp", "thomas")
"""The processes of :func:`large`."""


def large(process: str, n: int, *, seed: int, pairs: bool = False) -> Instance:
    """About ``n`` users in the paper's 2 km square (R = 400 m), for the scale benchmarks.

    ``process``: "hppp" (density n / 4e6 per m^2, so Poisson(n) users) or "thomas" (parents
    of density 2.5e-6 per m^2, sigma = 120 m, offspring drawn for about 1.5 n users in the
    square and then thinned at random to exactly n: an independent thinning of a Thomas
    process is a Thomas process with fewer offspring; a draw with fewer keeps them all).
    ``pairs``: half the users are heads, each with a D2D partner 10-50 m away."""
    if process not in LARGE_PROCESSES:
        raise ParameterError("process", process, f"must be one of {', '.join(LARGE_PROCESSES)}")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_USERS:
        raise ParameterError("n", n, f"must be an integer in 1..{MAX_USERS}")
    reg = as_region(PAPER_REGION)
    area = float((reg[2] - reg[0]) * (reg[3] - reg[1]))
    name = f"{process}-{'pairs' if pairs else 'nopairs'}-n{n}-s{seed}"
    if process == "hppp":
        return hppp(n / area, seed=seed, pairs=pairs, name=name)
    rng = np.random.default_rng(seed)
    heads_wanted = n // 2 if pairs else n
    parent_density = 2.5e-6
    pts = thomas_points(rng, parent_density, 1.5 * heads_wanted / (parent_density * area), 120.0, reg)
    if pts.shape[0] > heads_wanted:
        pts = pts[np.sort(rng.choice(pts.shape[0], heads_wanted, replace=False))]
    users, pr = add_pairs(pts, reg, rng) if pairs else (pts, None)
    return finish_instance(users, pr, reg, rng, radius=PAPER_RADIUS, altitude=DEFAULT_ALTITUDE,
                   origin=(0.0, 0.0), radii=None, name=name)


def dataset() -> list[Instance]:
    """The committed ``data/`` set: the paper's setting (2 km square, R = 400 m, H = 100 m,
    origin (0, 0)) at several sizes and densities, uniform and clustered, with and without
    D2D pairs, one with per-user radii. Names say what each is; ``n`` is the user count."""
    out: list[Instance] = []

    def named(inst: Instance, stem: str) -> None:
        out.append(inst.replace(name=f"{stem}-n{inst.n}"))

    # Small: the paper's figures (fixed pair counts), solve exactly in seconds.
    for seed, n_pairs, dist in [
        (1, 15, "hppp"),
        (2, 20, "hppp"),
        (3, 30, "hppp"),
        (4, 20, "clustered"),
        (5, 30, "clustered"),
    ]:
        named(
            paper_setting(seed=seed, n_pairs=n_pairs, distribution=dist),
            f"paper-{dist}-pairs-s{seed}",
        )
    named(
        paper_setting(seed=6, n_pairs=40, distribution="hppp", pairs=False), "paper-hppp-nopairs-s6"
    )
    named(
        paper_setting(seed=7, n_pairs=50, distribution="clustered", pairs=False),
        "paper-clustered-nopairs-s7",
    )
    named(
        paper_setting(seed=8, n_pairs=20, radii=(300.0, 400.0)), "paper-hppp-pairs-radii300to400-s8"
    )
    # HPPP at several densities (users per m^2): 200, 400, 1000, 2000 users expected.
    named(hppp(5e-5, seed=9, pairs=True), "hppp-pairs-lam5e-5-s9")
    named(hppp(1e-4, seed=10, pairs=False), "hppp-nopairs-lam1e-4-s10")
    named(hppp(2.5e-4, seed=11, pairs=True), "hppp-pairs-lam2.5e-4-s11")
    named(hppp(5e-4, seed=12, pairs=True), "hppp-pairs-lam5e-4-s12")
    # Thomas clusters: 8 parents expected, 40 users each.
    named(thomas(2e-6, 40.0, 120.0, seed=13, pairs=True), "thomas-pairs-s13")
    named(thomas(2e-6, 40.0, 120.0, seed=14, pairs=False), "thomas-nopairs-s14")
    return out


# ---------------------------------------------------------------------------- command line
def _parser(prog: str) -> ArgumentParser:
    p = ArgumentParser(prog=prog, description="Generate seeded instances.")
    sub = p.add_subparsers(dest="kind", required=True)

    def common(q: ArgumentParser, *, pairs: bool = True) -> None:
        q.add_argument("--seed", type=int, required=True, help="the generator's seed")
        q.add_argument("--out", required=True, metavar="FILE", help="output JSON file")
        q.add_argument("--name", default=None, help="the instance's name (default: the file stem)")
        if pairs:
            q.add_argument("--pairs", action="store_true", help="D2D pairs")
        q.add_argument(
            "--radii",
            type=float,
            nargs=2,
            metavar=("LO", "HI"),
            default=None,
            help="per-user radii, uniform in [LO, HI]",
        )

    def geometry(q: ArgumentParser) -> None:
        q.add_argument(
            "--region",
            type=float,
            nargs=4,
            default=list(PAPER_REGION),
            metavar=("XMIN", "YMIN", "XMAX", "YMAX"),
            help=f"the region, metres (default {list(PAPER_REGION)}: the paper's 4 km^2)",
        )
        q.add_argument("--radius", type=float, default=PAPER_RADIUS, metavar="M",
                       help=f"coverage radius R, metres (default {PAPER_RADIUS:g}, the paper's)")
        q.add_argument("--altitude", type=float, default=DEFAULT_ALTITUDE, metavar="M",
                       help=f"UAV altitude H, metres (default {DEFAULT_ALTITUDE:g})")
        q.add_argument("--origin", type=float, nargs=2, default=[0.0, 0.0], metavar=("X", "Y"),
                       help="the UAV's start, metres (default 0 0)")
        q.add_argument("--d2d-range", type=float, nargs=2, default=[10.0, 50.0], metavar=("LO", "HI"),
                       help="D2D partner distance, metres, uniform in [LO, HI] (default 10 50)")

    q = sub.add_parser("hppp", help="homogeneous Poisson users")
    q.add_argument("--density", type=float, required=True, help="users per m^2")
    common(q)
    geometry(q)
    q = sub.add_parser("thomas", help="Thomas-clustered users")
    q.add_argument("--parent-density", type=float, required=True, help="cluster centres per m^2")
    q.add_argument("--mean-offspring", type=float, required=True, help="mean users per cluster")
    q.add_argument("--sigma", type=float, required=True, metavar="M", help="cluster spread, metres")
    common(q)
    geometry(q)
    q = sub.add_parser("paper", help="the paper's setting")
    q.add_argument("--n-pairs", type=int, default=20, help="D2D pairs (default 20, the paper's)")
    q.add_argument("--distribution", choices=["hppp", "clustered"], default="hppp",
                   help="user distribution (default hppp)")
    q.add_argument("--no-pairs", action="store_true", help="users without D2D pairs")
    common(q, pairs=False)
    q = sub.add_parser("large", help="about N users in the paper's square (scale preset)")
    q.add_argument("--process", choices=list(LARGE_PROCESSES), default="hppp", help="point process (default hppp)")
    q.add_argument("--n", type=int, required=True, help="users (about)")
    common(q, pairs=True)
    q = sub.add_parser("dataset", help="write the committed data/ set")
    q.add_argument("--out", required=True, metavar="DIR", help="output folder")
    return p


PROG = "python -m disk_cover generate"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from bench.harness.output import check_writable
    from disk_cover.commands.common import check_out_file

    args = _parser(prog).parse_args(argv)
    if args.kind == "dataset":
        check_writable(Path(args.out))
    else:
        check_out_file(args.out)
    if args.kind == "dataset":
        folder = Path(args.out)
        folder.mkdir(parents=True, exist_ok=True)
        for inst in dataset():
            save_instance(inst, folder / f"{inst.name}.json")
            print(f"{folder / (inst.name + '.json')}: {inst.n} users, {len(inst.pairs)} pairs")
        return 0
    radii = tuple(args.radii) if args.radii else None
    if args.kind in ("hppp", "thomas"):
        common: dict[str, Any] = dict(
            seed=args.seed, radius=args.radius, altitude=args.altitude, origin=args.origin,
            pairs=args.pairs, d2d_range=args.d2d_range, radii=radii,
        )  # fmt: skip
    if args.kind == "hppp":
        inst = hppp(args.density, args.region, **common)
    elif args.kind == "large":
        if radii is not None:
            raise ParameterError("--radii", list(radii), "the large preset has the paper's R = 400 m")
        inst = large(args.process, args.n, seed=args.seed, pairs=args.pairs)
    elif args.kind == "thomas":
        inst = thomas(args.parent_density, args.mean_offspring, args.sigma, args.region, **common)
    else:
        inst = paper_setting(
            seed=args.seed,
            n_pairs=args.n_pairs,
            distribution=args.distribution,
            pairs=not args.no_pairs,
            radii=radii,
        )
    inst = inst.replace(name=args.name if args.name is not None else Path(args.out).stem)
    save_instance(inst, args.out)
    print(f"{args.out}: {inst.n} users, {len(inst.pairs)} pairs")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
