"""Ctrl-C: exit 130 (128 + SIGINT) with one line saying what was kept; a closed pipe
(``crankfe modal case.yaml | head -1``): the command's own exit code, quietly.

SIGINT raises :class:`Interrupted` (a BaseException that click does not turn into
"Aborted!" and exit 1).  Every output is written under a temporary name and renamed
when whole (:mod:`crankfe.core.runtime.atomic`), so what exists after an interrupt is complete;
the line lists it.  Sweep workers ignore SIGINT and are stopped by the parent.

A reader that closes stdout early makes click and rich exit 1 (their "broken pipe"
handling), the code of a failed analysis.  Every command writes its files before it prints, so the
process exits with what the command meant instead (:func:`set_outcome`: 0, or 3 for a
failed requirement).
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NoReturn

__all__ = ["EXIT_INTERRUPTED", "Interrupted", "closed_pipe", "kept_line", "run", "set_outcome"]

EXIT_INTERRUPTED = 130
_OUTCOME = [0]  # the exit code a command has settled on before it prints


def set_outcome(code: int) -> None:
    """The exit code of this command should its stdout be closed while it prints."""
    _OUTCOME[0] = code


def closed_pipe() -> NoReturn:
    """Stdout was closed by its reader: send the rest to the null device (no error at
    exit's flush) and exit with the command's own code (:func:`set_outcome`)."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    raise SystemExit(_OUTCOME[0])


def _pipe_closed() -> bool:
    """Whether click has met a closed stdout (it then wraps stdout to pacify flushes)."""
    from click import utils

    wrapper = getattr(utils, "PacifyFlushWrapper", None)  # typed as object by click 8.5
    return isinstance(wrapper, type) and isinstance(sys.stdout, wrapper)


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
    set_outcome(0)
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, _raise) if main else None
    try:
        app(args=list(args) if args is not None else None, prog_name="crankfe")
    except Interrupted:
        print(kept_line(), file=sys.stderr, flush=True)
        sys.exit(EXIT_INTERRUPTED)
    except SystemExit as exc:
        if exc.code == 1 and _pipe_closed():
            sys.exit(_OUTCOME[0])
        raise
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    sys.exit(0)
