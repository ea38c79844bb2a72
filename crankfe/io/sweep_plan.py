"""Reading a sweep file (``crankfe sweep``): the plan of :mod:`crankfe.studies.sweep`.

The file is validated by :class:`crankfe.io.schema_sweep.SweepFileSpec`; its target, load
case, web numbers and requirements are checked against the base case, which the plan
carries (so workers never read files).  Errors are one-line :class:`CaseError` naming
the file, line and key.
"""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path
from typing import Literal

from pydantic import ValidationError

from crankfe.core.model.variants import Change, SectorChange, SweepPlan, Variant
from crankfe.core.requirements import Requirement

from .case import Case, load_case, schema_error
from .schema_base import check_booleans
from .schema_loads import ChangeSpec, SectorChangeSpec, SweepSpec
from .schema_sweep import SweepFileSpec, sweep_requirements
from .yamlsrc import Source, load_source

__all__ = ["load_plan"]


def _sector(cw: SectorChangeSpec | Literal["none"] | None) -> SectorChange | None:
    """A fan counterweight's change (``counterweight:`` of a change), None if absent."""
    if cw is None:
        return None
    if cw == "none":
        return SectorChange(remove=True)
    return SectorChange(cw.radius, cw.half_angle, cw.thickness, cw.radius_change,
                        cw.half_angle_change, cw.thickness_change)  # fmt: skip


def _change(c: ChangeSpec) -> Change:
    webs = () if c.webs == "all" else tuple(c.webs)
    return Change(webs, c.mass, c.centroid_radius or 0.0, c.counterweight_extent, c.thickness,
                  c.width, _sector(c.counterweight))  # fmt: skip


def _variants(spec: SweepSpec) -> tuple[Variant, ...]:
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
            name = f"{m * 1e3:g}g_r{r * 1e3:g}mm_e{e * 1e3:+g}mm"  # every number with its unit
            out.append(Variant(name, (Change(webs, m, r, e),), "grid point"))
    return tuple(out)


def load_plan(path: str | Path) -> SweepPlan:
    """Read and validate a sweep file (raises CaseError, one line)."""
    src = load_source(path)
    check_booleans(src)
    try:
        spec = SweepFileSpec.model_validate(src.data)
    except ValidationError as exc:
        raise schema_error(src, exc.errors()[0], SweepFileSpec) from None
    base = (Path(path).parent / spec.base_case).resolve()
    case = _check_against_base(src, spec, base)
    assert case.load_cases is not None  # checked against the base
    reqs = sweep_requirements(spec, src, len(case.crankshaft.journals),
                              tuple(lc.name for lc in case.load_cases.cases))  # fmt: skip
    variants = _variants(spec)
    names = [v.name for v in variants]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup is not None:
        raise src.error(("variants",), f"duplicate variant name {dup!r}")
    p = Path(path)
    lim = spec.limits
    context = _context_fingerprint(base, spec, reqs)
    variants = tuple(dataclasses.replace(v, context=context) for v in variants)
    return SweepPlan(spec.name or p.stem, p, base, spec.target,
                     spec.load_case, spec.quantity, spec.component, lim.static_unbalance,
                     lim.couple_unbalance, variants, case, reqs)  # fmt: skip


def _check_against_base(src: Source, spec: SweepSpec, base: Path) -> Case:
    """The base case, whose target, load case and web numbers the sweep must name."""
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
    return case


def _context_fingerprint(base: Path, spec: SweepSpec, reqs: tuple[Requirement, ...]) -> str:
    """Hash of everything besides a variant's own changes that its result depends on
    (its verdicts too: changed requirements recompute every variant)."""
    import hashlib

    text = base.read_bytes() if base.exists() else b""
    lim = spec.limits
    what = (spec.target, spec.load_case, spec.quantity, spec.component,
            lim.static_unbalance, lim.couple_unbalance, *((reqs,) if reqs else ()))  # fmt: skip
    return hashlib.sha256(text + repr(what).encode()).hexdigest()[:24]
