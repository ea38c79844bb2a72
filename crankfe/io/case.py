"""Load a YAML case file into core objects; every input problem is one :class:`CaseError`."""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from pydantic import ValidationError
from pydantic_core import ErrorDetails

from crankfe.core.dynamics.frf import Damping
from crankfe.core.dynamics.modal import ModalSettings
from crankfe.core.geometry.geometry import (
    AddedCounterweight,
    CorePath,
    Crankshaft,
    Cylinder,
    FlyingWeb,
    GeometryError,
    LumpedMass,
    Material,
    NoseDamper,
    Throw,
    shaft_length,
    validate,
)
from crankfe.core.model.supports import (
    Bearing,
    EngineBlock,
    MeasurementPoint,
    MeshControl,
    Mount,
    Supports,
)

from . import schema as s
from .bounds import case_problem, check_web_scale
from .case_webs import build_webs, web_yaml_path
from .errors import CaseError
from .lengths import check_lengths
from .schema_base import check_booleans
from .schema_frf import FRFSettings, damping_from_spec, frf_settings_from_spec
from .schema_loads import load_set_from_spec
from .schema_requirements import requirements_from_spec
from .yamlsrc import KeyPath, Source, load_source

if TYPE_CHECKING:  # a case without load cases never imports crankfe.core.dynamics.loads
    from crankfe.core.dynamics.loads import LoadSet
    from crankfe.core.requirements import Requirement

__all__ = ["Case", "CaseError", "load_case", "problems", "schema_error"]

Tensor = tuple[tuple[float, float, float], ...]


@dataclass(frozen=True)
class Case:
    """A validated case: core objects plus the file they came from.

    name: the file stem (names the outputs); title: the optional ``name:`` key.
    points: the user's measurement points, or None for the core's default set.
    damping: the ``damping:`` section (default: loss factor 0.02); frf: the ``frf:`` section.
    load_cases: the ``load_cases:`` section (firing loads), None if absent.
    requirements: the ``requirements:`` section, in file order.
    """

    name: str
    title: str | None
    path: Path
    text: str
    crankshaft: Crankshaft
    supports: Supports
    mesh: MeshControl
    modal: ModalSettings
    points: tuple[MeasurementPoint, ...] | None
    spec: s.CaseSpec = field(repr=False, compare=False)
    source: Source = field(repr=False, compare=False)
    damping: Damping = field(default_factory=lambda: damping_from_spec(None))
    frf: FRFSettings = field(default_factory=FRFSettings)
    load_cases: LoadSet | None = None
    warnings: tuple[str, ...] = ()  # one line each, e.g. a deprecated key
    requirements: tuple[Requirement, ...] = ()

    @property
    def free(self) -> bool:
        """True for a free-free analysis."""
        return self.supports.kind == "free"

    def locate(self, error: GeometryError) -> CaseError:
        """Translate a core :class:`GeometryError` into a :class:`CaseError` on its YAML key."""
        path, context = _yaml_path(error.path, self.spec, self.source)
        return self.source.error(path, context + error.message)


def _tags(err: ErrorDetails) -> str:
    """The allowed values of a tagged union's 'type' key, from pydantic's error."""
    tags = re.findall(r"'([^']+)'", str(err.get("ctx", {}).get("expected_tags", "")))
    return " or ".join(repr(t) for t in tags) if tags else "see docs/case-format.md"


def _check_direct_damping(case: Case, src: Source) -> None:
    """The direct method has no matrix form of modal damping ratios: refuse the mix."""
    if case.load_cases is None or case.load_cases.method != "direct":
        return
    if np.any(np.asarray(case.damping.modal_ratio, dtype=float) > 0):
        raise src.error(("load_cases", "method"), "the direct method cannot use modal "
                        "damping ratios (no matrix form): use method: modal, or Rayleigh "
                        "damping or a loss factor")  # fmt: skip


