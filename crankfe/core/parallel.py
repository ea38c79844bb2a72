"""Two independent pieces of numerical work on two processes (the symmetry halves of a
3D part): the second in a forked child while the first runs here.

Why processes: the condensation's dense kernels go through SciPy's BLAS/LAPACK
wrappers, which hold the GIL, so threads gave no speed-up (measured); a forked child
shares the parent's arrays copy-on-write and sends back only its small result.  Off by
default (:func:`set_workers`); never nested (a child, e.g. a sweep worker, runs both
pieces itself); a child that dies is replaced by computing its piece here.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import warnings
from collections.abc import Callable
from typing import TypeVar

from .orphan import die_with_parent

__all__ = ["run_pair", "set_workers", "workers"]

T = TypeVar("T")
_WORKERS = [1]


def set_workers(n: int) -> None:
    """Processes the numerical core may use at once (1: everything in this process)."""
    _WORKERS[0] = max(1, int(n))


def workers() -> int:
    return _WORKERS[0]


def _forkable() -> bool:
    return (
        workers() >= 2
        and hasattr(os, "fork")
        and multiprocessing.parent_process() is None  # not inside a worker already
    )


def _unwind(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)


def _child(work: Callable[[], object], conn, other_end, parent: int) -> None:  # type: ignore[no-untyped-def]
    """In the child: numerical work only.  Its copy of the pipe's read end is closed (so
    a parent that gave up makes ``send`` fail instead of block), and it writes nothing
    to the terminal: a lock of the parent's (a progress display's refresh thread, a
    buffered stream) may have been held at the fork."""
    other_end.close()
    die_with_parent(parent)
    signal.signal(signal.SIGTERM, _unwind)  # terminate(): finally blocks remove temp files
    quiet = open(os.devnull, "w")  # noqa: SIM115 - lives as long as the child
    sys.stdout = sys.stderr = quiet
    warnings.simplefilter("ignore")
    try:
        conn.send((True, work()))
    except BaseException as exc:  # re-raised in the parent
        try:
            conn.send((False, exc))
        except Exception:  # not picklable
            conn.send((False, RuntimeError(f"{type(exc).__name__}: {exc}")))
    finally:
        conn.close()


def run_pair(first: Callable[[], T], second: Callable[[], T]) -> tuple[T, T]:
    """(first(), second()), the second on a forked child when allowed."""
    if not _forkable():
        return first(), second()
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_child, args=(second, send, recv, os.getpid()), daemon=True)
    child.start()
    send.close()
    try:
        a = first()
    except BaseException:
        child.terminate()  # its result is not wanted any more
        child.join()
        recv.close()
        raise
    try:
        ok, b = recv.recv()
    except EOFError:  # the child died (killed, out of memory): do it here
        ok, b = True, second()
    finally:
        recv.close()
        child.join()
    if not ok:
        raise b
    return a, b
