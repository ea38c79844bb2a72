"""Reading an optimisation file (``crankfe optimize``, issue 22) into an
:class:`~crankfe.core.model.design.OptimizeProblem`, every key checked against the base
case before anything is computed.  Errors are one line, ``file:line: key: what``.

Keys (docs/optimize.md): ``name``, ``base_case``, ``variables`` (``name``, ``webs``,
``key``, ``min``, ``max``; an added piece's fixed ``centroid_radius`` or ``mass``),
``objective`` (``minimize:`` or ``maximize:`` one quantity — an RMS, the run-up peak
over a speed range, mass, unbalance, first mode — or ``sum:`` of weighted terms),
``constraints`` (``static_unbalance``, ``couple_unbalance``, ``mass``, ``first_mode``:
``{max: …}`` and/or ``{min: …}``), ``requirements`` (the case's items a variant
computes, as a sweep's, and ``runup_peak``) and ``search``.
"""

from __future__ import annotations

import hashlib
import itertools
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, ValidationError, model_validator

from crankfe.core.geometry.geometry import Crankshaft, GeometryError, validate
from crankfe.core.geometry.webshape import FanWeb
from crankfe.core.model.design import (
    FAN_KEYS,
    DesignVariable,
    Limit,
    OptimizeProblem,
    SearchSettings,
    Term,
    web_of,
)
from crankfe.core.requirements import Requirement

from . import units as u
from .bounds import check_web_scale, mesh_problem
from .case import Case, load_case, schema_error
from .schema_base import StrictModel, check_booleans, core_default
from .schema_loads import Quantity, SpeedRangeSpec
from .schema_requirements import RequirementSpec, requirements_from_spec
from .schema_sweep import JUDGED
from .yamlsrc import KeyPath, Source, load_source

__all__ = ["OptimizeFileSpec", "load_problem"]

Value = float | str
Key = Literal[
    "counterweight.radius", "counterweight.half_angle", "counterweight.thickness",
    "counterweight_extent", "thickness", "width", "mass", "centroid_radius",
]  # fmt: skip
STATIC = u.Dimension("static unbalance", (1, 1, 0, 0), "kg m")
#: the dimension of each variable key's values, and its SI unit
DIMENSION = {"counterweight.half_angle": u.ANGLE, "mass": u.MASS}
UNIT = {"counterweight.half_angle": "rad", "mass": "kg"}
#: what the objective and the constraints may name, their dimension and SI unit
QUANTITY_DIM = {"static_unbalance": STATIC, "couple_unbalance": u.INERTIA, "mass": u.MASS,
                "first_mode": u.FREQUENCY}  # fmt: skip
QUANTITY_UNIT = {"static_unbalance": "kg m", "couple_unbalance": "kg m^2", "mass": "kg",
                 "first_mode": "Hz"}  # fmt: skip
Measure = Literal["rms", "runup_peak", "mass", "static_unbalance", "couple_unbalance",
                  "first_mode"]  # fmt: skip


class VariableSpec(StrictModel):
    name: str
    webs: Literal["all"] | list[Annotated[int, Field(ge=1)]]
    key: Key
    min: Value
    max: Value
    centroid_radius: Value | None = None
    mass: Value | None = None


class TermSpec(StrictModel):
    """The objective, or one term of its weighted sum (``minimize: sum``, terms under ``sum``)."""

    minimize: Measure | Literal["sum"] | None = None
    maximize: Measure | None = None
    quantity: Quantity | None = None
    response: Quantity | None = None
    rpm: SpeedRangeSpec | None = None
    journal: str = core_default(Term, "journal")
    load_case: str = core_default(Term, "load_case")
    component: Literal["y", "z", "radial"] = core_default(Term, "component")
    weight: float = core_default(Term, "weight")
    scale: float | None = Field(None, gt=0)
    sum: list[TermSpec] = Field(default_factory=list)

    @model_validator(mode="after")
    def _one(self) -> TermSpec:
        if (self.minimize is None) == (self.maximize is None):
            raise ValueError("give minimize or maximize (one quantity), not both or neither")
        if (self.minimize == "sum") != bool(self.sum):
            raise ValueError("a weighted sum is minimize: sum with its terms under sum:")
        if any(t.sum for t in self.sum):
            raise ValueError("a term of a weighted sum is one quantity, not another sum")
        return self


