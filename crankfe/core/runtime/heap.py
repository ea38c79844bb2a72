"""The C heap of a study's processes: large blocks mapped apart, freed memory given back.

A study evaluates many designs in each process, and each design allocates and frees some
100 MB of arrays between a few hundred kB and ~10 MB (element matrices, a coupled web
half's system and factor).  glibc serves a block above its mmap threshold with a mapping
of its own, returned to the system when freed, and a smaller one from the heap, where
freed blocks stay resident until reused; the threshold starts at 128 kB and rises to
each freed mapped block's size (up to 32 MB), so after a few designs most of them come
from the heap and its freed holes add to every process's peak.  A fixed threshold of
:data:`MMAP_THRESHOLD` keeps the large ones mapped (mallopt(3), M_MMAP_THRESHOLD).
Measured on a cold ``crankfe optimize cases/optimize_fan.yaml --workers 2`` (issue 22
§5), set when the study starts: the process tree's peak 430 → 352 MB PSS, 49.9 → 49.8 s;
a threshold of 128 kB gave 356 MB but took 68.6 s (every mid-size array a fresh mapping
to fault in), 4 MB gave 409 MB.  Its cost is the base case's core reduction, whose
13 MB column chunks are faulted in afresh each time (one process: 19 s instead of
13–15 s, 2.0 M minor faults instead of 0.4 M; ~2 s of the cold run's wall); set only
when the workers fork, after the base case, it left the tree's peak at 413 MB (the
workers' designs peaked ~35 MB higher each).  Elsewhere than glibc both functions do
nothing.
"""

from __future__ import annotations

import contextlib
import ctypes
import sys

__all__ = ["MMAP_THRESHOLD", "map_large_blocks", "trim_heap"]

MMAP_THRESHOLD = 1 << 20  # bytes
_M_MMAP_THRESHOLD = -3  # glibc's mallopt parameter


def _libc() -> ctypes.CDLL | None:
    if not sys.platform.startswith("linux"):
        return None
    try:
        return ctypes.CDLL(None)
    except OSError:
        return None


def map_large_blocks() -> None:
    """Serve blocks of :data:`MMAP_THRESHOLD` or more by mappings of their own from now
    on, in this process and the ones it forks (a process-wide setting: glibc's adaptive
    threshold stays off for the rest of the process)."""
    libc = _libc()
    with contextlib.suppress(AttributeError):
        if libc is not None:
            libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)


def trim_heap() -> None:
    """Give freed heap back to the system (glibc ``malloc_trim``): a web's condensation
    leaves some 100 MB of freed temporaries resident otherwise (measured on the fan I4:
    446 → 331 MB after one new counterweight), which a study's next variant need not
    reuse."""
    libc = _libc()
    with contextlib.suppress(AttributeError):
        if libc is not None:
            libc.malloc_trim(0)
