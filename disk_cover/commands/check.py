"""``python -m disk_cover check FILE...``: check instance files and say what each holds.

Exit status 0 when every file is a valid instance, 2 (with one line on stderr per bad file)
otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence

from disk_cover.cli import ArgumentParser, InstanceFiles, run

PROG = "python -m disk_cover check"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="Check instance files.")
    p.add_argument("files", nargs="+", help="instance JSON files")
    args = p.parse_args(argv)
    files = InstanceFiles(prog, args.files)
    for path, inst in files:
        r = (
            f"R={inst.radius:g} m"
            if inst.user_radii is None
            else f"radii {inst.radii.min():g}-{inst.radii.max():g} m"
        )
        print(
            f"{path}: {inst.n} users, {len(inst.pairs)} pairs, {r}, H={inst.altitude:g} m, S={inst.area / 1e6:g} km^2"
        )
    return 2 if files.bad else 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
