"""Seeded point processes of users: HPPP, Thomas clusters, D2D pairs.

Every generator takes ``seed`` and uses its own ``numpy.random.Generator``; the same seed
gives the same instance, bit for bit. The scenarios built on them (the paper's setting,
the large instances, the committed ``data/`` set) and the command line are in
:mod:`disk_cover.instance.generate`.

HPPP (homogeneous Poisson point process, the paper's phi_D): the user count is
Poisson(lambda * S) and the users are uniform in the region. With ``pairs=True`` the process
places the first member of each D2D pair with density lambda / 2 and each gets a partner at a
uniform distance in ``d2d_range`` (default 10 to 50 m) and a uniform direction, redrawn until
it falls inside the region; the expected user count stays lambda * S.

Thomas cluster process: parents are an HPPP of density ``parent_density`` on the region
grown by 4 sigma (so that clusters near the border are not thinned), each parent has a
Poisson(``mean_offspring``) number of users, Gaussian around it with standard deviation
``sigma`` per axis, and users outside the region are dropped. The intensity inside the
region is parent_density * mean_offspring.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from disk_cover.errors import ParameterError
from disk_cover.instance.model import DEFAULT_ALTITUDE, Instance
from disk_cover.limits import MAX_USERS

__all__ = [
    "hppp", "thomas", "add_pairs", "PAPER_REGION", "PAPER_RADIUS", "PAPER_ALTITUDE", "MAX_USERS",
    "as_region", "positive", "d2d_range_of", "expected_count", "in_region", "uniform_points",
    "per_user_radii", "finish_instance", "process_instance", "thomas_points",
]

PAPER_REGION = (0.0, 0.0, 2000.0, 2000.0)
"""The paper's 4 km^2 square region (section 4)."""
PAPER_RADIUS = 400.0
"""The coverage radius the paper's simulations use (section 4: R_C* = 430 m, rounded down)."""
PAPER_ALTITUDE = 100.0


def as_region(region: Sequence[float]) -> NDArray[np.float64]:
    r = np.asarray(region, dtype=np.float64).reshape(-1)
    if r.shape != (4,) or not np.isfinite(r).all() or r[2] <= r[0] or r[3] <= r[1]:
        raise ParameterError(
            "region", list(region), "must be [xmin, ymin, xmax, ymax] with positive area"
        )
    return r


