"""A pydantic validation error of a case (or sweep, optimisation) file as one
:class:`~crankfe.io.errors.CaseError` on the key the user wrote: its line, its key path
(union tags and pydantic's type names dropped) and a message that says what is wrong
(an unknown key with the known one it may mean, a missing key with what to add)."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from . import schema as s

if TYPE_CHECKING:
    from pydantic_core import ErrorDetails

    from .errors import CaseError
    from .yamlsrc import KeyPath, Source

__all__ = ["schema_error"]


def _tags(err: ErrorDetails) -> str:
    """The allowed values of a tagged union's 'type' key, from pydantic's error."""
    tags = re.findall(r"'([^']+)'", str(err.get("ctx", {}).get("expected_tags", "")))
    return " or ".join(repr(t) for t in tags) if tags else "see docs/case-format.md"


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
