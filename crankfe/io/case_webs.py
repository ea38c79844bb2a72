"""The ``crankshaft.webs`` section → one core web per web number, and back: a core
error's key path inside a web → the YAML key that set the value at fault.

A web's keys are its override's, else the common section's, of the keys of its shape
(``shape:`` of the override, else of the common section, else rectangle): an override
that changes the shape inherits only the common keys its new shape has (``thickness``).
An override's ``counterweight`` mapping replaces the common one key by key;
``counterweight: none`` removes it.  Keys of another shape, and missing keys, are errors.
"""

from __future__ import annotations

from dataclasses import dataclass

from crankfe.core.geometry.geometry import AnyWeb, Web
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb, OutlineVertex, OutlineWeb

from . import schema as s
from .yamlsrc import KeyPath, Source

__all__ = ["build_webs", "web_yaml_path"]

BASE: KeyPath = ("crankshaft", "webs")
_CW_KEYS = ("radius", "half_angle", "thickness")


@dataclass(frozen=True)
class _Resolved:
    """One web's shape and, per key, its value and the YAML path it came from."""

    shape: str
    values: dict[str, object]
    paths: dict[str, KeyPath]


def _given(model: s.WebOverride | None) -> set[str]:
    """The keys written in an override or the common section (not ``overrides``)."""
    if model is None:
        return set()
    return {k for k in model.model_fields_set if k not in ("shape", "overrides")
            and (getattr(model, k) is not None or k == "counterweight")}  # fmt: skip


def _shape_of(webs: s.WebsSpec, k: int) -> str:
    o = webs.overrides.get(k)
    if o is not None and o.shape is not None:
        return o.shape
    return webs.shape or "rectangle"


def _foreign_key(keys: set[str], shape: str) -> str | None:
    bad = sorted(keys - set(s.SHAPE_KEYS[shape]))
    return bad[0] if bad else None


def _a(shape: str) -> str:
    return f"an {shape}" if shape[0] in "aeiou" else f"a {shape}"


def _owner(key: str) -> str:
    return next(sh for sh, keys in s.SHAPE_KEYS.items() if key in keys)


def _check_common(webs: s.WebsSpec, src: Source) -> None:
    shape = webs.shape or "rectangle"
    bad = _foreign_key(_given(webs), shape)
    if bad is not None:
        raise src.error((*BASE, bad), f"{bad!r} is a key of shape: {_owner(bad)}, not of "
                        f"{shape} webs ({', '.join(s.SHAPE_KEYS[shape])})")  # fmt: skip


def _resolve(webs: s.WebsSpec, k: int, src: Source) -> _Resolved:
    """Web k's shape and keys (raises a CaseError for a foreign or missing key)."""
    shape = _shape_of(webs, k)
    o = webs.overrides.get(k)
    here: KeyPath = (*BASE, "overrides", k)
    bad = _foreign_key(_given(o), shape)
    if bad is not None:
        changes_shape = o is not None and o.shape  # a foreign key was written: o is not None
        hint = "" if changes_shape else f"; add shape: {_owner(bad)} to change its shape"
        raise src.error((*here, bad), f"web {k}: {bad!r} is not a key of {_a(shape)} web "
                        f"({', '.join(s.SHAPE_KEYS[shape])}){hint}")  # fmt: skip
    values: dict[str, object] = {}
    paths: dict[str, KeyPath] = {}
    for key in s.SHAPE_KEYS[shape]:
        if key in _given(o):
            values[key], paths[key] = getattr(o, key), (*here, key)
        elif key in _given(webs):
            values[key], paths[key] = getattr(webs, key), (*BASE, key)
    needed = [key for key in s.SHAPE_KEYS[shape] if key != "counterweight"]
    for key in needed:
        if key not in values:
            own = o is not None and o.shape is not None
            what = f"web {k} is {_a(shape)} web" if own else f"{shape} webs"
            raise src.error((*here, key) if own else (*BASE, key), f"missing required key "
                            f"({what}: {', '.join(needed)})")  # fmt: skip
    return _Resolved(shape, values, paths)