def load_case(path: str | Path) -> Case:
    """Read, validate and convert a case file (raises :class:`CaseError`)."""
    src = load_source(path)
    spec = _validate_schema(src)
    check_lengths(spec, src)  # unit slips, before the geometry judges them
    crank = _crankshaft(spec, src)
    supports = _supports(spec, src, len(crank.journals))
    case = Case(
        name=Path(path).stem,
        title=spec.name,
        path=Path(path),
        text=src.text,
        crankshaft=crank,
        supports=supports,
        mesh=MeshControl(
            spec.mesh.max_element_length,
            spec.mesh.web_element_size,
            interface_degree=spec.mesh.interface_degree,
        ),
        modal=spec.analysis.settings(),
        points=None,
        spec=spec,
        source=src,
        damping=damping_from_spec(spec.damping),
        frf=frf_settings_from_spec(spec.frf),
        load_cases=load_set_from_spec(
            spec.load_cases,
            src,
            Path(path).parent,
            crank.throws,
            supports.block is not None,
            crank.bank_angle,
            crank.split_angle,
            crank.rotation,
        ),
        warnings=deprecations(spec, src),
    )
    load_names = None if case.load_cases is None else tuple(c.name for c in case.load_cases.cases)
    reqs = requirements_from_spec(spec.requirements, src, len(crank.journals), load_names)
    try:
        check_web_scale(crank)  # before the plane geometry of validate squares a length
        validate(crank)
    except GeometryError as exc:
        raise case.locate(exc) from None
    _check_direct_damping(case, src)
    points = _points(spec, src, shaft_length(crank))
    case = Case(**{**case.__dict__, "points": points, "requirements": reqs})
    too_big = case_problem(case)  # sizes that set array lengths: before any allocation
    if too_big is not None:
        raise too_big
    return case


# --- schema errors -------------------------------------------------------------------


def _validate_schema(src: Source) -> s.CaseSpec:
    check_booleans(src)
    try:
        return s.CaseSpec.model_validate(src.data)
    except ValidationError as exc:
        errors = [schema_error(src, e) for e in exc.errors()]
    errors.sort(key=lambda e: (e.message.startswith("missing required key"), e.line))
    first = errors[0]
    more = f" (and {len(errors) - 1} more problem{'s' * (len(errors) > 2)})" * (len(errors) > 1)
    raise CaseError(first.file, first.line, first.key, first.message + more) from None


def problems(path: str | Path) -> list[str]:
    """Every problem of the case file at ``path``, one ``file:line: key: what`` line
    each, in file order (``crankfe check --all``); empty when the file is valid.  The
    schema's problems all come at once; past the schema, the first problem (the checks
    that follow need a valid schema)."""
    try:
        src = load_source(path)
        check_booleans(src)
        s.CaseSpec.model_validate(src.data)
    except CaseError as exc:
        return [str(exc)]
    except ValidationError as exc:
        found = sorted((schema_error(src, e) for e in exc.errors()), key=lambda e: e.line)
        return list(dict.fromkeys(str(e) for e in found))
    try:
        load_case(path)
    except CaseError as exc:
        return [str(exc)]
    return []


def _resolve(src: Source, loc: tuple[str | int, ...], keep_last: bool = True) -> KeyPath:
    """Map a pydantic loc onto the data, dropping union tags and ``[key]`` markers.

    keep_last: keep a last part that is not in the data (an unknown or missing key);
    False for a section's own validator, whose loc may end in a union tag."""
    out: list[str | int] = []
    node = src.data
    for i, part in enumerate(loc):
        last = i == len(loc) - 1
        in_dict = isinstance(node, dict) and part in node
        in_list = isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node)
        if in_dict or in_list:
            node = node[part]
        elif not (last and keep_last) or part == "[key]" or _internal(part):
            continue
        out.append(part)
    return tuple(out)


def _internal(part: object) -> bool:
    """A pydantic loc part naming a type, not a key: ``literal['all']``, ``list[int]``."""
    return isinstance(part, str) and "[" in part and part.endswith("]")


