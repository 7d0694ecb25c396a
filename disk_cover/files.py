"""Writing files so that nothing half-written is ever left behind, and nothing lands outside
the folder it was meant for.

Four pieces, each used wherever the toolkit writes:

- :func:`safe_name` turns any input string (an instance name, a spec name, a method name)
  into a file-name stem: no separator, no ``..``, no leading dot, bounded length, unicode
  normalised (NFKD without accents, then ASCII letters, digits, ``-``, ``_`` and ``.`` only). A name that had
  to change gets a short hash of the original, so two distinct inputs never share a file.
- :func:`inside` is the path of a file directly in a folder, refused (ParameterError) when
  the name would land anywhere else.
- :func:`atomic_write_text`, :func:`atomic_write_bytes` and :func:`atomic_save_figure` write a
  temporary file in the target's folder and ``os.replace`` it over the target. A rename
  replaces the directory entry, so a symlink planted at the target is replaced by the new
  file and its target is never written. The parent folder must exist (nothing here creates
  folders). :func:`clean_stale` removes the temporary files a killed writer left behind.
- :class:`Journal`, an append-only file of JSON rows that survives a SIGKILL: every line is
  whole or absent to its reader (each line carries the CRC32 of its row, a torn last line is
  dropped on read and cut off before the next append).
"""

from __future__ import annotations

import csv
import errno
import hashlib
import io
import json
import os
import re
import tempfile
import unicodedata
import zlib
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from disk_cover.errors import InstanceError, ParameterError

__all__ = [
    "safe_name",
    "inside",
    "atomic_write_text",
    "atomic_write_bytes",
    "atomic_save_figure",
    "clean_stale",
    "write_json_csv",
    "Journal",
    "NAME_LENGTH",
    "TMP_SUFFIX",
]

NAME_LENGTH = 80
"""The longest stem :func:`safe_name` returns (the hash suffix included)."""
TMP_SUFFIX = ".tmp"
"""Every temporary file of this module is ``.<name>.<pid>.<random>.tmp`` beside its target."""
_HASH = 8
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
_DOTS = re.compile(r"\.{2,}")
_EDGES = re.compile(r"^[._ ]+|[. ]+$")


# ----------------------------------------------------------------------------- names
def safe_name(text: str) -> str:
    """A file-name stem made from ``text``.

    Unicode-normalised (NFKD, accents dropped: ``"é"`` becomes ``"e"``); every run of characters other than ASCII letters, digits, ``-``, ``_``
    and ``.`` becomes ``_``; runs of dots become one; leading dots and trailing dots or
    blanks go; at most :data:`NAME_LENGTH` characters. When the stem is not ``text``
    itself, ``-`` and the first 8 hex digits of the SHA-256 of ``text`` are appended, so that
    two distinct inputs that reduce to the same stem (``"a/b"`` and ``"a\\\\b"``) get
    distinct names. The empty string becomes ``_-<hash>``.

    >>> safe_name("paper-hppp-s2")
    'paper-hppp-s2'
    >>> safe_name("../../escaped").startswith("escaped-")
    True
    """
    if not isinstance(text, str):
        raise ParameterError("name", text, "must be a string")
    stem = unicodedata.normalize("NFKD", text)
    stem = "".join(c for c in stem if not unicodedata.combining(c))
    stem = _UNSAFE.sub("_", stem)
    stem = _DOTS.sub(".", stem)
    stem = _EDGES.sub("", stem)
    limit = NAME_LENGTH - _HASH - 1
    if stem == text and 0 < len(stem) <= NAME_LENGTH:
        return stem
    digest = hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()[:_HASH]
    return f"{(stem[:limit].rstrip('.') or '_')}-{digest}"