def _counterweight(
    webs: s.WebsSpec, k: int, src: Source
) -> tuple[FanCounterweight | None, dict[str, KeyPath]]:
    """Web k's fan counterweight (an override's keys over the common ones) and the
    YAML path of each of its keys."""
    o = webs.overrides.get(k)
    layers: list[tuple[s.FanCounterweightSpec | str | None, KeyPath]] = [
        (webs.counterweight, (*BASE, "counterweight"))
    ]
    if o is not None and "counterweight" in o.model_fields_set:
        layers.append((o.counterweight, (*BASE, "overrides", k, "counterweight")))
    values: dict[str, float | None] = {}
    paths: dict[str, KeyPath] = {}
    for spec, path in layers:
        if not isinstance(spec, s.FanCounterweightSpec):  # None or "none"
            values, paths = {}, {"": path}
            continue
        for key in spec.model_fields_set:
            values[key], paths[key] = getattr(spec, key), (*path, key)
        paths[""] = path
    if not values:
        return None, paths
    radius, half_angle = values.get("radius"), values.get("half_angle")
    if radius is None or half_angle is None:
        key = "radius" if radius is None else "half_angle"
        who = f"web {k}: " if "overrides" in paths[""] else ""
        raise src.error((*paths[""], key), f"missing required key ({who}a fan "
                        "counterweight needs radius and half_angle)")  # fmt: skip
    cw = FanCounterweight(radius, half_angle, values.get("thickness"))
    return cw, paths


def _vertex(item: object) -> OutlineVertex:
    """An outline corner: an ``OutlineArcSpec`` or a point (s, τ), as the schema reads them."""
    if isinstance(item, s.OutlineArcSpec):
        return OutlineVertex(item.point, item.through, item.radius)
    if isinstance(item, tuple) and len(item) == 2:
        return OutlineVertex((float(item[0]), float(item[1])))
    raise TypeError(f"an outline corner is a point or an arc, got {item!r}")


def _length(values: dict[str, object], key: str) -> float:
    """A resolved web dimension (present: :func:`_resolve` checked; a float: the schema's)."""
    value = values[key]
    if not isinstance(value, float):
        raise TypeError(f"web key {key!r}: expected a length, got {value!r}")
    return value


def _web(webs: s.WebsSpec, k: int, src: Source) -> AnyWeb:
    r = _resolve(webs, k, src)
    v = r.values
    if r.shape == "rectangle":
        return Web(_length(v, "thickness"), _length(v, "width"), _length(v, "pin_extent"),
                   _length(v, "counterweight_extent"))  # fmt: skip
    if r.shape == "fan":
        cw, _ = _counterweight(webs, k, src)
        return FanWeb(_length(v, "thickness"), _length(v, "arm_width"),
                      _length(v, "pin_boss_radius"), _length(v, "journal_boss_radius"),
                      cw)  # fmt: skip
    outline = v["outline"]
    if not isinstance(outline, list):
        raise TypeError(f"web key 'outline': expected a list of corners, got {outline!r}")
    return OutlineWeb(_length(v, "thickness"), tuple(_vertex(item) for item in outline))


def build_webs(webs: s.WebsSpec, n: int, src: Source) -> list[AnyWeb]:
    """Webs 1…n from the section (overrides' numbers checked by the caller)."""
    _check_common(webs, src)
    return [_web(webs, k, src) for k in range(1, n + 1)]


def web_yaml_path(webs: s.WebsSpec, k: int, rest: KeyPath, src: Source) -> KeyPath:
    """The YAML key of web k's value at core path ``rest`` inside the web (e.g.
    ``("arm_width",)``, ``("counterweight", "radius")``, ``("vertices", 3, "radius")``)."""
    if not rest:
        return BASE
    r = _resolve(webs, k, src)
    head = str(rest[0])
    if head == "counterweight":
        _, paths = _counterweight(webs, k, src)
        attr = str(rest[1]) if len(rest) > 1 else ""
        return paths.get(attr) or paths.get("") or BASE
    if head == "vertices":
        path = r.paths.get("outline", BASE)
        return (*path, *_in_outline(src, path, rest[1:]))
    return r.paths.get(head, (*BASE, head))


def _in_outline(src: Source, path: KeyPath, rest: KeyPath) -> KeyPath:
    """The part of ``rest`` (vertex index, then key) that is in the YAML outline list."""
    node: object = src.data
    for part in path:
        node = node.get(part) if isinstance(node, dict) else None
    out: list[str | int] = []
    for part in rest:
        if isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        elif not (isinstance(node, dict) and part in node):
            break
        else:
            node = node[part]
        out.append(part)
    return tuple(out)
