"""Counterweight sweep (paper §5.4, Figs. 9–10): variants of the base case ranked by the
RMS at a target journal under one load case, with their static and couple unbalance.

Variants are named lists of additive changes (a counterweight piece of mass m at centroid
radius ρ added to some webs; deltas of a web's counterweight extent, thickness or width);
``steps`` accumulate (step k = base + changes of steps 1…k, the paper's Fig. 9), ``variants``
stand alone, ``grid`` is the cartesian product of values.

Unbalance of the rigid shaft turning about x (ISO 21940-2 terms): static unbalance
U_s = m |r_cg,yz| [kg m]; couple unbalance U_c = sqrt(I_xy² + I_xz²) [kg m²] with I the
inertia tensor about the CG — spinning at ω the shaft needs the bearing moment ω² U_c
(dL/dt = ω × I ω for L = I ω e_x).  Reciprocating masses are not part of the shaft.

Only counterweight masses changing: the webs' condensed superelements are reused from the
per-process cache (crankfe.core.web), so a variant costs a rebuild (ms), an assembly, a
modal solve and the response.  Web dimensions changing: a few seconds per new web.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from crankfe.core.assembly import assemble
from crankfe.core.geometry import AddedCounterweight, Crankshaft, GeometryError
from crankfe.core.massprops import geometry_mass_properties
from crankfe.core.modal import ModalResult
from crankfe.core.progress import stage

from .loads import ForceSpectrum, force_spectrum
from .pipeline import band_limit, crank_info
from .response import UNITS, journal_response

__all__ = [
    "Change", "SweepPlan", "SweepResult", "Unbalance", "Variant", "VariantResult",
    "apply_changes", "context", "evaluate", "load_plan", "run_sweep", "unbalance",
]  # fmt: skip


@dataclass(frozen=True)
class Change:
    """Additive change on webs (1-based; empty = all): a counterweight piece and web deltas."""

    webs: tuple[int, ...] = ()
    mass: float = 0.0
    centroid_radius: float = 0.0
    counterweight_extent: float = 0.0
    thickness: float = 0.0
    width: float = 0.0

    @property
    def changes_webs(self) -> bool:
        return any((self.counterweight_extent, self.thickness, self.width))


@dataclass(frozen=True)
class Variant:
    """A named variant: the base case with ``changes`` applied in order."""

    name: str
    changes: tuple[Change, ...] = ()
    description: str = ""
    context: str = ""  # fingerprint of the base case and of what is ranked

    @property
    def key(self) -> str:
        """Fingerprint of the definition: the changes and the plan context (base case
        text, target, load case, quantity, component, limits).  A finished result is
        reused only if it matches, so editing any of these recomputes the variant."""
        import hashlib

        return hashlib.sha256(f"{self.context}|{self.changes!r}".encode()).hexdigest()[:24]


@dataclass(frozen=True)
class Unbalance:
    """static [kg m] and couple [kg m²] unbalance of the shaft about its axis."""

    static: float
    couple: float


def unbalance(crank: Crankshaft) -> Unbalance:
    """U_s = m |r_cg,yz|, U_c = sqrt(I_xy² + I_xz²) about the CG (see the module doc)."""
    mp = geometry_mass_properties(crank)
    return Unbalance(mp.mass * math.hypot(mp.cg[1], mp.cg[2]),
                     math.hypot(mp.inertia[0, 1], mp.inertia[0, 2]))  # fmt: skip


def _add_piece(cw: AddedCounterweight | None, m: float, rho: float) -> AddedCounterweight | None:
    """Combine a point piece (m at radius ρ) with a counterweight: total mass, mass-weighted
    centroid radius, inertia by the parallel-axis rule along the radial axis."""
    m1, r1 = (cw.mass, cw.centroid_radius) if cw else (0.0, 0.0)
    total = m1 + m
    if abs(total) < 1e-12:
        return None
    r = (m1 * r1 + m * rho) / total
    inertia = np.array(cw.inertia if cw else np.zeros((3, 3)), dtype=float)
    shift = m1 * (r1 - r) ** 2 + m * (rho - r) ** 2
    inertia[0, 0] += shift  # axial and tangential axes are perpendicular to the radial offset
    inertia[2, 2] += shift
    return AddedCounterweight(total, r, tuple(tuple(row) for row in inertia.tolist()))


def apply_changes(crank: Crankshaft, changes: tuple[Change, ...]) -> Crankshaft:
    """The crankshaft with ``changes`` applied (web numbering 1…2n front to rear)."""
    throws = list(crank.throws)
    n_webs = 2 * len(throws)
    for ch in changes:
        for w in ch.webs or range(1, n_webs + 1):
            if not 1 <= w <= n_webs:
                raise GeometryError(f"webs[{w}]", f"there is no web {w}: the crank has {n_webs}")
            i, side = (w - 1) // 2, "front" if w % 2 else "rear"
            t = throws[i]
            web = getattr(t, f"{side}_web")
            web = dataclasses.replace(web, thickness=web.thickness + ch.thickness,
                                      width=web.width + ch.width,
                                      counterweight_extent=web.counterweight_extent
                                      + ch.counterweight_extent)  # fmt: skip
            cw = getattr(t, f"{side}_counterweight")
            if ch.mass:
                cw = _add_piece(cw, ch.mass, ch.centroid_radius)
            throws[i] = dataclasses.replace(t, **{f"{side}_web": web, f"{side}_counterweight": cw})
    return dataclasses.replace(crank, throws=tuple(throws))


@dataclass(frozen=True)
class SweepPlan:
    """What to sweep: the base case file, where and what to rank, the variants."""

    name: str
    path: Path
    base_case: Path
    target: str
    load_case: str
    quantity: str | None
    component: str
    max_static: float | None
    max_couple: float | None
    variants: tuple[Variant, ...]


def _change(c) -> Change:  # type: ignore[no-untyped-def]
    webs = () if c.webs == "all" else tuple(c.webs)
    return Change(webs, c.mass, c.centroid_radius or 0.0, c.counterweight_extent, c.thickness,
                  c.width)  # fmt: skip


def _variants(spec) -> tuple[Variant, ...]:  # type: ignore[no-untyped-def]
    out = [Variant("original", (), "the base case")]
    acc: tuple[Change, ...] = ()
    for s in spec.steps:
        acc = acc + tuple(_change(c) for c in s.change)
        out.append(Variant(s.name, acc, s.description or ""))
    out += [Variant(v.name, tuple(_change(c) for c in v.change), v.description or "")
            for v in spec.variants]  # fmt: skip
    if spec.grid is not None:
        g = spec.grid
        webs = () if g.webs == "all" else tuple(g.webs)
        for m, r, e in itertools.product(g.mass, g.centroid_radius or [0.0],
                                         g.counterweight_extent):  # fmt: skip
            name = f"m{m:g}_r{r * 1e3:g}mm_e{e * 1e3:+g}mm"
            out.append(Variant(name, (Change(webs, m, r, e),), "grid point"))
    return tuple(out)


def load_plan(path: str | Path) -> SweepPlan:
    """Read and validate a sweep file (raises CaseError, one line)."""
    from pydantic import ValidationError

    from crankfe.io.schema_base import check_booleans
    from crankfe.io.schema_loads import SweepSpec
    from crankfe.io.yamlsrc import load_source

    src = load_source(path)
    check_booleans(src)
    try:
        spec = SweepSpec.model_validate(src.data)
    except ValidationError as exc:
        from crankfe.io.case import _schema_error

        raise _schema_error(src, exc.errors()[0], SweepSpec) from None
    base = (Path(path).parent / spec.base_case).resolve()
    _check_against_base(src, spec, base)
    variants = _variants(spec)
    names = [v.name for v in variants]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup is not None:
        raise src.error(("variants",), f"duplicate variant name {dup!r}")
    p = Path(path)
    lim = spec.limits
    context = _context_fingerprint(base, spec)
    variants = tuple(dataclasses.replace(v, context=context) for v in variants)
    return SweepPlan(spec.name or p.stem, p, base, spec.target,
                     spec.load_case, spec.quantity, spec.component, lim.static_unbalance,
                     lim.couple_unbalance, variants)  # fmt: skip


def _check_against_base(src, spec, base: Path) -> None:  # type: ignore[no-untyped-def]
    """The sweep's target, load case and web numbers must exist in its base case."""
    from crankfe.io.case import load_case

    if not base.exists():
        raise src.error(("base_case",), f"no such file: {base}")
    case = load_case(base)  # its own errors name the base case file and line
    if case.load_cases is None:
        raise src.error(("base_case",), f"{base.name} has no load_cases section")
    journals = [f"J{k + 1}" for k in range(len(case.crankshaft.journals))]
    if spec.target not in journals:
        raise src.error(("target",), f"{spec.target!r} is not a main journal "
                        f"({journals[0]} … {journals[-1]})")  # fmt: skip
    names = [lc.name for lc in case.load_cases.cases]
    if spec.load_case not in names:
        raise src.error(("load_case",), f"{spec.load_case!r} is not a load case of "
                        f"{base.name} ({', '.join(names)})")  # fmt: skip
    n_webs = 2 * case.crankshaft.n_throws
    for group in ("steps", "variants"):
        for i, v in enumerate(getattr(spec, group)):
            for j, c in enumerate(v.change):
                bad = [w for w in ([] if c.webs == "all" else c.webs) if w > n_webs]
                if bad:
                    raise src.error(
                        (group, i, "change", j, "webs"),
                        f"web {bad[0]} does not exist (webs 1 … {n_webs})",
                    )
    if spec.grid is not None and spec.grid.webs != "all" and max(spec.grid.webs) > n_webs:
        raise src.error(("grid", "webs"), f"webs are numbered 1 … {n_webs}")