def inside(folder: str | os.PathLike[str], name: str) -> Path:
    """``folder / name`` when that is a file directly in ``folder``; ParameterError when the
    name holds a separator, is ``.``, ``..``, absolute, empty, or starts with a dot (the
    temporary files' prefix), or when the path would resolve elsewhere."""
    base = Path(folder)
    bad = (
        not isinstance(name, str)
        or not name
        or name in (".", "..")
        or name.startswith(".")
        or "/" in name
        or "\\" in name
        or "\0" in name
        or os.path.isabs(name)
    )
    if bad:
        raise ParameterError("file name", name, f"must be a plain file name directly in {base}")
    path = base / name
    if os.path.realpath(path.parent) != os.path.realpath(base):
        raise ParameterError("file name", name, f"would land outside {base}")
    return path


# ----------------------------------------------------------------------- atomic writes
def _temp(path: Path) -> tuple[int, str]:
    if not path.parent.is_dir():
        raise ParameterError("path", str(path), "its folder does not exist")
    return tempfile.mkstemp(
        prefix=f".{path.name}.{os.getpid()}.", suffix=TMP_SUFFIX, dir=path.parent
    )


def _commit(tmp: str, path: Path) -> None:
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)


def _atomic(path: str | os.PathLike[str], write: Callable[[IO[bytes]], object]) -> None:
    p = Path(path)
    fd, tmp = _temp(p)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        _commit(tmp, p)
    except BaseException:
        if os.path.lexists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically: the file is the whole new content or untouched;
    a symlink at ``path`` is replaced, its target untouched. The new file gets the usual
    permissions (0666 less the umask)."""
    _atomic(path, lambda fh: fh.write(data))


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """:func:`atomic_write_bytes` of ``text`` in UTF-8 (newlines as given)."""
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_save_figure(fig: Any, path: str | os.PathLike[str], **savefig: Any) -> Path:
    """``fig.savefig`` (a matplotlib Figure) into a temporary file, renamed over ``path``;
    the format is the suffix of ``path`` unless ``format`` is given. Returns the path."""
    p = Path(path)
    fmt = savefig.pop("format", None) or (p.suffix.lstrip(".") or "png")
    _atomic(p, lambda fh: fig.savefig(fh, format=fmt, **savefig))
    return p


def clean_stale(folder: str | os.PathLike[str]) -> list[str]:
    """Remove the temporary files (``.<name>.<pid>.<random>.tmp``) a killed writer left
    directly in ``folder``, except those of a process still alive; returns the names
    removed. Meant for the start of a run, before its own writers start. Links are removed
    as links (never followed)."""
    base = Path(folder)
    if not base.is_dir():
        return []
    removed = []
    for entry in os.scandir(base):
        name = entry.name
        if not (name.startswith(".") and name.endswith(TMP_SUFFIX)):
            continue
        if entry.is_dir(follow_symlinks=False):
            continue
        pid = _pid_of(name)
        if pid is not None and pid != os.getpid() and _alive(pid):
            continue
        try:
            os.unlink(entry.path)
        except FileNotFoundError:
            continue
        removed.append(name)
    return sorted(removed)


def _pid_of(name: str) -> int | None:
    for part in reversed(name[1 : -len(TMP_SUFFIX)].split(".")):
        if part.isdigit():
            return int(part)
    return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def write_json_csv(
    out: Path, records: Sequence[Mapping[str, Any]], columns: Sequence[str], *,
    allow_nan: bool = False,
) -> None:
    """``out/results.json`` (indented) and ``out/results.csv`` (``columns``) of ``records``,
    each written atomically; ``out`` is made if missing (the caller chose it)."""
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps(list(records), indent=1, allow_nan=allow_nan) + "\n"
    atomic_write_text(out / "results.json", text)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(columns))
    writer.writeheader()
    writer.writerows(records)
    atomic_write_text(out / "results.csv", buf.getvalue())


# --------------------------------------------------------------------------- journal
_HEAD = '{"row":'
_TAIL = ',"crc32":'


def _encode(row: Mapping[str, Any]) -> bytes:
    body = json.dumps(row, separators=(",", ":"), allow_nan=True, sort_keys=False)
    crc = zlib.crc32(body.encode("utf-8"))
    return f"{_HEAD}{body}{_TAIL}{crc}}}\n".encode()


def _decode(line: bytes) -> dict[str, Any] | None:
    """The row of one whole line, or None when the line is torn or corrupt."""
    try:
        text = line.decode("utf-8")
    except UnicodeDecodeError:
        return None
    if not (text.startswith(_HEAD) and text.endswith("}") and _TAIL in text):
        return None
    body, _, crc = text[len(_HEAD) : -1].rpartition(_TAIL)
    if not crc.isdigit() or zlib.crc32(body.encode("utf-8")) != int(crc):
        return None
    try:
        row = json.loads(body)
    except ValueError:
        return None
    return row if isinstance(row, dict) else None


class Journal:
    """An append-only file of JSON rows, one a line, that a SIGKILL cannot tear.

    Each line is the JSON object ``{"row": ROW, "crc32": C}`` with C the CRC32 of ROW's text
    as written (so the file is JSON Lines any reader can load). :meth:`append` writes a line
    with one ``os.write`` on a descriptor opened with ``O_APPEND`` (and ``O_NOFOLLOW``: a
    planted link is refused), then ``fsync``. A kill can leave at most the last line torn
    (no newline, or a CRC that does not match); :meth:`read` drops such a last line, and the
    first append of a new Journal on the file cuts it off, so a torn line never gets a whole
    one glued after it. A bad line anywhere else is not a kill's doing: InstanceError naming
    the file and the line.
    """

    def __init__(self, path: str | os.PathLike[str], *, fsync: bool = True) -> None:
        self.path = Path(path)
        self.fsync = fsync
        self._fd: int | None = None

    # ------------------------------------------------------------------ reading
    def _scan(self) -> tuple[list[dict[str, Any]], int]:
        """The whole rows and the byte length of the whole lines that hold them."""
        try:
            data = _read_nofollow(self.path)
        except FileNotFoundError:
            return [], 0
        rows: list[dict[str, Any]] = []
        good = 0
        lines = data.split(b"\n")
        for no, line in enumerate(lines, start=1):
            last = no == len(lines)
            if last:
                break  # after the final newline: empty, or a torn line without one
            row = _decode(line)
            if row is None:
                if no == len(lines) - 1 and lines[-1] == b"":
                    break  # the last line, whole in length but torn in content
                raise InstanceError(
                    str(self.path), f"line {no}", line[:60].decode("utf-8", "replace"),
                    "a corrupt line before the end of the journal (not a torn last line)",
                )
            rows.append(row)
            good += len(line) + 1
        return rows, good

    def read(self) -> list[dict[str, Any]]:
        """Every whole row, in the order appended (a missing file: no rows)."""
        return self._scan()[0]

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return iter(self.read())

    # ------------------------------------------------------------------ writing
    def _open(self) -> int:
        if self._fd is None:
            _, good = self._scan()
            flags = os.O_WRONLY | os.O_APPEND | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0)
            try:
                fd = os.open(self.path, flags, 0o666)
            except OSError as exc:
                if exc.errno == errno.ELOOP:
                    raise ParameterError("journal", str(self.path), "is a symlink") from None
                raise
            if os.fstat(fd).st_size != good:
                os.ftruncate(fd, good)  # cut off a torn last line
            self._fd = fd
        return self._fd

    def append(self, row: Mapping[str, Any]) -> None:
        """Append one row (a JSON-serialisable mapping) as one whole line."""
        data = _encode(row)
        fd = self._open()
        view = memoryview(data)
        while view:
            n = os.write(fd, view)
            view = view[n:]
        if self.fsync:
            os.fsync(fd)

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _read_nofollow(path: Path) -> bytes:
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise ParameterError("journal", str(path), "is a symlink") from None
        raise
    with os.fdopen(fd, "rb") as fh:
        return fh.read()
