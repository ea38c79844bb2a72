"""Run-up benchmark (issue 10): 200 speeds × 24 orders of cases/i4_runup.yaml after the
modes, against the import floor measured in the same run.

    python benchmarks/bench_runup.py [--repeat 3]

Floor: ``python -c "import numpy, scipy.sparse.linalg, h5py"`` (median of 5, a fresh
process each).  The run-up itself runs in this process after the model and its modes
(built once, not timed): every quantity at every journal, LC3 (gas + reactions + inertia
forces), 800 … 5775 rpm by 25 rpm, orders 0.5 … 12.  Target: ≤ 2 s.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parent.parent
FLOOR = [sys.executable, "-c", "import numpy, scipy.sparse.linalg, h5py"]


def floor_seconds(repeat: int) -> float:
    """Median wall time of a fresh interpreter importing numpy, scipy, h5py."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(FLOOR, check=True)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="timed run-ups (median)")
    args = ap.parse_args()
    from crankfe.core.dynamics.loads import Runup
    from crankfe.core.model.assembly import assemble
    from crankfe.core.model.build import build_model
    from crankfe.io.case import load_case
    from crankfe.studies.runup import run_runup, runup_modes

    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    floor = floor_seconds(5)
    case = load_case(ROOT / "cases" / "i4_runup.yaml")
    loads = dataclasses.replace(case.load_cases, runup=Runup(800.0, 5775.0, 25.0, "LC3"))
    case = dataclasses.replace(case, load_cases=loads)
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    mats = assemble(model)
    modes = runup_modes(model, loads, case.free)
    times = []
    for _ in range(max(1, args.repeat)):
        t = time.perf_counter()
        study = run_runup(case, model, mats, modes)
        times.append(time.perf_counter() - t)
    t_run = statistics.median(times)
    n = f"{study.rpm.size} speeds × {study.orders.size} orders"
    print(f"import floor                     {floor:7.3f} s   1.00x")
    print(f"run-up after the modes, {n}  {t_run:7.3f} s  {t_run / floor:5.2f}x  (target <= 2 s)")
    print(f"modes: {modes.frequencies.size} below {modes.frequencies.max():.0f} Hz; "
          f"load average after {os.getloadavg()[0]:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
