"""One kernel per idea (issue 25): no source module outside the kernels and the independent
checkers computes a point-to-segment distance or builds a fixed-order SOCP.

The scan reads every module of disk_cover/, heuristics/ and bench/ (AST, not text, so
comments and docstrings do not count) and flags

- a point-to-segment distance: the parameter of the nearest point of a segment clamped to
  [0, 1], i.e. ``clip(e, 0, 1)`` (``np.clip`` or the method) or ``minimum(maximum(e, 0), 1)``
  where ``e`` holds a division, directly or through a name the same function assigned from
  one (t = <p - a, b - a> / |b - a|^2);
- a second-order cone model: an import of ``clarabel``, or in a module that imports
  ``cvxpy`` a use of its ``norm`` / ``SOC`` atoms.

The kernels are disk_cover/geometry.py (segments, polylines, disks) and
disk_cover/path/fixed_order.py (the fixed-order SOCP). The independent checkers keep their
own arithmetic on purpose, so that a bug in a kernel cannot hide in the check of its
answer; each is listed below with where it lives. (disk_cover/verify.py and the bound
checker disk_cover/path/length_check.py compute no segment distance; should one of them
need one, it joins the list.)
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("disk_cover", "heuristics", "bench")
MODULES = sorted(p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py"))

SEGMENT_KERNEL = "disk_cover/geometry.py"
SOCP_KERNEL = "disk_cover/path/fixed_order.py"
CHECKERS = {
    # module -> functions (None: the whole module) that keep their own geometry on purpose
    "disk_cover/verify_trajectory.py": None,  # the fly-by check of every trajectory
    "disk_cover/path/length_bounds.py": {"_serves_all"},  # checks the bound's trajectory
    "disk_cover/verify_zones.py": None,  # the independent check that no leg crosses a zone
}


def _has_division(node: ast.AST, divided: set[str]) -> bool:
    for sub in ast.walk(node):
        if isinstance(sub, ast.BinOp) and isinstance(sub.op, ast.Div):
            return True
        if isinstance(sub, ast.Name) and sub.id in divided:
            return True
    return False


def _const(node: ast.AST | None, value: float) -> bool:
    return isinstance(node, ast.Constant) and isinstance(node.value, int | float) and node.value == value


def _name(func: ast.AST) -> str:
    if isinstance(func, ast.Attribute):
        return func.attr
    return func.id if isinstance(func, ast.Name) else ""


def _unit_clamp(call: ast.Call) -> ast.AST | None:
    """The clamped expression of clip(e, 0, 1), e.clip(0, 1) or minimum(maximum(e, 0), 1)."""
    name, args = _name(call.func), call.args
    if name == "clip":
        if isinstance(call.func, ast.Attribute) and len(args) == 2 and _const(args[0], 0) and _const(args[1], 1):
            return call.func.value
        if len(args) == 3 and _const(args[1], 0) and _const(args[2], 1):
            return args[0]
    if name == "minimum" and len(args) == 2 and _const(args[1], 1) and isinstance(args[0], ast.Call):
        inner = args[0]
        if _name(inner.func) == "maximum" and len(inner.args) == 2 and _const(inner.args[1], 0):
            return inner.args[0]
    return None


def _functions(tree: ast.Module) -> list[tuple[str, ast.AST]]:
    """(name, node) of every function, and ("<module>", tree) for the module level."""
    out: list[tuple[str, ast.AST]] = [("<module>", tree)]
    out += [(n.name, n) for n in ast.walk(tree) if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)]
    return out


def segment_distance_sites(source: str) -> list[tuple[str, int]]:
    """(function, line) of every clamp of a segment parameter in ``source``."""
    sites: set[tuple[str, int]] = set()
    for fname, fn in _functions(ast.parse(source)):
        divided = {
            t.id
            for n in ast.walk(fn)
            if isinstance(n, ast.Assign) and _has_division(n.value, set())
            for t in n.targets
            if isinstance(t, ast.Name)
        }
        for n in ast.walk(fn):
            if isinstance(n, ast.Call):
                e = _unit_clamp(n)
                if e is not None and _has_division(e, divided):
                    sites.add((fname, n.lineno))
    # a site inside a function is reported under that function, not also "<module>"
    inner = {line for f, line in sites if f != "<module>"}
    return sorted(s for s in sites if s[0] != "<module>" or s[1] not in inner)


def socp_sites(source: str) -> list[int]:
    """Lines that import clarabel, or use cvxpy's cone atoms in a module importing cvxpy."""
    tree = ast.parse(source)
    lines: list[int] = []
    cvx: set[str] = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            for a in n.names:
                if a.name.split(".")[0] == "clarabel":
                    lines.append(n.lineno)
                if a.name.split(".")[0] == "cvxpy":
                    cvx.add(a.asname or a.name)
        elif isinstance(n, ast.ImportFrom) and n.module and n.module.split(".")[0] in ("clarabel", "cvxpy"):
            lines.append(n.lineno)
    for n in ast.walk(tree):
        if isinstance(n, ast.Attribute) and n.attr in ("norm", "SOC", "norm2") and isinstance(n.value, ast.Name) and n.value.id in cvx:
            lines.append(n.lineno)
    return sorted(lines)


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


