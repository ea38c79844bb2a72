"""Lengths judged against the crank: a unit slip (``24 um`` for 24 mm, a plain ``24`` —
metres — for 24 mm) is an error naming the unit that was likely meant.

Rules (docs/case-format.md, "Plausibility"), on every length the case file gives in the
sections of the crank and what is fixed to it (:data:`SECTIONS`; not ``mesh`` sizes nor
``requirements`` limits, which may be microns):

* the crank radius r lies within :data:`CRANK_RADIUS` (1 mm … 3 m, a model engine's to a
  marine two-stroke's) and within 1 %…100× the pin radius;
* a size (a length that must be positive or non-negative) that is not zero is at least
  1 % of the pin radius — of the crank radius, for a pin's own diameter;
* any length, a signed coordinate too, is at most 100 crank radii;
* a main journal or a pin is at least 0.1 of its diameter long (plain bearings run at
  L/D 0.2…1).

The schema's length fields are found from their parsers (``"1 m"`` reads as 1.0), so a
new length key is judged without being listed here.
"""

from __future__ import annotations

import functools
import math
import re
import types
import typing
from collections.abc import Callable, Container, Iterator
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, BeforeValidator

from .schema_base import SIQuantity

if TYPE_CHECKING:
    from . import schema as s
    from .yamlsrc import KeyPath, Source

__all__ = ["CRANK_RADIUS", "SECTIONS", "check_lengths"]

SECTIONS = ("crankshaft", "lumped_masses", "boundary", "measurement_points", "load_cases")
CRANK_RADIUS = (1e-3, 3.0)  # [m]
SMALL, LARGE, MIN_L_OVER_D = 0.01, 100.0, 0.1
_LENGTH_UNITS = {"um": 1e-6, "µm": 1e-6, "mm": 1e-3, "cm": 1e-2, "dm": 0.1, "m": 1.0, "km": 1e3}
_SHOWN = ("um", "mm", "cm", "m")  # the units a suggestion offers
_VALUE = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([^\s\d.+-]*)\s*$")


@functools.cache
def _kind_of(parse: Callable[[object], object]) -> str | None:
    """ "size" (≥ 0), "coordinate" (signed) or None: what a field's parser takes."""
    try:
        length = parse("1 m") == 1.0
    except (ValueError, TypeError):
        return None
    try:
        signed = length and parse("-1 m") == -1.0
    except (ValueError, TypeError):
        signed = False
    return None if not length else "coordinate" if signed else "size"


def _annotated_kind(meta: typing.Iterable[object]) -> str | None:
    """The length kind of a field's metadata (exact types: SIQuantity is a Protocol's
    subclass, whose isinstance is slow)."""
    for m in meta:
        if type(m) is SIQuantity:
            kind = _kind_of(m.parse)
        elif type(m) is BeforeValidator:
            kind = _kind_of(m.func)
        else:
            continue
        if kind is not None:
            return kind
    return None


def _walk(
    value: Any, ann: Any, path: KeyPath, lines: Container[KeyPath], meta: tuple[object, ...] = ()
) -> Iterator[tuple[KeyPath, float, str]]:
    """(key path, SI value, kind) of every length in ``value`` (typed ``ann``, with a
    field's ``meta``data) at a key path in ``lines`` (those the file gives)."""
    origin = typing.get_origin(ann)
    if origin is typing.Annotated:
        ann, *more = typing.get_args(ann)
        meta, origin = (*meta, *more), typing.get_origin(ann)
    kind = _annotated_kind(meta)
    if kind is not None and isinstance(value, float):
        yield path, value, kind
        return
    if origin in (typing.Union, types.UnionType):
        for arg in typing.get_args(ann):
            if arg is not type(None):
                yield from _walk(value, arg, path, lines, meta)
    elif isinstance(value, BaseModel):
        for name, info in type(value).model_fields.items():
            key = (*path, info.alias or name)
            if key in lines:  # a key the file gives (a default is no slip)
                yield from _walk(getattr(value, name), info.annotation, key, lines,
                                 tuple(info.metadata))  # fmt: skip
    elif isinstance(value, dict) and origin is dict:
        for k, v in value.items():
            yield from _walk(v, typing.get_args(ann)[1], (*path, k), lines)
    elif isinstance(value, (list, tuple)) and origin in (list, tuple):
        args = [a for a in typing.get_args(ann) if a is not Ellipsis]
        for i, v in enumerate(value):
            yield from _walk(v, args[min(i, len(args) - 1)] if origin is tuple else args[0],
                             (*path, i), lines)  # fmt: skip


