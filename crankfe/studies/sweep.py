"""Counterweight sweep (paper §5.4, Figs. 9–10): variants of the base case ranked by the
RMS at a target journal under one load case, with their static and couple unbalance.

Variants are named lists of changes (a counterweight piece of mass m at centroid radius ρ
added to some webs; deltas of a web's counterweight extent, thickness or width; a fan web's
sector counterweight set, changed, added or removed,
:class:`crankfe.core.model.variants.SectorChange`);
``steps`` accumulate (step k = base + changes of steps 1…k, the paper's Fig. 9), ``variants``
stand alone, ``grid`` is the cartesian product of values.

Unbalance of the rigid shaft turning about x (ISO 21940-2 terms): static unbalance
U_s = m |r_cg,yz| [kg m]; couple unbalance U_c = sqrt(I_xy² + I_xz²) [kg m²] with I the
inertia tensor about the CG — spinning at ω the shaft needs the bearing moment ω² U_c
(dL/dt = ω × I ω for L = I ω e_x).  Reciprocating masses are not part of the shaft.

Only counterweight masses changing: the webs' condensed superelements are reused from the
per-process cache (crankfe.core.reduction.web), so a variant costs a rebuild (ms), an assembly, a
modal solve and the response.  A web's counterweight extent changing: each web's
unchanged core is kept and refactorised only where it changed (crankfe.core.reduction.reuse), about
half the cost of a new web; other web dimensions: a new condensation (seconds).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from functools import cache
from typing import Any, Protocol

import numpy as np

from crankfe.core.dynamics.loads import ForceSpectrum, force_spectrum
from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.dynamics.records import (
    JournalResponse,
    SweepResult,
    VariantResult,
    describe_excitation,
)
from crankfe.core.geometry.geometry import GeometryError
from crankfe.core.model.assembly import assemble
from crankfe.core.model.variants import (
    Change,
    SweepPlan,
    Unbalance,
    Variant,
    apply_changes,
    unbalance,
)
from crankfe.core.reduction.reuse import keep_cores, sharing_variant
from crankfe.core.requirements import UNITS as KIND_UNITS
from crankfe.core.requirements import Requirement, Verdict
from crankfe.core.runtime.heap import trim_heap
from crankfe.core.runtime.progress import stage
from crankfe.studies.pipeline import band_limit, crank_info, firing_loads

from .inputs import CaseInputs
from .response import UNITS, journal_response

__all__ = [
    "Change", "SweepPlan", "SweepResult", "Unbalance", "Variant", "VariantResult",
    "VariantStore", "apply_changes", "context", "evaluate", "evaluate_trimmed", "judge",
    "run_sweep", "unbalance",
]  # fmt: skip


@dataclass(frozen=True)
class _Context:
    case: CaseInputs
    force: ForceSpectrum
    quantity: str
    plan: SweepPlan
    excitation: str = ""


@cache
def context(plan: SweepPlan) -> _Context:
    """Base case and load-case force, computed once per process."""
    case = plan.case
    if case.load_cases is None:
        raise ValueError(f"{plan.base_case}: the base case has no load_cases section")
    lc = case.load_cases.case(plan.load_case)
    force = force_spectrum(lc, case.load_cases, crank_info(case))
    return _Context(case, force, plan.quantity or case.load_cases.quantity, plan,
                    describe_excitation(case.load_cases.excitation))  # fmt: skip


def evaluate(plan: SweepPlan, variant: Variant) -> VariantResult:
    """Rebuild, solve and respond one variant; failures are returned, not raised."""
    from crankfe.core.dynamics.modal import AnalysisError
    from crankfe.core.model.build import build_model

    ctx = context(plan)
    case = ctx.case
    t0 = time.perf_counter()
    sharing_variant(all(c.keeps_web_cores for c in variant.changes))
    try:
        crank = apply_changes(case.crankshaft, variant.changes)
        model = build_model(crank, case.supports, case.mesh, case.points)
        t1 = time.perf_counter()
        mats = assemble(model)
        modes = solve_modes(model, ModalSettings(None, 2.0 * band_limit(firing_loads(case)),
                            case.modal.rigid_tol), case.free, mats)  # fmt: skip
        t2 = time.perf_counter()
        journals, quantities = _responses(plan, ctx.quantity, len(crank.journals))
        r = journal_response(model, mats, modes, ctx.force, case.damping, journals, quantities)
        u = unbalance(crank)
    except (GeometryError, AnalysisError, ArithmeticError, np.linalg.LinAlgError, KeyError) as exc:
        return VariantResult(variant.name, variant.key, False, error=f"{type(exc).__name__}: {exc}",
                             description=variant.description)  # fmt: skip
    t3 = time.perf_counter()
    rms = r.value(ctx.quantity, plan.target, plan.component)
    if not math.isfinite(rms):  # a non-finite result is a failure, never ranked
        return VariantResult(variant.name, variant.key, False, error=f"non-finite RMS {rms}",
                             description=variant.description)  # fmt: skip
    rejected = (plan.max_static is not None and u.static > plan.max_static) or (
        plan.max_couple is not None and u.couple > plan.max_couple)  # fmt: skip
    verdicts = judge(plan.requirements, r, u, modes.mass_properties.mass, modes.first_crank_mode())
    return VariantResult(variant.name, variant.key, True, rms, u.static, u.couple,
                         bool(rejected), "", t1 - t0, t2 - t1, t3 - t2,
                         variant.description, verdicts)  # fmt: skip


def evaluate_trimmed(plan: SweepPlan, variant: Variant) -> VariantResult:
    """:func:`evaluate`, then the freed heap given back (a worker's resident memory)."""
    r = evaluate(plan, variant)
    trim_heap()
    return r


def _responses(
    plan: SweepPlan, quantity: str, n_journals: int
) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The journals and quantities a variant's response needs: the target's ranking
    quantity, and what the requirements ask (a requirement without ``journal``: every
    main journal)."""
    rms = [q for q in plan.requirements if q.kind in ("rms", "bearing_force")]
    journals = [plan.target]
    if any(q.journal is None for q in rms):
        journals = [f"J{k + 1}" for k in range(n_journals)]
    journals += [q.journal for q in rms if q.journal is not None and q.journal not in journals]
    quantities = [quantity]
    quantities += [q.response for q in rms if q.response and q.response not in quantities]
    return tuple(journals), tuple(quantities)


def judge(
    requirements: tuple[Requirement, ...], response: JournalResponse, u: Unbalance, mass: float,
    first_mode: tuple[int, float] | None,
) -> tuple[Verdict, ...]:  # fmt: skip
    """The verdicts of a sweep's requirements (:data:`crankfe.io.schema_sweep.JUDGED`) on
    one variant: its response to the sweep's load case, unbalance, mass and the (index,
    frequency) of its crank's first elastic mode (``ModalResult.first_crank_mode``)."""
    from crankfe.core.dynamics.quantities import UNITS as RESPONSE_UNITS

    out = []
    for q in requirements:
        unit, where = KIND_UNITS.get(q.kind, ""), ""
        if q.kind in ("rms", "bearing_force") and q.response is not None:
            js = [j for j in response.journals if q.journal in (None, j)]
            values = [response.value(q.response, j, q.component) for j in js]
            k = int(np.argmax(values))
            value, unit = values[k], RESPONSE_UNITS[q.response]
            where = f"{response.load_case} {js[k]} ({q.component})"
        elif q.kind == "first_mode":
            value = first_mode[1] if first_mode is not None else math.nan
            where = f"mode {first_mode[0] + 1}" if first_mode is not None else "no crank mode"
        elif q.kind in ("static_unbalance", "couple_unbalance"):
            value = u.static if q.kind == "static_unbalance" else u.couple
        else:  # mass (the sweep file admits no other kind)
            value = mass
        out.append(Verdict(q.name, q.kind, float(value), q.limit, q.sense, unit, where))
    return tuple(out)


