"""Two independent pieces of numerical work on two processes (the symmetry halves of a
3D part): the second in a forked child while the first runs here.

Why processes: the condensation's dense kernels go through SciPy's BLAS/LAPACK
wrappers, which hold the GIL, so threads gave no speed-up (measured); a forked child
shares the parent's arrays copy-on-write and sends back only its small result.  Off by
default (:func:`set_workers`); never nested (a child, e.g. a sweep worker, runs both
pieces itself); a child that dies is replaced by computing its piece here.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from multiprocessing.connection import Connection
from typing import Any, TypeVar

from crankfe.core.runtime.heap import trim_heap
from crankfe.core.runtime.orphan import die_with_parent

__all__ = [
    "Prepared", "forkable", "one_process", "run_pair", "set_workers", "shared_map", "workers",
]  # fmt: skip

T = TypeVar("T")
_WORKERS = [1]


def set_workers(n: int) -> None:
    """Processes the numerical core may use at once (1: everything in this process)."""
    _WORKERS[0] = max(1, int(n))


def workers() -> int:
    return _WORKERS[0]


@contextlib.contextmanager
def one_process() -> Iterator[None]:
    """Everything in this process inside the block (its other cores are busy elsewhere:
    a study's own workers), :func:`workers` restored after."""
    before = _WORKERS[0]
    _WORKERS[0] = 1
    try:
        yield
    finally:
        _WORKERS[0] = before


def shared_map(
    pool: Any, n_pool: int, fn: Callable[..., T], calls: Sequence[tuple[Any, ...]]
) -> Iterator[tuple[int, T]]:
    """(index into ``calls``, ``fn(*call)``) as each finishes, the calls taken in turn by
    the ``pool``'s ``n_pool`` processes (a ``concurrent.futures`` executor; ``fn``
    picklable) and by this one, on a thread under :func:`one_process` (its other cores
    are busy), so what a worker finishes is yielded at once, not after this one's call.
    A pool as large as the cores with this process idle held its memory beside theirs;
    one worker fewer saves a worker's resting memory (its copied pages and heap: ~25–40
    MB on the fan I4, issue 22 §5) at no cost in CPU.  Each worker has a second call
    queued, so it does not wait between calls.  The pool forks its workers at the first
    submit, before the thread starts (a fork copies no running thread's locks)."""
    from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

    def here(call: tuple[Any, ...]) -> T:
        with one_process():
            return fn(*call)

    todo = list(range(len(calls)))[::-1]  # popped from the end: in order
    pooled: dict[Any, int] = {}
    mine: dict[Any, int] = {}
    local = ThreadPoolExecutor(1, thread_name_prefix="crankfe-here")
    try:
        while todo or pooled or mine:
            while todo and len(pooled) < 2 * n_pool:
                i = todo.pop()
                pooled[pool.submit(fn, *calls[i])] = i
            if todo and not mine:
                i = todo.pop()
                mine[local.submit(here, calls[i])] = i
            finished, _ = wait([*pooled, *mine], return_when=FIRST_COMPLETED)
            done = [(pooled.pop(j) if j in pooled else mine.pop(j), j) for j in finished]
            for i, job in sorted(done, key=lambda pair: pair[0]):  # not the set's order
                yield i, job.result()
    finally:
        local.shutdown(wait=False, cancel_futures=True)


def forkable() -> bool:
    """Whether :func:`run_pair` would run its second piece on a forked child."""
    return _forkable()


def _forkable() -> bool:
    return (
        workers() >= 2
        and hasattr(os, "fork")
        and multiprocessing.parent_process() is None  # not inside a worker already
    )


def _unwind(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)


def _detach(other_end: Connection, parent: int) -> None:
    """In a child: close its copy of the parent's pipe end (so a parent that gave up makes
    ``send`` fail instead of block), die with the parent, and write nothing to the
    terminal: a lock of the parent's (a progress display's refresh thread, a buffered
    stream) may have been held at the fork."""
    other_end.close()
    die_with_parent(parent)
    signal.signal(signal.SIGTERM, _unwind)  # terminate(): finally blocks remove temp files
    quiet = open(os.devnull, "w")  # noqa: SIM115 - lives as long as the child
    sys.stdout = sys.stderr = quiet
    warnings.simplefilter("ignore")


def _answer(work: Callable[[], object], conn: Connection) -> None:
    """Send (True, work()) or (False, its exception) on ``conn``, then close it."""
    try:
        conn.send((True, work()))
    except BaseException as exc:  # re-raised in the parent
        try:
            conn.send((False, exc))
        except Exception:  # not picklable
            conn.send((False, RuntimeError(f"{type(exc).__name__}: {exc}")))
    finally:
        conn.close()


def _child(
    work: Callable[[], object], conn: Connection, other_end: Connection, parent: int
) -> None:
    """In the child of :func:`run_pair`: numerical work only."""
    _detach(other_end, parent)
    _answer(work, conn)


def _prepared_child(
    warm: Callable[[], object], conn: Connection, other_end: Connection, parent: int
) -> None:
    """In the child of :class:`Prepared`: ``warm()``, then the one piece of work the
    parent sends (nothing sent: the parent gave up)."""
    _detach(other_end, parent)
    with contextlib.suppress(Exception):  # the work itself will fail and say why
        warm()
    try:
        fn, args = conn.recv()
    except (EOFError, OSError):
        return
    _answer(lambda: fn(*args), conn)


class Prepared:
    """One piece of later work on a child forked now, which runs ``warm()`` first (an
    import, on the core that is idle while this process reads its input and starts).

    ``start(fn, *args)`` sends the work (pickled), ``result()`` waits for its value; with
    no second worker (:func:`set_workers`), or if the child died or the work cannot be
    pickled, the work runs here in ``result()``.  Use as a context manager: leaving it
    stops the child."""

    def __init__(self, warm: Callable[[], object], enabled: bool = True) -> None:
        self._work: tuple[Callable[..., object], tuple[object, ...]] | None = None
        self._sent = False
        self._child, self._conn = None, None
        if enabled and _forkable():
            ctx = multiprocessing.get_context("fork")
            self._conn, child_end = ctx.Pipe()
            self._child = ctx.Process(target=_prepared_child,
                                      args=(warm, child_end, self._conn, os.getpid()),
                                      daemon=True)  # fmt: skip
            self._child.start()
            child_end.close()

    @property
    def remote(self) -> bool:
        """Whether the work goes to the child (else it runs here in ``result()``)."""
        return self._child is not None

    def __enter__(self) -> Prepared:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def start(self, fn: Callable[..., object], *args: object) -> None:
        self._work = (fn, args)
        if self._conn is not None:
            try:
                self._conn.send(self._work)
                self._sent = True
            except Exception:  # not picklable, or the child is gone: done here
                self.close()

    def result(self) -> object:
        """The value of the started work (its exception re-raised)."""
        assert self._work is not None, "start() first"
        fn, args = self._work
        if not (self._sent and self._conn is not None):
            return fn(*args)
        answered = False
        try:
            ok, value = self._conn.recv()
            answered = True
        except (EOFError, OSError):  # the child died: do it here
            ok, value = True, fn(*args)
        finally:
            self.close(answered)
        if not ok:
            raise value
        return value

    def close(self, answered: bool = False) -> None:
        """Stop the child (it exits by itself once it has ``answered``) and close the pipe."""
        child, conn, sent = self._child, self._conn, self._sent
        self._child, self._conn, self._sent = None, None, False
        if child is not None:
            if not sent:  # only warming up or waiting: nothing of its own to clean up
                child.kill()
            elif not answered:  # SIGTERM: a figure being written removes its temp file
                child.terminate()
            child.join(timeout=2.0)
            if child.is_alive():  # a SIGTERM before the child's own handler (it inherits
                child.kill()  # the parent's, which may not exit)
                child.join()
        if conn is not None:
            conn.close()


class _Answer:
    """The child's answer, received on a thread while this process works: a child that
    finishes first would otherwise wait in ``send`` (a pipe holds 64 kB) until it is
    read, holding its memory (the segments' child of a fan I4's base case: ~50 MB for
    ~12 s, during the run's peak)."""

    def __init__(self, conn: Connection) -> None:
        self._conn = conn
        self._value: tuple[bool, Any] | None = None
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._receive, daemon=True, name="pair-answer")
        self._thread.start()

    def _receive(self) -> None:
        try:
            self._value = self._conn.recv()
        except BaseException as exc:  # EOFError: the child died; OSError: closed here
            self._error = exc

    def join(self) -> None:
        self._thread.join()

    def get(self) -> tuple[bool, Any]:
        """(ok, value) as :func:`_answer` sent it; EOFError if the child died."""
        self._thread.join()
        if self._error is not None:
            raise self._error
        assert self._value is not None
        return self._value


def run_pair(first: Callable[[], T], second: Callable[[], T]) -> tuple[T, T]:
    """(first(), second()), the second on a forked child when allowed."""
    if not _forkable():
        return first(), second()
    trim_heap()  # freed heap resident at the fork: the parent's, and the child's once written
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_child, args=(second, send, recv, os.getpid()), daemon=True)
    child.start()
    send.close()
    answer = _Answer(recv)  # read as soon as it is sent: a child done first exits at once
    try:
        a = first()
    except BaseException:
        child.terminate()  # its result is not wanted any more
        child.join()
        answer.join()
        recv.close()
        raise
    try:
        ok, b = answer.get()
    except EOFError:  # the child died (killed, out of memory): do it here
        ok, b = True, second()
    finally:
        recv.close()
        child.join()
    if not ok:
        raise b
    return a, b