def _context_fingerprint(base: Path, spec) -> str:  # type: ignore[no-untyped-def]
    """Hash of everything besides a variant's own changes that its result depends on."""
    import hashlib

    text = base.read_bytes() if base.exists() else b""
    lim = spec.limits
    what = (spec.target, spec.load_case, spec.quantity, spec.component,
            lim.static_unbalance, lim.couple_unbalance)  # fmt: skip
    return hashlib.sha256(text + repr(what).encode()).hexdigest()[:24]


@dataclass(frozen=True)
class VariantResult:
    """One variant's outcome; ``ok`` False with ``error`` when it failed."""

    name: str
    key: str
    ok: bool
    rms: float = math.nan
    static_unbalance: float = math.nan
    couple_unbalance: float = math.nan
    rejected: bool = False
    error: str = ""
    t_build: float = 0.0
    t_solve: float = 0.0
    t_response: float = 0.0
    description: str = ""


@dataclass(frozen=True)
class SweepResult:
    """All variants (sweep order), what was ranked, and the best acceptable variant."""

    plan_name: str
    target: str
    load_case: str
    quantity: str
    unit: str
    rows: tuple[VariantResult, ...]

    @property
    def ranked(self) -> tuple[VariantResult, ...]:
        """Finished, not rejected variants, lowest RMS first."""
        return tuple(sorted((r for r in self.rows if r.ok and not r.rejected), key=lambda r: r.rms))

    @property
    def best(self) -> VariantResult | None:
        return self.ranked[0] if self.ranked else None


