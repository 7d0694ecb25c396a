"""bench.report's page, read back from the HTML (the browser tests are in
test_report_browser.py): every number of the table is the one of results.json, the hover
lists the users a brute-force distance check finds, the page fetches nothing, bad folders
and files are the toolkit's own errors (one line and exit status 2 at the command line)."""

from __future__ import annotations

import json
import math
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from bench.report import read_run, write_report
from bench.report.style import HOVER_USERS
from bench.report.table import cell_text
from disk_cover.commands import main as disk_cover_main
from disk_cover.errors import InstanceError, ParameterError
from disk_cover.instance.model import load_instance


class Page(HTMLParser):
    """The table's rows (per cell: key, data-v, text) and the page's JSON and scripts."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.rows: list[list[tuple[str, str, str]]] = []
        self.scripts: dict[str, str] = {}
        self.srcs: list[str] = []
        self._cell: list[str] | None = None
        self._script: str | None = None
        self.feed(text)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        self.srcs += [v for k, v in attrs if k in ("src", "href") and v and not v.startswith("#")]
        if tag == "tr" and "data-i" in a:
            self.rows.append([])
        elif tag == "td" and self.rows:
            self._cell = [a["data-k"] or "", a["data-v"] or "", ""]
        elif tag == "script":
            self._script = a.get("id") or f"inline-{len(self.scripts)}"
            self.scripts[self._script] = ""

    def handle_endtag(self, tag: str) -> None:
        if tag == "td" and self._cell is not None:
            self.rows[-1].append((self._cell[0], self._cell[1], self._cell[2]))
            self._cell = None
        elif tag == "script":
            self._script = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell[2] += data
        if self._script is not None:
            self.scripts[self._script] += data


@pytest.fixture(scope="module")
def page(report_run: Path) -> tuple[Page, Path]:
    path = write_report(report_run)
    return Page(path.read_text(encoding="utf-8")), path


def test_every_number_of_the_table_is_the_one_in_results_json(page: tuple[Page, Path], report_run: Path) -> None:
    parsed, _ = page
    rows = json.loads((report_run / "results.json").read_text())
    assert len(parsed.rows) == len(rows) > 0
    for cells, row in zip(parsed.rows, rows, strict=True):
        assert {k for k, _, _ in cells} >= {"sp_ratio", "own_length", "path_length", "path_gap", "energy_kj", "runtime_s"}
        for key, raw, text in cells:
            assert json.loads(raw) == row[key], (key, raw, row[key])
            if isinstance(row[key], float):  # the text is the value, rounded
                shown = float(text.rstrip("%")) / (100 if text.endswith("%") else 1)
                digits = len(text.rstrip("%").split(".")[1]) + (2 if text.endswith("%") else 0)
                assert math.isclose(shown, row[key], abs_tol=0.51 * 10**-digits), (key, text, row[key])
            else:
                assert text == cell_text(key, row[key])


def test_the_page_is_one_file_that_fetches_nothing(page: tuple[Page, Path]) -> None:
    parsed, path = page
    assert parsed.srcs == []  # no src= or href= but in-page anchors
    text = path.read_text(encoding="utf-8")
    assert not re.search(r"https?://[^\s\"']*\.(js|css)\b", text.split('id="plotly-gz"')[0])
    assert path.stat().st_size < 5_000_000
    figures = json.loads(parsed.scripts["report-data"])["figures"]
    assert set(figures) == {f"plan-{i}-{m}" for i in (0, 1) for m in ("strict", "d2d")}


def test_same_run_same_bytes(report_run: Path, tmp_path: Path) -> None:
    a = write_report(report_run, tmp_path / "a.html").read_bytes()
    b = write_report(report_run, tmp_path / "b.html").read_bytes()
    assert a == b


def in_disks(users: np.ndarray, radii: np.ndarray, stops: np.ndarray) -> list[list[int]]:
    """Per stop, the users within their radius of it (by brute force)."""
    d = np.hypot(users[:, None, 0] - stops[None, :, 0], users[:, None, 1] - stops[None, :, 1])
    return [np.nonzero(d[:, k] <= radii + 1e-6)[0].tolist() for k in range(stops.shape[0])]


def test_each_stops_hover_lists_the_users_within_its_radius(page: tuple[Page, Path], report_run: Path) -> None:
    parsed, _ = page
    figures = json.loads(parsed.scripts["report-data"])["figures"]
    run = read_run(report_run)
    checked = 0
    for plan in run.plans:
        if plan.mode != "strict":
            continue
        inst = load_instance(plan.instance_file or "")
        n = sorted({p.instance for p in run.plans}).index(plan.instance)
        fig = figures[f"plan-{n}-strict"]
        (trace,) = [t for t in fig["data"] if t.get("meta") == "stops" and t["legendgroup"] == plan.method]
        flown = np.asarray(json.loads((plan.source).read_text())["refined"])
        assert np.allclose(np.c_[trace["x"], trace["y"]], flown, atol=0.05)
        for k, want in enumerate(in_disks(inst.users, inst.radii, flown)):
            text = trace["text"][k]
            assert f"stop {k} " in text and f"covers {len(want)} users: " in text
            listed = re.search(r"covers \d+ users: ([\d, ]+)", text)
            assert listed is not None
            assert [int(u) for u in listed.group(1).strip(", ").split(", ")] == want[:HOVER_USERS]
            assert f"hover time {plan.hover_s[k]:.1f} s" in text  # type: ignore[index]
            checked += 1
    assert checked >= 10


def test_routes_and_no_fly_zones_are_drawn_when_present(report_run: Path, tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    shutil.copytree(report_run, run_dir)
    plan_file = sorted((run_dir / "plans").glob("*__kmeans__strict.json"))[0]
    rec = json.loads(plan_file.read_text())
    rec["routes"] = [[[0, 0], [500, 500]], [[0, 0], [900, 100], [1200, 300]]]
    rec["no_fly"] = [[[100, 100], [300, 100], [300, 300]]]
    plan_file.write_text(json.dumps(rec))
    figures = json.loads(Page(write_report(run_dir).read_text()).scripts["report-data"])["figures"]
    data = [t for f in figures.values() for t in f["data"]]
    routes = [t for t in data if t["name"].startswith("kmeans: UAV ")]
    assert [t["name"] for t in routes] == ["kmeans: UAV 1", "kmeans: UAV 2"]
    assert routes[0]["line"]["color"] != routes[1]["line"]["color"]
    zones = [t for t in data if t["name"] == "no-fly zones"]
    assert zones and zones[0]["x"][:4] == [100.0, 300.0, 300.0, 100.0]


def test_huge_instances_are_sampled_and_say_so(report_run: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import bench.report.viewer as viewer
    from bench.report.sections import SECTIONS

    monkeypatch.setattr(viewer, "MAX_DRAWN_USERS", 12)
    figures: dict[str, Any] = {}
    SECTIONS["plans"].render(read_run(report_run), figures)
    fig = figures["plan-0-strict"]
    (users,) = [t for t in fig["data"] if t["name"] == "users" and t["showlegend"]]
    assert len(users["x"]) == 12 and "12 of 40 users drawn" in fig["layout"]["title"]["text"]


def sweep_folder(report_run: Path, out: Path) -> list[dict[str, Any]]:
    """A sweep folder (results.csv and its store) of the run's rows, two grid points."""
    from bench.harness.store import Store
    from bench.sweep import write_results

    rows = json.loads((report_run / "results.json").read_text())
    for i, r in enumerate(rows):
        r.update(key=f"k{i}", family="hppp", label=f"n{r['users']}", seed=i % 2)
        Store(out / "store").put(r)
    write_results(rows, out)
    return rows


