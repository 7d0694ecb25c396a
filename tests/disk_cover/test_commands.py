"""The one command line: every subcommand starts, and hostile input never gives a traceback.

A property test (hypothesis) drives the pipeline's subcommands with corrupt instance and plan
files, wrong types, out-of-range numbers and unwritable output paths, and asserts the
contract of :mod:`disk_cover.commands`: exit status 0, 1 (an infeasible plan) or 2 (bad
input, then exactly one line on stderr), never a traceback, and no file left half-written.
"""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from disk_cover.commands import COMMANDS, main

GOOD = {"schema": 1, "users": [[10.0, 10.0], [300.0, 40.0], [320.0, 60.0]], "radius": 50.0,
        "pairs": [[1, 2]]}
PLAN = {"schema": 1, "stops": [[10.0, 10.0], [310.0, 50.0]]}


def _call(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as stop:
            code = int(stop.code or 0)
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_command_has_help(name: str) -> None:
    code, out, err = _call(name, "--help")
    assert code == 0 and "usage" in out.lower() and err == "", (name, err)
    assert f"python -m disk_cover {name}" in out or name in ("sweep", "pareto", "scale", "cetsp"), out


def test_unknown_command_lists_the_known_ones() -> None:
    code, _, err = _call("covr")
    assert code == 2 and "known: check, generate" in err and len(err.strip().splitlines()) == 1


def test_the_pipeline_by_commands(tmp_path: Path) -> None:
    inst = tmp_path / "i.json"
    inst.write_text(json.dumps(GOOD))
    cover, path, plan = tmp_path / "c.json", tmp_path / "p.json", tmp_path / "k.json"
    assert _call("cover", str(inst), "--out", str(cover))[0] == 0
    assert _call("path", str(inst), str(cover), "--method", "exact", "--refine", "--out", str(path))[0] == 0
    code, out, _ = _call("score", str(inst), str(path), "--json")
    scored = json.loads(out)
    assert code == 0 and scored["feasible"] and scored["stops"] == scored["lower_bound"] == 2
    assert _call("plan", str(inst), "--method", "greedy", "--d2d", "--out", str(plan))[0] == 0
    assert json.loads(plan.read_text())["mode"] == "d2d"
    code, out, _ = _call("energy", str(inst), str(plan), "--json")
    assert code == 0 and json.loads(out)["energy_kj"] > 0
    bad = tmp_path / "one.json"
    bad.write_text(json.dumps({"schema": 1, "stops": [[10.0, 10.0]]}))
    code, out, _ = _call("score", str(inst), str(bad), "--quick")
    assert code == 1 and out.startswith("INFEASIBLE: 2 of 3 users unserved (users 1, 2)")


def _mutations() -> st.SearchStrategy[object]:
    junk = st.one_of(st.none(), st.booleans(), st.text(max_size=5), st.integers(-10**40, 10**40),
                     st.floats(allow_nan=True, allow_infinity=True), st.lists(st.integers(-3, 5), max_size=3))
    fields = st.sampled_from(["schema", "users", "radius", "pairs", "origin", "region", "altitude",
                              "radii", "channel", "name", "bogus"])
    return st.one_of(
        st.tuples(st.just("set"), fields, junk),
        st.tuples(st.just("drop"), fields, st.none()),
        st.tuples(st.just("text"), st.sampled_from(["{", "[]", "", "null", '{"schema": 1, "users": [[1e999, 0]]}',
                                                     "[" * 5000 + "]" * 5000]), st.none()),
    )


def _write(path: Path, base: dict, mutation: tuple) -> None:  # type: ignore[type-arg]
    kind, key, value = mutation
    if kind == "text":
        path.write_text(key)
        return
    data = dict(base)
    if kind == "drop":
        data.pop(key, None)
    else:
        data[key] = value
    path.write_text(json.dumps(data))


COMMAND_LINES = [
    ["check", "{i}"], ["cover", "{i}", "--out", "{o}"], ["cover", "{i}", "--fast", "--out", "{o}"],
    ["path", "{i}", "{p}", "--out", "{o}"], ["trajectory", "{i}", "--out", "{o}"],
    ["plan", "{i}", "--out", "{o}"], ["score", "{i}", "{p}", "--quick"], ["energy", "{i}", "{p}"],
]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(line=st.sampled_from(COMMAND_LINES), inst_mut=st.one_of(st.none(), _mutations()),
       plan_mut=st.one_of(st.none(), _mutations()), out_bad=st.booleans())
def test_hostile_input_never_gives_a_traceback(tmp_path_factory: pytest.TempPathFactory, line: list[str],
                                               inst_mut: tuple | None, plan_mut: tuple | None,  # type: ignore[type-arg]
                                               out_bad: bool) -> None:
    d = tmp_path_factory.mktemp("hostile")
    inst, plan = d / "i.json", d / "p.json"
    _write(inst, GOOD, inst_mut) if inst_mut else inst.write_text(json.dumps(GOOD))
    _write(plan, PLAN, plan_mut) if plan_mut else plan.write_text(json.dumps(PLAN))
    out = d / ("no-such-folder/o.json" if out_bad else "o.json")
    argv = [a.format(i=inst, p=plan, o=out) for a in line]
    code, _, err = _call(*argv)
    assert code in (0, 1, 2), (argv, code, err)
    assert "Traceback" not in err, err
    if code == 2:
        assert len(err.strip().splitlines()) == 1, err
        assert not out.exists()  # nothing written on bad input
    assert not list(d.rglob("*.tmp")), "a temporary file was left behind"
    if out.exists():
        json.loads(out.read_text())  # whole, never half-written
