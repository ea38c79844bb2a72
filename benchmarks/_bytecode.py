"""Compile crankfe's bytecode before timing, as ``pip install`` does.

An editable checkout run with ``PYTHONDONTWRITEBYTECODE=1`` (this machine's image sets
it) never writes ``__pycache__``: every crankfe process then compiles its ~80 modules
from source, 50–95 ms per command here, which an installed package never pays.  The
benchmarks measure what a user runs, so they compile first (``compileall`` writes the
files whatever that variable says; ``__pycache__/`` is git-ignored).
"""

from __future__ import annotations

import compileall
import importlib.util
from pathlib import Path


def compile_crankfe() -> str:
    """Compile the imported crankfe package in place; one line saying so."""
    spec = importlib.util.find_spec("crankfe")
    assert spec is not None and spec.origin is not None
    package = Path(spec.origin).parent
    ok = compileall.compile_dir(package, quiet=1)
    return f"bytecode of {package} compiled ({'ok' if ok else 'with errors'})"
