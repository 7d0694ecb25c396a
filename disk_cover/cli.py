"""Command-line plumbing shared by every ``python -m`` entry point.

A bad input at the command line gives one line on stderr and exit status 2, never a
traceback: argparse's own usage errors included.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import NoReturn

from disk_cover.errors import DiskCoverError
from disk_cover.instance.model import Instance, load_instance

__all__ = ["ArgumentParser", "InstanceFiles", "run", "fail", "report", "comma_list",
           "EXIT_BAD_INPUT"]

EXIT_BAD_INPUT = 2


def report(prog: str, message: object) -> None:
    """Print ``prog: error: message`` as one line on stderr."""
    one_line = " ".join(str(message).split())
    print(f"{prog}: error: {one_line}", file=sys.stderr)


def fail(prog: str, message: str) -> NoReturn:
    """Print ``prog: error: message`` as one line on stderr and exit with status 2."""
    report(prog, message)
    raise SystemExit(EXIT_BAD_INPUT)


class InstanceFiles:
    """The instances of ``paths``, loaded one at a time as they are iterated: a file that
    does not load is one :func:`report` line and counted in ``bad``; the others go on."""

    def __init__(self, prog: str, paths: Iterable[str]) -> None:
        self.prog, self.paths, self.bad = prog, list(paths), 0

    def __iter__(self) -> Iterator[tuple[str, Instance]]:
        for path in self.paths:
            try:
                instance = load_instance(path)
            except DiskCoverError as exc:
                report(self.prog, exc)
                self.bad += 1
                continue
            yield path, instance


def comma_list(
    option: str, known: Sequence[str] | None = None, item: Callable[[str], object] = str
) -> Callable[[str], list[object]]:
    """An argparse ``type`` for the one list convention: comma-separated items (``a,b``),
    each converted by ``item`` (``int``, ``float``, ...) and, with ``known``, one of those;
    a bad item is a one-line error naming ``option``."""

    def parse(text: str) -> list[object]:
        parts = [t.strip() for t in text.split(",") if t.strip()]
        if not parts:
            raise argparse.ArgumentTypeError(f"{option} {text!r} must name at least one")
        out = []
        for t in parts:
            if known is not None and t not in known:
                raise argparse.ArgumentTypeError(f"{option}: unknown {t!r} (known: {', '.join(known)})")
            try:
                out.append(item(t))
            except ValueError:
                raise argparse.ArgumentTypeError(f"{option}: {t!r} is not a valid {getattr(item, '__name__', 'value')}") from None
        return out

    parse.__name__ = "list"
    return parse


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
