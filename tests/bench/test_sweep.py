"""bench.sweep on a LocalCluster of 2 worker processes: rows equal a serial bench.compare
run, a killed worker loses and duplicates nothing, interrupt + resume gives the same store,
a failing task is a failed row, a bad spec is one line."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from bench.compare import Settings, evaluate_instance
from bench.harness.executor import dask_client
from bench.harness.store import Store
from bench.sweep import FAILED, finalize, run_sweep
from bench.sweep_spec import SpecError, parse_spec

ROOT = Path(__file__).resolve().parents[2]

TINY: dict[str, Any] = {
    "sweep": {
        "methods": ["milp-exact", "greedy"],
        "modes": ["strict", "d2d"],
        "seeds": [0, 1],
        "time_limit": 5.0,
    },
    "instances": [
        {"name": "tiny", "generator": "paper_setting", "params": {"n_pairs": 5}},
    ],
}


def _content(rows: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Rows by key, without the runtime (the only field that may differ between runs)."""
    return {r["key"]: {k: v for k, v in r.items() if k != "runtime_s"} for r in rows}


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    with dask_client(workers=2) as c:
        yield c


@pytest.fixture(scope="module")
def reference(client: Any, tmp_path_factory: pytest.TempPathFactory) -> list[dict[str, Any]]:
    """The tiny sweep run once, uninterrupted."""
    store = Store(tmp_path_factory.mktemp("ref") / "store")
    counts = run_sweep(parse_spec(TINY), client, store)
    assert (counts.done, counts.failed, counts.remaining) == (8, 0, 0)
    return store.rows()


def test_rows_equal_serial_compare(reference: list[dict[str, Any]]) -> None:
    spec = parse_spec(TINY)
    got = {(r["instance"], r["method"], r["mode"]): r for r in finalize(reference)}
    assert len(got) == len(spec.tasks) == 8
    # the sweep's tasks prove no trajectory bound of their own (they report no path gap)
    settings = Settings(("milp-exact", "greedy"), ("strict", "d2d"), 5.0, path_bound=False)
    seen = set()
    for task in spec.tasks:
        if task.instance_name in seen:
            continue
        seen.add(task.instance_name)
        for row in evaluate_instance(task.instance(), settings):
            mine = got[(row.instance, row.method, row.mode)]
            for field, value in row.record().items():
                if field != "runtime_s":
                    assert mine[field] == value, (row.instance, row.method, row.mode, field)
    assert len(seen) == 2
    assert any("bound by milp" in r["note"] for r in got.values() if r["method"] != "milp-exact")


def test_killed_worker_loses_and_duplicates_nothing(
    client: Any, reference: list[dict[str, Any]], tmp_path: Path
) -> None:
    store = Store(tmp_path / "store")
    arrived: list[str] = []
    killed: list[str] = []

    pids = client.run(os.getpid)

    def kill_one(row: dict[str, Any], _: Any) -> None:
        arrived.append(row["key"])
        if killed:
            return
        busy = [w for w, keys in client.processing().items() if keys]
        if busy:  # end a worker process that is running a task, as a crash would
            killed.append(busy[0])
            os.kill(pids[busy[0]], signal.SIGKILL)

    counts = run_sweep(parse_spec(TINY), client, store, on_row=kill_one)
    assert killed, "no worker was busy to kill"
    assert len(client.run(os.getpid)) < 2 or client.run(os.getpid) != pids  # it did die
    assert sorted(arrived) == sorted(set(arrived))  # no task stored twice
    assert (counts.done, counts.failed) == (8, 0)
    assert _content(store.rows()) == _content(reference)


def test_interrupted_and_resumed_equals_uninterrupted(
    client: Any, reference: list[dict[str, Any]], tmp_path: Path
) -> None:
    store = Store(tmp_path / "store")

    def stop(_: dict[str, Any], counts: Any) -> None:
        if counts.done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(parse_spec(TINY), client, store, on_row=stop)
    assert len(store.keys()) == 3
    with pytest.raises(Exception, match="--resume"):
        run_sweep(parse_spec(TINY), client, store)
    counts = run_sweep(parse_spec(TINY), client, store, resume=True)
    assert (counts.skipped, counts.done, counts.failed) == (3, 5, 0)
    assert _content(store.rows()) == _content(reference)