def dense_modes(model, mats, f_cut: float) -> ModalResult:  # type: ignore[no-untyped-def]
    """All modes below ``f_cut`` by a dense generalised eigensolver (LAPACK ?sygvx): for the
    few hundred DOF of a beam model faster than shift-invert Lanczos, same eigenpairs.

    Only what :func:`crankfe.core.frf.frf_modal` uses is filled (frequencies, mass-
    normalised shapes, rigid-body shapes); rigid modes are the model's expected number.
    """
    import scipy.linalg as sla

    from crankfe.core.massprops import MassProperties
    from crankfe.core.modal import AnalysisError

    lam, vec = sla.eigh(mats.K.toarray(), mats.M.toarray(), driver="gvx",
                        subset_by_value=(-np.inf, (2 * np.pi * f_cut) ** 2))  # fmt: skip
    f = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    n_rigid = model.expected_rigid_modes
    if np.sum(np.abs(f) < 1.0) != n_rigid:
        raise AnalysisError(f"{int(np.sum(np.abs(f) < 1.0))} rigid-body modes, expected {n_rigid}")
    el = slice(n_rigid, None)
    n = f[el].size
    none = MassProperties(0.0, np.zeros(3), np.zeros((3, 3)))
    free = model.expected_rigid_modes == 6
    return ModalResult(f[el], vec[:, el], ("",) * n, np.zeros((n, 4)), np.zeros((n, 6)),
                       f[:n_rigid], vec[:, :n_rigid], 0.0, none, free)  # fmt: skip


