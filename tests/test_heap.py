"""The study processes' C heap (crankfe.core.runtime.heap): large blocks mapped apart.

Reference: glibc's documented malloc behaviour (mallopt(3): "M_MMAP_THRESHOLD ... the
lower limit for allocation requests that are satisfied using mmap"; the dynamic threshold
rises to the size of a freed mapped block; mallinfo2(3): hblkhd, the bytes in mapped
blocks).  Each case runs in a fresh interpreter: the setting is process-wide.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc only")

_PROBE = """
import ctypes, sys
import numpy as np
from crankfe.core.runtime import heap

class Info(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in
                ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks",
                 "uordblks", "fordblks", "keepcost")]

libc = ctypes.CDLL(None)
libc.mallinfo2.restype = Info
if sys.argv[1] == "mapped":
    heap.map_large_blocks()
big = np.ones(20 * 2**20 // 8)  # mapped (above the default threshold), then freed:
del big                          # glibc's dynamic threshold rises to 20 MB
before = libc.mallinfo2().hblkhd
block = np.ones(5 * 2**20 // 8)  # 5 MB: from the heap, unless mapped
print((libc.mallinfo2().hblkhd - before) / 2**20)
"""


def _mapped_mb(mode: str) -> float:
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(_PROBE), mode],
                         capture_output=True, text=True, check=True)  # fmt: skip
    return float(out.stdout.strip())


def test_a_5_mb_block_is_mapped_after_map_large_blocks_and_not_before() -> None:
    """After a 20 MB block was freed, glibc's adaptive threshold serves a 5 MB block from
    the heap (where its memory stays resident once freed); with map_large_blocks it is a
    mapping of its own (≥ 5 MB more in mapped blocks), given back when freed."""
    assert _mapped_mb("default") < 1.0
    assert _mapped_mb("mapped") >= 5.0