def schema_error(src: Source, err: ErrorDetails, root: type | None = None) -> CaseError:
    """One pydantic error as a CaseError; ``root``: the schema model (default CaseSpec)."""
    from .suggest import keys_at, missing, suggestion

    path = _resolve(src, tuple(err["loc"]), keep_last=err["type"] != "value_error")
    kind, msg = err["type"], str(err["msg"])
    if kind == "extra_forbidden":
        key = str(path[-1]) if path else ""
        hint = suggestion(key, keys_at(root or s.CaseSpec, tuple(err["loc"])))
        msg = f"unknown key {key!r}" + (f" (did you mean {hint}?)" if hint else "")
    elif kind == "missing":
        msg = missing(path)
    elif kind == "union_tag_not_found":
        disc = str(err.get("ctx", {}).get("discriminator", "type")).strip("'")
        msg = f"missing key {disc!r} ({_tags(err)})"
    elif kind == "union_tag_invalid":  # on the union's key: type, or a requirement's quantity
        path = (*path, str(err["ctx"].get("discriminator", "type")).strip("'"))
        msg = f"must be {_tags(err)}, got {err['ctx'].get('tag')!r}"
    elif "[key]" in err["loc"]:
        msg = f"override keys are numbers 1, 2, …; got {err['input']!r}"
    elif msg.startswith("Value error, "):
        msg = msg.removeprefix("Value error, ")
    elif not isinstance(err["input"], (dict, list)):  # pydantic's errors() include the input
        msg = f"{msg}, got {err['input']!r}"
    return src.error(path, msg)


# --- conversion to core objects ----------------------------------------------------------


def _tensor(
    value: s.InertiaComponents | tuple[s.Row3, s.Row3, s.Row3], src: Source, path: KeyPath
) -> Tensor:
    if isinstance(value, s.InertiaComponents):
        return value.tensor()
    rows = tuple((float(a), float(b), float(c)) for a, b, c in value)
    for a in range(3):
        if rows[a][a] < 0.0:
            raise src.error(path, f"diagonal term {a + 1} must not be negative")
        for b in range(a):
            if abs(rows[a][b] - rows[b][a]) > 1e-12 * max(1.0, abs(rows[a][b])):
                raise src.error(path, "the inertia tensor must be symmetric")
    return rows


def _check_numbers(
    overrides: Mapping[int, object], n: int, what: str, src: Source, base: KeyPath
) -> None:
    for k in overrides:
        if not 1 <= k <= n:
            raise src.error(
                (*base, "overrides", k), f"there is no {what} {k}: this crankshaft has {n} (1…{n})"
            )


def _cylinders(parts: s.PartsSpec, n: int, what: str, src: Source, base: KeyPath) -> list[Cylinder]:
    _check_numbers(parts.overrides, n, what, src, base)
    out = []
    for k in range(1, n + 1):
        o = parts.overrides.get(k, s.PartOverride())
        out.append(Cylinder(o.diameter or parts.diameter, o.length or parts.length))
    return out


def _counterweights(c: s.CrankshaftSpec, n_webs: int, src: Source) -> dict[int, AddedCounterweight]:
    out: dict[int, AddedCounterweight] = {}
    for i, cw in enumerate(c.counterweights):
        path: KeyPath = ("crankshaft", "counterweights", i)
        if cw.web > n_webs:
            raise src.error(
                (*path, "web"), f"there is no web {cw.web}: this crankshaft has {n_webs}"
            )
        if cw.web in out:
            raise src.error((*path, "web"), f"web {cw.web} already has a counterweight")
        inertia = _tensor(cw.inertia, src, (*path, "inertia"))
        out[cw.web] = AddedCounterweight(cw.mass, cw.centroid_radius, inertia)
    return out


def _reciprocating(c: s.CrankshaftSpec, n: int, src: Source) -> list[float]:
    masses = c.reciprocating_mass
    if len(masses) == 1:
        return masses * n
    if len(masses) != n:
        raise src.error(
            ("crankshaft", "reciprocating_mass"),
            f"give one mass for all pins or one per throw ({n}), got a list of {len(masses)}",
        )
    return list(masses)


