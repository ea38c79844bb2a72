"""Counterweight optimisation (``crankfe optimize``, issue 22): a seeded global phase on
the bumpy surface, then a bounded local refinement with the constraints.

* Global: differential evolution (Storn & Price 1997; ``scipy.optimize.
  differential_evolution``, ``best1bin``, Latin-hypercube start, the base design as one
  member when it lies in the bounds), its population evaluated in parallel, for a fixed
  budget (``tol = 0``: ``population`` × (``generations`` + 1) evaluations).  The
  constraints enter by Deb's rules (2000), encoded as one number: a feasible design
  scores f/|f_base|, an infeasible one 10⁹ + Σ max(0, −mᵢ), a failed one 10¹².
* Local: COBYLA (Powell 1994; ``scipy.optimize.minimize``, in the variables scaled to
  [0, 1], bounds kept, each limit's margin mᵢ ≥ 0 a constraint) from the best design of
  the global phase, derivative-free: the response surface has kinks where modes cross
  the band's resonances and steps where a web's mesh changes.

Every evaluation is memoised on its exact variable vector (the bits of each float) and
recorded as it completes (:class:`EvaluationStore`); both phases are deterministic for a
given seed, so a rerun asks for the same vectors in the same order, is served the recorded
ones and ends at the same optimum.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from crankfe.core.model.design import (
    ComparisonRow,
    Evaluation,
    OptimizeProblem,
    OptimizeRun,
    pick_optimum,
    point_key,
)
from crankfe.core.reduction.reuse import any_kept, keep_cores, keeps_cores
from crankfe.core.runtime.heap import trim_heap
from crankfe.core.runtime.parallel import one_process, shared_map
from crankfe.core.runtime.progress import Stage, stage

from .optimize_eval import comparison, context, evaluate_point

__all__ = [
    "EvaluationStore", "budget", "evaluate_trimmed", "point_key", "run_compared", "run_optimize",
]  # fmt: skip

FAILED = 1e12
INFEASIBLE = 1e9
_KEPT_HALVES = 4  # the two halves of two distinct webs (a variable's front and rear webs)
_PRIMING = 3  # designs evaluated here at most before the workers fork, for the cores


class EvaluationStore(Protocol):
    """Where the evaluations are recorded (:class:`crankfe.io.results_optimize.OptimizeStore`):
    those recorded so far by :func:`point_key`, and a new one."""

    def finished(self) -> Mapping[str, Evaluation]: ...
    def write(self, e: Evaluation) -> None: ...


def budget(problem: OptimizeProblem) -> int:
    """Evaluations the search asks for at most: base, global, local."""
    s, n = problem.search, len(problem.variables)
    members = max(5, math.ceil(s.population / n) * n)
    local = max(n + 2, s.local_evaluations) if s.local != "none" else 0  # as _local asks
    return 1 + members * (s.generations + 1) + local


def _trim() -> None:
    """Give the heap a design freed back to the system
    (:func:`crankfe.core.runtime.heap.trim_heap`)."""
    trim_heap()


def evaluate_trimmed(
    problem: OptimizeProblem, x: tuple[float, ...], base: tuple[float, ...]
) -> Evaluation:
    """:func:`~crankfe.studies.optimize_eval.evaluate_point`, then :func:`_trim`."""
    e = evaluate_point(problem, x, base)
    _trim()
    return e


class _Backend:
    """Where evaluations run: here, on forked local workers (they inherit the base
    case's condensed webs and kept cores), or on a dask.distributed scheduler."""

    def __init__(self, problem: OptimizeProblem, workers: int, scheduler: str | None) -> None:
        self.problem, self.workers, self.scheduler = problem, workers, scheduler
        self.stack = contextlib.ExitStack()
        self.pool_stack = contextlib.ExitStack()  # inside ``stack``: closed first
        self.stack.enter_context(self.pool_stack)
        self.pool: Any = None
        self.client: Any = None
        self.here = False  # every design here from now on (stop_pool)

    def __enter__(self) -> _Backend:
        return self

    def start(self) -> None:
        """Connect to the scheduler; local workers are forked on the first batch of
        several designs, after its first design is evaluated here (they inherit the base
        case, the condensed webs and the web cores that design reduced)."""
        if self.scheduler:
            from distributed import Client

            self.client = self.stack.enter_context(Client(self.scheduler))

    def start_pool(self) -> None:
        """``workers`` − 1 forked processes: this one evaluates designs too
        (:func:`crankfe.core.runtime.parallel.shared_map`)."""
        from crankfe.core.runtime.orphan import worker_pool

        self.pool = self.pool_stack.enter_context(worker_pool(self.workers - 1))

    def stop_pool(self) -> None:
        """The local workers go, and every later design runs here (the local phase asks
        for one at a time, :func:`_search` runs its web halves in turn): idle, they held
        ~60 MB of private memory each (the fan I4), counted in the run's peak."""
        self.pool_stack.close()
        self.pool, self.here = None, self.client is None

    def __exit__(self, *exc: Any) -> None:
        self.stack.__exit__(*exc)

    def run(
        self, xs: list[tuple[float, ...]], base: tuple[float, ...]
    ) -> Iterator[tuple[int, Evaluation]]:
        """(index into ``xs``, evaluation) as each finishes."""
        if self.client is not None:
            from distributed import as_completed

            futures = {self.client.submit(evaluate_trimmed, self.problem, x, base, pure=False): i
                       for i, x in enumerate(xs)}  # fmt: skip
            for fut in as_completed(list(futures)):
                yield futures[fut], fut.result()
        elif self.workers > 1 and self.pool is None and len(xs) > 1 and not self.here:
            k = 0  # here until a design kept the web cores (the first may be the base's)
            while k == 0 or (k < min(_PRIMING, len(xs) - 1) and keeps_cores() and not any_kept()):
                yield k, evaluate_trimmed(self.problem, xs[k], base)
                k += 1
            self.start_pool()  # the workers inherit the cores (shared pages, not copies)
            yield from ((i + k, e) for i, e in self.run(xs[k:], base))
        elif self.pool is not None and len(xs) == 1:  # the local phase's one design: here,
            yield 0, evaluate_trimmed(self.problem, xs[0], base)  # its web halves on 2 cores
        elif self.pool is not None:
            calls = [(self.problem, x, base) for x in xs]  # here and on workers − 1
            yield from shared_map(self.pool, self.workers - 1, evaluate_trimmed, calls)
        else:
            for i, x in enumerate(xs):
                yield i, evaluate_trimmed(self.problem, x, base)


class _Evaluator:
    """Evaluations memoised on the exact vector, recorded as they finish."""

    def __init__(
        self, problem: OptimizeProblem, store: EvaluationStore, backend: _Backend, s: Stage,
        on_evaluation: Callable[[Evaluation], None] | None,
    ) -> None:  # fmt: skip
        self.problem, self.store, self.backend, self.stage = problem, store, backend, s
        self.memo: dict[str, Evaluation] = dict(store.finished())
        self.on_evaluation = on_evaluation
        self.base_terms: tuple[float, ...] = ()
        self.scale = 1.0
        self.phase = "global"
        #: what this run asked for, by phase (a resumed file may hold more: another
        #: run's local phase, other bounds), which alone decides where a phase starts
        self.asked: dict[str, dict[str, Evaluation]] = {"base": {}, "global": {}, "local": {}}
        #: what this run has finished or been served so far, the batch under way included
        #: (the progress row's best so far)
        self.seen: dict[str, Evaluation] = {}

    def physical(self, z: np.ndarray) -> tuple[float, ...]:
        """Scaled variables (0…1) → SI values."""
        vs = self.problem.variables
        return tuple(float(v.lower + float(np.clip(zi, 0.0, 1.0)) * (v.upper - v.lower))
                     for v, zi in zip(vs, z, strict=True))  # fmt: skip

    def base(self) -> Evaluation:
        """The base case itself (the scales of a weighted sum, the table's left column)."""
        e = self.memo.get("base")
        if e is None:
            e = evaluate_point(self.problem, None)
            _trim()
            e = self._record("base", e, "base")
        self.asked["base"]["base"] = e
        self.base_terms = e.terms
        self.scale = abs(e.objective) if e.ok and e.objective else 1.0
        return e

    def _record(self, key: str, e: Evaluation, phase: str) -> Evaluation:
        e = e.with_index(len(self.memo), phase)
        self.memo[key] = e
        self.seen[key] = e
        self.store.write(e)
        detail = "(the base case)" if phase == "base" else f"({self.phase}, {self._best()})"
        self.stage.advance(detail=detail)
        if self.on_evaluation is not None:
            self.on_evaluation(e)
        return e

    def _best(self) -> str:
        """The progress row's best so far: of the designs finished or served in this run
        (the base case is no candidate: :func:`pick_optimum`)."""
        best = pick_optimum(list(self.seen.values()))
        if best is None:
            designs = any(e.phase != "base" for e in self.seen.values())
            return "no design evaluated successfully" if designs else "no design yet"
        if not best.feasible:
            return "none feasible"
        return f"best {best.objective:.5g} {self.problem.objective_unit}".rstrip()

    def batch(self, xs: list[tuple[float, ...]]) -> list[Evaluation]:
        """The evaluations of ``xs`` (recorded ones served from the memo)."""
        keys = [point_key(x) for x in xs]
        self.seen.update((k, self.memo[k]) for k in keys if k in self.memo)
        todo = list(dict.fromkeys(k for k in keys if k not in self.memo))
        points = [xs[keys.index(k)] for k in todo]
        for i, e in self.backend.run(points, self.base_terms):
            self._record(todo[i], e, self.phase)
        self.asked[self.phase].update((k, self.memo[k]) for k in keys)
        return [self.memo[k] for k in keys]

    def merit(self, e: Evaluation) -> float:
        """Deb's feasibility rules as one number (the module's docstring)."""
        if not e.ok:
            return FAILED
        if e.feasible:
            return e.objective / self.scale
        return INFEASIBLE + e.violation


def _global(ev: _Evaluator, base_x: tuple[float, ...]) -> None:
    """Differential evolution for the fixed budget, its populations in parallel."""
    from scipy.optimize import differential_evolution

    p, s = ev.problem, ev.problem.search
    n = len(p.variables)

    def mapper(_: object, zs: Sequence[np.ndarray]) -> list[float]:
        return [ev.merit(e) for e in ev.batch([ev.physical(z) for z in zs])]

    x0 = None
    if all(v.lower <= b <= v.upper for v, b in zip(p.variables, base_x)):  # NaN: False
        x0 = np.array([(b - v.lower) / (v.upper - v.lower) for v, b in zip(p.variables, base_x)])
    differential_evolution(lambda z: 0.0, [(0.0, 1.0)] * n, maxiter=s.generations,
                           popsize=max(1, math.ceil(s.population / n)), tol=0.0, rng=s.seed,
                           polish=False, init="latinhypercube", updating="deferred",
                           workers=mapper, x0=x0)  # fmt: skip


def _local(ev: _Evaluator, start: Evaluation) -> None:
    """COBYLA from ``start`` in the scaled variables, bounds and margins kept."""
    from scipy.optimize import minimize

    p, s = ev.problem, ev.problem.search
    z0 = np.array([(x - v.lower) / (v.upper - v.lower) for v, x in zip(p.variables, start.x)])

    def one(z: np.ndarray) -> Evaluation:
        return ev.batch([ev.physical(z)])[0]

    def objective(z: np.ndarray) -> float:
        e = one(z)
        return e.objective / ev.scale if e.ok else FAILED

    def margins(z: np.ndarray) -> np.ndarray:
        e = one(z)
        return np.array(e.margins if e.ok else [-1.0] * len(p.limits))

    cons = [{"type": "ineq", "fun": margins}] if p.limits else []
    minimize(objective, z0, method="COBYLA", bounds=[(0.0, 1.0)] * len(z0), constraints=cons,
             options={"rhobeg": s.initial_step, "tol": s.tolerance,
                      "maxiter": max(len(z0) + 2, s.local_evaluations)})  # fmt: skip


def _varying_cores(problem: OptimizeProblem) -> frozenset[object] | None:
    """The cut keys of the webs the variables change
    (:func:`crankfe.core.model.placement.varying_cut_keys`, from the base design and the
    designs at the lower and at the upper bounds); None (every cut part) when neither
    bound is a valid geometry or a web of one is not."""
    from crankfe.core.geometry.geometry import GeometryError
    from crankfe.core.model.design import changes_at
    from crankfe.core.model.placement import varying_cut_keys
    from crankfe.core.model.variants import apply_changes

    crank = problem.case.crankshaft
    cranks = [crank]
    for bound in ("lower", "upper"):
        x = tuple(float(getattr(v, bound)) for v in problem.variables)
        try:
            cranks.append(apply_changes(crank, changes_at(problem, x)))
        except GeometryError:  # the search meets it as a failed design
            continue
    try:
        return varying_cut_keys(cranks, problem.case.mesh) if len(cranks) > 1 else None
    except GeometryError:
        return None


def run_optimize(
    problem: OptimizeProblem,
    store: EvaluationStore,
    workers: int = 1,
    scheduler: str | None = None,
    on_evaluation: Callable[[Evaluation], None] | None = None,
) -> OptimizeRun:
    """Search ``problem`` (the base case, the global phase, the local one), recording
    every evaluation in ``store`` as it finishes and serving recorded ones from it."""
    return _run(problem, store, workers, scheduler, on_evaluation, compare=False)[0]


def run_compared(
    problem: OptimizeProblem,
    store: EvaluationStore,
    workers: int = 1,
    scheduler: str | None = None,
    on_evaluation: Callable[[Evaluation], None] | None = None,
) -> tuple[OptimizeRun, tuple[ComparisonRow, ...]]:
    """:func:`run_optimize` and the base-against-optimum table
    (:func:`~crankfe.studies.optimize_eval.comparison`), made while the web cores are
    still kept: the base's webs are this process's, the optimum's coupled to the cores
    as its evaluation was (its RMS the evaluation's), not condensed again directly."""
    return _run(problem, store, workers, scheduler, on_evaluation, compare=True)


def _run(
    problem: OptimizeProblem,
    store: EvaluationStore,
    workers: int,
    scheduler: str | None,
    on_evaluation: Callable[[Evaluation], None] | None,
    compare: bool,
) -> tuple[OptimizeRun, tuple[ComparisonRow, ...]]:
    context(problem)  # errors surface here, and forked workers inherit it
    cores = problem.search.reuse_cores and any(
        v.key not in ("mass", "centroid_radius") for v in problem.variables
    )
    done = len(store.finished())
    if cores:  # the designs still to evaluate share the cores (at most)
        keep_cores(_KEPT_HALVES, reduced=True, uses=budget(problem) - done,
                   varying=_varying_cores(problem))  # fmt: skip
    try:
        run = _search(problem, store, workers, scheduler, on_evaluation, done)
        return run, (comparison(problem, run) if compare else ())
    finally:
        if cores:
            keep_cores(0)


def _search(
    problem: OptimizeProblem,
    store: EvaluationStore,
    workers: int,
    scheduler: str | None,
    on_evaluation: Callable[[Evaluation], None] | None,
    done: int,
) -> OptimizeRun:
    """The three phases, then the optimum of every evaluation asked for."""
    base_x = tuple(v.base_value(problem.case.crankshaft) for v in problem.variables)
    with stage("evaluations", total=budget(problem), done=done) as s, \
            _Backend(problem, workers, scheduler) as backend:  # fmt: skip
        ev = _Evaluator(problem, store, backend, s, on_evaluation)
        ev.phase = "base"
        ev.base()
        backend.start()
        ev.phase = "global"
        if problem.search.generations >= 0:
            _global(ev, base_x)
        start = pick_optimum(list(ev.asked["global"].values()))
        ev.phase = "local"
        backend.stop_pool()
        if problem.search.local != "none" and start is not None:
            with one_process():  # halves in turn: a second process ~120 MB (the fan I4)
                _local(ev, start)
    asked = {k: e for d in ev.asked.values() for k, e in d.items()}
    evaluations = tuple(sorted(asked.values(), key=lambda e: e.index))
    optimum = pick_optimum(evaluations)
    if optimum is None:
        from crankfe.core.dynamics.errors import AnalysisError

        first = next((e.error for e in evaluations if e.error), "")
        raise AnalysisError(f"no design could be evaluated ({first})")
    return OptimizeRun(problem, evaluations, base_x, optimum)
