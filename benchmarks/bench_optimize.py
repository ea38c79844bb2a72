"""Optimisation speed and memory on the installed fan I4 (issue 22 §5).

    python benchmarks/bench_optimize.py [--evaluations 12] [--skip-cold] [--skip-sweep]

* rate: new counterweight designs (radius, half-angle on webs 1, 4, 5, 8; 2 × the
  population, more than ``reuse.MANY_USES``: the fan web's cores kept reduced) evaluated
  per second on 2 forked workers (the base case's condensed webs in the cache), after
  the first new design (which reduces the web cores, unless the store holds them); new
  designs of another seed (the cores from the store: what a user's next optimisation
  sees); the same designs again without their record (each new web served by the cache
  of condensed parts: memoisation); the record replayed;
* cold: ``crankfe optimize cases/optimize_fan.yaml --workers 2`` with an empty cache
  directory, wall time;
* memory: the peak resident memory of the optimisation's process tree and of a
  56-variant fan sweep (7 radii × 8 half-angles, ``crankfe sweep --workers 2``, on the
  cold run's cache: its base webs and cores warm, every variant new), the sum
  over the parent and its workers sampled every 0.05 s from /proc (Linux), with each
  process's own peak (``ru_maxrss``).

Every figure is printed with the load average, which on a shared machine says how far
from an idle one it was measured.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import threading  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
FAN = ROOT / "cases" / "optimize_fan.yaml"


def _load() -> str:
    return f"load {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"


def _cpu() -> float:
    """CPU seconds of this process and its reaped children (the workers), user + system."""
    import resource

    me, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _tree_cpu() -> float:
    """CPU seconds so far of this process and its descendants, live ones included (Linux
    /proc: utime + stime + the reaped children's, fields 14–17 of ``stat``); NaN elsewhere.
    The pool's workers are alive until the study ends, so ``_cpu`` sees them only then."""
    tick = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
    total = 0
    for p in _family(os.getpid()):
        try:
            with open(f"/proc/{p}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += sum(int(x) for x in fields[11:15])  # utime stime cutime cstime
        except (OSError, ValueError):
            if p == os.getpid():
                return float("nan")
    return total / tick


def _family(pid: int) -> list[int]:
    """``pid`` and its descendants alive now (Linux /proc), parents first."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        try:
            with open(f"/proc/{p}/task/{p}/children") as f:
                todo += [int(c) for c in f.read().split()]
        except OSError:
            continue
    return out


def _timed(problem: object, out: str) -> tuple[int, list[float]]:
    """(evaluations, the time each finished, the first the base case's), 2 workers; prints
    the CPU time a design cost (all processes: on a loaded machine the steadier figure),
    with and without the base case's (its webs and, on a cold cache, the cores)."""
    import crankfe

    stamps: list[float] = []
    cpu: list[float] = []

    def seen(_: object) -> None:
        stamps.append(time.perf_counter())
        cpu.append(_tree_cpu())

    c0 = _cpu()
    res = crankfe.optimize(problem, out, workers=2, on_evaluation=seen)
    n = len(res.run.evaluations)
    after = (cpu[-1] - cpu[0]) / max(1, n - 1)
    print(f"  ({n - 1} designs after the base: {(_cpu() - c0) / max(1, n - 1):.2f} s CPU each, "
          f"every process, the base case's and the core reductions included; "
          f"{after:.2f} s each from the base case's end)")  # fmt: skip
    return n, stamps


def rate(n: int, seed: int) -> None:
    """New designs per second on 2 workers after the base case (the first new one, in
    the parent, reduces the web cores unless the store holds them), a second seed's new
    designs (the cores from the store), then the same designs again, then replays."""
    import crankfe
    from crankfe.core.model.design import SearchSettings
    from crankfe.io.webcache import setup_cache

    setup_cache(None, None, False)  # the user's cache (or CRANKFE_CACHE_DIR): warm
    problem = crankfe.load_optimize(FAN)
    search = SearchSettings(seed=seed, population=n, generations=1, local="none")
    problem = dataclasses.replace(problem, search=search)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        count, stamps = _timed(problem, tmp)
        t1 = time.perf_counter()
        new = count - 1
        first, rest = stamps[1] - stamps[0], stamps[-1] - stamps[1]
        print(f"rate: base case {stamps[0] - t0:.1f} s, first new design {first:.1f} s, then "
              f"{new - 1} new designs in {rest:.1f} s: {(new - 1) / rest:.2f} evaluations/s on "
              f"2 workers ({_load()})")  # fmt: skip
        other = dataclasses.replace(problem, search=dataclasses.replace(search, seed=seed + 1000))
        with tempfile.TemporaryDirectory() as fresh:  # new designs, the cores kept in the store
            count, stamps = _timed(other, fresh)
            print(f"new designs of another seed (web cores from the store): {count - 1} in "
                  f"{stamps[-1] - stamps[0]:.1f} s: {(count - 1) / (stamps[-1] - stamps[0]):.2f}"
                  f" evaluations/s on 2 workers ({_load()})")  # fmt: skip
        with tempfile.TemporaryDirectory() as fresh:  # no record: the part cache serves
            count, stamps = _timed(problem, fresh)
            span = stamps[-1] - stamps[0]
            print(f"warm part cache: the same {new} designs again, no record: "
                  f"{new / span:.2f} evaluations/s on 2 workers ({_load()})")  # fmt: skip
        t2 = time.perf_counter()
        again = crankfe.optimize(problem, tmp, workers=2)
        t3 = time.perf_counter()
        print(f"replay: {len(again.run.evaluations)} recorded evaluations served in "
              f"{t3 - t2:.2f} s, the first run {t1 - t0:.1f} s ({_load()})")  # fmt: skip


def _tree(pid: int) -> tuple[int, int]:
    """(RSS, PSS) [kB] of ``pid`` and its descendants (Linux /proc): RSS counts a page
    the forked workers share with the parent in each of them, PSS shares it out."""
    rss = pss = 0
    for p in _family(pid):
        try:
            with open(f"/proc/{p}/status") as f:
                rss += next(int(x.split()[1]) for x in f if x.startswith("VmRSS:"))
            with open(f"/proc/{p}/smaps_rollup") as f:
                pss += next(int(x.split()[1]) for x in f if x.startswith("Pss:"))
        except (OSError, StopIteration):
            continue
    return rss, pss


def _measured(cmd: list[str], env: dict[str, str]) -> tuple[float, int, int, int]:
    """(wall s, peak tree RSS kB, peak tree PSS kB, largest process's ru_maxrss kB)."""
    import resource

    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    peak = [0, 0]

    def sample() -> None:
        while proc.poll() is None:
            rss, pss = _tree(proc.pid)
            peak[:] = [max(peak[0], rss), max(peak[1], pss)]
            time.sleep(0.05)  # 0.1 s missed peaks ~35 MB higher (issue 22 §5, session 15)

    watcher = threading.Thread(target=sample, daemon=True)
    watcher.start()
    _, err = proc.communicate()
    watcher.join()
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}): {err.decode()[-500:]}")
    maxrss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return time.perf_counter() - t0, peak[0], peak[1], maxrss


def _report(what: str, m: tuple[float, int, int, int]) -> None:
    wall, rss, pss, own = m
    print(
        f"{what}: {wall:.1f} s wall; peak memory of the tree {rss / 1024:.0f} MB RSS, "
        f"{pss / 1024:.0f} MB PSS; largest process {own / 1024:.0f} MB ({_load()})"
    )


def _sweep_file(tmp: Path) -> Path:
    """56 fan variants: radius 75-95 mm in 7 steps, half-angle 50-85 deg in 8."""
    lines = [f"base_case: {ROOT / 'cases' / 'i4_fan_installed.yaml'}", "target: J2",
             "load_case: LC3", "quantity: relative_acceleration",
             "limits: {static_unbalance: 1e-4 kg m, couple_unbalance: 2e-5 kg m^2}",
             "variants:"]  # fmt: skip
    for i in range(7):
        for j in range(8):
            r, a = 75 + 20 * i / 6, 50 + 5 * j
            cw = f"{{radius: {r:.6g} mm, half_angle: {a}}}"
            change = f"[{{webs: [1, 4, 5, 8], counterweight: {cw}}}]"
            lines.append(f"  - {{name: r{r:.4g}_a{a}, change: {change}}}")
    path = tmp / "fan56.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=12, help="population (2 generations)")
    ap.add_argument("--skip-cold", action="store_true")
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--skip-rate", action="store_true")
    ap.add_argument("--seed", type=int, default=11, help="another seed: designs not cached")
    args = ap.parse_args()
    exe = [sys.executable, "-m", "crankfe"]
    if not args.skip_rate:
        rate(args.evaluations, args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "CRANKFE_CACHE_DIR": str(Path(tmp) / "cold")}
        if not args.skip_cold:
            cmd = [*exe, "optimize", str(FAN), "--workers", "2", "--no-plots", "--out", tmp]
            _report("cold optimisation (2 workers)", _measured(cmd, env))
        if not args.skip_sweep:  # the cold run's cache: the base webs and cores warm, its
            cmd = [*exe, "sweep", str(_sweep_file(Path(tmp))), "--workers", "2", "--no-plots",
                   "--out", str(Path(tmp) / "sweep")]  # variants new  # fmt: skip
            what = "warm cache" if not args.skip_cold else "empty cache"
            _report(f"56-variant fan sweep (2 workers, {what})", _measured(cmd, env))


if __name__ == "__main__":
    main()
