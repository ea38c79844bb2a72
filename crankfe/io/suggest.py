"""'Did you mean' for an unknown key: only keys valid at that place in the schema, plus
the names people use for them (``poisson`` → ``nu``); never a schema internal."""

from __future__ import annotations

import difflib
import types
import typing
from typing import Any

from pydantic import BaseModel

__all__ = ["ALIASES", "EXAMPLES", "keys_at", "missing", "suggestion"]

# common names → the schema key (offered only where that key is valid)
ALIASES: dict[str, tuple[str, ...]] = {
    "poisson": ("nu",), "poissons_ratio": ("nu",), "poisson_ratio": ("nu",), "v": ("nu",),
    "young": ("E",), "youngs_modulus": ("E",), "young_modulus": ("E",), "e": ("E",),
    "modulus": ("E",), "shear_modulus": ("G",), "g": ("G",), "density": ("rho",),
    "stiffness": ("ky", "kz"), "damping": ("cy", "cz"), "radius": ("crank_radius",),
    "stroke": ("crank_radius",), "angles": ("throw_angles",), "modes": ("n_modes",),
    "num_modes": ("n_modes",), "element_length": ("max_element_length",),
    "element_size": ("web_element_size",), "diameter_mm": ("diameter",),
}  # fmt: skip


# a missing key or section → what to add (the bundled I4's values, docs/case-format.md)
_WEBS = "{thickness: 19 mm, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}"
EXAMPLES: dict[tuple[str, ...], str] = {
    ("material",): "material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}",
    ("material", "E"): "E: 210 GPa",
    ("material", "rho"): "rho: 7850 kg/m^3",
    ("crankshaft",): "crankshaft: {crank_radius: 43 mm, throw_angles: [0, 180, 180, 0], "
    "journals: {diameter: 55 mm, length: 24 mm}, pins: {diameter: 48 mm, length: 26 mm}, "
    f"webs: {_WEBS}}}",
    ("crankshaft", "crank_radius"): "crank_radius: 43 mm",
    ("crankshaft", "throw_angles"): "throw_angles: [0, 180, 180, 0]",
    ("crankshaft", "journals"): "journals: {diameter: 55 mm, length: 24 mm}",
    ("crankshaft", "pins"): "pins: {diameter: 48 mm, length: 26 mm}",
    ("crankshaft", "webs"): f"webs: {_WEBS}",
    ("boundary", "bearings"): "bearings: {ky: 5e8 N/m, kz: 5e8 N/m}",
    ("load_cases", "bore"): "bore: 86 mm",
    ("load_cases", "excitation", "rpm"): "rpm: 3000 rpm",
    ("load_cases", "runup", "rpm"): "rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}",
}


def missing(path: tuple[object, ...]) -> str:
    """``missing required key``, with what to add where :data:`EXAMPLES` has it."""
    example = EXAMPLES.get(tuple(p for p in path if isinstance(p, str)))
    return "missing required key" + (f": add e.g. {example}" if example else "")


def _step(tp: Any, part: object) -> list[Any]:
    """The types one loc ``part`` below ``tp`` ([] if ``part`` does not apply to ``tp``)."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _step(typing.get_args(tp)[0], part)
    if origin in (typing.Union, types.UnionType):
        return [t for a in typing.get_args(tp) for t in _step(a, part)]
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        field = tp.model_fields.get(part) if isinstance(part, str) else None
        return [field.annotation] if field is not None else []
    if origin in (list, tuple) and isinstance(part, int):
        return [a for a in typing.get_args(tp) if a is not Ellipsis]
    if origin is dict:
        return [typing.get_args(tp)[1]]
    return []


def _fields(tp: Any) -> set[str]:
    """Key names of the model(s) ``tp`` stands for (through Annotated and unions)."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _fields(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        return set().union(*(_fields(a) for a in typing.get_args(tp)))
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return set(tp.model_fields)
    return set()


def keys_at(root: type[BaseModel], loc: tuple[object, ...]) -> set[str]:
    """The keys valid in the mapping at pydantic ``loc`` (its last part is the unknown key).

    Parts that do not apply (union tags such as ``installed``) are skipped."""
    state: list[Any] = [root]
    for part in loc[:-1]:
        nxt = [t for tp in state for t in _step(tp, part)]
        state = nxt or state
    return set().union(*(_fields(tp) for tp in state)) if state else set()


def suggestion(key: str, valid: set[str]) -> str | None:
    """The valid key closest to ``key`` (an alias first), or None."""
    for target in ALIASES.get(key.lower(), ()):
        if target in valid:
            hits = [t for t in ALIASES[key.lower()] if t in valid]
            return " or ".join(repr(t) for t in hits)
    close = difflib.get_close_matches(key, sorted(valid), n=1, cutoff=0.6)
    return repr(close[0]) if close else None
