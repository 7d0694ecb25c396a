"""Command-line plumbing shared by every ``python -m`` entry point.

A bad input at the command line gives one line on stderr and exit status 2, never a
traceback: argparse's own usage errors included.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from disk_cover.errors import DiskCoverError

__all__ = ["ArgumentParser", "run", "fail", "EXIT_BAD_INPUT"]

EXIT_BAD_INPUT = 2


def fail(prog: str, message: str) -> NoReturn:
    """Print ``prog: error: message`` as one line on stderr and exit with status 2."""
    one_line = " ".join(str(message).split())
    print(f"{prog}: error: {one_line}", file=sys.stderr)
    raise SystemExit(EXIT_BAD_INPUT)


class ArgumentParser(argparse.ArgumentParser):
    """argparse with one-line errors (argparse prints the usage first)."""

    def error(self, message: str) -> NoReturn:
        fail(self.prog, f"{message} (see --help)")


def run(
    main: Callable[[Sequence[str] | None], int | None], prog: str, argv: Sequence[str] | None = None
) -> int:
    """Run ``main(argv)``; a DiskCoverError becomes the one-line message and status 2."""
    try:
        code = main(argv)
    except DiskCoverError as exc:
        fail(prog, str(exc))
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    return 0 if code is None else int(code)