class BoundSpec(StrictModel):
    max: Value | None = None
    min: Value | None = None


class ConstraintsSpec(StrictModel):
    static_unbalance: BoundSpec | None = None
    couple_unbalance: BoundSpec | None = None
    mass: BoundSpec | None = None
    first_mode: BoundSpec | None = None


class SearchSpec(StrictModel):
    seed: Annotated[int, Field(ge=0)] = SearchSettings.seed
    population: Annotated[int, Field(ge=5, le=1000)] = SearchSettings.population
    generations: Annotated[int, Field(ge=0, le=1000)] = SearchSettings.generations
    local: Literal["cobyla", "none"] = core_default(SearchSettings, "local")
    local_evaluations: Annotated[int, Field(ge=0, le=100_000)] = SearchSettings.local_evaluations
    tolerance: Annotated[float, Field(gt=0, lt=1)] = SearchSettings.tolerance
    initial_step: Annotated[float, Field(gt=0, le=1)] = SearchSettings.initial_step
    reuse_cores: bool = SearchSettings.reuse_cores


class OptimizeFileSpec(StrictModel):
    """An optimisation file (docs/optimize.md)."""

    name: str | None = None
    base_case: str
    variables: list[VariableSpec] = Field(min_length=1, max_length=12)
    objective: TermSpec
    constraints: ConstraintsSpec = ConstraintsSpec()
    requirements: list[RequirementSpec] = Field(default_factory=list)
    search: SearchSpec = SearchSpec()


def load_problem(path: str | Path) -> OptimizeProblem:
    """Read and check the optimisation file ``path`` (CaseError, one line)."""
    src = load_source(path)
    check_booleans(src)
    try:
        spec = OptimizeFileSpec.model_validate(src.data)
    except ValidationError as exc:
        raise schema_error(src, exc.errors()[0], OptimizeFileSpec) from None
    base = (Path(path).parent / spec.base_case).resolve()
    if not base.is_file():
        what = "a folder, not a case file" if base.is_dir() else "no such file"
        raise src.error(("base_case",), f"{what}: {base}")
    case = load_case(base)  # its own errors name the base case file and line
    variables = tuple(_variable(src, case, i, v) for i, v in enumerate(spec.variables))
    _check_names(src, variables)
    _check_corners(src, case, variables)
    terms = _terms(src, case, spec.objective)
    limits = _limits(src, spec.constraints) + _requirements(src, case, spec, terms)
    s = spec.search
    search = SearchSettings(s.seed, s.population, s.generations, s.local, s.local_evaluations,
                            s.tolerance, s.initial_step, s.reuse_cores)  # fmt: skip
    what = repr(([(v.key, v.webs, v.fixed) for v in variables], terms, limits))
    fingerprint = hashlib.sha256(base.read_bytes() + what.encode()).hexdigest()[:24]
    unit = "" if len(terms) > 1 else _term_unit(case, terms[0])
    where = Path(path).resolve()  # a reopened result finds its file from anywhere
    return OptimizeProblem(spec.name or where.stem, where, base, variables, terms, limits,
                           search, fingerprint, unit, case)  # fmt: skip


def _si(src: Source, key: KeyPath, value: Value, dim: u.Dimension) -> float:
    try:
        return u.to_si(value, dim)
    except (u.UnitError, ValueError) as exc:
        raise src.error(key, str(exc)) from None


