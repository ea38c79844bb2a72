"""Wall time of ``crankfe check`` against the import floor of the numerical stack.

Run:  python benchmarks/bench_check.py [--repeat N] [CASE]

Prints the median of N runs (default 7) of

* ``python -m crankfe.cli check CASE`` (default cases/i4_reference.yaml), run from the
  repository root so that this checkout's crankfe is imported, and
* ``python -c "import numpy, scipy.sparse.linalg, h5py"``, the floor no crankfe
  command that reads a case can go below,

and their ratio (target: at most 2).  ``check`` runs BLAS on one thread (crankfe.cli
sets OPENBLAS_NUM_THREADS etc. to 1 unless already set), which also makes the numpy
import itself faster, so the floor is timed that way too and a second ratio given.
The commands alternate, so a load that comes and goes on the machine hits all alike.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from _bytecode import compile_crankfe

ROOT = Path(__file__).resolve().parent.parent
FLOOR = [sys.executable, "-c", "import numpy, scipy.sparse.linalg, h5py"]
ONE_THREAD = {v: "1" for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}


def wall(cmd: list[str], env: dict[str, str] | None = None) -> float:
    """Wall time [s] of one run of ``cmd`` from the repository root (must succeed)."""
    full = None if env is None else {**os.environ, **env}
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL, env=full)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="?", default="cases/i4_reference.yaml")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    check = [sys.executable, "-m", "crankfe.cli", "check", args.case]
    compiled = compile_crankfe()
    wall(check)  # warm the file cache
    wall(FLOOR)
    t_check: list[float] = []
    t_floor: list[float] = []
    t_floor1: list[float] = []
    for _ in range(args.repeat):
        t_check.append(wall(check))
        t_floor.append(wall(FLOOR))
        t_floor1.append(wall(FLOOR, ONE_THREAD))
    c, f, f1 = (statistics.median(t) for t in (t_check, t_floor, t_floor1))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"crankfe check {args.case}: {c:.3f} s  (median of {args.repeat})")
    print(f"import numpy, scipy.sparse.linalg, h5py: {f:.3f} s  (one BLAS thread: {f1:.3f} s)")
    print(f"ratio {c / f:.2f}  (to the one-thread floor {c / f1:.2f}; target <= 2)")
    print(f"load average {load:.2f} on {os.cpu_count()} CPUs; {compiled}")


if __name__ == "__main__":
    main()