def _rotating(spec: s.CaseSpec) -> float:
    """The con-rod big end's rotating mass per cylinder [kg]: ``load_cases.excitation.
    inertia_forces.rotating_mass`` (0 without it); the model carries it at every pin."""
    exc = spec.load_cases.excitation if spec.load_cases is not None else None
    inertia = getattr(exc, "inertia_forces", None)  # a random excitation has none
    return 0.0 if inertia is None else float(inertia.rotating_mass)


def _check_inertia_mass(spec: s.CaseSpec, recip: list[float], src: Source) -> None:
    """``inertia_forces.reciprocating_mass``, where given, must be the mass the model
    carries at the pins (``crankshaft.reciprocating_mass``): one piston, one mass in the
    forces m_r r ω² Σ A_k cos kθ and in the mass matrix."""
    exc = spec.load_cases.excitation if spec.load_cases is not None else None
    inertia = getattr(exc, "inertia_forces", None)
    given = None if inertia is None else inertia.reciprocating_mass
    if given is None or all(abs(m - given) <= 1e-9 * max(abs(m), abs(given)) for m in recip):
        return
    carried = ", ".join(f"{m:g}" for m in dict.fromkeys(recip))
    raise src.error(("load_cases", "excitation", "inertia_forces", "reciprocating_mass"),
                    f"{given:g} kg differs from crankshaft.reciprocating_mass ({carried} kg), "
                    "the piston mass the model carries at the pins: give it once, under "
                    "crankshaft (the inertia forces then use it)")  # fmt: skip


def _material(m: s.MaterialSpec) -> Material:
    if m.nu is not None:
        nu = m.nu
    elif m.G is not None:
        nu = m.E / (2.0 * m.G) - 1.0
    else:  # MaterialSpec's validator refuses a material with neither
        raise AssertionError("a material gives nu or G")
    return Material(E=m.E, nu=nu, rho=m.rho)


def _crankshaft(spec: s.CaseSpec, src: Source) -> Crankshaft:
    c = spec.crankshaft
    n = len(c.throw_angles)
    journals = _cylinders(c.journals, n + 1, "journal", src, ("crankshaft", "journals"))
    pins = _cylinders(c.pins, n, "pin", src, ("crankshaft", "pins"))
    _check_numbers(c.webs.overrides, 2 * n, "web", src, ("crankshaft", "webs"))
    webs = build_webs(c.webs, 2 * n, src)
    cws = _counterweights(c, 2 * n, src)
    recip = _reciprocating(c, n, src)
    _check_inertia_mass(spec, recip, src)
    throws = tuple(
        Throw(
            angle=c.throw_angles[i],
            pin=pins[i],
            front_web=webs[2 * i],
            rear_web=webs[2 * i + 1],
            front_counterweight=cws.get(2 * i + 1),
            rear_counterweight=cws.get(2 * i + 2),
            reciprocating_mass=recip[i],
            rotating_mass=_rotating(spec),
        )
        for i in range(n)
    )
    nose = Cylinder(c.nose.diameter, c.nose.length) if c.nose else None
    flange = Cylinder(c.flange.diameter, c.flange.length) if c.flange else None
    split, flying = _split_pins(spec)
    bare = Crankshaft(_material(spec.material), c.crank_radius, tuple(journals), throws,
                      nose=nose, flange=flange, bank_angle=spec.engine.bank_angle,
                      split_angle=split, flying_web=flying, rotation=spec.engine.sense,
                      damper=_damper(c.damper))  # fmt: skip
    lumped = tuple(
        LumpedMass(
            name, _part_start(bare, _relative_to(lm, src, name), src, name) + lm.x, lm.mass,
            _tensor(lm.inertia, src, ("lumped_masses", name, "inertia")),
        )
        for name, lm in spec.lumped_masses.items()
    )  # fmt: skip
    return replace(bare, lumped_masses=lumped)