@pytest.mark.parametrize("path", MODULES, ids=_rel)
def test_no_point_to_segment_distance_outside_the_kernel(path: Path) -> None:
    rel = _rel(path)
    if rel == SEGMENT_KERNEL or (rel in CHECKERS and CHECKERS[rel] is None):
        return
    allowed = CHECKERS.get(rel) or set()
    sites = [s for s in segment_distance_sites(path.read_text()) if s[0] not in allowed]
    assert sites == [], f"{rel}: import it from disk_cover.geometry instead"


@pytest.mark.parametrize("path", MODULES, ids=_rel)
def test_no_socp_built_outside_the_kernel(path: Path) -> None:
    rel = _rel(path)
    if rel == SOCP_KERNEL:
        return
    assert socp_sites(path.read_text()) == [], f"{rel}: use disk_cover.path.fixed_order"


def test_the_kernels_are_what_the_scan_finds() -> None:
    """The scan sees the kernels' own code (so it is not blind) and each listed checker
    really holds what it is excused for (so no entry is stale)."""
    assert segment_distance_sites((ROOT / SEGMENT_KERNEL).read_text())
    assert socp_sites((ROOT / SOCP_KERNEL).read_text())
    for rel, allowed in CHECKERS.items():
        found = {f for f, _ in segment_distance_sites((ROOT / rel).read_text())}
        assert found and (allowed is None or found <= allowed), rel


PLANTED = {
    "bnb_style": '''
def polyline_distance(points, path):
    px, py = points[:, 0:1], points[:, 1:2]
    ax, ay = path[:-1, 0], path[:-1, 1]
    bx, by = path[1:, 0] - ax, path[1:, 1] - ay
    den = np.maximum(bx * bx + by * by, 1e-300)
    dx, dy = px - ax, py - ay
    t = np.clip((dx * bx + dy * by) / den, 0.0, 1.0)
    return np.sqrt(((dx - t * bx) ** 2 + (dy - t * by) ** 2).min(axis=1))
''',
    "two_steps": '''
def seg(c, a, b):
    ab = b - a
    t = np.einsum("ij,ij->i", c - a, ab) / np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.where(np.isfinite(t), t, 0.0), 0, 1)
    return np.linalg.norm(c - a - t[:, None] * ab, axis=1)
''',
    "method_and_minmax": '''
def f(p, a, b):
    u = ((p - a) @ (b - a)) / ((b - a) @ (b - a))
    return u.clip(0, 1), np.minimum(np.maximum(u, 0), 1)
''',
}


@pytest.mark.parametrize("name", sorted(PLANTED))
def test_the_scan_catches_a_planted_copy(name: str, tmp_path: Path) -> None:
    planted = tmp_path / "planted.py"
    planted.write_text("import numpy as np\n" + PLANTED[name])
    assert segment_distance_sites(planted.read_text()) != []


def test_the_scan_catches_a_planted_socp(tmp_path: Path) -> None:
    planted = tmp_path / "planted_socp.py"
    planted.write_text("import clarabel\ncones = [clarabel.SecondOrderConeT(3)]\n")
    assert socp_sites(planted.read_text()) == [1]
    planted.write_text("import cvxpy as cp\nobj = cp.Minimize(cp.sum(cp.norm(x, 2, axis=1)))\n")
    assert socp_sites(planted.read_text()) == [2]


def test_the_scan_leaves_other_clamps_alone() -> None:
    """Clipping an LP's x or a fraction given by the caller is no segment distance."""
    assert segment_distance_sites("def f(x):\n    return np.clip(x, 0.0, 1.0)\n") == []
    assert segment_distance_sites("def f(x, y):\n    return np.clip(x / y, 1e-3, 1 - 1e-3)\n") == []
    assert socp_sites("import cvxpy as cp\np = cp.Problem(cp.Maximize(cp.sum(y)), [A @ y <= 1])\n") == []
