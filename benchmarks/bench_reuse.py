"""A counterweight variant of the I4 web with the unchanged core kept (crankfe.core.reduction.reuse)
against the same web condensed from scratch, on one process (issue #8 §2).

The I4 web's core is kept reduced (crankfe.core.reduction.twolevel: its boundary is small), the fan
web's factored; ``--factored`` keeps the I4 web's factored too (the other form, for
comparison).

    python benchmarks/bench_reuse.py [--repeat 3] [--fan]

``--fan``: the fan web of cases/i4_fan.yaml (webs 1, 4, 5, 8: 15 mm counterweight of
radius 85 mm, half-angle 70°), its variants stepping the counterweight radius (issue #9).

Prints seconds and ratios: each figure against the import floor measured in the same run
(``python -c "import numpy, scipy.sparse.linalg, h5py"``), and variant / scratch.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import math  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from crankfe.core import craig_bampton, reuse, web  # noqa: E402
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb  # noqa: E402
from crankfe.core.runtime.parallel import set_workers  # noqa: E402

# the web of cases/i4_reference.yaml at its default mesh (t/3)
SPEC = web.WebSpec(0.019, 0.08, -0.05, 0.073, 0.043, 0.0275, 0.024, 0.012, 0.013, 0.019 / 3,
                   210e9, 0.3, 7850.0, n_modes=6, interface_degree=3)  # fmt: skip


FAN = FanWeb(0.019, 0.060, 0.033, 0.040, FanCounterweight(0.085, math.radians(70.0), 0.015))
FAN_SPEC = dataclasses.replace(SPEC, width=0.17, s_min=-0.085, s_max=0.076, shape=FAN)


def _variants(fan: bool, n: int) -> tuple[web.WebSpec, list[web.WebSpec]]:
    if not fan:
        return SPEC, [
            dataclasses.replace(SPEC, s_min=SPEC.s_min - 0.001 * (k + 1)) for k in range(n)
        ]
    cw = FAN.counterweight
    out = []
    for k in range(n):
        shape = dataclasses.replace(
            FAN, counterweight=dataclasses.replace(cw, radius=cw.radius + 0.001 * (k + 1))
        )
        out.append(dataclasses.replace(FAN_SPEC, s_min=-shape.counterweight.radius, shape=shape))
    return FAN_SPEC, out


def _timed(fn) -> float:  # type: ignore[no-untyped-def]
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--fan", action="store_true", help="the fan web of cases/i4_fan.yaml")
    ap.add_argument("--factored", action="store_true", help="keep every core factored")
    args = ap.parse_args()
    set_workers(1)
    if args.factored:
        craig_bampton._REDUCED_MAX_BOUNDARY = 0
    condense = web.condensed_web.__wrapped__
    floor = statistics.median(
        _timed(lambda: subprocess.run([sys.executable, "-c",
                                       "import numpy, scipy.sparse.linalg, h5py"], check=True))
        for _ in range(5)
    )  # fmt: skip
    spec, variants = _variants(args.fan, args.repeat)
    scratch = statistics.median(_timed(lambda v=v: condense(v)) for v in variants)
    reuse.keep_cores(2)
    base = _timed(lambda: condense(spec))
    kept = [_timed(lambda v=v: condense(v)) for v in variants]
    kind = type(next(iter(reuse._KEPT.values()))).__name__
    reuse.keep_cores(0)
    variant = statistics.median(kept)
    what = "fan web (i4_fan)" if args.fan else "I4 reference web"
    what += f", core kept as {kind}"
    print(f"{what}; load average {os.getloadavg()[0]:.2f}; one process; median of {args.repeat}")
    print(f"{'':44s}{'seconds':>9} {'x floor':>8}")
    rows = (("import floor", floor), ("web from scratch", scratch),
            ("base web, core kept", base), ("variant web, core reused", variant))  # fmt: skip
    for label, t in rows:
        print(f"{label:44s}{t:9.2f} {t / floor:8.2f}")
    print(f"{'variant / scratch':44s}{variant / scratch:9.2f}")
    assert np.isfinite(variant)


if __name__ == "__main__":
    main()