def test_failing_task_is_a_failed_row(
    client: Any, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from bench.sweep import main

    # Poisson(1) users: seeds 0 and 1 draw some, seed 2 none, which hppp refuses (on the worker)
    spec = tmp_path / "sparse.toml"
    spec.write_text(
        '[sweep]\nmethods = ["greedy"]\nmodes = ["strict"]\nseeds = [0, 1, 2]\n'
        'path_time_limit = 0.1\n[[instances]]\nname = "sparse"\ngenerator = "hppp"\n'
        "params = { density = 2.5e-7 }\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    code = main([str(spec), "--scheduler", client.scheduler.address, "--out", str(out)])
    assert code == 1
    assert "FAILED: sparse-s2 greedy strict: ParameterError: " in capsys.readouterr().err
    rows = {r["seed"]: r for r in Store(out / "store").rows()}
    assert sorted(rows) == [0, 1, 2]
    assert rows[2]["status"] == FAILED and rows[2]["note"].startswith("ParameterError: ")
    assert "\n" not in rows[2]["note"]
    assert rows[0]["verified"] and rows[1]["verified"]
    assert len((out / "results.csv").read_text(encoding="utf-8").splitlines()) == 4


def test_store_reads_no_temporary_file(tmp_path: Path, reference: list[dict[str, Any]]) -> None:
    store = Store(tmp_path)
    store.put(reference[0])
    (tmp_path / f".{reference[1]['key']}.123.tmp").write_bytes(b"PAR1 half")
    assert store.keys() == {reference[0]["key"]}
    assert _content(store.rows()) == _content(reference[:1])


@pytest.mark.parametrize(
    ("text", "expect"),
    [
        (
            '[sweep]\nmethods = ["greedy", "tsp"]\n[[instances]]\nname = "a"\ngenerator = "hppp"\nparams = { density = 1e-5 }\n',
            "sweep.methods = 'tsp'",
        ),
        (
            '[sweep]\nmethods = ["greedy"]\n[[instances]]\nname = "a"\ngenerator = "paper_setting"\ngrid = { n_pairs = [5, 0] }\n',
            "instances[0].grid.n_pairs = 0",
        ),
        (
            '[sweep]\nmethods = ["greedy"]\n[[instances]]\nname = "a"\ngenerator = "hppp"\nparams = { densty = 1e-5 }\n',
            "instances[0].params.densty = 1e-05",
        ),
        (
            '[sweep]\nmethods = ["greedy"]\ntime_limit = -1\n[[instances]]\nname = "a"\ngenerator = "hppp"\nparams = { density = 1e-5 }\n',
            "sweep.time_limit = -1",
        ),
        ("[sweep\n", "<toml>"),
    ],
)
def test_bad_spec_is_one_line_exit_2(tmp_path: Path, text: str, expect: str) -> None:
    from bench.sweep import PROG, main
    from disk_cover.cli import run

    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SystemExit) as exit_info:
        run(main, PROG, [str(path), "--out", str(tmp_path / "out")])
    assert exit_info.value.code == 2
    with pytest.raises(SpecError, match=expect.replace("[", r"\[").replace("]", r"\]")):
        from bench.sweep_spec import load_spec

        load_spec(path)
    assert not (tmp_path / "out").exists()


def test_ctrl_c_exits_130_and_keeps_rows(client: Any, tmp_path: Path) -> None:
    """Ctrl-C of ``python -m bench.sweep --scheduler`` (the fixture's workers, already
    started, keep the test short)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(
        '[sweep]\nmethods = ["greedy", "kmeans"]\nseeds = 300\npath_time_limit = 0.1\n'
        '[[instances]]\nname = "t"\ngenerator = "paper_setting"\nparams = { n_pairs = 10 }\n',
        encoding="utf-8",
    )
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "bench.sweep",
            str(spec),
            "--scheduler",
            client.scheduler.address,
            "--out",
            str(out),
        ],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # Ctrl-C in a terminal signals the whole process group
    )
    deadline = time.monotonic() + 60
    while len(Store(out / "store").keys()) < 3 and time.monotonic() < deadline:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert len(err.strip().splitlines()) == 1, err  # one line, no traceback
    (line,) = err.strip().splitlines()
    assert line.startswith("python -m bench.sweep: interrupted: ")
    stored = Store(out / "store").keys()
    assert 3 <= len(stored) < 1200  # stopped before the end (1200 tasks: minutes of work)
    lines = (out / "results.csv").read_text(encoding="utf-8").splitlines()
    assert len(lines) == 1 + len(stored)
    report = (out / "report.md").read_text(encoding="utf-8")
    assert f"{len(stored)} rows ({len(stored)} finished, 0 failed)" in report
    assert (out / "sp_ratio.png").stat().st_size > 0 and (out / "runtime.png").stat().st_size > 0


def test_executor_yields_results_and_one_line_errors(client: Any) -> None:
    import math

    from bench.harness.executor import run_unordered

    outs = {o.item: o for o in run_unordered(client, math.sqrt, [4.0, -1.0, 9.0])}
    assert outs[4.0].ok and outs[4.0].result == 2.0 and outs[9.0].result == 3.0
    assert not outs[-1.0].ok and outs[-1.0].error == "ValueError: math domain error"
