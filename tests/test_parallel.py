"""crankfe.core.runtime.parallel: the forked second piece of work gives the same result as in
process, its exceptions reach the caller, a dead child is replaced by local work, and a
condensed web is bit-identical either way."""

from __future__ import annotations

import os

import numpy as np
import pytest

from crankfe.core.runtime import parallel


@pytest.fixture
def two_workers():
    parallel.set_workers(2)
    yield
    parallel.set_workers(1)


def test_pair_results_and_pid(two_workers) -> None:
    a, b = parallel.run_pair(lambda: os.getpid(), lambda: os.getpid())
    assert a == os.getpid() and b != a  # the second ran on a child


def test_one_process_runs_a_pair_here_and_restores_the_workers(two_workers) -> None:
    """Inside ``one_process`` both pieces run in this process (a study's parent beside its
    own workers); the worker count is back after, an exception too."""
    with parallel.one_process():
        assert parallel.run_pair(os.getpid, os.getpid) == (os.getpid(), os.getpid())
    assert parallel.workers() == 2
    with pytest.raises(KeyError), parallel.one_process():
        raise KeyError("x")
    assert parallel.workers() == 2


def _napping(i: int, nap: float) -> tuple[int, int]:
    import time

    time.sleep(nap)
    return i, parallel.workers()


def test_shared_map_yields_the_workers_results_as_they_come(two_workers) -> None:
    """``shared_map``: every call once; the first 2 × n_pool calls go to the pool and the
    next runs here, on a thread under ``one_process`` (workers() is 1 there); a pool
    result is yielded while this process's own call still runs (a study records it at
    once), so the long call here comes last.  Calls that finish together are yielded in
    their order (0 and 1 both done at one wait came out 1, 0 once: a set's order)."""
    from concurrent.futures import ThreadPoolExecutor

    calls = [(0, 0.0), (1, 0.0), (2, 0.3), (3, 0.0)]
    with ThreadPoolExecutor(1) as pool:  # a stand-in for the forked workers
        out = list(parallel.shared_map(pool, 1, _napping, calls))
    assert sorted(i for i, _ in out) == [0, 1, 2, 3]
    assert [i for i, _ in out][:2] == [0, 1] and out[-1][0] == 2
    assert dict(out)[2] == (2, 1)  # here: one process
    assert parallel.workers() == 2


def test_pair_child_exception_reaches_caller(two_workers) -> None:
    def fail() -> int:
        raise np.linalg.LinAlgError("not positive definite")

    with pytest.raises(np.linalg.LinAlgError, match="positive definite"):
        parallel.run_pair(lambda: 1, fail)


def test_pair_dead_child_is_replaced(two_workers) -> None:
    parent = os.getpid()

    def die_in_child() -> str:
        if os.getpid() != parent:
            os._exit(9)  # the child vanishes without a word
        return "done here"

    assert parallel.run_pair(lambda: 1, die_in_child) == (1, "done here")


def test_one_worker_stays_in_process() -> None:
    a, b = parallel.run_pair(lambda: os.getpid(), lambda: os.getpid())
    assert a == b == os.getpid()


def test_forked_halves_give_the_same_segment(two_workers, monkeypatch: pytest.MonkeyPatch) -> None:
    """A cylinder segment condensed with its halves on two processes equals the
    in-process condensation bit for bit."""
    from crankfe.core.reduction.segment import CylinderSpec, condensed_cylinder

    spec = CylinderSpec(0.02, 0.012, 0.006, 210e9, 0.3, 7850.0, 3)
    monkeypatch.setattr("crankfe.core.reduction.craig_bampton._FORK_DOF", 0)  # fork even this one
    K2, M2 = condensed_cylinder.__wrapped__(spec)
    parallel.set_workers(1)
    K1, M1 = condensed_cylinder.__wrapped__(spec)
    assert np.array_equal(K1, K2) and np.array_equal(M1, M2)


