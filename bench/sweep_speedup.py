"""``python -m bench.sweep_speedup [SPEC.toml] [--workers 1,2]``: the sweep's speed-up with
more local worker processes.

Runs the spec (default ``bench/sweeps/smoke.toml``) from an empty store once per worker
count, each on a fresh LocalCluster, and prints the cluster's start-up seconds, the sweep's
seconds (first task submitted to last row stored), the tasks per second and the speed-up
over the first worker count. The stores go to a temporary folder and are dropped, after a
check that every run stored the same keys with the same SP counts.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from bench.harness.executor import dask_client
from bench.harness.store import Store
from bench.sweep import run_sweep
from bench.sweep_spec import load_spec


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m bench.sweep_speedup", description=__doc__.split("\n")[0]
    )
    p.add_argument("spec", nargs="?", default="bench/sweeps/smoke.toml")
    p.add_argument("--workers", default="1,2", help="comma-separated worker counts (default 1,2)")
    args = p.parse_args(argv)
    spec = load_spec(args.spec)
    counts = [int(w) for w in args.workers.split(",")]
    print(f"{args.spec}: {len(spec.tasks)} tasks")
    print("| workers | start-up s | sweep s | tasks/s | speed-up |\n|---|---|---|---|---|")
    first: float | None = None
    stops: dict[str, object] | None = None
    with tempfile.TemporaryDirectory() as tmp:
        for w in counts:
            t0 = time.perf_counter()
            store = Store(Path(tmp) / f"w{w}" / "store")
            with dask_client(workers=w) as client:
                t1 = time.perf_counter()
                done = run_sweep(spec, client, store)
                t2 = time.perf_counter()
            sweep = t2 - t1
            first = sweep if first is None else first
            mine = {r["key"]: r["stops"] for r in store.rows()}
            if stops is not None and mine != stops:
                print(f"warning: {w} workers stored other SP counts than the first run")
            stops = mine
            print(
                f"| {w} | {t1 - t0:.1f} | {sweep:.1f} | {done.done / sweep:.2f} | {first / sweep:.2f} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
