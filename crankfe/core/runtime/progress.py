"""Progress of the slow steps, told to whoever listens (a terminal bar, a log, a test).

The slow code paths open a *stage* and count their steps::

    with stage("condensing", total=n) as s:
        for k, part in enumerate(parts):
            s.note(f"web {k + 1} of {n}")   # what is being done now
            ...                              # the work
            s.advance()                      # one more done

By default nobody listens: :func:`stage` then returns one shared stage whose methods
do nothing (no objects made, no clock read).  :func:`reporting` installs a
:class:`Reporter` for a block; stages nest (a load case inside a firing study, a modal
solve inside a load case).  A forked worker process starts with no reporter: its
parent reports what the workers return.  No terminal code here (``crankfe.cli.progress``
draws the stages with rich).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Protocol

__all__ = ["Reporter", "Stage", "current", "reporting", "stage"]


class Reporter(Protocol):
    """Told when a stage begins, each time its count or detail changes, and when it ends
    (also when it ends by an exception).  A stage is its own identity among those open."""

    def begin(self, stage: Stage) -> None: ...

    def update(self, stage: Stage) -> None: ...

    def end(self, stage: Stage) -> None: ...


class Stage:
    """A step of work: ``label`` with ``done`` of ``total`` steps done (total None: not
    counted) and ``detail``, what is being done now.  Use as a context manager."""

    __slots__ = ("_pid", "_reporter", "detail", "done", "label", "total")

    def __init__(
        self, reporter: Reporter | None, label: str, total: int | None, done: int, detail: str
    ) -> None:
        self._reporter = reporter
        self._pid = os.getpid()  # a stage inherited by a forked child stays silent there
        self.label, self.total, self.done, self.detail = label, total, done, detail

    @property
    def _listener(self) -> Reporter | None:
        return self._reporter if os.getpid() == self._pid else None

    def __enter__(self) -> Stage:
        if (listener := self._listener) is not None:
            listener.begin(self)
        return self

    def __exit__(self, *exc_info: object) -> None:
        if (listener := self._listener) is not None:
            listener.end(self)

    def note(self, detail: str) -> None:
        """Say what is being done now (nothing more is counted done)."""
        if (listener := self._listener) is not None:
            self.detail = detail
            listener.update(self)

    def advance(self, steps: int = 1, detail: str | None = None) -> None:
        """Count ``steps`` more done (and say what is being done now, if given)."""
        if (listener := self._listener) is not None:
            self.done += steps
            if detail is not None:
                self.detail = detail
            listener.update(self)


_SILENT = Stage(None, "", None, 0, "")  # what nobody listens to: never changes
_current: Reporter | None = None


def current() -> Reporter | None:
    """The reporter in use (None: progress is not reported)."""
    return _current


def stage(label: str, total: int | None = None, done: int = 0, detail: str = "") -> Stage:
    """A stage for ``with``: ``total`` steps (None: not counted), ``done`` already done."""
    if _current is None:
        return _SILENT
    return Stage(_current, label, total, done, detail)


@contextmanager
def reporting(reporter: Reporter | None) -> Iterator[Reporter | None]:
    """Report the stages opened in this block to ``reporter`` (None: to nobody)."""
    global _current
    before, _current = _current, reporter
    try:
        yield reporter
    finally:
        _current = before


def _forget_in_child() -> None:
    global _current
    _current = None


if hasattr(os, "register_at_fork"):  # a forked worker reports nothing itself
    os.register_at_fork(after_in_child=_forget_in_child)