def _variable(src: Source, case: Case, i: int, v: VariableSpec) -> DesignVariable:
    """One variable, its bounds in SI; a key no web of it has is an error."""
    here: KeyPath = ("variables", i)
    crank = case.crankshaft
    n_webs = 2 * crank.n_throws
    webs = tuple(range(1, n_webs + 1)) if v.webs == "all" else tuple(v.webs)
    bad = [w for w in webs if w > n_webs]
    if bad or len(set(webs)) != len(webs) or not webs:
        why = (f"web {bad[0]} does not exist (webs 1 … {n_webs})" if bad
               else "list at least one web" if not webs else "list each web once")  # fmt: skip
        raise src.error((*here, "webs"), why)
    dim = DIMENSION.get(v.key, u.LENGTH)
    lo, hi = _si(src, (*here, "min"), v.min, dim), _si(src, (*here, "max"), v.max, dim)
    if not lo < hi:
        raise src.error((*here, "max"), f"max {v.max} must exceed min {v.min}")
    for w in webs:
        problem = _no_such_key(web_of(crank, w), v.key)
        if problem:
            raise src.error((*here, "key"), f"web {w} {problem}: no {v.key} to vary")
    fixed = 0.0
    if v.key in ("mass", "centroid_radius"):
        other = "centroid_radius" if v.key == "mass" else "mass"
        raw = getattr(v, other)
        if raw is None:
            raise src.error((*here, "key"), f"an added piece's {v.key} needs its fixed {other}")
        fixed = _si(src, (*here, other), raw, u.LENGTH if other == "centroid_radius" else u.MASS)
    elif v.centroid_radius is not None or v.mass is not None:
        which = "centroid_radius" if v.centroid_radius is not None else "mass"
        raise src.error((*here, which), f"only a mass or centroid_radius variable takes {which}")
    return DesignVariable(v.name, v.key, webs, lo, hi, UNIT.get(v.key, "m"), fixed)


def _no_such_key(web: object, key: str) -> str:
    """Why a web has no ``key`` ("" when it has)."""
    if key in FAN_KEYS:
        if not isinstance(web, FanWeb):
            return "is not a fan web"
        return "" if web.counterweight is not None else "has no fan counterweight"
    if key in ("counterweight_extent", "width") and not hasattr(web, key):
        return "is not a rectangular web"
    return ""


def _check_names(src: Source, variables: tuple[DesignVariable, ...]) -> None:
    """Unique names; no two variables setting one key of one web."""
    for k, v in enumerate(variables):
        if v.name in [w.name for w in variables[:k]]:
            raise src.error(("variables", k, "name"), f"duplicate variable name {v.name!r}")
        clash = next((w for w in variables[:k] if w.key == v.key and set(w.webs) & set(v.webs)
                      and v.key not in ("mass", "centroid_radius")), None)  # fmt: skip
        if clash is not None:
            raise src.error(("variables", k, "webs"), f"{v.key} of web "
                            f"{min(set(clash.webs) & set(v.webs))} is already variable "
                            f"{clash.name!r}")  # fmt: skip


def _check_corners(src: Source, case: Case, variables: tuple[DesignVariable, ...]) -> None:
    """Every corner of the box (up to 64; beyond, each variable at its bounds) must give
    a valid, meshable crankshaft; the error names the variable and bound at fault."""
    from crankfe.core.model.variants import apply_changes

    crank: Crankshaft = case.crankshaft
    n = len(variables)
    corners = list(itertools.product((0, 1), repeat=n)) if n <= 6 else []
    corners += [tuple(int(j == k) * b for j in range(n)) for k in range(n) for b in (0, 1)]
    for corner in corners:
        x = [v.upper if c else v.lower for v, c in zip(variables, corner)]
        changes = tuple(ch for v, xv in zip(variables, x) for ch in v.changes(xv, crank))
        try:
            changed = apply_changes(crank, changes)
            check_web_scale(changed)
            validate(changed)
            big = mesh_problem(changed, case.mesh)
        except GeometryError as exc:
            k = _culprit(variables, exc.path)
            bound = "max" if corner[k] else "min"
            raise src.error(("variables", k, bound), f"variable {variables[k].name!r} at its "
                            f"{bound}: {exc.message}") from None  # fmt: skip
        if big is not None:
            raise src.error(("variables",), f"at a corner of the bounds: mesh.{big[0]} {big[1]}")


def _culprit(variables: tuple[DesignVariable, ...], path: tuple[str | int, ...]) -> int:
    """The variable whose key a geometry error's core path names (else the first)."""
    attr = ".".join(str(p) for p in path[3:5]) if len(path) > 3 else ""
    for k, v in enumerate(variables):
        if attr and (v.key == attr or v.key == attr.split(".")[0]):
            return k
    return 0


