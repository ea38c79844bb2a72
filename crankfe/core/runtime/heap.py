"""The C heap of a study's processes: freed memory given back after each design.

A study evaluates many designs in each process, and each design allocates and frees
some 100 MB of arrays (element matrices, a coupled web half's system and factor).

Measured and not kept (issue 22 §5, a cold ``crankfe optimize cases/optimize_fan.yaml
--workers 2``): glibc serves a block above its mmap threshold by a mapping of its own,
given back when freed, and the threshold rises from 128 kB to each freed mapped block's
size (up to 32 MB), so after a few designs most arrays come from the heap, whose freed
holes add to each process's peak.  A fixed threshold of 1 MB (``mallopt``, or the
environment variable ``MALLOC_MMAP_THRESHOLD_=1048576``) took the process tree's peak
from ~440 to 352–371 MB PSS, but every design's arrays were then faulted in afresh
(3.6 M minor faults instead of 0.4 M over 25 designs): 20–30 % more CPU a design
(1.07–1.24 → 1.44–1.64 s, one process, interleaved runs), the base case's core
reduction 13–15 → 19 s; 4 MB: +12 % a design, 409 MB; 128 kB: 356 MB, 68.6 s cold.  A
user short of memory can set the variable; crankfe does not, for the speed.  Elsewhere
than glibc :func:`trim_heap` does nothing.
"""

from __future__ import annotations

import contextlib
import ctypes
import sys

__all__ = ["trim_heap"]


def trim_heap() -> None:
    """Give freed heap back to the system (glibc ``malloc_trim``): a web's condensation
    leaves some 100 MB of freed temporaries resident otherwise (measured on the fan I4:
    446 → 331 MB after one new counterweight), which a study's next variant need not
    reuse."""
    if not sys.platform.startswith("linux"):
        return
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).malloc_trim(0)
