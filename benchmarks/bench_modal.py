"""Wall-time benchmark of crankfe: CLI start-up, import, model build, assembly, modal solve.

Run:  python benchmarks/bench_modal.py [--repeat N]

Every figure is the median of N runs (default 5; fewer for the refined meshes).
The model is the reference 4-cylinder crank (I4, 0/180/180/0) of the tests, free-free,
10 elastic modes.  "build (cold)" clears the in-process caches of the condensed 3D
parts first (webs and cylinder segments are condensed again); "build (warm)" reuses
them (functools.lru_cache on crankfe.core.reduction.web.condensed_web and
crankfe.core.reduction.segment.condensed_cylinder).  Refinement divides max_element_length (0.01 m)
by 10 and 100; the webs are unchanged.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # as the CLI does: one BLAS thread

import argparse  # noqa: E402
import math  # noqa: E402
import shutil  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402


def median_time(fn: Callable[[], object], repeat: int) -> tuple[float, object]:
    """Median wall time [s] of ``repeat`` calls, and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def run(cmd: list[str]) -> None:
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def cli_command() -> list[str] | None:
    """The installed console script, else ``python -m crankfe`` if it has a __main__."""
    exe = shutil.which("crankfe")
    if exe:
        return [exe]
    import importlib.util

    if importlib.util.find_spec("crankfe.__main__") is not None:
        return [sys.executable, "-m", "crankfe"]
    return None


def reference_i4():
    from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web

    web = Web(0.019, 0.080, 0.030, 0.050)
    pin = Cylinder(0.048, 0.026)
    throws = tuple(Throw(math.radians(a), pin, web, web) for a in (0.0, 180.0, 180.0, 0.0))
    journals = tuple(Cylinder(0.055, x) for x in (0.030, 0.024, 0.026, 0.024, 0.030))
    return Crankshaft(
        Material(210e9, 0.3, 7850.0),
        0.043,
        journals,
        throws,
        Cylinder(0.038, 0.050),
        Cylinder(0.085, 0.020),
    )


def fmt(t: float) -> str:
    if t < 1e-3:
        return f"{t * 1e6:8.1f} µs"
    if t < 1.0:
        return f"{t * 1e3:8.1f} ms"
    return f"{t:8.2f} s "


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs per figure (median)")
    args = ap.parse_args()
    rep = max(1, args.repeat)

    rows: list[tuple[str, str]] = []
    print(f"crankfe benchmark: python {sys.version.split()[0]}, median of {rep} runs\n")

    # --- start-up -------------------------------------------------------------------
    t_py, _ = median_time(lambda: run([sys.executable, "-c", "pass"]), rep)
    rows.append(("python -c pass (interpreter baseline)", fmt(t_py)))
    cmd = cli_command()
    if cmd is None:
        rows.append(("crankfe --help", "skipped: no CLI (console script / __main__)"))
    else:
        t_cli, _ = median_time(lambda: run([*cmd, "--help"]), rep)
        label = "crankfe --help" if len(cmd) == 1 else "python -m crankfe --help"
        rows.append((label, fmt(t_cli)))
    t_imp, _ = median_time(
        lambda: run([sys.executable, "-c", "import crankfe.core.model.build"]), rep
    )
    rows.append(("import crankfe.core.model.build (subprocess)", fmt(t_imp)))
    rows.append(("  of which the import itself", fmt(t_imp - t_py)))

    # --- reference model -------------------------------------------------------------
    from crankfe.core.dynamics.modal import ModalSettings, solve_modes
    from crankfe.core.model.assembly import assemble
    from crankfe.core.model.build import build_model
    from crankfe.core.model.supports import MeshControl, Supports
    from crankfe.core.reduction.segment import condensed_cylinder
    from crankfe.core.reduction.web import condensed_web

    crank = reference_i4()
    settings = ModalSettings(n_modes=10)

    def cold_build():
        condensed_web.cache_clear()
        condensed_cylinder.cache_clear()
        return build_model(crank, Supports(), MeshControl(0.01))

    cold_rep = max(1, min(rep, 3))
    t_cold, model = median_time(cold_build, cold_rep)
    rows.append((f"build I4, cold web cache (median of {cold_rep})", fmt(t_cold)))
    from crankfe.core.runtime.parallel import set_workers

    set_workers(2)
    t_two, model = median_time(cold_build, cold_rep)
    set_workers(1)
    rows.append(("  the same, halves and segments on 2 processes", fmt(t_two)))
    t_warm, model = median_time(lambda: build_model(crank, Supports(), MeshControl(0.01)), rep)
    rows.append(("build I4, warm web cache", fmt(t_warm)))

    width = max(len(r[0]) for r in rows) + 2
    print("start-up and build")
    print("-" * (width + 14))
    for name, value in rows:
        print(f"{name:<{width}}{value}")
    print()

    # --- refinement ------------------------------------------------------------------
    header = (
        f"{'h [m]':>8} {'beams':>6} {'DOF':>7} {'build':>11} {'assemble':>11} "
        f"{'solve':>11} {'f1 [Hz]':>9} {'asm/elem':>10} {'solve/elem':>11}"
    )
    print("free-free modal analysis, 10 elastic modes (warm web cache)")
    print("-" * len(header))
    print(header)
    for h, r in ((0.01, rep), (0.001, rep), (0.0001, max(1, min(rep, 3)))):
        t_b, model = median_time(lambda h=h: build_model(crank, Supports(), MeshControl(h)), r)
        t_a, _ = median_time(lambda m=model: assemble(m), r)
        t_s, res = median_time(lambda m=model: solve_modes(m, settings, free=True), r)
        n_el = model.n_beams
        print(
            f"{h:8.4f} {n_el:6d} {model.n_dof:7d} {fmt(t_b):>11} {fmt(t_a):>11} "
            f"{fmt(t_s):>11} {res.frequencies[0]:9.2f} {fmt(t_a / n_el):>10} "
            f"{fmt(t_s / n_el):>11}"
        )
    print("\nsolve = solve_modes (assembly + shift-invert Lanczos + post-processing).")


if __name__ == "__main__":
    main()
