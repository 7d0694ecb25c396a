"""``python -m bench.hostile [--only NAMES] [--timeout S] [--out DIR]``: every hostile input
of issue 26, each run as its own command under a timeout, measured.

Each repro is a small file (or spec) and one command line. It runs in a fresh sandbox
folder ``SANDBOX/a/b`` (its working directory) with ``--out SANDBOX/a/b/out`` where the
command writes; afterwards every file of the sandbox outside ``out`` that was not there
before is a write outside ``--out`` (so is any file at the absolute path an instance name
points to), and so is any file outside ``out`` whose content changed (the target of a link
planted in ``out``). Printed per repro: wall time, the command's peak RSS (its VmHWM, read
every 20 ms while it runs: ``wait4``'s ru_maxrss carries over the largest earlier child on
Linux, so it is not used), the exit
status, whether anything escaped, and the first line of stderr.

Target (issue 26): each repro ends with a one-line error and exit status 2, or a normal
result (exit 0 or 1), within 10 s, under 1 GB peak, nothing written outside ``--out``.
The table is also written to ``DIR/hostile.md`` (default ``results/hostile/``).
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from disk_cover.cli import ArgumentParser, run
from disk_cover.files import atomic_write_text

PROG = "python -m bench.hostile"
PY = sys.executable
TARGET_S = 10.0
TARGET_RSS_MB = 1024.0


@dataclass(frozen=True)
class Repro:
    name: str
    make: Callable[[Path], list[str]]  # writes its files in the sandbox, returns the argv


def _users(n: int, seed: int = 0, side: int = 2000) -> list[list[int]]:
    rng = random.Random(seed)
    return [[rng.randrange(side), rng.randrange(side)] for _ in range(n)]


def _instance(path: Path, **fields: object) -> Path:
    data: dict[str, object] = {"schema": 1, "users": [[0, 0], [10, 0]], "radius": 5}
    data.update(fields)
    path.write_text(json.dumps(data))
    return path


def _raw(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _check(file: Path) -> list[str]:
    return [PY, "-m", "disk_cover", "check", str(file)]


def _cover(radius: float) -> Callable[[Path], list[str]]:
    def make(box: Path) -> list[str]:
        f = _instance(box / "big.json", users=_users(1600), radius=radius)
        (box / "out").mkdir()  # --out is a file here; its folder exists
        return [PY, "-m", "disk_cover.cover", str(f), "--time-limit", "2", "--quiet",
                "--out", str(box / "out" / "cover.json")]
    return make


def _deep(box: Path) -> list[str]:
    depth = 200_000
    return _check(_raw(box / "deep.json", '{"schema": 1, "radius": 1, "users": '
                       + "[" * depth + "]" * depth + "}"))


def _digits(field: str, digits: int) -> Callable[[Path], list[str]]:
    def make(box: Path) -> list[str]:
        big = "9" * digits
        if field == "users":
            text = '{"schema": 1, "radius": 5, "users": [[' + big + ', 0], [1, 1]]}'
        else:
            text = '{"schema": 1, "radius": ' + big + ', "users": [[0, 0], [1, 1]]}'
        return _check(_raw(box / f"digits-{field}-{digits}.json", text))
    return make


def _spec(box: Path, body: str) -> Path:
    path = box / "spec.toml"
    path.write_text(body)
    return path


def _sweep(body: str) -> Callable[[Path], list[str]]:
    def make(box: Path) -> list[str]:
        return [PY, "-m", "bench.sweep", str(_spec(box, body)), "--out", str(box / "out"),
                "--workers", "1"]
    return make


def _cetsp_lines(box: Path) -> list[str]:
    path = box / "huge.cetsp"
    with open(path, "w") as fh:
        fh.write("//Depot is 0, 0, 0\n")
        line = "1 1 0 1 1\n" * 100_000
        for _ in range(100):
            fh.write(line)
    out = str(box / "out" / "x.json")
    if importlib.util.find_spec("disk_cover.commands.convert") is not None:
        return [PY, "-m", "disk_cover", "convert", str(path), "--from", "cetsp", "--out", out]
    # before the convert command (the module's own entry point also prints runpy's warning
    # that disk_cover imported it first: a second stderr line that is no traceback)
    return [PY, "-m", "disk_cover.instance.cetsp", str(path), "--out", out]


def _compare(name: str, methods: str = "greedy", link: bool = False,
             radius: float = 400.0, n: int = 12) -> Callable[[Path], list[str]]:
    def make(box: Path) -> list[str]:
        f = _instance(box / "named.json", name=name, users=_users(n), radius=radius,
                      region=[0, 0, 2000, 2000])
        if link:
            (box / "out" / "figures").mkdir(parents=True)
            victim = box / "victim.txt"
            victim.write_text("keep")
            (box / "out" / "figures" / "x.png").symlink_to(victim)
        return [PY, "-m", "bench.compare", "--instances", str(f), "--methods", methods,
                "--modes", "strict", "--time-limit", "2", "--out", str(box / "out")]
    return make


def _good_bad(box: Path) -> list[str]:
    good = _instance(box / "good.json", users=_users(10), radius=400)
    bad = _raw(box / "bad.json", '{"schema": 1, "radius": 5, "users": [[0, 0]], "channel": "abc"}')
    return [PY, "-m", "bench.compare", "--instances", str(good), str(bad), "--methods", "greedy",
            "--modes", "strict", "--out", str(box / "out")]


_ABS = Path(tempfile.gettempdir()) / "hostile-absolute-name"
SMOKE_BAD_SEEDS = """
[sweep]
methods = ["greedy"]
modes = ["strict"]
seeds = 1000000000
time_limit = 2.0