def _lc_names(case: Case) -> tuple[str, ...]:
    return tuple(lc.name for lc in case.load_cases.cases) if case.load_cases else ()


def _term(src: Source, case: Case, key: KeyPath, t: TermSpec) -> Term:
    """One objective term, checked against what the base case can compute."""
    measure = t.minimize or t.maximize
    assert measure is not None and measure != "sum"
    which = "minimize" if t.minimize else "maximize"
    for extra in ("response", "rpm"):
        if getattr(t, extra) is not None and measure != "runup_peak":
            raise src.error((*key, extra), f"{extra} is a runup_peak term's key (the RMS "
                            "names its response by quantity:)")  # fmt: skip
    if measure == "runup_peak":
        return _runup_term(src, case, key, which, t)
    if measure != "rms":
        return Term(measure, maximize=t.maximize is not None, weight=t.weight, scale=t.scale)
    if case.load_cases is None:
        raise src.error((*key, which), f"{case.path.name} has no load_cases section: the RMS "
                        "of a response cannot be computed")  # fmt: skip
    _check_journal(src, case, key, t.journal)
    names = _lc_names(case)
    if t.load_case not in (*names, "max"):
        raise src.error((*key, "load_case"), f"{t.load_case!r} is not a load case of "
                        f"{case.path.name} ({', '.join(names)}) or max")  # fmt: skip
    quantity = t.quantity or case.load_cases.quantity
    return Term("rms", quantity, t.journal, t.load_case, t.component, t.maximize is not None,
                t.weight, t.scale)  # fmt: skip


def _check_journal(src: Source, case: Case, key: KeyPath, journal: str) -> None:
    journals = [f"J{k + 1}" for k in range(len(case.crankshaft.journals))]
    if journal not in (*journals, "max"):
        raise src.error((*key, "journal"), f"{journal!r} is not a main journal "
                        f"({journals[0]} … {journals[-1]}) or max")  # fmt: skip


def _harmonic(src: Source, case: Case, key: KeyPath, what: str) -> None:
    """A run-up needs the base case's pressure trace (an error at ``key`` if none)."""
    from crankfe.core.dynamics.loads import HarmonicExcitation

    loads = case.load_cases
    if loads is None or not isinstance(loads.excitation, HarmonicExcitation):
        raise src.error(key, f"{case.path.name} has no harmonic excitation (load_cases."
                        f"excitation of type harmonic): {what} cannot be computed")  # fmt: skip


def _runup_range(src: Source, case: Case, key: KeyPath, what: str) -> tuple[float, float, float]:
    """The base case's run-up speeds (from, to, step) [rpm]; a case without a pressure
    trace or without ``load_cases.runup`` is an error at ``key``."""
    _harmonic(src, case, key, what)
    runup = case.load_cases.runup if case.load_cases is not None else None
    if runup is None:
        raise src.error(key, f"{case.path.name} has no load_cases.runup: {what} cannot "
                        "take its speeds from it")  # fmt: skip
    return (runup.start, runup.stop, runup.step)


def _runup_term(src: Source, case: Case, key: KeyPath, which: str, t: TermSpec) -> Term:
    """A run-up peak term: over ``rpm`` (default the base case's run-up), the run-up's
    quantity by default; the base case needs a harmonic excitation."""
    if t.quantity is not None:
        raise src.error((*key, "quantity"), "a runup_peak term names its response by response:")
    _harmonic(src, case, (*key, which), "the run-up peak")
    if t.rpm is not None:
        rpm = (t.rpm.from_, t.rpm.to, t.rpm.step)
    else:
        rpm = _runup_range(src, case, (*key, which), "the run-up peak (give its rpm: {from, to, "
                           "step})")  # fmt: skip
    _check_journal(src, case, key, t.journal)
    assert case.load_cases is not None
    response = t.response or case.load_cases.quantity
    return Term("runup_peak", response, t.journal, "", t.component, t.maximize is not None,
                t.weight, t.scale, rpm)  # fmt: skip