def _suggest(raw: object, lo: float, hi: float, typical: float) -> str:
    """``: did you mean 24 mm?`` — the same number in the length unit that puts it within
    [lo, hi] nearest (in ratio) ``typical`` [m] — or ``: check the units``."""
    match = _VALUE.match(raw) if isinstance(raw, str) else None
    number = float(match[1]) if match else float(raw) if isinstance(raw, (int, float)) else None
    given = _LENGTH_UNITS.get(match[2] or "m") if match else 1.0
    if number is None or given is None or number == 0.0:
        return ": check the units"
    fits = [u for u in _SHOWN if lo <= abs(number) * _LENGTH_UNITS[u] <= hi]
    best = min(fits, key=lambda u: abs(math.log(abs(number) * _LENGTH_UNITS[u] / typical)),
               default=None)  # fmt: skip
    text = match[1] if match else f"{raw:g}" if isinstance(raw, float) else str(raw)
    return f": did you mean {text} {best}?" if best else ": check the units"


def _shown(raw: object, si: float) -> str:
    """The value as written (``24 um``; a plain number: ``24 (plain numbers are metres)``)."""
    return raw.strip() if isinstance(raw, str) else f"{si:g} (plain numbers are metres)"


def _mm(x: float) -> str:
    return f"{x * 1e3:.4g} mm"


def check_lengths(spec: s.CaseSpec, src: Source) -> None:
    """Raise the first implausible length of ``spec`` (as written in ``src``): the crank
    radius, then the pins' diameters (the scales of the rest), then every other length."""
    c = spec.crankshaft
    r, rp = c.crank_radius, c.pins.diameter / 2.0
    lo_r, hi_r = CRANK_RADIUS
    _judge(src, ("crankshaft", "crank_radius"), r, lo_r, hi_r, 0.05,
           f"a crank radius lies within {_mm(lo_r)}…{_mm(hi_r)}")  # fmt: skip
    hi = LARGE * r
    given = {p for p in src.lines if p[0] in SECTIONS}
    found = [f for f in _walk(spec, type(spec), (), given) if f[0] in src.spans]
    pins = [f for f in found if f[0][:2] == ("crankshaft", "pins") and f[0][-1] == "diameter"]
    for path, si, _ in pins:
        _judge(src, path, si, SMALL * r, hi, r, f"a pin's diameter lies within 1 % and 100× "
               f"the crank radius here: {_mm(SMALL * r)}…{_mm(hi)}")  # fmt: skip
    for path, si, kind in found:
        if (path, si, kind) in pins or path == ("crankshaft", "crank_radius"):
            continue
        lo = SMALL * rp if kind == "size" and si != 0.0 else 0.0
        _judge(src, path, si, lo, hi, r, f"a length lies within 1 % of the pin radius and 100 "
               f"crank radii here: {_mm(lo)}…{_mm(hi)}")  # fmt: skip
    _check_bearing_lengths(spec, src)


def _judge(
    src: Source, path: KeyPath, si: float, lo: float, hi: float, typical: float, rule: str
) -> None:
    """Raise at ``path`` unless ``lo`` ≤ |si| ≤ ``hi``."""
    if lo <= abs(si) <= hi:
        return
    raw = _raw(src, path)
    raise src.error(path, f"{_shown(raw, si)}{_suggest(raw, lo, hi, typical)} ({rule})")


def _raw(src: Source, path: KeyPath) -> object:
    node: Any = src.data
    for part in path:
        node = node[part]
    return node


def _check_bearing_lengths(spec: s.CaseSpec, src: Source) -> None:
    """A journal or pin at least :data:`MIN_L_OVER_D` diameters long."""
    c = spec.crankshaft
    for name, parts, n in (("journal", c.journals, len(c.throw_angles) + 1),
                           ("pin", c.pins, len(c.throw_angles))):  # fmt: skip
        for k in range(1, n + 1):
            o = parts.overrides.get(k)
            d = o.diameter if o is not None and o.diameter is not None else parts.diameter
            own = o is not None and o.length is not None
            length = o.length if own and o is not None and o.length is not None else parts.length
            if length >= MIN_L_OVER_D * d:
                continue
            base: KeyPath = ("crankshaft", f"{name}s")
            path = (*base, "overrides", k, "length") if own else (*base, "length")
            raw = _raw(src, path)
            hint = _suggest(raw, MIN_L_OVER_D * d, LARGE * c.crank_radius, 0.5 * d)
            raise src.error(path, f"{name} {k}: {_shown(raw, length)}{hint} ({length / d:.2g} "
                            f"of its {_mm(d)} diameter; a {name} is at least {MIN_L_OVER_D:g} "
                            "diameters long)")  # fmt: skip