def result_of(plan: SweepPlan, rows: tuple[VariantResult, ...]) -> SweepResult:
    ctx = context(plan)
    q = ctx.quantity
    return SweepResult(plan.name, plan.target, plan.load_case, q, UNITS[q], rows, ctx.excitation,
                       tuple(r.name for r in plan.requirements))  # fmt: skip


def _local(plan: SweepPlan, todo: list[Variant], workers: int) -> Iterator[VariantResult]:
    """Results as they finish: in this process, or on ``workers`` forked processes (they
    inherit the warm caches of the parent)."""
    if workers <= 1 or len(todo) <= 1:
        yield from (evaluate(plan, v) for v in todo)
        return
    from crankfe.core.runtime.orphan import worker_pool
    from crankfe.core.runtime.parallel import shared_map

    yield evaluate_trimmed(plan, todo[0])  # here, on all cores: the workers inherit its
    with worker_pool(workers - 1) as pool:  # kept cores; they die with it (kill -9, Ctrl-C)
        calls = [(plan, v) for v in todo[1:]]  # here too (shared_map: a worker's memory less)
        yield from (r for _, r in shared_map(pool, workers - 1, evaluate_trimmed, calls))


def _dask(plan: SweepPlan, todo: list[Variant], scheduler: str) -> Iterator[VariantResult]:
    """Results from a dask.distributed cluster (``pip install "crankfe[cluster]"``)."""
    from distributed import Client, as_completed

    with Client(scheduler) as client:
        futures = [client.submit(evaluate, plan, v, pure=False) for v in todo]
        for fut in as_completed(futures):
            yield fut.result()


