"""One design of an optimisation evaluated (issue 22): the base case with the variables'
changes, its unbalance and mass from the geometry, and, only when the objective or a
limit asks for them, its modes and journal responses, as a sweep's variant
(:func:`crankfe.studies.sweep.evaluate`: the same rebuild, modes up to twice the load
band, response), reusing the webs' kept cores; a run-up peak term or limit runs
``crankfe runup``'s study (:func:`crankfe.studies.runup.run_runup`, on its own modes,
:func:`~crankfe.studies.runup.runup_settings`) on the design's model over its speeds.

Unbalance (ISO 21940-2, :func:`crankfe.core.model.variants.unbalance`) and ``mass`` (the
shaft's exact mass with its rigid attachments, reciprocating masses apart,
:func:`crankfe.core.geometry.crankmass.geometry_mass_properties`) need no model: a
problem on them alone builds none.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from functools import cache, lru_cache

import numpy as np

from crankfe.core.dynamics.loads import ForceSpectrum, Runup, force_spectrum
from crankfe.core.dynamics.modal import ModalResult, ModalSettings, crank_modes, solve_modes
from crankfe.core.dynamics.quantities import UNITS
from crankfe.core.dynamics.records import JournalResponse, RunupStudy
from crankfe.core.geometry.crankmass import geometry_mass_properties, placed_web_mass_properties
from crankfe.core.geometry.geometry import (
    Crankshaft,
    GeometryError,
    WebPlacement,
    local_frame,
    web_placements,
)
from crankfe.core.geometry.massprops import MassProperties, combine
from crankfe.core.model.assembly import SystemMatrices, assemble
from crankfe.core.model.design import (
    ComparisonRow,
    Evaluation,
    OptimizeProblem,
    OptimizeRun,
    Term,
    changes_at,
)
from crankfe.core.model.model import FEModel
from crankfe.core.model.variants import Unbalance, apply_changes, unbalance_of
from crankfe.core.reduction.reuse import sharing_variant
from crankfe.core.requirements import Requirement, campbell_separation
from crankfe.studies.pipeline import band_limit, crank_info, firing_loads

from .response import journal_response
from .runup import run_runup, runup_settings
from .sweep import judge

__all__ = [
    "Detail", "Solved", "comparison", "context", "detail", "evaluate_point", "needs_model",
    "runup_peak", "runup_speeds",
]  # fmt: skip

#: what needs the design's modes (solved up to twice the load band)
MODE_QUANTITIES = ("rms", "first_mode", "bearing_force", "campbell_margin")
FE_QUANTITIES = (*MODE_QUANTITIES, "runup_peak")
#: a run-up's speeds (from, to, step) [rpm]
Speeds = tuple[float, float, float]
N_MODES_SHOWN = 6


@dataclass(frozen=True)
class _Context:
    forces: dict[str, ForceSpectrum]
    journals: tuple[str, ...]
    quantities: tuple[str, ...]


def needs_model(problem: OptimizeProblem) -> bool:
    """Whether an evaluation solves the model (an rms or first-mode term or limit)."""
    kinds = [t.quantity for t in problem.terms] + [lim.quantity for lim in problem.limits]
    return any(k in FE_QUANTITIES for k in kinds)


@cache
def context(problem: OptimizeProblem) -> _Context:
    """The load cases' forces, journals and quantities an evaluation needs (once per
    process)."""
    case = problem.case
    names: set[str] = set()
    quantities: list[str] = []
    journals: set[str] = set()
    all_j = tuple(f"J{k + 1}" for k in range(len(case.crankshaft.journals)))
    all_lc = tuple(lc.name for lc in case.load_cases.cases) if case.load_cases else ()
    asks: list[tuple[str | None, str | None, str | None]] = [
        (t.response, t.journal, t.load_case) for t in problem.terms if t.quantity == "rms"
    ]
    asks += [(r.response, r.journal, r.load_case) for r in _reqs(problem)
             if r.kind in ("rms", "bearing_force")]  # fmt: skip
    for q, j, lc in asks:
        names |= set(all_lc) if lc in ("max", None) else {lc}
        journals |= set(all_j) if j in ("max", None) else {j}
        quantities += [q] if q and q not in quantities else []
    forces = {}
    if names:
        loads = firing_loads(case)
        forces = {n: force_spectrum(loads.case(n), loads, crank_info(case))
                  for n in all_lc if n in names}  # fmt: skip
    return _Context(forces, tuple(j for j in all_j if j in journals), tuple(quantities))


def _reqs(problem: OptimizeProblem) -> list[Requirement]:
    return [lim.requirement for lim in problem.limits if lim.requirement is not None]


@dataclass(frozen=True)
class Solved:
    """A design's model results: frequencies [Hz] (every elastic mode), whether each is
    the crank's (``modal.crank_modes``: an installed case's block modes are not), the
    crank's first mode (``ModalResult.first_crank_mode``: index, Hz), model mass [kg],
    responses by load case, run-ups by their speeds."""

    frequencies: np.ndarray
    crank: np.ndarray
    first_mode: tuple[int, float] | None
    model_mass: float
    responses: dict[str, JournalResponse]
    runups: dict[Speeds, RunupStudy]


def _solve(problem: OptimizeProblem, crank: Crankshaft, journals: tuple[str, ...]) -> Solved:
    """Build, solve and respond: the sweep's variant evaluation for every load case, and
    each run-up a term or limit asks for (on the run-up's own modes)."""
    from crankfe.core.model.build import build_model

    case, ctx = problem.case, context(problem)
    model = build_model(crank, case.supports, case.mesh, case.points)
    mats = assemble(model)
    runups = {rpm: _runup(problem, crank, model, mats, rpm) for rpm in runup_speeds(problem)}
    kinds = [t.quantity for t in problem.terms] + [lim.quantity for lim in problem.limits]
    if runups and not any(k in MODE_QUANTITIES for k in kinds):
        modes = next(iter(runups.values()))[1]  # the model's mass: any solved set's
        return Solved(np.asarray(modes.frequencies), crank_modes(modes.energy_fractions),
                      modes.first_crank_mode(), float(modes.mass_properties.mass), {},
                      {k: v[0] for k, v in runups.items()})  # fmt: skip
    f_max = 2.0 * band_limit(firing_loads(case)) if case.load_cases is not None else None
    f_max = max(f_max or 0.0, _campbell_band(problem)) or None
    # no band: the table's crank modes, past an installed case's 6 block modes on mounts
    settings = ModalSettings(None if f_max else N_MODES_SHOWN + 6, f_max, case.modal.rigid_tol)
    modes = solve_modes(model, settings, case.free, mats)
    responses = {n: journal_response(model, mats, modes, f, case.damping, journals, ctx.quantities)
                 for n, f in ctx.forces.items()}  # fmt: skip
    return Solved(np.asarray(modes.frequencies), crank_modes(modes.energy_fractions),
                  modes.first_crank_mode(), float(modes.mass_properties.mass), responses,
                  {k: v[0] for k, v in runups.items()})  # fmt: skip


def runup_speeds(problem: OptimizeProblem) -> tuple[Speeds, ...]:
    """The distinct run-ups the problem asks for: each run-up term's speeds, and the base
    case's for a ``runup_peak`` requirement."""
    keys = [t.rpm for t in problem.terms if t.quantity == "runup_peak" and t.rpm is not None]
    base = problem.case.load_cases.runup if problem.case.load_cases is not None else None
    if base is not None and any(r.kind == "runup_peak" for r in _reqs(problem)):
        keys.append((base.start, base.stop, base.step))
    return tuple(dict.fromkeys(keys))


def _runup(
    problem: OptimizeProblem, crank: Crankshaft, model: FEModel, mats: SystemMatrices, rpm: Speeds
) -> tuple[RunupStudy, ModalResult]:
    """``crankfe runup`` on the design (its crankshaft, ``model``) over ``rpm``: the
    modes of :func:`runup_settings` for those speeds, then :func:`run_runup` — the
    study :meth:`crankfe.Study.runup` runs (the whirl left out: it moves no RMS)."""
    case = problem.case
    base = case.load_cases.runup
    runup = Runup(*rpm, load_case=base.load_case if base is not None else None)
    loads = replace(case.load_cases, runup=runup)
    design = replace(case, crankshaft=crank, load_cases=loads)
    modes = solve_modes(model, runup_settings(loads, case.modal.rigid_tol), case.free, mats)
    return run_runup(design, model, mats, modes), modes


def runup_peak(study: RunupStudy, response: str, journal: str, component: str) -> float:
    """The largest RMS of ``response`` in ``component`` over the run-up's speeds, at
    ``journal`` (max: every journal) — :meth:`RunupStudy.peak`'s number."""
    t = np.asarray(study.table(response, component))  # (speed, journal)
    cols = [k for k, j in enumerate(study.journals) if journal in ("max", j)]
    return float(t[:, cols].max())


def _campbell_band(problem: OptimizeProblem) -> float:
    """[Hz] the modes a Campbell margin needs: up to the highest order's band,
    k_max · rpm_max / 60, raised by the margin and 5 %; any mode above it is further
    from every band than the margin asks (0: no Campbell margin)."""
    margins = [r for r in _reqs(problem) if r.kind == "campbell_margin" and r.rpm and r.orders]
    needs = [max(r.orders) * r.rpm[1] / 60.0 * (1.0 + r.limit / 100.0) * 1.05
             for r in margins if r.rpm is not None]  # fmt: skip
    return max(needs, default=0.0)


def _rms(solved: Solved, response: str, journal: str, load_case: str, component: str) -> float:
    lcs = list(solved.responses) if load_case == "max" else [load_case]
    values = [
        solved.responses[lc].value(response, j, component)
        for lc in lcs
        for j in solved.responses[lc].journals
        if journal in ("max", j)
    ]
    return max(values)


def _quantity(kind: str, u: Unbalance, mass: float, solved: Solved | None) -> float:
    if kind == "static_unbalance":
        return u.static
    if kind == "couple_unbalance":
        return u.couple
    if kind == "mass":
        return mass
    assert solved is not None  # first_mode: the problem solves the model
    return solved.first_mode[1] if solved.first_mode is not None else math.nan


@lru_cache(maxsize=256)
def _placed(wp: WebPlacement, r: float, rho: float) -> MassProperties:
    return placed_web_mass_properties(wp, r, rho)


def _web_parts(crank: Crankshaft, wp: WebPlacement) -> list[MassProperties]:
    """The web at ``wp`` and its added piece, as
    :func:`~crankfe.core.geometry.crankmass.geometry_mass_properties` counts them."""
    parts = [_placed(wp, crank.crank_radius, crank.material.rho)]
    cw = getattr(crank.throws[wp.throw], f"{wp.side}_counterweight")
    if cw is not None:
        Q = local_frame(wp.angle, 1.0)
        c = np.array([0.5 * (wp.x0 + wp.x1), 0.0, 0.0]) - cw.centroid_radius * Q[:, 1]
        parts.append(MassProperties(cw.mass, c, Q @ np.asarray(cw.inertia) @ Q.T))
    return parts


@cache
def _base_mass(problem: OptimizeProblem) -> MassProperties:
    return geometry_mass_properties(problem.case.crankshaft)


def shaft_mass_properties(problem: OptimizeProblem, crank: Crankshaft) -> MassProperties:
    """The changed shaft's exact mass properties: the base shaft's, less each changed web
    (with its piece), plus the new one — exact, as mass, first and second moments are
    sums over the parts (:func:`~crankfe.core.geometry.massprops.combine` of negative
    masses removes a part); a change that moves the webs along the axis: computed whole."""
    base = problem.case.crankshaft
    old, new = web_placements(base), web_placements(crank)
    where = [(p.x0, p.x1, p.journal_face_x, p.pin_face_x) for p in old]
    if where != [(p.x0, p.x1, p.journal_face_x, p.pin_face_x) for p in new]:
        return geometry_mass_properties(crank)
    parts = [_base_mass(problem)]
    for a, b in zip(old, new, strict=True):
        pa, pb = _web_parts(base, a), _web_parts(crank, b)
        if (
            a.web == b.web
            and len(pa) == len(pb)
            and all(x.mass == y.mass and np.array_equal(x.cg, y.cg) for x, y in zip(pa, pb))
        ):
            continue
        parts += [MassProperties(-p.mass, p.cg, -p.inertia) for p in pa] + pb
    return combine(parts)


def _term(t: Term, u: Unbalance, mass: float, solved: Solved | None) -> float:
    """One objective term's value."""
    if t.quantity == "rms" and solved is not None:
        return _rms(solved, t.response or "", t.journal, t.load_case, t.component)
    if t.quantity == "runup_peak" and solved is not None and t.rpm is not None:
        return runup_peak(solved.runups[t.rpm], t.response or "", t.journal, t.component)
    return _quantity(t.quantity, u, mass, solved)


def _values(problem: OptimizeProblem, crank: Crankshaft) -> tuple[tuple[float, ...], ...]:
    """(terms' values, limits' values) of one design."""
    mp = shaft_mass_properties(problem, crank)
    u = unbalance_of(mp)
    solved = _solve(problem, crank, context(problem).journals) if needs_model(problem) else None
    terms = tuple(_term(t, u, mp.mass, solved) for t in problem.terms)
    limits = []
    for lim in problem.limits:
        r = lim.requirement
        if r is None:
            limits.append(_quantity(lim.quantity, u, mp.mass, solved))
            continue
        if r.kind in ("rms", "bearing_force"):
            assert solved is not None  # the problem solves the model
            (verdict,) = judge((r,), solved.responses[r.load_case or ""], u, mp.mass,
                               solved.first_mode)  # fmt: skip
            limits.append(verdict.value)
        elif r.kind == "campbell_margin" and r.rpm is not None:
            assert solved is not None  # the problem solves the model
            limits.append(campbell_separation(solved.frequencies, r.orders, r.rpm)[0])
        elif r.kind == "runup_peak" and solved is not None:
            base = problem.case.load_cases.runup
            study = solved.runups[base.start, base.stop, base.step]
            limits.append(runup_peak(study, r.response or "", r.journal or "max", r.component))
        elif r.kind == "mass" and solved is not None:
            limits.append(solved.model_mass)  # a requirement's mass: the model's, as a sweep's
        else:
            limits.append(_quantity(r.kind, u, mp.mass, solved))
    return terms, tuple(limits)


def evaluate_point(
    problem: OptimizeProblem, x: tuple[float, ...] | None, base: tuple[float, ...] = ()
) -> Evaluation:
    """The design at ``x`` (None: the base case itself); ``base``: the base design's term
    values (the scales of a weighted sum).  Failures are returned, not raised."""
    from crankfe.core.dynamics.errors import AnalysisError

    t0 = time.perf_counter()
    changes = changes_at(problem, x) if x is not None else ()
    sharing_variant(all(c.keeps_web_cores for c in changes))
    xs = tuple(float(v) for v in x) if x is not None else ()
    try:
        crank = apply_changes(problem.case.crankshaft, changes)
        terms, values = _values(problem, crank)
    except (GeometryError, AnalysisError, ArithmeticError, np.linalg.LinAlgError, KeyError) as exc:
        return Evaluation(xs, False, error=f"{type(exc).__name__}: {exc}",
                          seconds=time.perf_counter() - t0)  # fmt: skip
    objective = problem.objective(terms, base or terms)
    margins = tuple(lim.margin(v) for lim, v in zip(problem.limits, values, strict=True))
    ok = math.isfinite(objective)
    error = "" if ok else f"non-finite objective {objective}"
    seconds = time.perf_counter() - t0
    return Evaluation(xs, ok, objective, terms, values, margins, error=error, seconds=seconds)


@dataclass(frozen=True)
class Detail:
    """What the base-against-optimum table shows of one design: RMS of each response
    the objective names at every journal under each of its load cases, unbalance, mass,
    the crank's first modes."""

    rms: dict[tuple[str, str, str], float]  # (response, load case, journal) → RMS
    static_unbalance: float
    couple_unbalance: float
    mass: float
    frequencies: tuple[float, ...]
    runup: tuple[tuple[str, str, float], ...] = ()  # (label, unit, peak) of each run-up term


def detail(problem: OptimizeProblem, x: tuple[float, ...] | None) -> Detail:
    """The table's numbers of the design at ``x`` (None: the base case); a run-up
    term's peak among them."""
    changes = changes_at(problem, x) if x is not None else ()
    sharing_variant(all(c.keeps_web_cores for c in changes))  # as evaluate_point says
    crank = apply_changes(problem.case.crankshaft, changes)
    mp = geometry_mass_properties(crank)
    u = unbalance_of(mp)
    rms: dict[tuple[str, str, str], float] = {}
    freqs: tuple[float, ...] = ()
    runup: tuple[tuple[str, str, float], ...] = ()
    if needs_model(problem):
        all_j = tuple(f"J{k + 1}" for k in range(len(crank.journals)))
        solved = _solve(problem, crank, all_j)
        freqs = tuple(float(f) for f in solved.frequencies[solved.crank][:N_MODES_SHOWN])
        for lc, r in solved.responses.items():
            for q in r.quantities:
                rms.update({(q, lc, j): r.value(q, j, "radial") for j in r.journals})
        runup = tuple((t.label, UNITS[t.response or ""], _term(t, u, mp.mass, solved))
                      for t in problem.terms if t.quantity == "runup_peak")  # fmt: skip
    return Detail(rms, u.static, u.couple, mp.mass, freqs, runup)


def comparison(problem: OptimizeProblem, run: OptimizeRun) -> tuple[ComparisonRow, ...]:
    """The base-against-optimum table: each variable, the RMS of the objective's
    responses at every journal under its load cases, unbalance, mass, the crank's first
    modes (an installed case's block modes left out)."""
    a, b = detail(problem, None), detail(problem, run.optimum.x)
    rows = [ComparisonRow(f"{v.name} ({v.key})", v.unit, x0, x1)
            for v, x0, x1 in zip(problem.variables, run.base_x, run.optimum.x)]  # fmt: skip
    rows += [ComparisonRow(f"RMS {q} {lc} {j}", UNITS[q], a.rms[q, lc, j], b.rms[q, lc, j])
             for (q, lc, j) in a.rms if (q, lc, j) in b.rms]  # fmt: skip
    rows += [ComparisonRow(label, unit, va, vb)
             for (label, unit, va), (_, _, vb) in zip(a.runup, b.runup)]  # fmt: skip
    rows += [ComparisonRow("static unbalance", "kg m", a.static_unbalance, b.static_unbalance),
             ComparisonRow("couple unbalance", "kg m^2", a.couple_unbalance, b.couple_unbalance),
             ComparisonRow("mass", "kg", a.mass, b.mass)]  # fmt: skip
    n = max(len(a.frequencies), len(b.frequencies))  # one side's missing: NaN, not dropped
    fa, fb = (np.pad(np.asarray(d.frequencies, float), (0, n - len(d.frequencies)),
                     constant_values=np.nan) for d in (a, b))  # fmt: skip
    rows += [ComparisonRow(f"crank mode {k + 1}", "Hz", float(fa[k]), float(fb[k]))
             for k in range(n)]  # fmt: skip
    return tuple(rows)