def test_build_with_two_processes_equals_one(two_workers, monkeypatch: pytest.MonkeyPatch) -> None:
    """A whole model built with the segments on a forked child and the web halves on two
    processes has the same superelements, bit for bit, as one built in one process; the
    segments condensed by the child are kept for the next build in this process."""
    import math

    from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web
    from crankfe.core.model.build import build_model
    from crankfe.core.model.supports import MeshControl, Supports
    from crankfe.core.reduction import store
    from crankfe.core.reduction.segment import condensed_cylinder
    from crankfe.core.reduction.web import condensed_web

    web = Web(0.015, 0.062, 0.025, 0.040)
    throws = tuple(Throw(math.radians(a), Cylinder(0.040, 0.022), web, web) for a in (0, 180))
    journals = (Cylinder(0.045, 0.030), Cylinder(0.045, 0.020), Cylinder(0.045, 0.030))
    crank = Crankshaft(Material(210e9, 0.3, 7850.0), 0.035, journals, throws)
    mesh = MeshControl(0.01, 0.01)  # a coarse web mesh: fast; its halves forked anyway
    monkeypatch.setattr("crankfe.core.reduction.craig_bampton._FORK_DOF", 0)

    def build():
        condensed_web.cache_clear()
        condensed_cylinder.cache_clear()
        store._MEMO.clear()
        return build_model(crank, Supports(), mesh)

    forked = build()
    assert store._MEMO  # the child's segments, kept here
    parallel.set_workers(1)
    local = build()
    assert len(forked.superelements) == len(local.superelements) > 2
    for a, b in zip(forked.superelements, local.superelements):
        assert a.name == b.name and a.nodes == b.nodes
        assert np.array_equal(a.Ke, b.Ke) and np.array_equal(a.Me, b.Me)


def test_failing_parent_does_not_wait_for_a_large_child_result(two_workers) -> None:
    """The parent's own piece fails while the child holds a result larger than a pipe
    buffer: the error comes back at once (the child is stopped), no hang."""
    import time

    def fail() -> int:
        raise ZeroDivisionError("here")

    t = time.perf_counter()
    with pytest.raises(ZeroDivisionError):
        parallel.run_pair(fail, lambda: np.ones(200_000))
    assert time.perf_counter() - t < 10.0


# -------------------------------------------------- Prepared (the figures' process)
_WARMED: list[int] = []


def _warm() -> None:
    _WARMED.append(os.getpid())


def _pid_and_warmed(x: int) -> tuple[int, int, list[int]]:
    return x, os.getpid(), list(_WARMED)


def _raise(message: str) -> None:
    raise ValueError(message)


def _die_if_child(parent: int) -> str:
    if os.getpid() != parent:
        os._exit(9)
    return "done here"


def test_prepared_work_runs_on_the_warmed_child(two_workers) -> None:
    """The work (a module function and its pickled arguments) runs on the child forked
    at construction, after ``warm`` ran there, and its value comes back."""
    with parallel.Prepared(_warm) as p:
        p.start(_pid_and_warmed, 7)
        x, pid, warmed = p.result()
    assert x == 7 and pid != os.getpid() and warmed == [pid]
    assert _WARMED == []  # nothing warmed here


def test_prepared_exception_reaches_caller_and_dead_child_is_replaced(two_workers) -> None:
    with parallel.Prepared(_warm) as p:
        p.start(_raise, "no figure")
        with pytest.raises(ValueError, match="no figure"):
            p.result()
    with parallel.Prepared(_warm) as p:
        p.start(_die_if_child, os.getpid())
        assert p.result() == "done here"


def test_prepared_unused_child_is_stopped(two_workers) -> None:
    """A child never sent work (the command failed first) is stopped on leaving the
    block, also when this process has a SIGTERM handler of its own that the child may
    inherit before it installs its own (pytest's workers do)."""
    import signal

    previous = signal.signal(signal.SIGTERM, lambda *_: None)  # a handler that does not exit
    try:
        with parallel.Prepared(_warm) as p:
            child = p._child
        assert child is not None and not child.is_alive()
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_prepared_with_one_worker_runs_here() -> None:
    with parallel.Prepared(_warm) as p:
        p.start(_pid_and_warmed, 1)
        assert p.result() == (1, os.getpid(), [])