def _split_pins(spec: s.CaseSpec) -> tuple[float, FlyingWeb | None]:
    """(split_angle, flying_web) of a split-pin V (width default: the pin diameter);
    (0, None) for a common pin (crankfe.io.schema_engine)."""
    e, pins = spec.engine, spec.crankshaft.pins
    if e.split_angle is None or e.flying_web is None:
        return 0.0, None
    width = e.flying_web.width if e.flying_web.width is not None else pins.diameter
    return e.split_angle, FlyingWeb(e.flying_web.thickness, width)


def _damper(d: s.DamperSpec | None) -> NoseDamper | None:
    """The core damper of ``crankshaft.damper`` (a viscous one: stiffness 0)."""
    if d is None:
        return None
    return NoseDamper(d.x, d.ring_inertia, d.stiffness or 0.0, d.damping, d.ring_mass)


def _relative_to(lm: s.LumpedMassSpec, src: Source, name: str) -> str | None:
    """``relative_to``, or its deprecated alias ``on`` (not both)."""
    if lm.on is not None and lm.relative_to is not None:
        raise src.error(("lumped_masses", name, "on"), "give relative_to only (on is its "
                        "deprecated alias)")  # fmt: skip
    return lm.relative_to if lm.on is None else lm.on


def deprecations(spec: s.CaseSpec, src: Source) -> tuple[str, ...]:
    """One-line warnings for deprecated keys in the case file."""
    return tuple(
        f"{src.file}:{src.line_of(('lumped_masses', n, 'on'))}: lumped_masses.{n}.on: "
        "deprecated, write relative_to: (on: is a YAML 1.1 boolean)"
        for n, lm in spec.lumped_masses.items()
        if lm.on is not None
    )


def _part_start(crank: Crankshaft, part: str | None, src: Source, name: str) -> float:
    """Axial position [m] of the front face of ``part`` (None: the shaft's front)."""
    from crankfe.core.geometry.geometry import journal_spans

    if part is None or (part == "nose" and crank.nose is not None):
        return 0.0
    if part == "flange" and crank.flange is not None:
        return journal_spans(crank)[-1][1]
    spans = journal_spans(crank)
    m = re.fullmatch(r"J(\d+)", part)
    if m and 1 <= int(m.group(1)) <= len(spans):
        return spans[int(m.group(1)) - 1][0]
    parts = ["nose"] * (crank.nose is not None) + [f"J1 … J{len(spans)}"]
    parts += ["flange"] * (crank.flange is not None)
    key = "on" if ("lumped_masses", name, "on") in src.lines else "relative_to"
    raise src.error(("lumped_masses", name, key), f"no part {part!r} (use {', '.join(parts)})")


def _supports(spec: s.CaseSpec, src: Source, n_journals: int) -> Supports:
    b = spec.boundary
    if isinstance(b, s.FreeBoundary):
        return Supports("free")
    base: KeyPath = ("boundary", "bearings")
    _check_numbers(b.bearings.overrides, n_journals, "main bearing", src, base)
    bearings = []
    for k in range(1, n_journals + 1):
        o = b.bearings.overrides.get(k, s.BearingOverride())
        values = {f: getattr(o, f) for f in ("ky", "kz", "cy", "cz", "n_sets")}
        merged = {f: getattr(b.bearings, f) if v is None else v for f, v in values.items()}
        bearings.append(Bearing(**merged))
    block = None
    if b.block is not None:
        mounts = tuple(
            Mount(m.position, m.kx, m.ky, m.kz, m.cx, m.cy, m.cz) for m in b.block.mounts
        )
        inertia = _tensor(b.block.inertia, src, ("boundary", "block", "inertia"))
        block = EngineBlock(b.block.mass, b.block.cg, inertia, mounts)
    return Supports("installed", tuple(bearings), block)


