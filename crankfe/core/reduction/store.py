"""Condensed 3D parts kept between runs (the command line's cache, ``crankfe --cache-dir``).

Condensing a web takes seconds; the beam model then solves in milliseconds.  A store
keeps the condensed (K, M) of every web and segment keyed by its exact specification
and a hash of the source of the formulation, so a changed geometry, mesh or model
never reuses old matrices.  The core keeps no store of its own: the command line
installs one (:func:`crankfe.io.webcache.setup_cache`, on by default), a library user
calls :func:`use_store`.  Within a process the condensation functions are also
``lru_cache``d.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Mapping
from functools import lru_cache
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "ArrayStore",
    "WebStore",
    "active_store",
    "condensed",
    "formulation_digest",
    "formulation_modules",
    "formulation_sources",
    "keep_arrays",
    "lookup",
    "remember",
    "spec_key",
    "stored_arrays",
    "use_store",
]

# the condensation lives in this room; the key covers it and every core module it imports
_ROOTS = "crankfe.core.reduction"
_IMPORT = re.compile(
    rb"^[ \t]*(?:from[ \t]+(crankfe\.core(?:\.\w+)*)[ \t]+import[ \t]+\(?([\w, \t]*)"
    rb"|import[ \t]+(crankfe\.core(?:\.\w+)+))",
    re.M,
)


class WebStore(Protocol):
    """Somewhere condensed parts are kept between runs (see crankfe.io.webcache).

    Neither method may raise: a store that cannot be read is a miss, one that cannot
    be written keeps nothing.
    """

    def get(self, key: str) -> tuple[np.ndarray, np.ndarray] | None:
        """The (K, M) stored under ``key``, or None."""
        ...

    def put(self, key: str, K: np.ndarray, M: np.ndarray) -> None:
        """Keep (K, M) under ``key`` (best effort)."""
        ...


class ArrayStore(WebStore, Protocol):
    """A store that also keeps named arrays (a sweep's reduced web cores,
    :func:`stored_arrays`); neither method may raise."""

    def get_arrays(self, key: str, names: tuple[str, ...]) -> dict[str, np.ndarray] | None:
        """Exactly the arrays ``names`` stored under ``key``, or None."""
        ...

    def put_arrays(self, key: str, named: Mapping[str, np.ndarray]) -> None:
        """Keep the arrays ``named`` under ``key`` (best effort)."""
        ...


_STORE: list[WebStore] = []


def use_store(store: WebStore | None) -> None:
    """Keep condensed parts in ``store`` (None: in this process only)."""
    _STORE.clear()
    if store is not None:
        _STORE.append(store)


def active_store() -> WebStore | None:
    """The store in use (None: in this process only)."""
    return _STORE[0] if _STORE else None


@lru_cache(maxsize=1)
def _core_files() -> dict[str, str]:
    """Module name → source file of every ``crankfe.core`` module (a package: its
    ``__init__.py``), found by walking the folder."""
    core = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    top = os.path.dirname(os.path.dirname(core))  # the folder holding crankfe/
    out = {}
    for folder, _, files in os.walk(core):
        for f in files:
            if f.endswith(".py"):
                path = os.path.join(folder, f)
                name = os.path.relpath(path, top)[:-3].replace(os.sep, ".")
                out[name.removesuffix(".__init__")] = path
    return out


def formulation_sources(roots: str = _ROOTS) -> dict[str, bytes]:
    """The source of every core module whose code can shape a condensed part: the
    package ``roots`` and its modules and, transitively, every ``crankfe.core`` module
    they import, at module level or inside a function (core imports itself by absolute
    name, which ``tests/test_house.py`` keeps true), so no list is kept by hand."""
    files = _core_files()
    todo = [n for n in files if n == roots or n.startswith(roots + ".")]
    found: dict[str, bytes] = {}
    while todo:
        name = todo.pop()
        if name in found or name not in files:
            continue
        with open(files[name], "rb") as fh:
            found[name] = source = fh.read()
        for m in _IMPORT.finditer(source):
            module = (m.group(1) or m.group(3)).decode()
            todo.append(module)
            names = (m.group(2) or b"").decode().replace("(", "").split(",")
            todo.extend(f"{module}.{n.split()[0]}" for n in names if n.split())
    return found


def formulation_modules(roots: str = _ROOTS) -> list[str]:
    """The names of the modules of :func:`formulation_sources`, sorted."""
    return sorted(formulation_sources(roots))


def formulation_digest(sources: Mapping[str, bytes]) -> str:
    """SHA-256 (16 hex digits) of module names and sources, in name order."""
    import hashlib

    h = hashlib.sha256()
    for name in sorted(sources):
        h.update(name.encode() + b"\0" + sources[name] + b"\0")
    return h.hexdigest()[:16]


@lru_cache(maxsize=1)
def _formulation_hash() -> str:
    """The digest of the condensation's code (:func:`formulation_sources`)."""
    return formulation_digest(formulation_sources())