def test_a_sweep_folder_gets_its_table_and_curves(report_run: Path, tmp_path: Path) -> None:
    rows = sweep_folder(report_run, tmp_path / "sweep")
    parsed = Page(write_report(tmp_path / "sweep").read_text())
    assert len(parsed.rows) == len(rows)
    for cells, row in zip(parsed.rows, rows, strict=True):
        assert {k for k, _, _ in cells} >= {"family", "label", "seed", "sp_ratio", "path_length"}
        for key, raw, _ in cells:
            assert json.loads(raw) == row[key], (key, raw, row[key])
    figures = json.loads(parsed.scripts["report-data"])["figures"]
    assert set(figures) == {"sweep-strict", "sweep-d2d"}
    lines = {t["name"]: t for t in figures["sweep-strict"]["data"] if t.get("showlegend")}
    assert set(lines) == {"trajectory", "kmeans"}
    strict = [r for r in rows if r["mode"] == "strict" and r["method"] == "kmeans"]
    users = sorted({r["users"] for r in strict})
    assert lines["kmeans"]["x"] == users  # one point per grid point, at its user count
    assert lines["kmeans"]["y"] == [np.mean([r["stops"] / r["lower_bound"] for r in strict if r["users"] == u])
                                    for u in users]


def test_an_older_sweep_csv_gets_the_spec_from_its_store(report_run: Path, tmp_path: Path) -> None:
    import csv

    from bench.harness.output import COLUMNS
    from bench.report.load import sweep_rows

    rows = sweep_folder(report_run, tmp_path)
    with open(tmp_path / "results.csv", "w", newline="") as fh:  # the columns before the spec's
        w = csv.DictWriter(fh, fieldnames=[*COLUMNS, "key"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    read = sweep_rows(tmp_path)
    assert [(r["label"], r["seed"], r["family"]) for r in read] == [(r["label"], r["seed"], "hppp") for r in rows]


def test_a_pareto_folder_gets_its_fronts(tmp_path: Path) -> None:
    rec = {"instance": "t", "mode": "strict", "min_stops": 3, "min_stops_status": "OPTIMAL",
           "points": [{"n_stops": 3, "length": 900.0, "energy_kj": 41.0, "mission_s": 80.0, "source": "milp"},
                      {"n_stops": 5, "length": 700.0, "energy_kj": 43.0, "mission_s": 90.0, "source": "kmeans"}],
           "baselines": {"kmeans": {"n_stops": 6, "length": 990.0, "energy_kj": 45.0, "mission_s": 99.0,
                                    "toolkit_length": 800.0, "toolkit_energy_kj": 42.5}}}
    (tmp_path / "fronts.json").write_text(json.dumps([rec]))
    fig = json.loads(Page(write_report(tmp_path).read_text()).scripts["report-data"])["figures"]["front-0"]
    front = [t for t in fig["data"] if t["name"] == "front"]
    assert front[0]["x"] == [900.0, 700.0] and front[1]["x"] == [41.0, 43.0]
    assert front[0]["y"] == [3, 5]
    toolkit = [t for t in fig["data"] if t["name"] == "kmeans (toolkit path)"]
    assert [t["x"] for t in toolkit] == [[800.0], [42.5]]


def test_bad_folders_and_files_are_the_toolkits_errors(report_run: Path, tmp_path: Path) -> None:
    with pytest.raises(ParameterError, match="holds none of"):
        write_report(tmp_path)
    run_dir = tmp_path / "run"
    shutil.copytree(report_run, run_dir)
    plan_file = sorted((run_dir / "plans").glob("*.json"))[0]
    rec = json.loads(plan_file.read_text())
    plan_file.write_text(json.dumps({**rec, "order": [0, 0]}))
    with pytest.raises(InstanceError, match=rf"{re.escape(plan_file.name)}: field 'order'"):
        write_report(run_dir)
    plan_file.write_text(json.dumps({**rec, "hover_s": [1.0] * (len(rec["refined"]) + 1)}))
    with pytest.raises(InstanceError, match="field 'hover_s' .*one per flown stop"):
        write_report(run_dir)
    plan_file.write_text(json.dumps({**rec, "routes": [[[0, 0], [1, float("nan")]]]}))
    with pytest.raises(InstanceError, match=r"field 'routes\[0\]"):
        write_report(run_dir)
    plan_file.write_text(json.dumps(rec))
    (run_dir / "results.json").write_text('{"rows": []}')
    with pytest.raises(InstanceError, match="results.json: field '<top>'"):
        write_report(run_dir)


def test_the_command_line(report_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "page.html"
    assert disk_cover_main(["report", str(report_run), "--out", str(out), "--quiet"]) == 0
    assert out.stat().st_size > 0 and capsys.readouterr().out == ""
    for argv in (["report", str(tmp_path / "missing")], ["report", str(tmp_path)],
                 ["report", str(report_run), "--out", "/proc/no/page.html"]):
        with pytest.raises(SystemExit) as exc:
            disk_cover_main(argv)
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and err.startswith("python -m disk_cover report: error: ")
