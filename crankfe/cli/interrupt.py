"""Ctrl-C: exit 130 (128 + SIGINT) with one line saying what was kept.

SIGINT raises :class:`Interrupted` (a BaseException that click does not turn into
"Aborted!" and exit 1).  Every output is written under a temporary name and renamed
when whole (:mod:`crankfe.core.runtime.atomic`), so what exists after an interrupt is complete;
the line lists it.  Sweep workers ignore SIGINT and are stopped by the parent.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NoReturn

__all__ = ["EXIT_INTERRUPTED", "Interrupted", "kept_line", "run"]

EXIT_INTERRUPTED = 130


class Interrupted(BaseException):
    """The user pressed Ctrl-C (SIGINT)."""


def _raise(signum: int, frame: object) -> None:
    raise Interrupted


def kept_line() -> str:
    """One line: the complete files this run wrote before the interrupt."""
    from crankfe.core.runtime.atomic import kept

    files = kept()
    parts = [p for p in files if p.parent.suffix == ".parts" and p.name.startswith("v_")]
    shown = [str(p) for p in files if p.parent.suffix != ".parts"]
    what = []
    if shown:
        what.append(
            ", ".join(shown[:4]) + (f" and {len(shown) - 4} more" if len(shown) > 4 else "")
        )
    if parts:
        where = Path(parts[0]).parent
        what.append(f"{len(parts)} finished variant(s) in {where} (a rerun resumes from them)")
    if not what:
        return "interrupted: nothing was written"
    return "interrupted: kept " + "; ".join(what) + " (complete files; nothing half-written)"


def run(app: Callable[..., object], args: Sequence[str] | None = None) -> NoReturn:
    """Run the typer ``app`` (it exits); on Ctrl-C print :func:`kept_line` and exit 130."""
    from crankfe.core.runtime.atomic import forget

    forget()
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, _raise) if main else None
    try:
        app(args=list(args) if args is not None else None, prog_name="crankfe")
    except Interrupted:
        print(kept_line(), file=sys.stderr, flush=True)
        sys.exit(EXIT_INTERRUPTED)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    sys.exit(0)