def spec_key(spec: Any) -> str:
    """Stable key of a part: its kind, exact specification and the formulation's hash."""
    import hashlib

    values = [getattr(spec, f) for f in spec.__dataclass_fields__]
    # numbers as floats; a web's shape (a frozen dataclass of floats) by its exact repr
    text = repr(tuple(float(v) if isinstance(v, int | float) else repr(v)
                      for v in values if v is not None))  # fmt: skip
    raw = f"{_formulation_hash()}|{type(spec).__name__}|{text}{_method(spec)}"
    return hashlib.sha256(raw.encode()).hexdigest()[:32]


def _method(spec: Any) -> str:
    """The part's own addition to its key (``spec.key_tag()``, e.g. a web condensed in a
    sweep), so the store keys parts without knowing their types."""
    tag = getattr(spec, "key_tag", None)
    return tag() if callable(tag) else ""


_MEMO: dict[Any, tuple[np.ndarray, np.ndarray]] = {}  # parts condensed by a forked child
_MEMO_SIZE = 64


def remember(spec: Any, K: np.ndarray, M: np.ndarray) -> None:
    """Keep a part condensed elsewhere (a forked child) for later builds in this process."""
    if len(_MEMO) >= _MEMO_SIZE:
        _MEMO.pop(next(iter(_MEMO)))
    K.setflags(write=False)
    M.setflags(write=False)
    _MEMO[(spec, _method(spec))] = (K, M)


def lookup(spec: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """(K, M) of a part from this process's memory or the store, or None."""
    if (spec, _method(spec)) in _MEMO:
        return _MEMO[(spec, _method(spec))]
    return _STORE[0].get(spec_key(spec)) if _STORE else None


def condensed(
    spec: Any, condense: Callable[[Any], tuple[np.ndarray, np.ndarray]]
) -> tuple[np.ndarray, np.ndarray]:
    """(K, M) of a part: from this process's memory or the store when one is in use
    and has it, else ``condense(spec)`` (and put in the store)."""
    hit = lookup(spec)
    if hit is not None:
        return hit
    K, M = condense(spec)
    if _STORE:
        _STORE[0].put(spec_key(spec), K, M)
    return K, M


def arrays_key(kind: str, parts: tuple[Any, ...]) -> str:
    """Stable key of named arrays of ``kind`` identified by ``parts`` (bytes as they are,
    arrays by dtype, shape and content, anything else by its repr) and the formulation's
    hash."""
    import hashlib

    h = hashlib.sha256(f"{_formulation_hash()}|{kind}".encode())
    for p in parts:
        if isinstance(p, bytes):
            raw = p
        elif hasattr(p, "dtype"):  # an array
            raw = f"{p.dtype.str}{p.shape}".encode() + p.tobytes()
        else:
            raw = repr(p).encode()
        h.update(b"|" + raw)
    return h.hexdigest()[:32]


def stored_arrays(
    kind: str, parts: tuple[Any, ...], names: tuple[str, ...]
) -> dict[str, np.ndarray] | None:
    """The arrays ``names`` kept by :func:`keep_arrays` under (kind, parts) in the store
    in use, or None (no store, a store that keeps only (K, M), a miss)."""
    get = getattr(_STORE[0], "get_arrays", None) if _STORE else None
    return get(arrays_key(kind, parts), names) if get is not None else None


def keep_arrays(kind: str, parts: tuple[Any, ...], named: Mapping[str, np.ndarray]) -> None:
    """Keep ``named`` in the store in use, if it keeps named arrays (best effort)."""
    put = getattr(_STORE[0], "put_arrays", None) if _STORE else None
    if put is not None:
        put(arrays_key(kind, parts), named)
