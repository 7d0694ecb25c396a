"""Progress on stderr, one convention for every command: a live bar on a terminal, a line
per finished task otherwise (with the elapsed time and an estimate of what is left, so that
a run under nohup shows its progress in the log), nothing with ``--quiet``."""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import Any, TextIO

__all__ = ["Progress"]


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


class Progress:
    """``with Progress("instances", total, quiet=...) as p: ... p.done("name")``."""

    def __init__(self, what: str, total: int, *, quiet: bool = False,
                 stream: TextIO | None = None) -> None:
        self.what, self.total, self.quiet = what, int(total), bool(quiet)
        self.stream = sys.stderr if stream is None else stream
        self.count = 0
        self.t0 = time.monotonic()
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> Progress:
        if not self.quiet and self.stream.isatty():
            from rich.console import Console
            from rich.progress import Progress as Bar

            self._bar = Bar(transient=True, console=Console(file=self.stream))
            self._bar.__enter__()
            self._task = self._bar.add_task(self.what, total=self.total)
        return self

    def done(self, label: str, detail: str = "") -> None:
        """One task finished."""
        self.count += 1
        if self.quiet:
            return
        if self._bar is not None and self._task is not None:
            self._bar.advance(self._task)
            return
        elapsed = time.monotonic() - self.t0
        left = elapsed / self.count * (self.total - self.count)
        extra = f" {detail}" if detail else ""
        print(f"[{self.count}/{self.total}] {label}{extra} (elapsed {_clock(elapsed)}, "
              f"about {_clock(left)} left)", file=self.stream, flush=True)

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self._bar is not None:
            self._bar.__exit__(kind, exc, tb)
