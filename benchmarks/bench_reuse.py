"""A counterweight variant of the I4 web with the unchanged core kept (crankfe.core.reuse)
against the same web condensed from scratch, on one process (issue #8 §2).

    python benchmarks/bench_reuse.py [--repeat 3]

Prints seconds and ratios: each figure against the import floor measured in the same run
(``python -c "import numpy, scipy.sparse.linalg, h5py"``), and variant / scratch.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from crankfe.core import reuse, web  # noqa: E402
from crankfe.core.parallel import set_workers  # noqa: E402

# the web of cases/i4_reference.yaml at its default mesh (t/3)
SPEC = web.WebSpec(0.019, 0.08, -0.05, 0.073, 0.043, 0.0275, 0.024, 0.012, 0.013, 0.019 / 3,
                   210e9, 0.3, 7850.0, n_modes=6, interface_degree=3)  # fmt: skip


def _timed(fn) -> float:  # type: ignore[no-untyped-def]
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    set_workers(1)
    condense = web.condensed_web.__wrapped__
    floor = statistics.median(
        _timed(lambda: subprocess.run([sys.executable, "-c",
                                       "import numpy, scipy.sparse.linalg, h5py"], check=True))
        for _ in range(5)
    )  # fmt: skip
    variants = [dataclasses.replace(SPEC, s_min=SPEC.s_min - 0.001 * (k + 1))
                for k in range(args.repeat)]  # fmt: skip
    scratch = statistics.median(_timed(lambda v=v: condense(v)) for v in variants)
    reuse.keep_cores(2)
    base = _timed(lambda: condense(SPEC))
    kept = [_timed(lambda v=v: condense(v)) for v in variants]
    reuse.keep_cores(0)
    variant = statistics.median(kept)
    print(f"load average {os.getloadavg()[0]:.2f}; one process; median of {args.repeat}")
    print(f"{'':44s}{'seconds':>9} {'x floor':>8}")
    rows = (("import floor", floor), ("web from scratch", scratch),
            ("base web, core kept", base), ("variant web, core reused", variant))  # fmt: skip
    for label, t in rows:
        print(f"{label:44s}{t:9.2f} {t / floor:8.2f}")
    print(f"{'variant / scratch':44s}{variant / scratch:9.2f}")
    assert np.isfinite(variant)


if __name__ == "__main__":
    main()