@dataclass(frozen=True)
class _Context:
    case: object
    force: ForceSpectrum
    quantity: str
    plan: SweepPlan


@cache
def context(plan: SweepPlan) -> _Context:
    """Base case and load-case force, loaded once per process (CaseError if bad)."""
    from crankfe.io.case import load_case

    case = load_case(plan.base_case)
    if case.load_cases is None:
        raise ValueError(f"{plan.base_case}: the base case has no load_cases section")
    lc = case.load_cases.case(plan.load_case)
    force = force_spectrum(lc, case.load_cases, crank_info(case))
    return _Context(case, force, plan.quantity or case.load_cases.quantity, plan)


def evaluate(plan: SweepPlan, variant: Variant) -> VariantResult:
    """Rebuild, solve and respond one variant; failures are returned, not raised."""
    from crankfe.core.build import build_model
    from crankfe.core.modal import AnalysisError

    ctx = context(plan)
    case = ctx.case
    t0 = time.perf_counter()
    try:
        crank = apply_changes(case.crankshaft, variant.changes)  # type: ignore[attr-defined]
        model = build_model(crank, case.supports, case.mesh, case.points)  # type: ignore[attr-defined]
        t1 = time.perf_counter()
        mats = assemble(model)
        modes = dense_modes(model, mats, 2.0 * band_limit(case.load_cases))  # type: ignore[attr-defined]
        t2 = time.perf_counter()
        r = journal_response(model, mats, modes, ctx.force, case.damping, (plan.target,),  # type: ignore[attr-defined]
                             (ctx.quantity,))  # fmt: skip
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
    return VariantResult(variant.name, variant.key, True, rms, u.static, u.couple,
                         bool(rejected), "", t1 - t0, t2 - t1, t3 - t2,
                         variant.description)  # fmt: skip


def result_of(plan: SweepPlan, rows: tuple[VariantResult, ...]) -> SweepResult:
    q = context(plan).quantity
    return SweepResult(plan.name, plan.target, plan.load_case, q, UNITS[q], rows)


def _local(plan: SweepPlan, todo: list[Variant], workers: int) -> Iterator[VariantResult]:
    """Results as they finish: in this process, or on ``workers`` forked processes (they
    inherit the warm caches of the parent)."""
    if workers <= 1:
        yield from (evaluate(plan, v) for v in todo)
        return
    from concurrent.futures import as_completed

    from crankfe.core.orphan import worker_pool

    with worker_pool(workers) as pool:  # workers die with this process (kill -9, Ctrl-C)
        futures = [pool.submit(evaluate, plan, v) for v in todo]
        for fut in as_completed(futures):
            yield fut.result()


def _dask(plan: SweepPlan, todo: list[Variant], scheduler: str) -> Iterator[VariantResult]:
    """Results from a dask.distributed cluster (``pip install "crankfe[cluster]"``)."""
    from distributed import Client, as_completed

    with Client(scheduler) as client:
        futures = [client.submit(evaluate, plan, v, pure=False) for v in todo]
        for fut in as_completed(futures):
            yield fut.result()


def run_sweep(
    plan: SweepPlan,
    store,  # type: ignore[no-untyped-def]
    workers: int = 1,
    scheduler: str | None = None,
    on_result: Callable[[VariantResult], None] | None = None,
) -> SweepResult:
    """Evaluate the variants the store does not hold yet (same definition, finished ok),
    writing each result to the store as it arrives; returns all rows in plan order.

    Progress: the stage "variants", done of all in the plan (those finished before
    count as done), advanced here as each result arrives, from whichever process."""
    done = store.finished()
    todo = [v for v in plan.variants
            if not (v.name in done and done[v.name].key == v.key and done[v.name].ok)]  # fmt: skip
    context(plan)  # the base case: errors surface here, and forked workers inherit it
    stream = _dask(plan, todo, scheduler) if scheduler else _local(plan, todo, workers)
    n = len(plan.variants)
    with stage("variants", total=n, done=n - len(todo)) as s:
        for r in stream:
            store.write(r)
            s.advance(detail=f"(last: {r.name}{'' if r.ok else ', failed'})")
            if on_result is not None:
                on_result(r)
    final = store.finished()
    return result_of(plan, tuple(final[v.name] for v in plan.variants if v.name in final))
