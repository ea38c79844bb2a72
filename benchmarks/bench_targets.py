"""The issue-#8 targets, each as a ratio to the import floor measured in the same run.

    python benchmarks/bench_targets.py [--repeat 3] [--workers 2] [--fan]

Floor: ``python -c "import numpy, scipy.sparse.linalg, h5py"`` (median).  Every crankfe
command runs as a fresh process (the console script), "cold" with an empty cache
directory of its own (CRANKFE_CACHE_DIR), "warm" after a first run filled it.  The
geometry sweep is 6 variants of cases/i4_installed.yaml, each changing every web's
counterweight extent (new web geometry: a condensation per variant), cold; its rate
counts the 6 variants over the whole command's wall time; a second sweep of 6 other
variants of the same webs then runs on the cache the first left (its reduced web
cores).  Peak memory is the maximum resident set of the cold ``crankfe modal`` process.
The load average is printed: on a busy machine every figure, the floor included, is
slower.

Targets (issue #8): cold modal ≤ 6×, check ≤ 2×, cold run ≤ 12×, sweep ≥ 1 variant/s,
warm modal ≤ 2×, peak memory ≤ 250 MB.

``--fan``: the same figures on the fan-web cases (issue #9: cases/i4_fan.yaml,
cases/i4_fan_installed.yaml), the sweep stepping the radius of the four fan
counterweights (webs 1, 4, 5, 8) by 1 … 6 mm.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from _bytecode import compile_crankfe

ROOT = Path(__file__).resolve().parent.parent
FLOOR = [sys.executable, "-c", "import numpy, scipy.sparse.linalg, h5py"]

SWEEP = """\
name: counterweight extent steps (benchmark)
base_case: {base}
target: J2
load_case: LC3
variants:
{variants}
"""


def crankfe() -> list[str]:
    exe = shutil.which("crankfe")
    return [exe] if exe else [sys.executable, "-m", "crankfe.cli"]


def timed(cmd: list[str], env: dict[str, str]) -> tuple[float, int]:
    """Wall time [s] and peak resident memory [kB] of one run of ``cmd``."""
    wrapper = (
        "import resource, subprocess, sys, time; t = time.perf_counter(); "
        "r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE); "
        "dt = time.perf_counter() - t; "
        "sys.exit(r.stderr.decode()[-2000:]) if r.returncode else None; "
        "print(dt, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    out = subprocess.run(
        [sys.executable, "-c", wrapper, *cmd], env=env, capture_output=True, text=True, check=True
    )
    dt, rss = out.stdout.split()
    return float(dt), int(rss)


def median(
    cmd: list[str], env: dict[str, str], repeat: int, fresh_cache: bool
) -> tuple[float, int]:
    times, peak = [], 0
    for _ in range(repeat):
        if fresh_cache:
            shutil.rmtree(env["CRANKFE_CACHE_DIR"], ignore_errors=True)
        t, rss = timed(cmd, env)
        times.append(t)
        peak = max(peak, rss)
    return statistics.median(times), peak


def sweep_file(folder: Path, fan: bool = False, first: int = 1) -> Path:
    """The 6-variant sweep file, steps ``first`` … ``first`` + 5 mm."""
    steps = range(first, first + 6)
    if fan:
        variants = "\n".join(
            f"  - name: radius+{k}mm\n    change: [{{webs: [1, 4, 5, 8], "
            f"counterweight: {{radius_change: {k} mm}}}}]"
            for k in steps
        )
    else:
        variants = "\n".join(
            f"  - name: extent+{k}mm\n    change: [{{counterweight_extent: {k} mm}}]" for k in steps
        )
    path = folder / f"extent_sweep_{first}.yaml"
    base = ROOT / "cases" / ("i4_fan_installed.yaml" if fan else "i4_installed.yaml")
    path.write_text(SWEEP.format(base=base, variants=variants))
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (median)")
    ap.add_argument("--workers", type=int, default=2, help="sweep worker processes")
    ap.add_argument("--fan", action="store_true", help="the fan-web cases (issue #9)")
    args = ap.parse_args()
    rep = max(1, args.repeat)
    tmp = Path(tempfile.mkdtemp(prefix="crankfe-bench-"))
    env = {**os.environ, "CRANKFE_CACHE_DIR": str(tmp / "cache")}
    cli = crankfe()
    stem = ("i4_fan", "i4_fan_installed") if args.fan else ("i4_reference", "i4_installed")
    ref, installed = (ROOT / "cases" / f"{name}.yaml" for name in stem)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs; median of {rep}")
    print(compile_crankfe())

    floor, _ = median(FLOOR, env, max(rep, 5), False)
    rows = [("import floor (numpy, scipy.sparse.linalg, h5py)", floor, 1.0, "")]

    def add(label: str, seconds: float, target: str) -> None:
        rows.append((label, seconds, seconds / floor, target))

    t_check, _ = median([*cli, "check", str(ref)], env, rep, True)
    add(f"crankfe check cases/{ref.name}", t_check, "<= 2x")
    modal = [*cli, "modal", str(ref), "--out", str(tmp / "out")]
    t_cold, rss = median(modal, env, rep, True)
    add("crankfe modal, cold (empty cache)", t_cold, "<= 6x")
    t_warm, _ = median(modal, env, rep, False)
    add("crankfe modal, warm cache", t_warm, "<= 2x")
    t_run, _ = median([*cli, "run", str(installed), "--out", str(tmp / "out")], env, 1, True)
    add(f"crankfe run cases/{installed.name}, cold", t_run, "<= 12x")
    sweep = [*cli, "sweep", str(sweep_file(tmp, args.fan)), "--out", str(tmp / "sweep"),
             "--workers", str(args.workers)]  # fmt: skip
    shutil.rmtree(tmp / "sweep", ignore_errors=True)
    t_sweep, _ = median(sweep, env, 1, True)
    # 6 other variants of the same webs, the cache as the first sweep left it
    again = [*cli, "sweep", str(sweep_file(tmp, args.fan, 7)), "--out", str(tmp / "sweep2"),
             "--workers", str(args.workers)]  # fmt: skip
    t_again, _ = median(again, env, 1, False)

    width = max(len(r[0]) for r in rows) + 2
    print(f"{'':{width}}{'seconds':>9} {'x floor':>8}  target")
    for label, seconds, ratio, target in rows:
        print(f"{label:<{width}}{seconds:9.2f} {ratio:8.2f}  {target}")
    print(f"{'geometry sweep, 6 variants, cold, ' + str(args.workers) + ' workers':<{width}}"
          f"{t_sweep:9.2f} {6 / t_sweep:8.2f}  variants/s (>= 1)")  # fmt: skip
    print(f"{'  then 6 new variants of the same webs, warm cache':<{width}}"
          f"{t_again:9.2f} {6 / t_again:8.2f}  variants/s")  # fmt: skip
    print(f"{'peak memory, cold crankfe modal':<{width}}{rss / 1024:9.0f} MB        (<= 250 MB)")
    print(f"load average after {os.getloadavg()[0]:.2f}")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
