"""The output location, checked before any work: ``--out`` must be a directory crankfe can
create and write in, so a bad path fails in a second, not after the analysis."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["out_problem"]


def _existing_ancestor(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (as anything)."""
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def out_problem(out: Path) -> str | None:
    """What is wrong with ``out`` as an output directory, or None.

    An existing file, a path below a file, a folder without write permission (probed
    by creating and removing a file, so it also holds for read-only file systems)."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        return "is an existing file, not a directory: choose another --out"
    base = _existing_ancestor(out.absolute())
    if not base.is_dir():
        return f"{base} is a file: no directory can be created below it"
    probe = base / f".crankfe-probe-{os.getpid()}"
    try:
        probe.touch(exist_ok=False)
    except OSError as exc:
        what = exc.strerror or type(exc).__name__
        return f"cannot write in {base} ({what}): choose another --out"
    probe.unlink(missing_ok=True)
    return None
