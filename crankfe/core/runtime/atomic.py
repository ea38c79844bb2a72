"""Whole files or none: every output goes through a temporary name in its directory and
``os.replace`` (atomic on POSIX), with the permissions the user's umask gives a new file
(``tempfile.mkstemp`` alone creates 0600), and is recorded so an interrupted run can say
what it kept.

    with staged(path) as tmp:      # tmp: same directory, same suffix (matplotlib's format)
        write(tmp)                 # renamed onto path only if the block succeeds
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Iterator
from pathlib import Path

__all__ = ["file_mode", "finish", "forget", "kept", "record", "staged", "temp_name", "write_text"]

_KEPT: list[Path] = []


def _umask() -> int:
    """The process umask (read from /proc on Linux, else set-and-restore)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def file_mode() -> int:
    """Mode of a new regular file under the current umask: 0o666 & ~umask (0644 for 022)."""
    return 0o666 & ~_umask()


def temp_name(target: Path) -> Path:
    """A unique hidden temporary name next to ``target``, keeping its suffix."""
    return target.with_name(
        f".{target.stem}.{os.getpid()}.{secrets.token_hex(4)}.tmp{target.suffix}"
    )


def finish(tmp: Path, target: Path) -> None:
    """Give ``tmp`` the umask's mode and rename it onto ``target``; record ``target``."""
    os.chmod(tmp, file_mode())
    os.replace(tmp, target)
    record(target)


def record(path: Path) -> None:
    """Note a finished output file (for the interrupt message)."""
    if Path(path) not in _KEPT:
        _KEPT.append(Path(path))


def forget() -> None:
    """Start a new record (a new command in the same process)."""
    _KEPT.clear()


def kept() -> list[Path]:
    """Output files finished so far in this process, in order."""
    return list(_KEPT)


@contextlib.contextmanager
def staged(target: Path) -> Iterator[Path]:
    """A temporary file for ``target``, renamed onto it if the block succeeds, else removed."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_name(target)
    try:
        yield tmp
        finish(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def write_text(path: Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with staged(Path(path)) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)
