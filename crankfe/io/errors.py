"""The one error type of bad input: a one-line ``file:line: key.path: what is wrong``."""

from __future__ import annotations

from pathlib import Path

__all__ = ["CaseError", "ResultFileError"]


class CaseError(Exception):
    """Bad input in a case file.  ``str()`` is one line: ``file:line: key: message``.

    ``line`` 0 means the file as a whole (missing, unreadable, not YAML).
    """

    def __init__(self, file: str, line: int, key: str, message: str) -> None:
        self.file = file
        self.line = line
        self.key = key
        self.message = " ".join(str(message).split())
        super().__init__(f"{file}:{line}: {key}: {self.message}")


class ResultFileError(Exception):
    """A file that is not a result file this crankfe can read; ``str()`` is one line,
    ``file:0: (file): what``."""

    def __init__(self, path: str | Path, message: str) -> None:
        self.path = Path(path)
        self.message = message
        super().__init__(f"{path}:0: (file): {message}")
