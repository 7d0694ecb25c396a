"""bench.compare end to end on the small data/ instances, its guard, and what it keeps when a
run is interrupted or fails (all in-process through ``main``)."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import bench.compare as compare
import bench.harness.methods as methods
from disk_cover import load_instance
from disk_cover.cli import run
from disk_cover.files import Journal
from disk_cover.status import Status

ROOT = Path(__file__).resolve().parents[2]


def small_files() -> list[Path]:
    files = [p for p in sorted((ROOT / "data").glob("*.json")) if load_instance(p).n <= 40]
    assert len(files) >= 4
    return files


def _jsonl(path: Path) -> list[dict]:  # type: ignore[type-arg]
    lines = [json.loads(line) for line in path.read_text().splitlines()]  # plain JSON Lines
    assert Journal(path).read() == [line["row"] for line in lines]  # each with its CRC32
    return [line["row"] for line in lines]


def test_compare_on_small_instances(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    files = small_files()[:4]  # clustered, no pairs, per-user radii, pairs
    out = tmp_path / "out"
    code = compare.main(["--instances", *map(str, files), "--out", str(out), "--jobs", "2"])
    captured = capsys.readouterr()
    assert code == 0, captured.out[-3000:] + captured.err[-3000:]
    rows = json.loads((out / "results.json").read_text())
    assert len(rows) == len(files) * len(methods.METHODS) * 2
    assert sorted(map(json.dumps, _jsonl(out / "results.jsonl"))) == sorted(map(json.dumps, rows))
    assert (out / "results.csv").read_text().count("\n") == len(rows) + 1
    assert "| instance |" in (out / "results.md").read_text()
    summary = (out / "summary.md").read_text()
    assert summary.count("\n") == 2 + len(methods.METHODS) * 2 and "| milp-exact | d2d |" in summary
    assert len(list((out / "figures").glob("*.png"))) == len(files)
    groups: dict[tuple[str, str], list[dict]] = {}  # type: ignore[type-arg]
    for r in rows:
        groups.setdefault((r["instance"], r["mode"]), []).append(r)
        assert r["verified"], r
        assert r["lower_bound"] is not None and r["stops"] >= r["lower_bound"], r
        assert math.isclose(r["sp_ratio"], r["stops"] / r["lower_bound"]), r
        # the reported path is the shortest tried: never longer than the method's own or
        # than the proven optimal order of the same SPs
        assert r["path_length"] <= r["own_length"] + 1e-6, r
        if r["path_opt"] is not None:
            assert r["own_length"] >= r["path_opt"] - 1e-6
            assert r["path_length"] <= r["path_opt"] + 1e-6, r
            assert math.isclose(r["own_path_ratio"], r["own_length"] / r["path_opt"]), r
    for group in groups.values():
        shortest = min(r["path_length"] for r in group)  # recomputed here, from every row
        for r in group:
            assert math.isclose(r["path_ratio"], r["path_length"] / shortest), r
    by = {(r["instance"], r["method"], r["mode"]): r for r in rows}
    for f in files:
        for mode in ("strict", "d2d"):
            exact = by[(f.stem, "milp-exact", mode)]
            assert exact["status"] == "OPTIMAL"
            assert exact["stops"] == exact["lower_bound"]  # a proven optimum meets its bound
            for m in methods.METHODS:
                assert by[(f.stem, m, mode)]["stops"] >= exact["stops"]
        assert (
            by[(f.stem, "milp-exact", "d2d")]["stops"]
            <= by[(f.stem, "milp-exact", "strict")]["stops"]
        )


def _lying_method(instance, *, d2d, seed, time_limit):  # type: ignore[no-untyped-def]
    # one SP at the origin: too few, and it serves almost nobody
    return np.array([instance.origin])


def _args(files: list[Path], out: Path, method: str = "greedy") -> list[str]:
    return [
        "--instances", *map(str, files), "--methods", method, "--modes", "strict",
        "--out", str(out), "--no-figures", "--quiet", "--no-report",
    ]  # fmt: skip


def _swap(monkeypatch: pytest.MonkeyPatch, name: str, func: Callable[..., object]) -> None:
    monkeypatch.setitem(methods.METHODS, name, methods.MethodSpec(name, func, "test"))  # type: ignore[arg-type]


def test_an_infeasible_plan_is_reported_never_a_reference(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    f = small_files()[0]
    code = compare.main(_args([f], tmp_path / "ref", "milp-exact,greedy"))
    assert code == 0
    ref = {r["method"]: r for r in json.loads((tmp_path / "ref" / "results.json").read_text())}
    capsys.readouterr()
    methods.register("liar", _lying_method)
    try:
        code = compare.main(_args([f], tmp_path / "run", "milp-exact,greedy,liar"))
    finally:
        methods.METHODS.pop("liar")
    err = capsys.readouterr().err
    assert code == 1
    assert f"{f.stem} liar strict: INFEASIBLE" in err and "unserved" in err
    rows = {r["method"]: r for r in json.loads((tmp_path / "run" / "results.json").read_text())}
    liar = rows.pop("liar")
    assert liar["status"] == "INFEASIBLE" and not liar["verified"]
    inst = load_instance(f)  # strict: a user is served when within its radius of the origin
    far = np.linalg.norm(inst.users - inst.origin, axis=1) > inst.radii
    assert liar["unserved"] == int(far.sum())
    assert liar["unserved"] > 0 and liar["sp_ratio"] is None and liar["path_gap"] is None
    assert liar["path_length"] < min(r["path_length"] for r in rows.values())  # short, and no reference
    for name, r in rows.items():  # every other row and reference is unchanged
        for key in ("stops", "lower_bound", "path_length", "path_ratio", "path_gap", "energy_kj"):
            assert r[key] == ref[name][key], (name, key)
    plan = tmp_path / "run" / "plans" / f"{f.stem}__liar__strict.json"
    assert json.loads(plan.read_text())["meta"]["status"] == "INFEASIBLE"


def test_guard_function() -> None:
    row = compare.Row(
        "i", "m", "strict", 5, 2, 3, 2 / 3, 10.0, "own", 1.0, 9.0, 0.1, 12.0, 30.0, 10.0,
        None, None, 0.1, True, Status.FEASIBLE, "",
    )  # fmt: skip
    assert len(compare.guard([row])) == 1
    row.stops = 3
    assert compare.guard([row]) == []
    row.verified, row.unserved = False, 2
    assert len(compare.guard([row])) == 1
    row.verified, row.unserved = True, 0
    row.path_lower_bound = 10.5  # a path shorter than a proven trajectory bound is a bug
    (line,) = compare.guard([row])
    assert "below the proven trajectory bound" in line
    row.path_lower_bound = 10.0
    assert compare.guard([row]) == []
    assert compare.Row.from_record(row.record()) == row
    row.claimed_bound = 4  # a claimed bound above a verified plan's 3 SPs is refuted
    assert "claims at least 4 SPs" in compare.guard([row])[0]
    row.claimed_bound = None
    # a heuristic that says it serves not everyone is honest, but still no plan: exit 1
    row.verified, row.status, row.stops, row.unserved = False, Status.INCOMPLETE, 1, 3
    (line,) = compare.guard([row])
    assert "INCOMPLETE" in line and "3 of 5 users unserved" in line


def _failing_on(name: str, exc: BaseException) -> Callable[..., object]:
    greedy = methods.BUILTIN["greedy"].func

    def method(instance, *, d2d, seed, time_limit):  # type: ignore[no-untyped-def]
        if instance.name == name:
            raise exc
        return greedy(instance, d2d=d2d, seed=seed, time_limit=time_limit)

    return method


def test_an_interrupted_run_keeps_the_finished_rows(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    files = small_files()[:3]
    _swap(monkeypatch, "greedy", _failing_on(files[1].stem, KeyboardInterrupt()))
    assert compare.main(_args(files, tmp_path)) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "interrupted" in err[0] and "kept 1 rows of 1 finished instance " in err[0], err
    assert f"{tmp_path}/results.jsonl" in err[0]
    rows = json.loads((tmp_path / "results.json").read_text())
    assert [r["instance"] for r in rows] == [files[0].stem]
    assert [r["instance"] for r in _jsonl(tmp_path / "results.jsonl")] == [files[0].stem]
    run_json = json.loads((tmp_path / "run.json").read_text())
    assert run_json["exit"] == 130 and run_json["end"] is not None


def test_a_failing_method_gets_failed_rows_and_the_others_go_on(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    files = small_files()[:3]
    _swap(monkeypatch, "greedy", _failing_on(files[1].stem, RuntimeError("bug")))
    assert compare.main(_args(files, tmp_path)) == 1
    err = capsys.readouterr().err
    assert f"{files[1].stem} greedy strict: FAILED: RuntimeError: bug" in err
    rows = json.loads((tmp_path / "results.json").read_text())
    assert [r["instance"] for r in rows] == [f.stem for f in files]
    assert [r["status"] for r in rows] == ["FEASIBLE", "FAILED", "FEASIBLE"]
    assert rows[0]["verified"] and rows[2]["verified"] and not rows[1]["verified"]


def test_an_output_folder_that_cannot_be_written_stops_before_any_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    calls: list[str] = []
    _swap(monkeypatch, "greedy", lambda instance, **k: calls.append(instance.name))
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    with pytest.raises(SystemExit) as stop:
        run(compare.main, compare.PROG, _args(small_files()[:1], blocker / "out"))
    err = capsys.readouterr().err
    assert stop.value.code == 2 and calls == []
    assert len(err.strip().splitlines()) == 1 and "--out" in err and "Traceback" not in err


@pytest.mark.parametrize(
    "extra",
    [["--methods", "magic"], ["--modes", "both"], ["--time-limit", "0"], ["--jobs", "0"], ["--methods", ","]],
)
def test_bad_options(tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]) -> None:
    f = str(small_files()[0])
    with pytest.raises(SystemExit) as stop:
        run(compare.main, compare.PROG, ["--instances", f, "--out", str(tmp_path), *extra])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert extra[1] in err
    assert not (tmp_path / "results.json").exists()


@pytest.mark.parametrize("name", ["../../escaped", "/tmp/abs/escaped", "ü/../ø", "x" * 300])
def test_no_file_lands_outside_out(tmp_path: Path, name: str) -> None:
    src = json.loads(small_files()[0].read_text())
    src["name"] = name
    inst = tmp_path / "in" / "i.json"
    inst.parent.mkdir()
    inst.write_text(json.dumps(src))
    out = tmp_path / "a" / "b" / "out"
    out.parent.mkdir(parents=True)
    (out / "figures").mkdir(parents=True)
    victim = tmp_path / "victim.png"
    victim.write_bytes(b"keep")
    before = {p for p in tmp_path.rglob("*") if out not in p.parents and p != out}
    args = ["--instances", str(inst), "--methods", "greedy", "--modes", "strict", "--out", str(out), "--quiet"]
    assert compare.main(args) == 0
    after = {p for p in tmp_path.rglob("*") if out not in p.parents and p != out}
    assert after == before and victim.read_bytes() == b"keep"
    assert not Path("/tmp/abs/escaped.png").exists()
    (fig,) = (out / "figures").iterdir()
    (plan,) = (out / "plans").iterdir()
    assert fig.parent == out / "figures" and plan.parent == out / "plans" and len(plan.name) < 255
    assert json.loads(plan.read_text())["instance"]["name"] == name  # the name itself is kept


def test_battery_gives_every_row_its_endurance(tmp_path: Path) -> None:
    from disk_cover.fleet import endurance

    f = small_files()[0]
    rows = {}
    for kj in ("10000", "20"):
        out = tmp_path / kj
        assert compare.main([*_args([f], out), "--battery-kj", kj]) == 0
        (rows[kj],) = json.loads((out / "results.json").read_text())
    assert rows["10000"]["one_charge"] is True and rows["10000"]["sorties"] == 1
    small = rows["20"]
    plan = json.loads((tmp_path / "20" / "plans" / f"{f.stem}__greedy__strict.json").read_text())
    again = endurance(load_instance(f), np.array(plan["refined"]), battery_j=20e3)
    assert small["energy_kj"] > 20 and small["one_charge"] is False
    assert small["sorties"] == again.sorties and (again.sorties is None or again.sorties >= 2)