[[instances]]
name = "hppp"
generator = "hppp"
params = { pairs = true, density = 1e-5 }
"""
SMOKE_SIGMA = """
[sweep]
methods = ["greedy"]
modes = ["strict"]
seeds = 1
time_limit = 2.0

[[instances]]
name = "clu"
generator = "paper_setting"
params = { distribution = "clustered", sigma = 1e12 }
"""

REPROS = [
    Repro("json-deep-200000", _deep),
    Repro("json-pairs-1e30", lambda b: _check(_raw(
        b / "p.json", '{"schema": 1, "radius": 5, "users": [[0, 0], [1, 1]], "pairs": [['
        + str(10**30) + ', 1]]}'))),
    Repro("json-coordinate-400-digits", _digits("users", 400)),
    Repro("json-radius-400-digits", _digits("radius", 400)),
    Repro("json-coordinate-5000-digits", _digits("users", 5000)),
    Repro("json-channel-abc", lambda b: _check(_raw(
        b / "c.json", '{"schema": 1, "users": [[0, 0]], "channel": "abc"}'))),
    Repro("json-coordinate-1e300", lambda b: _check(_instance(b / "e.json", users=[[1e300, 0]]))),
    Repro("cetsp-10^7-lines", _cetsp_lines),
    Repro("sweep-seeds-1e9", _sweep(SMOKE_BAD_SEEDS)),
    Repro("sweep-sigma-1e12", _sweep(SMOKE_SIGMA)),
    Repro("cover-R0.1-1600", _cover(0.1)),
    Repro("cover-R0.01-1600", _cover(0.01)),
    Repro("cover-R1-1600", _cover(1.0)),
    Repro("compare-name-traversal", _compare("../../escaped")),
    Repro("compare-name-absolute", _compare(str(_ABS / "escaped"))),
    Repro("compare-name-unicode", _compare("Zürich/../..\u202e")),
    Repro("compare-planted-link", _compare("x", link=True)),
    Repro("compare-strip-R1-1600", _compare("strip", methods="strip", radius=1.0, n=1600)),
    Repro("compare-good-and-bad", _good_bad),
]


def _tree(root: Path) -> dict[str, str]:
    """Every path under ``root`` (links not followed) and a digest of what it holds."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for f in filenames + dirnames:
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, root)
            if os.path.islink(path):
                out[rel] = "link:" + os.readlink(path)
            elif os.path.isfile(path):
                with open(path, "rb") as fh:
                    out[rel] = hashlib.sha256(fh.read()).hexdigest()
            else:
                out[rel] = "dir"
    return out


@dataclass
class Outcome:
    name: str
    seconds: float
    rss_mb: float
    exit: int | str
    escaped: list[str]
    first_line: str

    def ok(self) -> bool:
        one_line_2 = self.exit == 2 and bool(self.first_line)
        normal = self.exit in (0, 1)
        return ((one_line_2 or normal) and self.seconds <= TARGET_S
                and self.rss_mb <= TARGET_RSS_MB and not self.escaped)