def _terms(src: Source, case: Case, o: TermSpec) -> tuple[Term, ...]:
    for key in ("weight", "scale"):  # a weight scales a term against the sum's others
        if key in o.model_fields_set:
            what = "belongs to a term of a weighted sum (minimize: sum, terms under sum:)"
            raise src.error(("objective", key), f"{key} {what}, not to the objective")
    if o.minimize != "sum":
        return (_term(src, case, ("objective",), o),)
    return tuple(_term(src, case, ("objective", "sum", i), t) for i, t in enumerate(o.sum))


def _term_unit(case: Case, t: Term) -> str:
    if t.quantity in ("rms", "runup_peak"):
        from crankfe.core.dynamics.quantities import UNITS

        return UNITS[t.response or ""]
    return QUANTITY_UNIT[t.quantity]


def _limits(src: Source, c: ConstraintsSpec) -> tuple[Limit, ...]:
    out = []
    for name, dim in QUANTITY_DIM.items():
        b: BoundSpec | None = getattr(c, name)
        if b is None:
            continue
        if b.max is None and b.min is None:
            raise src.error(("constraints", name), "give max and/or min")
        for sense in ("max", "min"):
            raw = getattr(b, sense)
            if raw is not None:
                limit = _si(src, ("constraints", name, sense), raw, dim)
                if sense == "max" and limit <= 0.0:  # each is a magnitude (|U|, kg, Hz)
                    raise src.error(("constraints", name, sense), f"{name} is never below 0: "
                                    "a max at or below 0 no design can meet")  # fmt: skip
                out.append(Limit(f"{name} {sense}", name, limit, sense, QUANTITY_UNIT[name]))
    return tuple(out)


def _requirements(
    src: Source, case: Case, spec: OptimizeFileSpec, terms: tuple[Term, ...]
) -> tuple[Limit, ...]:
    """The ``requirements:`` items as limits: what an evaluation computes (as a sweep's,
    :data:`crankfe.io.schema_sweep.JUDGED`); an rms item without ``load_case`` is judged
    under the objective's load case (the first a term names, else the case's first)."""
    from crankfe.core.requirements import UNITS as KIND_UNITS

    names = _lc_names(case)
    reqs = requirements_from_spec(list(spec.requirements), src, len(case.crankshaft.journals),
                                  names)  # fmt: skip
    default = next((t.load_case for t in terms if t.load_case not in ("", "max")),
                   names[0] if names else None)  # fmt: skip
    out = []
    for i, r in enumerate(reqs):
        if r.kind not in (*JUDGED, "campbell_margin", "runup_peak"):
            raise src.error(("requirements", i, "quantity"), f"{r.kind} is not judged by an "
                            f"optimisation (it judges {', '.join(JUDGED)}, "
                            "campbell_margin, runup_peak)")  # fmt: skip
        if r.kind == "runup_peak":
            r = _runup_requirement(src, case, i, r)
        if r.kind == "campbell_margin" and r.rpm is None:
            raise src.error(("requirements", i), "a Campbell margin needs its rpm: [from, to] "
                            "(an optimisation runs no run-up to take the range from)")  # fmt: skip
        if r.kind in ("rms", "bearing_force") and r.load_case is None:
            if default is None:
                raise src.error(("requirements", i), "the base case has no load cases")
            import dataclasses

            r = dataclasses.replace(r, load_case=default)
        unit = KIND_UNITS.get(r.kind, "")
        if r.response is not None:
            from crankfe.core.dynamics.quantities import UNITS

            unit = UNITS[r.response]
        out.append(Limit(r.name, r.kind, r.limit, r.sense, unit, r))
    return tuple(out)


def _runup_requirement(src: Source, case: Case, i: int, r: Requirement) -> Requirement:
    """A ``runup_peak`` item: over the base case's run-up speeds (its ``rpm``), of the
    run-up's quantity unless it names its ``response``."""
    import dataclasses

    a, b, _ = _runup_range(src, case, ("requirements", i), "a runup_peak requirement")
    assert case.load_cases is not None
    return dataclasses.replace(r, rpm=(a, b), response=r.response or case.load_cases.quantity)
