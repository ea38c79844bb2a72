"""Progress on a terminal: the stages of :mod:`crankfe.core.runtime.progress`, drawn by
rich on stderr.

One row per open stage (spinner, what, bar, done/total, elapsed, ETA), transient: the
rows vanish when their stage ends, so nothing of them stays on the screen or in a file.
Shown only when stderr is a terminal and neither ``--quiet`` nor ``CRANKFE_QUIET=1``
is given.  rich is imported when the first stage opens, not before (``crankfe --help``
stays fast); the display runs only while a stage is open.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, TextIO

if TYPE_CHECKING:
    from rich.progress import Progress, TaskID

    from crankfe.core.runtime.progress import Stage

__all__ = ["RichReporter", "terminal_progress", "wanted"]


def wanted(quiet: bool, stream: TextIO | None = None) -> bool:
    """Show progress?  Not when quiet, nor when ``stream`` (default: stderr) is no terminal."""
    if quiet:
        return False
    stream = sys.stderr if stream is None else stream
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def _make_progress() -> Progress:
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        Progress,
        ProgressColumn,
        SpinnerColumn,
        Task,
        TextColumn,
        TimeElapsedColumn,
    )
    from rich.text import Text

    class Count(ProgressColumn):
        """done/total, blank for a stage that is not counted."""

        def render(self, task: Task) -> Text:
            if task.total is None:
                return Text("")
            return Text(f"{int(task.completed)}/{int(task.total)}", style="progress.download")

    class Eta(ProgressColumn):
        """Time left at the rate of this run (steps done before it started do not count)."""

        def render(self, task: Task) -> Text:
            ran = task.completed - task.fields.get("done0", 0)
            if task.total is None or ran <= 0 or task.elapsed is None or task.finished:
                return Text("")
            left = task.elapsed * (task.total - task.completed) / ran
            m, s = divmod(round(left), 60)
            return Text(f"ETA {m // 60}:{m % 60:02d}:{s:02d}", style="progress.remaining")

    return Progress(
        SpinnerColumn(),
        TextColumn("{task.description}", markup=False),
        BarColumn(bar_width=24),
        Count(),
        TimeElapsedColumn(),
        Eta(),
        console=Console(stderr=True),
        transient=True,
        redirect_stdout=wanted(False, sys.stdout),  # stdout to a file stays untouched
        redirect_stderr=True,
    )


class RichReporter:
    """A :class:`crankfe.core.runtime.progress.Reporter` drawing open stages as rich
    progress rows."""

    def __init__(self) -> None:
        self._progress: Progress | None = None
        self._off = False  # stderr turned out to be no interactive terminal (TERM=dumb …)
        self._tasks: dict[int, TaskID] = {}
        self._lock = threading.Lock()

    @staticmethod
    def _description(stage: Stage) -> str:
        return f"{stage.label} {stage.detail}" if stage.detail else stage.label

    def begin(self, stage: Stage) -> None:
        with self._lock:
            if self._progress is None and not self._off:
                self._progress = _make_progress()
                self._off = not self._progress.console.is_interactive
            if self._off or self._progress is None:
                return
            self._tasks[id(stage)] = self._progress.add_task(
                self._description(stage), total=stage.total, completed=stage.done,
                done0=stage.done,
            )  # fmt: skip
            if len(self._tasks) == 1:
                self._progress.start()

    def update(self, stage: Stage) -> None:
        task = self._tasks.get(id(stage))
        if task is not None and self._progress is not None:
            self._progress.update(task, completed=stage.done, description=self._description(stage))

    def end(self, stage: Stage) -> None:
        with self._lock:
            task = self._tasks.pop(id(stage), None)
            if task is None or self._progress is None:
                return
            self._progress.remove_task(task)
            if not self._tasks:
                self._progress.stop()

    def close(self) -> None:
        """Stop the display (stages left open by an interrupt are dropped)."""
        with self._lock:
            if self._tasks and self._progress is not None:
                self._progress.stop()
            self._tasks.clear()


@contextmanager
def terminal_progress() -> Iterator[RichReporter]:
    """Draw the stages opened in this block on the terminal (stderr)."""
    from crankfe.core.runtime.progress import reporting

    reporter = RichReporter()
    try:
        with reporting(reporter):
            yield reporter
    finally:
        reporter.close()
