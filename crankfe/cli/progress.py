"""Progress on a terminal: the stages of :mod:`crankfe.core.runtime.progress`, drawn by
rich on stderr.

One row per open stage (spinner, what, bar, done/total, elapsed, ETA), transient: the
rows vanish when their stage ends, so nothing of them stays on the screen or in a file.
A row fits 80 columns (what is being done is cut with an ellipsis); the ETA comes from
the measured rate of completed steps (:class:`EtaClock`).
Shown only when stderr is a terminal and neither ``--quiet`` nor ``CRANKFE_QUIET=1``
is given.  rich is imported when the first stage opens, not before (``crankfe --help``
stays fast); the display runs only while a stage is open.
"""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, TextIO

if TYPE_CHECKING:
    from rich.console import Console
    from rich.progress import Progress, TaskID

    from crankfe.core.runtime.progress import Stage

__all__ = ["EtaClock", "RichReporter", "make_progress", "terminal_progress", "wanted"]


def wanted(quiet: bool, stream: TextIO | None = None) -> bool:
    """Show progress?  Not when quiet, nor when ``stream`` (default: stderr) is no terminal."""
    if quiet:
        return False
    stream = sys.stderr if stream is None else stream
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


@dataclass(frozen=True)
class EtaClock:
    """Time left from the measured rate of completed steps.

    Each completed step updates the smoothed time per step τ ← α d + (1 − α) τ (d: the
    step's duration, α = :data:`ALPHA`; several steps at once share their time).  Between
    steps the estimate counts down from τ·(steps left) at the last completed step, but not
    below τ·(steps left − 1), the work after the current step: so it never increases
    while the rate holds, and a step that overruns holds it instead of driving it to 0.
    Steps done before the stage began (a cache) are not a rate: no estimate until one
    step is measured."""

    total: int
    done: int
    since: float  # time of the last completed step (or of the start) [s]
    per_step: float | None = None

    def advanced(self, done: int, now: float) -> EtaClock:
        """The clock after ``done`` steps completed at ``now``."""
        steps = done - self.done
        if steps <= 0:
            return self
        d = (now - self.since) / steps
        tau = d if self.per_step is None else ALPHA * d + (1.0 - ALPHA) * self.per_step
        return replace(self, done=done, since=now, per_step=tau)

    def left(self, now: float) -> float | None:
        """Seconds left at ``now`` (None: no step measured yet)."""
        if self.per_step is None:
            return None
        todo = max(self.total - self.done, 0)
        return max(self.per_step * max(todo - 1, 0), self.per_step * todo - (now - self.since))


ALPHA = 0.3
ROW = 80  # columns a row fits in (a narrower terminal: its width)
_FIXED = 1 + 16 + 7 + 7 + 11 + 5  # spinner, bar, done/total, elapsed, ETA, the gaps


def make_progress(console: Console | None = None) -> Progress:
    """The rich display of the stages (on stderr, or on ``console``)."""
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
    from rich.table import Column
    from rich.text import Text

    class Count(ProgressColumn):
        """done/total, blank for a stage that is not counted."""

        def render(self, task: Task) -> Text:
            if task.total is None:
                return Text("")
            return Text(f"{int(task.completed)}/{int(task.total)}", style="progress.download")

    class Eta(ProgressColumn):
        """Time left by the stage's :class:`EtaClock`."""

        def render(self, task: Task) -> Text:
            clock = task.fields.get("eta")
            left = clock.left(time.monotonic()) if isinstance(clock, EtaClock) else None
            if left is None or task.finished:
                return Text("")
            m, s = divmod(math.ceil(left), 60)
            return Text(f"ETA {m // 60}:{m % 60:02d}:{s:02d}", style="progress.remaining")

    console = Console(stderr=True) if console is None else console
    text = max(12, min(console.width, ROW) - _FIXED)
    return Progress(
        SpinnerColumn(),
        TextColumn("{task.description}", markup=False,
                   table_column=Column(no_wrap=True, overflow="ellipsis", max_width=text)),
        BarColumn(bar_width=16),
        Count(table_column=Column(no_wrap=True)),
        TimeElapsedColumn(),
        Eta(table_column=Column(no_wrap=True)),
        console=console,
        transient=True,
        redirect_stdout=wanted(False, sys.stdout),  # stdout to a file stays untouched
        redirect_stderr=True,
    )  # fmt: skip


class RichReporter:
    """A :class:`crankfe.core.runtime.progress.Reporter` drawing open stages as rich
    progress rows."""

    def __init__(self) -> None:
        self._progress: Progress | None = None
        self._off = False  # stderr turned out to be no interactive terminal (TERM=dumb …)
        self._tasks: dict[int, TaskID] = {}
        self._clocks: dict[int, EtaClock] = {}
        self._lock = threading.Lock()

    @staticmethod
    def _description(stage: Stage) -> str:
        return f"{stage.label} {stage.detail}" if stage.detail else stage.label

    def begin(self, stage: Stage) -> None:
        with self._lock:
            if self._progress is None and not self._off:
                self._progress = make_progress()
                self._off = not self._progress.console.is_interactive
            if self._off or self._progress is None:
                return
            clock = self._clocks[id(stage)] = EtaClock(stage.total or 0, stage.done,
                                                       time.monotonic())  # fmt: skip
            self._tasks[id(stage)] = self._progress.add_task(
                self._description(stage), total=stage.total, completed=stage.done, eta=clock
            )
            if len(self._tasks) == 1:
                self._progress.start()

    def update(self, stage: Stage) -> None:
        task = self._tasks.get(id(stage))
        clock = self._clocks.get(id(stage))
        if task is None or clock is None or self._progress is None:
            return
        clock = self._clocks[id(stage)] = clock.advanced(stage.done, time.monotonic())
        self._progress.update(task, completed=stage.done, description=self._description(stage),
                              eta=clock)  # fmt: skip

    def end(self, stage: Stage) -> None:
        with self._lock:
            task = self._tasks.pop(id(stage), None)
            self._clocks.pop(id(stage), None)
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
            self._clocks.clear()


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