def _points(spec: s.CaseSpec, src: Source, length: float) -> tuple[MeasurementPoint, ...] | None:
    if spec.measurement_points is None:
        return None
    seen: set[str] = set()
    for i, p in enumerate(spec.measurement_points):
        path: KeyPath = ("measurement_points", i)
        if p.name in seen:
            raise src.error((*path, "name"), f"duplicate measurement point name {p.name!r}")
        if p.x > length:
            raise src.error((*path, "x"), f"{p.x:.6g} m lies beyond the shaft end ({length:.6g} m)")
        seen.add(p.name)
    return tuple(MeasurementPoint(p.name, p.x) for p in spec.measurement_points)


# --- core paths → YAML paths -----------------------------------------------------------------


def _override(base: KeyPath, overrides: Mapping[int, object], k: int, attr: str) -> KeyPath:
    o = overrides.get(k)
    if o is not None and getattr(o, attr, None) is not None:
        return (*base, "overrides", k, attr)
    return (*base, attr)


def _parts(core_path: CorePath) -> list[tuple[str, int | None]]:
    """``("throws", 1, "rear_web", "width")`` → [("throws", 1), ("rear_web", None), …]."""
    out: list[tuple[str, int | None]] = []
    for p in core_path:
        if isinstance(p, int) and out and out[-1][1] is None:
            out[-1] = (out[-1][0], p)
        elif isinstance(p, str):
            out.append((p, None))
    return out


def _yaml_path(core_path: CorePath, spec: s.CaseSpec, src: Source) -> tuple[KeyPath, str]:
    """A core key path like ``("throws", 1, "rear_web", "width")`` → (YAML key path,
    message prefix)."""
    parts = _parts(core_path)
    c = spec.crankshaft
    head, idx = parts[0] if parts else ("", None)
    attr = parts[-1][0] if len(parts) > 1 else ""
    if head == "material":
        use_g = attr == "nu" and spec.material.G is not None
        return ("material", "G" if use_g else attr), ""
    if head in ("crank_radius", "nose", "flange", "damper"):
        return ("crankshaft", *(p[0] for p in parts)), ""
    if head == "journals" and idx is not None and attr:
        base: KeyPath = ("crankshaft", "journals")
        return _override(base, c.journals.overrides, idx + 1, attr), f"journal {idx + 1}: "
    if head == "journals" or (head == "throws" and idx is None):
        return ("crankshaft", "throw_angles"), ""
    if head == "lumped_masses" and idx is not None:
        names = list(spec.lumped_masses)
        return ("lumped_masses", names[idx], attr) if idx < len(names) else ("lumped_masses",), ""
    if head == "throws" and idx is not None and len(parts) > 1:
        side = parts[1][0]
        if side in ("front_web", "rear_web"):
            k = 2 * idx + (1 if side == "front_web" else 2)
            return web_yaml_path(c.webs, k, tuple(core_path[3:]), src), f"web {k}: "
        return _throw_path(side, attr, idx, c)
    return _other_path(parts), ""


def _other_path(parts: list[tuple[str, int | None]]) -> KeyPath:
    """Paths outside the crankshaft: mesh, measurement points, bearings, block."""
    if not parts:
        return ("crankshaft",)
    head, idx = parts[0]
    rest = tuple(p[0] for p in parts[1:])
    if head in ("points", "measurement_points") and idx is not None:
        return ("measurement_points", idx, *rest)
    if head == "mesh":
        return ("mesh", *rest)
    if head in ("bearings", "block"):
        return ("boundary", head)
    return ("crankshaft",)


def _throw_path(part: str, attr: str, i: int, c: s.CrankshaftSpec) -> tuple[KeyPath, str]:
    if part == "pin":
        return _override(("crankshaft", "pins"), c.pins.overrides, i + 1, attr), f"pin {i + 1}: "
    if part in ("front_counterweight", "rear_counterweight"):
        k = 2 * i + (1 if part == "front_counterweight" else 2)
        for j, cw in enumerate(c.counterweights):
            if cw.web == k:
                return ("crankshaft", "counterweights", j, attr), ""
    if part == "rotating_mass":
        return ("load_cases", "excitation", "inertia_forces", "rotating_mass"), ""
    return ("crankshaft", part if part == "reciprocating_mass" else "throw_angles"), ""