def positive(name: str, value: float, *, zero_ok: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(name, value, "must be a finite number")
    if value < 0 or (value == 0 and not zero_ok):
        raise ParameterError(name, value, "must be >= 0" if zero_ok else "must be > 0")
    return float(value)


def d2d_range_of(d2d_range: Sequence[float], region: NDArray[np.float64]) -> tuple[float, float]:
    if len(d2d_range) != 2:
        raise ParameterError("d2d_range", d2d_range, "must be (min, max) in metres")
    lo = positive("d2d_range[0]", d2d_range[0], zero_ok=True)
    hi = positive("d2d_range[1]", d2d_range[1])
    if lo > hi:
        raise ParameterError("d2d_range", list(d2d_range), "needs min <= max")
    diag = math.hypot(region[2] - region[0], region[3] - region[1])
    if lo >= diag:
        raise ParameterError(
            "d2d_range", list(d2d_range), f"no partner fits: the region's diagonal is {diag:.1f} m"
        )
    return lo, hi


def expected_count(name: str, mean: float) -> None:
    if mean > MAX_USERS:
        raise ParameterError(
            name, mean, f"expects {mean:.3g} users, more than the cap MAX_USERS = {MAX_USERS}"
        )


def in_region(points: NDArray[np.float64], region: NDArray[np.float64]) -> NDArray[np.bool_]:
    """(k,) which points lie in the region [xmin, ymin, xmax, ymax] (borders included)."""
    inside = np.logical_and((points >= region[:2]).all(axis=1), (points <= region[2:]).all(axis=1))
    return np.asarray(inside, dtype=bool)


def uniform_points(
    rng: np.random.Generator, count: int, region: NDArray[np.float64]
) -> NDArray[np.float64]:
    return rng.uniform(region[:2], region[2:], size=(count, 2))


def add_pairs(
    heads: NDArray[np.float64],
    region: NDArray[np.float64],
    rng: np.random.Generator,
    d2d_range: tuple[float, float] = (10.0, 50.0),
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Give each head a D2D partner at a uniform distance in ``d2d_range`` and a uniform
    direction, redrawn until inside ``region``. Returns the users (heads first, then their
    partners in the same order) and the pairs [[i, i + h], ...]."""
    h = heads.shape[0]
    partners = np.empty_like(heads)
    todo = np.arange(h)
    for _ in range(10_000):
        if todo.size == 0:
            break
        dist = rng.uniform(d2d_range[0], d2d_range[1], size=todo.size)
        ang = rng.uniform(0.0, 2.0 * np.pi, size=todo.size)
        cand = heads[todo] + np.column_stack([dist * np.cos(ang), dist * np.sin(ang)])
        inside = in_region(cand, region)
        partners[todo[inside]] = cand[inside]
        todo = todo[~inside]
    if todo.size:
        raise ParameterError(
            "d2d_range", list(d2d_range), "no partner position inside the region was found"
        )
    users = np.vstack([heads, partners])
    pairs = np.column_stack([np.arange(h), np.arange(h) + h]).astype(np.int64)
    return users, pairs


def per_user_radii(
    rng: np.random.Generator, n: int, radii: tuple[float, float] | None
) -> NDArray[np.float64] | None:
    if radii is None:
        return None
    lo = positive("radii[0]", radii[0])
    hi = positive("radii[1]", radii[1])
    if lo > hi:
        raise ParameterError("radii", list(radii), "needs min <= max")
    return rng.uniform(lo, hi, size=n)


def finish_instance(
    users: NDArray[np.float64],
    pairs: NDArray[np.int64] | None,
    region: NDArray[np.float64],
    rng: np.random.Generator,
    *,
    radius: float,
    altitude: float,
    origin: Sequence[float],
    radii: tuple[float, float] | None,
    name: str,
) -> Instance:
    if users.shape[0] == 0:
        raise ParameterError(
            "density", 0, "the draw holds no user; raise the density or change the seed"
        )
    return Instance(
        users=users,
        radius=positive("radius", radius),
        altitude=positive("altitude", altitude),
        origin=np.asarray(origin, dtype=np.float64),
        region=region,
        pairs=pairs if pairs is not None else np.zeros((0, 2), dtype=np.int64),
        user_radii=per_user_radii(rng, users.shape[0], radii),
        name=name,
        source="<generate>",
    )


def process_instance(
    draw: Callable[[np.random.Generator, float], NDArray[np.float64]],
    reg: NDArray[np.float64],
    seed: int,
    pairs: bool,
    d2d_range: Sequence[float],
    **finish: Any,
) -> Instance:
    """The instance of a point process: ``draw(rng, 1)`` gives the users, or with ``pairs``
    ``draw(rng, 1/2)`` the heads (half the intensity), each then given a partner."""
    rng = np.random.default_rng(seed)
    if pairs:
        rng_d2d = d2d_range_of(d2d_range, reg)
        users, pr = add_pairs(draw(rng, 0.5), reg, rng, rng_d2d)
    else:
        users, pr = draw(rng, 1.0), None
    return finish_instance(users, pr, reg, rng, **finish)


def hppp(
    density: float,
    region: Sequence[float] = PAPER_REGION,
    *,
    seed: int,
    radius: float = PAPER_RADIUS,
    altitude: float = DEFAULT_ALTITUDE,
    origin: Sequence[float] = (0.0, 0.0),
    pairs: bool = False,
    d2d_range: Sequence[float] = (10.0, 50.0),
    radii: tuple[float, float] | None = None,
    name: str = "",
) -> Instance:
    """Users of a homogeneous Poisson point process of ``density`` (users per m^2).

    With ``pairs``, heads of density lambda / 2 each get a partner (see the module notes).
    ``radii=(lo, hi)`` draws a per-user radius uniformly in [lo, hi].
    """
    lam = positive("density", density)
    reg = as_region(region)
    area = float((reg[2] - reg[0]) * (reg[3] - reg[1]))
    expected_count("density", lam * area)

    def draw(rng: np.random.Generator, share: float) -> NDArray[np.float64]:
        return uniform_points(rng, int(rng.poisson(lam * area * share)), reg)

    return process_instance(
        draw, reg, seed, pairs, d2d_range,
        radius=radius, altitude=altitude, origin=origin, radii=radii, name=name,
    )  # fmt: skip


def thomas_points(
    rng: np.random.Generator,
    parent_density: float,
    mean_offspring: float,
    sigma: float,
    reg: NDArray[np.float64],
) -> NDArray[np.float64]:
    grown = np.concatenate([reg[:2] - 4 * sigma, reg[2:] + 4 * sigma])
    garea = float((grown[2] - grown[0]) * (grown[3] - grown[1]))
    parents = uniform_points(rng, int(rng.poisson(parent_density * garea)), grown)
    counts: NDArray[np.int64] = np.asarray(rng.poisson(mean_offspring, size=parents.shape[0]))
    centres: NDArray[np.float64] = np.repeat(parents, counts, axis=0)
    pts: NDArray[np.float64] = centres + rng.normal(0.0, sigma, size=centres.shape)
    inside = in_region(pts, reg)
    return pts[inside]


def thomas(
    parent_density: float,
    mean_offspring: float,
    sigma: float,
    region: Sequence[float] = PAPER_REGION,
    *,
    seed: int,
    radius: float = PAPER_RADIUS,
    altitude: float = DEFAULT_ALTITUDE,
    origin: Sequence[float] = (0.0, 0.0),
    pairs: bool = False,
    d2d_range: Sequence[float] = (10.0, 50.0),
    radii: tuple[float, float] | None = None,
    name: str = "",
) -> Instance:
    """Clustered users of a Thomas process (see the module notes). With ``pairs`` the
    process gives the heads (mean_offspring / 2 per parent) and each gets a partner."""
    lam_p = positive("parent_density", parent_density)
    mu = positive("mean_offspring", mean_offspring)
    sd = positive("sigma", sigma)
    reg = as_region(region)
    area = float((reg[2] - reg[0]) * (reg[3] - reg[1]))
    expected_count("mean_offspring", lam_p * mu * area)

    def draw(rng: np.random.Generator, share: float) -> NDArray[np.float64]:
        return thomas_points(rng, lam_p, mu * share, sd, reg)

    return process_instance(
        draw, reg, seed, pairs, d2d_range,
        radius=radius, altitude=altitude, origin=origin, radii=radii, name=name,
    )  # fmt: skip