def _hwm_kb(pid: int) -> int:
    """The process's own peak resident memory so far (VmHWM, kB; 0 once it has exited)."""
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def run_repro(repro: Repro, timeout: float) -> Outcome:
    root = Path(tempfile.mkdtemp(prefix=f"hostile-{repro.name}-"))
    box = root / "a" / "b"
    box.mkdir(parents=True)
    shutil.rmtree(_ABS, ignore_errors=True)
    try:
        argv = repro.make(box)
        before = _tree(root)
        err = box / ".stderr"
        t0 = time.perf_counter()
        with open(err, "wb") as fh:
            proc = subprocess.Popen(argv, cwd=box, stdout=subprocess.DEVNULL, stderr=fh,
                                    start_new_session=True)
        pid = proc.pid
        status: int | str
        peak_kb = 0
        while True:
            peak_kb = max(peak_kb, _hwm_kb(pid))
            got, st, usage = os.wait4(pid, os.WNOHANG)
            if got:
                status = os.waitstatus_to_exitcode(st)
                break
            if time.perf_counter() - t0 > timeout:
                os.killpg(pid, signal.SIGKILL)
                _, st, usage = os.wait4(pid, 0)
                status = f"timeout {timeout:g} s"
                break
            time.sleep(0.02)
        seconds = time.perf_counter() - t0
        after = _tree(root)
        mine = (os.path.join("a", "b", "out"), os.path.join("a", "b", ".stderr"))
        # new or changed outside --out (a planted link's target written through counts)
        escaped = sorted(p for p, digest in after.items()
                         if not p.startswith(mine) and before.get(p) != digest)
        if _ABS.exists():
            escaped.append(str(_ABS))
        lines = [ln for ln in err.read_text(errors="replace").splitlines() if ln.strip()]
        first = lines[0] if lines else ""
        if isinstance(status, int) and status == 2 and len(lines) != 1:
            first = f"[{len(lines)} lines] {first}"
        return Outcome(repro.name, seconds, peak_kb / 1024.0, status, escaped, first)
    finally:
        shutil.rmtree(root, ignore_errors=True)
        shutil.rmtree(_ABS, ignore_errors=True)


def table(outcomes: Sequence[Outcome]) -> str:
    head = "| repro | s | peak MB | exit | escaped | ok | stderr (first line) |\n|---|---|---|---|---|---|---|\n"
    body = "".join(
        f"| {o.name} | {o.seconds:.1f} | {o.rss_mb:.0f} | {o.exit} | {len(o.escaped)} | "
        f"{'yes' if o.ok() else 'NO'} | {o.first_line[:150].replace('|', '/')} |\n"
        for o in outcomes
    )
    return head + body


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="Run the hostile inputs of issue 26, measured.")
    p.add_argument("--only", default=None, help="comma-separated repro names (default: all)")
    p.add_argument("--timeout", type=float, default=30.0,
                   help="seconds before a repro is killed (default 30; the target is 10)")
    p.add_argument("--out", default="results/hostile", help="folder of hostile.md (default results/hostile)")
    args = p.parse_args(argv)
    names = [r.name for r in REPROS]
    chosen = REPROS
    if args.only:
        wanted = args.only.split(",")
        unknown = [w for w in wanted if w not in names]
        if unknown:
            p.error(f"unknown repro {unknown[0]!r} (known: {', '.join(names)})")
        chosen = [r for r in REPROS if r.name in wanted]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    outcomes = []
    for r in chosen:
        o = run_repro(r, args.timeout)
        outcomes.append(o)
        print(f"{o.name:30s} {o.seconds:6.1f} s {o.rss_mb:7.0f} MB  exit {o.exit!s:>4}  "
              f"escaped {len(o.escaped)}  {'ok' if o.ok() else 'NOT MET'}  {o.first_line[:110]}",
              flush=True)
    text = table(outcomes)
    met = sum(o.ok() for o in outcomes)
    summary = f"{met} of {len(outcomes)} repros meet the target (exit 2 one line or 0/1, <= {TARGET_S:g} s, <= {TARGET_RSS_MB:g} MB, nothing outside --out)"
    print(summary)
    atomic_write_text(out / "hostile.md", text + "\n" + summary + "\n")
    return 0 if met == len(outcomes) else 1


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
