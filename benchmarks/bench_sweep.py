"""Sweep throughput on the installed I4 (issue #4 §6): variants per second with 1 and 2
local workers, and the cost split per variant (build, solve, response).

    python benchmarks/bench_sweep.py [--variants 40]

"fast" variants change only added counterweight masses (the condensed webs come from the
per-process cache); "slow" variants change a web's counterweight extent, which
re-condenses that web (first use of each new web geometry in each process).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from crankfe.io.results_firing import SweepStore  # noqa: E402
from crankfe.io.sweep_plan import load_plan  # noqa: E402
from crankfe.studies import sweep as sw  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def _plan(kind: str, n: int, offset: int = 0) -> sw.SweepPlan:
    base = load_plan(ROOT / "cases" / "counterweights.yaml")
    if kind == "fast":
        changes = [(sw.Change((1, 4, 5, 8), 0.01 * (k + 1), 0.06),) for k in range(n)]
    else:
        de = [0.0005 * (k + 1 + offset) for k in range(n)]
        changes = [(sw.Change((), counterweight_extent=d),) for d in de]
    named = [sw.Variant(f"{kind}{k}", c) for k, c in enumerate(changes)]
    variants = (sw.Variant("original"), *named)
    return sw.SweepPlan(**{**base.__dict__, "variants": variants})


def _run(plan: sw.SweepPlan, workers: int) -> tuple[float, sw.SweepResult]:
    with tempfile.TemporaryDirectory() as tmp:
        store = SweepStore(Path(tmp) / "bench.h5", {})
        t = time.perf_counter()
        res = sw.run_sweep(plan, store, workers=workers)
        return time.perf_counter() - t, res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=40)
    ap.add_argument("--slow", type=int, default=4, help="web-geometry variants")
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    sw.context(_plan("fast", 1))
    _run(_plan("fast", 2), 1)  # warm the web cache of the parent (workers fork from it)
    print(f"{'kind':6} {'workers':>7} {'variants':>8} {'seconds':>8} {'variants/s':>10} "
          f"{'build ms':>9} {'solve ms':>9} {'response ms':>11}")  # fmt: skip
    for kind, n in (("fast", args.variants), ("slow", args.slow)):
        for workers in (1, 2):
            # new web extents for every run: no condensation is reused from an earlier run
            seconds, res = _run(_plan(kind, n, offset=10 * workers), workers)
            rows = [r for r in res.rows if r.ok]
            b, s, r = (1e3 * np.mean([getattr(x, a) for x in rows])
                       for a in ("t_build", "t_solve", "t_response"))  # fmt: skip
            print(f"{kind:6} {workers:7d} {len(res.rows):8d} {seconds:8.2f} "
                  f"{len(res.rows) / seconds:10.1f} {b:9.1f} {s:9.1f} {r:11.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
