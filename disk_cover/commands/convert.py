"""``python -m disk_cover convert FILE --out INSTANCE.json [--from cetsp|tsplib]``: a Mennell
CETSP file (:func:`disk_cover.read_cetsp`) or a TSPLIB ``.tsp`` file (every city a user, the
radius from ``--radius``) as an instance file. The format is guessed from the extension
(``.tsp``: TSPLIB, else CETSP) unless ``--from`` says."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from disk_cover.cli import ArgumentParser, run
from disk_cover.commands.common import check_out_file, positive

PROG = "python -m disk_cover convert"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = ArgumentParser(prog=prog, description="CETSP or TSPLIB files to the instance format.")
    p.add_argument("file", metavar="FILE", help="the CETSP or TSPLIB file")
    p.add_argument("--from", dest="fmt", choices=("cetsp", "tsplib"), default=None,
                   help="the input format (default: .tsp is tsplib, else cetsp)")
    p.add_argument("--radius", type=float, default=None, metavar="M",
                   help="TSPLIB only: every user's radius, in the file's units (required for tsplib)")
    p.add_argument("--out", required=True, metavar="FILE", help="the instance JSON file to write")
    args = p.parse_args(argv)
    check_out_file(args.out)
    fmt = args.fmt or ("tsplib" if Path(args.file).suffix.lower() == ".tsp" else "cetsp")
    from disk_cover.instance.model import Instance, save_instance

    if fmt == "cetsp":
        from disk_cover.instance.cetsp import read_cetsp

        inst = read_cetsp(args.file)
    else:
        from disk_cover.errors import ParameterError
        from disk_cover.instance.tsplib import read_tsplib

        if args.radius is None:
            raise ParameterError("--radius", None, "TSPLIB files have no radius: give --radius")
        positive("--radius (m)", args.radius)
        tsp = read_tsplib(args.file)
        inst = Instance(users=tsp.coords, radius=float(args.radius), origin=tsp.coords[0],
                        name=Path(args.file).stem)
    save_instance(inst, args.out)
    print(f"{args.out}: {inst.n} users, origin {inst.origin.tolist()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, PROG))
