"""The base of every case-file schema model: unknown keys, booleans given for numbers
and non-finite floats are errors.

Pydantic's lax mode reads ``true`` as the integer 1 and accepts ``.inf``/``.nan`` for a
float; a case file never means either (``n_modes: true`` is a typo, not one mode).
"""

from __future__ import annotations

import dataclasses
import inspect
import typing
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

from annotated_types import GroupedMetadata
from pydantic import BaseModel, BeforeValidator, ConfigDict, WithJsonSchema

if TYPE_CHECKING:
    from .yamlsrc import KeyPath, Source

__all__ = ["LAZY_MODELS", "SIQuantity", "StrictModel", "check_booleans", "core_default"]

#: Imports of schema modules loaded only with their section (:mod:`crankfe.io.schema`
#: registers them): run before a boolean under a key no loaded model knows is refused.
LAZY_MODELS: list[Callable[[], object]] = []


@dataclasses.dataclass(frozen=True, eq=False)
class SIQuantity(GroupedMetadata):
    """The metadata of a quantity field, ``Annotated[float, SIQuantity(parse, schema)]``:
    ``parse`` reads the value (a number or a string with units) to an SI float, ``schema``
    is its JSON schema.  Pydantic unpacks the group into a ``BeforeValidator`` and a
    ``WithJsonSchema``; to a type checker the field is a ``float``."""

    parse: Callable[[object], float]
    schema: dict[str, Any]

    def __iter__(self) -> Iterator[object]:
        yield BeforeValidator(self.parse)
        yield WithJsonSchema(self.schema)


def core_default(cls: Callable[..., object], name: str) -> Any:
    """The default of field ``name`` of the core dataclass ``cls`` (a factory's value), or
    of parameter ``name`` of the core function ``cls``.

    The one source of truth: a schema field whose value becomes that core field takes its
    default from here, so each default is written once, in the core."""
    if not dataclasses.is_dataclass(cls):
        default = inspect.signature(cls).parameters[name].default
        if default is inspect.Parameter.empty:
            raise TypeError(f"{cls.__qualname__}({name}) has no default")
        return default
    for f in dataclasses.fields(cls):
        if f.name == name and f.default is not dataclasses.MISSING:
            return f.default
        if f.name == name and f.default_factory is not dataclasses.MISSING:
            return f.default_factory()
        if f.name == name:
            raise TypeError(f"{cls.__name__}.{name} has no default")
    raise AttributeError(f"{cls.__name__} has no field {name!r}")


def _takes_bool(annotation: object) -> bool:
    """True if a field's type admits a boolean (``bool``, ``bool | None``, ``Literal[True]``)."""
    if annotation is bool:
        return True
    if typing.get_origin(annotation) is typing.Literal:
        return any(isinstance(a, bool) for a in typing.get_args(annotation))
    return any(_takes_bool(a) for a in typing.get_args(annotation))


class StrictModel(BaseModel):
    """Frozen, unknown keys forbidden, no inf/nan floats (booleans: :func:`check_booleans`)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, defer_build=True)


def _bool_keys() -> frozenset[str]:
    """Names of the schema keys that take true/false (every loaded StrictModel subclass)."""
    out: set[str] = set()
    todo = list(StrictModel.__subclasses__())
    while todo:
        cls = todo.pop()
        todo += cls.__subclasses__()
        out.update(n for n, f in cls.model_fields.items() if _takes_bool(f.annotation))
    return frozenset(out)


def check_booleans(src: Source) -> None:
    """Refuse true/false (also YAML 1.1's yes/no/on/off) anywhere but under a key that takes
    a boolean: pydantic would read ``n_modes: true`` as 1 and ``f_max: yes`` as 1.0."""
    allowed = _bool_keys()

    def refused(key: object) -> bool:
        if key in allowed:
            return False
        for load in LAZY_MODELS:
            load()
        return key not in _bool_keys()

    def walk(node: object, path: KeyPath, key: object) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, (*path, k), k)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, (*path, i), key)
        elif isinstance(node, bool) and refused(key):
            word = str(node).lower()
            raise src.error(path, f"expected a number or text, got {word}: true/false (and "
                            "yes/no, on/off) are not numbers; quote text")  # fmt: skip

    walk(src.data, (), None)
