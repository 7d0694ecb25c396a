"""``python -m disk_cover score INSTANCE PLAN [--d2d] [--json]``: score a plan file.

The plan (:mod:`disk_cover.planfile`, made here or elsewhere) is scored exactly as
``bench.compare`` scores a method's plan, by the same code (:func:`bench.harness.evaluate.
evaluate_instance` with the plan beside the exact MILP and the trajectory method, whose
proven bounds it is held against): verified by :func:`disk_cover.verify`, its SP count
against the proven lower bound, its own path (its order, or the nearest-SP rule) and the
toolkit's path (best order, then SOCP refinement) against the proven trajectory bound, and
the energy of both. So re-scoring a plan that ``bench.compare`` saved reproduces its row.
``--quick`` skips the two methods: the SP bound is then the packing / LP bound and the
length bound the branch-and-bound's at its node budget, both proven, maybe weaker.

Mode: ``--d2d`` or ``--strict``, else the plan's own ``mode``, else strict. Exit status: 0
when the plan serves every user, 1 when it does not (how many, and which), 2 on bad input.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from disk_cover.cli import ArgumentParser, run
from disk_cover.errors import ParameterError

PROG = "python -m disk_cover score"
SHOW_UNSERVED = 20


def _parser(prog: str) -> ArgumentParser:
    p = ArgumentParser(prog=prog, description="Verify a plan file and hold it against proven bounds.")
    p.add_argument("instance", metavar="INSTANCE", help="the instance JSON file")
    p.add_argument("plan", metavar="PLAN", help="the plan JSON file (docs/formats.md)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--d2d", action="store_true", help="D2D mode (default: the plan's mode, else strict)")
    mode.add_argument("--strict", action="store_true", help="strict mode")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--quick", action="store_true",
                   help="skip the exact MILP and the trajectory (weaker proven bounds, seconds less)")
    p.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                   help="seconds for the MILP and the trajectory bound (default 60, as bench.compare)")
    p.add_argument("--seed", type=int, default=0, help="seed of the trajectory search (default 0)")
    p.add_argument("--hover-s", type=float, default=None, metavar="S", help="hover seconds per stop")
    p.add_argument("--demand-mbit", type=float, default=None, metavar="MBIT",
                   help="per-user demand, Mbit (default 10 Mbit at 1 MHz)")
    p.add_argument("--speed", type=float, default=None, metavar="M_PER_S",
                   help="mission speed, m/s (default: the maximum-range speed)")
    return p


def _mode(args: Any, plan_mode: str | None) -> str:
    if args.d2d:
        return "d2d"
    if args.strict:
        return "strict"
    return plan_mode or "strict"


def score(instance_path: str, plan_path: str, *, mode: str | None = None, quick: bool = False,
          time_limit: float = 60.0, seed: int = 0, **mission: Any) -> dict[str, Any]:
    """The scored row of a plan file as a dict (bench.compare's row fields, plus
    ``feasible``, ``unserved_users`` and ``instance_sha256``)."""
    from bench.harness.evaluate import Settings, evaluate_instance
    from disk_cover.instance.model import load_instance
    from disk_cover.planfile import file_sha256, load_plan
    from disk_cover.verify import verify

    instance = load_instance(instance_path)
    plan = load_plan(plan_path)
    mode = mode or plan.mode or "strict"
    name = plan.instance.get("name")
    if name is not None and name != instance.name:
        raise ParameterError("PLAN", plan_path, f"is for instance {name!r}, not {instance.name!r}")
    sha = file_sha256(instance_path)
    label = f"plan:{plan.method or 'plan'}"
    plan = replace(plan, mode=mode, instance={})
    settings = Settings(methods=() if quick else ("milp-exact", "trajectory"), modes=(mode,),
                        time_limit=time_limit, seed=seed, plans=((label, plan),), **mission)
    (row,) = [r for r in evaluate_instance(instance, settings) if r.method == label]
    unserved = verify(instance, plan.own_stops, d2d=mode == "d2d").unserved
    out = {**row.record(), "method": plan.method, "feasible": row.verified,
           "unserved_users": [int(u) for u in unserved[:SHOW_UNSERVED]], "instance_sha256": sha}
    if plan.instance.get("sha256") not in (None, sha):
        out["note"] = "; ".join(x for x in (out["note"], "the plan names another sha256 of the instance") if x)
    return out


def _text(r: dict[str, Any]) -> str:
    def m(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f} m"

    def pct(v: float | None) -> str:
        return "-" if v is None else f"{100 * v:.2f} %"

    lines = [
        f"{r['instance']} ({r['mode']}): {r['stops']} SPs, proven lower bound {r['lower_bound']}"
        + ("" if r["sp_ratio"] is None else f" (SPs / LB {r['sp_ratio']:.3f})"),
        f"own path {m(r['own_length'])}, toolkit path {m(r['path_length'])} ({r['path_method']}), "
        f"proven trajectory bound {m(r['path_lower_bound'])}, path gap {pct(r['path_gap'])}",
        f"energy {r['energy_kj']:.2f} kJ along the toolkit path ({r['own_energy_kj']:.2f} kJ own), "
        f"mission {r['mission_s']:.0f} s",
    ]
    if r["feasible"]:
        lines.insert(0, "FEASIBLE: every user served")
    else:
        shown = ", ".join(map(str, r["unserved_users"]))
        more = "" if r["unserved"] <= len(r["unserved_users"]) else ", ..."
        lines.insert(0, f"INFEASIBLE: {r['unserved']} of {r['users']} users unserved (users {shown}{more})")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    from disk_cover.energy.mission import hover_from_args
    from disk_cover.planfile import load_plan

    args = _parser(prog).parse_args(argv)
    if not (args.time_limit > 0):
        raise ParameterError("--time-limit", args.time_limit, "must be > 0 (seconds)")
    plan_mode = load_plan(args.plan).mode
    r = score(args.instance, args.plan, mode=_mode(args, plan_mode), quick=args.quick,
              time_limit=args.time_limit, seed=args.seed, speed=args.speed,
              hover=hover_from_args(args.hover_s, args.demand_mbit))
    print(json.dumps(r, allow_nan=False, default=str) if args.json else _text(r))
    return 0 if r["feasible"] else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