_KEPT_HALVES = 8
_SHARED_USES = 3  # a reduced core pays off from its third use (docs/web-model.md)


def _sharing(todo: list[Variant]) -> int:
    """How many web geometries to evaluate share the base webs' cores: each variant that
    changes webs only on their counterweight side (extent, a fan's sector) is one, the
    base geometry (every variant that changes no web, e.g. added masses, uses it) one
    more.  From ``_SHARED_USES`` on the cores are kept reduced rather than factored
    (those with a large boundary from :data:`~crankfe.core.reduction.reuse.MANY_USES`)."""
    sharing = sum(any(c.changes_webs for c in v.changes)
                  and all(c.keeps_web_cores for c in v.changes) for v in todo)  # fmt: skip
    return sharing + any(not any(c.changes_webs for c in v.changes) for v in todo)


def _varying_cores(plan: SweepPlan, todo: list[Variant]) -> frozenset[object] | None:
    """The cut keys of the webs the variants to evaluate change, the base among them
    (:func:`crankfe.core.model.placement.varying_cut_keys`); None (every cut part) if a
    variant's geometry is invalid (its evaluation reports it)."""
    from crankfe.core.model.placement import varying_cut_keys

    base = plan.case.crankshaft
    try:
        return varying_cut_keys([base, *(apply_changes(base, v.changes) for v in todo)],
                                plan.case.mesh)  # fmt: skip
    except GeometryError:
        return None


def _share_cores(todo: list[Variant]) -> bool:
    """Whether enough geometries share the cores for them to be kept reduced."""
    return _sharing(todo) >= _SHARED_USES


class VariantStore(Protocol):
    """Where a sweep keeps its results (:class:`crankfe.io.results_firing.SweepStore`):
    the finished rows by variant name (as :class:`VariantResult` fields), and a new row."""

    def finished(self) -> Mapping[str, Mapping[str, Any]]: ...
    def write(self, r: VariantResult) -> None: ...


def run_sweep(
    plan: SweepPlan,
    store: VariantStore,
    workers: int = 1,
    scheduler: str | None = None,
    on_result: Callable[[VariantResult], None] | None = None,
) -> SweepResult:
    """Evaluate the variants the store does not hold yet (same definition, finished ok),
    writing each result to the store as it arrives; returns all rows in plan order.

    Progress: the stage "variants", done of all in the plan (those finished before
    count as done), advanced here as each result arrives, from whichever process."""
    done = {n: VariantResult(**d) for n, d in store.finished().items()}
    todo = [v for v in plan.variants
            if not (v.name in done and done[v.name].key == v.key and done[v.name].ok)]  # fmt: skip
    context(plan)  # the base case: errors surface here, and forked workers inherit it
    if any(c.changes_webs for v in todo for c in v.changes):
        # the two halves of up to 4 distinct webs: variants redo only what changed
        uses = _sharing(todo)
        keep_cores(_KEPT_HALVES, reduced=_share_cores(todo), uses=uses,
                   varying=_varying_cores(plan, todo))  # fmt: skip
    stream = _dask(plan, todo, scheduler) if scheduler else _local(plan, todo, workers)
    n = len(plan.variants)
    try:
        with stage("variants", total=n, done=n - len(todo)) as s:
            for r in stream:
                store.write(r)
                s.advance(detail=f"(last: {r.name}{'' if r.ok else ', failed'})")
                if on_result is not None:
                    on_result(r)
    finally:
        keep_cores(0)  # up to 60 MB a half: not beyond the sweep
    final = {n: VariantResult(**d) for n, d in store.finished().items()}
    return result_of(plan, tuple(final[v.name] for v in plan.variants if v.name in final))
