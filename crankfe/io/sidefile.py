"""Side files (a ``pressure_file``, a test CSV): read as UTF-8 text (a BOM and CRLF line
ends are fine), split into CSV rows that keep their 1-based line numbers, every problem a
one-line :class:`CaseError` ``file:line: column: what is wrong``.

A side file a case file names is reported on behalf of that key (:func:`side_error`):
``case.yaml:71: load_cases.excitation.pressure_file: p.csv:12: pressure: what`` — the
case file, the key's line and path, then the side file as written with its own line
(none for a problem of the whole file: ``p.csv: no such file``)."""

from __future__ import annotations

import csv
import math
import stat
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import CaseError

if TYPE_CHECKING:
    from .yamlsrc import KeyPath, Source

__all__ = ["MAX_SIDE_FILE_BYTES", "check_regular", "number", "read_rows", "side_error"]

MAX_SIDE_FILE_BYTES = 64 * 1024**2


def check_regular(path: Path, max_bytes: int) -> None:
    """A regular file of at most ``max_bytes``, else a CaseError (a FIFO or /dev/zero would
    block or never end).  Raises FileNotFoundError / OSError as ``os.stat`` does."""
    info = path.stat()
    if stat.S_ISDIR(info.st_mode):
        raise CaseError(str(path), 0, "(file)", "is a directory, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise CaseError(str(path), 0, "(file)", "not a regular file (a pipe or a device?)")
    if info.st_size > max_bytes:
        raise CaseError(str(path), 0, "(file)", f"{info.st_size / 1024**2:.0f} MB: larger "
                        f"than the bound of {max_bytes // 1024**2} MB")  # fmt: skip


def _text(path: Path) -> str:
    try:
        check_regular(path, MAX_SIDE_FILE_BYTES)
        data = path.read_bytes()
    except FileNotFoundError:
        raise CaseError(str(path), 0, "(file)", "no such file") from None
    except OSError as exc:
        raise CaseError(str(path), 0, "(file)", f"cannot read: {exc.strerror or exc}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        byte = data[exc.start]
        raise CaseError(str(path), line, "(file)", f"byte 0x{byte:02x} is not UTF-8 text: "
                        "save the file as UTF-8") from None  # fmt: skip


def read_rows(path: str | Path) -> list[tuple[int, list[str]]]:
    """(line number, cells) of every non-empty CSV row of ``path``; cells are stripped."""
    p = Path(path)
    out = []
    for i, line in enumerate(_text(p).splitlines(), start=1):
        if not line.strip():
            continue
        try:
            cells = next(csv.reader([line]))
        except csv.Error as exc:
            raise CaseError(str(p), i, "(row)", f"not a CSV row: {exc}") from None
        out.append((i, [c.strip() for c in cells]))
    return out


def number(path: str | Path, line: int, column: str, text: str) -> float:
    """The finite float in a cell, else a :class:`CaseError` at ``path:line``."""
    try:
        value = float(text)
    except ValueError:
        raise CaseError(str(path), line, column, f"expected a number, got {text[:40]!r}") from None
    if not math.isfinite(value):
        raise CaseError(str(path), line, column, f"must be a finite number, got {text[:40]!r}")
    return value


def side_error(src: Source, key: KeyPath, written: str, err: CaseError) -> CaseError:
    """``err`` (raised about the side file ``written`` at case key ``key``) as one line at
    the key: ``case.yaml:71: key: p.csv:12: column: what`` (``p.csv: what`` for the file
    as a whole)."""
    where = f"{written}:{err.line}: {err.key}" if err.line > 0 else written
    return src.error(key, f"{where}: {err.message}")
