"""Every variant of a sweep checked before the first is computed: its geometry (the base
case with the variant's changes, :func:`crankfe.core.geometry.geometry.validate`) and its mesh
size (:func:`crankfe.io.bounds.mesh_problem`); an error names the variant's YAML key.
A sweep with nothing to compare with the original is an error too."""

from __future__ import annotations

from typing import TYPE_CHECKING

from crankfe.core.geometry.geometry import GeometryError, validate
from crankfe.core.geometry.webshape import CorePath

from .bounds import check_web_scale, mesh_problem
from .errors import CaseError
from .yamlsrc import KeyPath, Source, load_source

if TYPE_CHECKING:
    from crankfe.core.model.variants import SweepPlan

    from .case import Case

__all__ = ["plan_problem"]

_PARTS = ("front_web", "rear_web", "front_counterweight", "rear_counterweight")


def _entries(src: Source) -> list[KeyPath]:
    """The YAML key of each variant in plan order (``original`` first: the base case)."""
    data = src.data if isinstance(src.data, dict) else {}
    keys: list[KeyPath] = [("base_case",)]
    for group in ("steps", "variants"):
        keys += [(group, i) for i in range(len(data.get(group) or []))]
    return keys


def _child(node: object, part: str | int) -> object:
    """``node[part]`` in the plain YAML data, or None."""
    if isinstance(node, dict):
        return node.get(part)
    if isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
        return node[part]
    return None


def _where(entry: KeyPath, src: Source, core_path: CorePath) -> tuple[KeyPath, str]:
    """(YAML key, 'web k: ') of a geometry error (its core key path, e.g. ``("throws", 1,
    "front_web", "counterweight_extent")`` or ``(…, "counterweight", "radius")``) of the
    variant at ``entry``: the last change of the variant that sets that key."""
    if not (len(core_path) >= 4 and core_path[0] == "throws" and core_path[2] in _PARTS):
        return (*entry, "change"), ""
    web = 2 * int(core_path[1]) + (1 if core_path[2].startswith("front") else 2)
    attr = str(core_path[3])
    node: object = src.data
    for part in entry:
        node = _child(node, part)
    if entry == ("grid",):
        return (
            ("grid", attr) if isinstance(node, dict) and attr in node else entry
        ), f"web {web}: "
    changes = node.get("change") if isinstance(node, dict) else None
    if isinstance(changes, list):
        for j in range(len(changes) - 1, -1, -1):
            if isinstance(changes[j], dict) and attr in changes[j]:
                sub = _sub_key(changes[j][attr], core_path[4:])
                return (*entry, "change", j, attr, *sub), f"web {web}: "
    return (*entry, "change"), f"web {web}: "


def _sub_key(value: object, rest: CorePath) -> KeyPath:
    """Inside a change's ``counterweight:`` mapping, the key of ``rest[0]`` ("radius"):
    the key itself or its ``*_change`` (the last written)."""
    if not rest or not isinstance(value, dict):
        return ()
    keys = [k for k in value if k in (rest[0], f"{rest[0]}_change")]
    return (keys[-1],) if keys else ()


def plan_problem(plan: SweepPlan, base: Case) -> CaseError | None:
    """The first problem of the sweep ``plan`` on the loaded base case ``base``, or None."""
    from crankfe.core.model.variants import apply_changes

    src = load_source(plan.path)
    if len(plan.variants) <= 1:
        return src.error(("steps",), "the sweep has no steps, variants or grid: nothing to "
                         "compare with the original")  # fmt: skip
    entries = _entries(src)
    for k, variant in enumerate(plan.variants):
        entry = entries[k] if k < len(entries) else ("grid",)
        try:
            crank = apply_changes(base.crankshaft, variant.changes)
            check_web_scale(crank)
            validate(crank)
        except GeometryError as exc:
            key, prefix = _where(entry, src, exc.path)
            return src.error(key, f"variant {variant.name!r}: {prefix}{exc.message}")
        too_big = mesh_problem(crank, base.mesh)
        if too_big is not None:
            return src.error(entry, f"variant {variant.name!r}: mesh.{too_big[0]} {too_big[1]}")
    return None
