"""Worker processes that die with their parent: a ``kill -9`` of ``crankfe sweep`` must not
leave its workers computing (and holding 100-150 MB each) for minutes.

Two mechanisms, as the process may be re-parented at any instant:

* Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` (man 2 prctl) - the kernel kills the child
  when the thread that forked it ends;
* everywhere: a daemon thread polling ``os.getppid()`` every :data:`POLL_S` seconds (a
  re-parented orphan sees another parent pid) and ending the process.

Workers also ignore SIGINT: on Ctrl-C the parent stops them and reports.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor

__all__ = ["POLL_S", "die_with_parent", "worker_pool"]

POLL_S = 0.25
_PR_SET_PDEATHSIG = 1


def _poll(parent: int) -> None:
    while True:
        if os.getppid() != parent:
            os._exit(1)
        time.sleep(POLL_S)


def die_with_parent(parent: int) -> None:
    """In a child of process ``parent``: end this process when the parent is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # died before the death signal was armed
        os._exit(1)
    threading.Thread(target=_poll, args=(parent,), daemon=True, name="parent-watch").start()


@contextlib.contextmanager
def worker_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """``workers`` forked processes that die with this one; if the block does not finish
    (an exception, Ctrl-C, a consumer that stops early) they are killed, not awaited."""
    pool = ProcessPoolExecutor(
        workers, mp_context=multiprocessing.get_context("fork"),
        initializer=die_with_parent, initargs=(os.getpid(),),
    )  # fmt: skip
    finished = False
    try:
        yield pool
        finished = True
    finally:
        if finished:
            pool.shutdown()
        else:
            procs = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for p in procs:
                with contextlib.suppress(Exception):
                    p.kill()
