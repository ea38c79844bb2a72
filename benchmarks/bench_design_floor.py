"""A new fan counterweight design's CPU, stage by stage, against this machine's floor
(issue 22 §5: ≥ 5 new designs/s on 2 cores needs ≤ 0.4 s of CPU a design).

    python benchmarks/bench_design_floor.py [--designs 24] [--seed 11]

* the machine, measured in this run, one thread: ``dpotrf`` of 800 and ``dgemm`` of
  1 000 (GFlop/s), the memory read rate (GB/s, the sum of a 256 MB array);
* ``cases/optimize_fan.yaml``'s base case and a first new design (which reduces the web
  cores, kept reduced for the ≥ ``reuse.MANY_USES`` designs to come, as an optimisation
  keeps them), then ``--designs`` − 1 more new designs in this process, on a cache
  directory of the run's own (~1 min): the CPU seconds of each stage a design, by timers around the
  functions that do them;
* one coupled web half of a new design, captured as it is coupled, timed again alone
  and set against the floor of its linear algebra: the factorisation's flops (the fronts'
  ``dpotrf``, ``dtrsm`` and ``dsyrk``) at the ``dpotrf`` rate; each block solve's factor read
  twice at the memory rate, or its flops at the ``dgemm`` rate if more; each product's
  mass matrix read once at the memory rate.

It prints what a design costs at the measured speed and what it would cost with every
linear-algebra kernel of both halves at its floor (the coupling stage counted as its
factorisation's floor alone, its assembly and renumbering free: optimistic; the other
stages as measured): the rates on 2 processes that those allow, against the issue's 5/s.
Speeds drift on a shared machine; the ratios within one run are what to compare.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import collections  # noqa: E402
import copy  # noqa: E402
import dataclasses  # noqa: E402
import importlib  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

FAN = Path(__file__).resolve().parent.parent / "cases" / "optimize_fan.yaml"
BUDGET = 2 / 5.0  # CPU seconds a design may cost for 5 designs/s on 2 cores

# (module, attribute, stage): the functions timed, where their callers look them up
STAGES = [
    ("crankfe.core.reduction.web", "web_mesh", "mesh and cut cells"),
    ("crankfe.core.reduction.web", "_element_matrices", "element matrices"),
    ("crankfe.core.reduction.craig_bampton", "assemble_half", "assembly"),
    ("crankfe.core.reduction.twolevel", "couple", "coupling and factorisation"),
    ("crankfe.core.reduction.craig_bampton", "reduce_half", "static modes and Guyan blocks"),
    ("crankfe.core.reduction.halfmodes", "lowest_modes", "fixed-interface modes"),
    ("crankfe.studies.optimize_eval", "solve_modes", "installed model's modes"),
    ("crankfe.studies.optimize_eval", "journal_response", "installed model's response"),
]
NESTED = {"static modes and Guyan blocks": "fixed-interface modes"}  # outer: inner


def _best(f: Callable[[], object], repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def machine() -> dict[str, float]:
    """One thread's dpotrf and dgemm rates (flop/s) and memory read rate (byte/s)."""
    from scipy.linalg import lapack

    rng = np.random.default_rng(0)
    A = rng.standard_normal((800, 800))
    A = A @ A.T + 800 * np.eye(800)
    potrf = (800**3 / 3) / _best(lambda: lapack.dpotrf(A, lower=1))
    B = rng.standard_normal((1000, 1000))
    gemm = 2e9 / _best(lambda: B @ B)
    big = np.ones(32 * 2**20)  # 256 MB
    read = big.nbytes / _best(lambda: big.sum())
    return {"dpotrf": potrf, "dgemm": gemm, "read": read}


class _Timers:
    """CPU seconds spent in each stage (re-entrant calls counted once)."""

    def __init__(self) -> None:
        self.spent: dict[str, float] = collections.defaultdict(float)
        self._depth: dict[str, int] = collections.defaultdict(int)

    def wrap(self, module: str, name: str, stage: str) -> None:
        owner = importlib.import_module(module)
        inner = getattr(owner, name)

        def timed(*args: Any, **kwargs: Any) -> Any:
            self._depth[stage] += 1
            t = time.process_time()
            try:
                return inner(*args, **kwargs)
            finally:
                self._depth[stage] -= 1
                if not self._depth[stage]:
                    self.spent[stage] += time.process_time() - t

        setattr(owner, name, timed)


def designs(n: int, seed: int, timers: _Timers) -> tuple[int, float, dict[str, float], list]:
    """(designs, CPU a design, the stages' CPU a design, one captured coupling's inputs):
    the base case, a first new design (which reduces the web cores unless the store
    holds them), then the n − 1 designs timed, all in this process, on a cache directory
    of this run's own (a design seen before would be served from it)."""
    import crankfe
    from crankfe.core.model.design import SearchSettings
    from crankfe.core.reduction import twolevel
    from crankfe.io.webcache import setup_cache

    problem = crankfe.load_optimize(FAN)
    search = SearchSettings(seed=seed, population=max(1, n // 2), generations=1, local="none")
    problem = dataclasses.replace(problem, search=search)
    captured: list = []
    couple = twolevel.couple

    def spy(core: Any, held: list, coords: np.ndarray) -> Any:
        if len(stamps) >= 2 and not captured:  # a half of a design timed
            captured.append((core, copy.deepcopy(held), coords.copy()))
        return couple(core, held, coords)

    twolevel.couple = spy
    for module, name, stage in STAGES:
        timers.wrap(module, name, stage)
    stamps: list[float] = []
    start: dict[str, float] = {}

    def seen(_: object) -> None:
        stamps.append(time.process_time())
        if len(stamps) == 2:
            start.update(timers.spent)

    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
        setup_cache(Path(cache))
        crankfe.optimize(problem, out, workers=1, on_evaluation=seen)
    count = len(stamps) - 2
    per = {k: (v - start.get(k, 0.0)) / count for k, v in timers.spent.items()}
    for outer, inner in NESTED.items():
        per[outer] = per.get(outer, 0.0) - per.get(inner, 0.0)
    return count, (stamps[-1] - stamps[1]) / count, per, captured


def half_floor(captured: list, rates: dict[str, float]) -> dict[str, float]:
    """One coupled half alone: measured seconds of coupling and of its modes, and their
    floors (see the module docstring), with the kernels' counts."""
    import scipy.sparse as sp

    from crankfe.core.reduction import twolevel
    from crankfe.core.reduction.halfmodes import Blocks, reduce_half
    from crankfe.core.reduction.multifrontal import CholeskyFactor

    core, held, coords = captured[0]
    core.lower_entries, core.master_mass  # noqa: B018  (cached once a process, as in a run)
    (fb, bb), M, factor = twolevel.couple(core, copy.deepcopy(held), coords)
    copies = [copy.deepcopy(held) for _ in range(5)]  # made before the clock runs
    t_couple = _best(lambda: twolevel.couple(core, copies.pop(), coords))
    K_b, M_b = Blocks(sp.csr_matrix((0, 0)), fb, bb), Blocks(*M)
    counts: collections.Counter[str] = collections.Counter()
    widths: list[int] = []
    solve = CholeskyFactor.solve

    def counted(self: CholeskyFactor, b: np.ndarray) -> np.ndarray:
        counts["solves"] += 1
        widths.append(b.shape[1] if b.ndim == 2 else 1)
        return solve(self, b)

    CholeskyFactor.solve = counted  # type: ignore[method-assign]
    try:
        reduce_half(factor, K_b, M_b, 6, 1e-4)
    finally:
        CholeskyFactor.solve = solve  # type: ignore[method-assign]
    t_reduce = _best(lambda: reduce_half(factor, K_b, M_b, 6, 1e-4))
    flops = 0.0
    factor_bytes = 0.0
    for f in factor.fronts:
        p, u = f.stop - f.start, f.update.size
        flops += p**3 / 3 + p * p * u + p * u * u
        factor_bytes += 8 * (p * (p + 1) / 2 + p * u)
    mass_bytes = sum(12 * (A.rows.nnz if hasattr(A, "rows") else A.nnz) for A in M[0].parts)
    products = counts["solves"] + 1  # one product with M a solve, and M X for the Guyan mass
    floor_factor = flops / rates["dpotrf"]
    entries = factor_bytes / 8  # a solve: each entry read twice, 2 flops a column each time
    solves = sum(max(2 * factor_bytes / rates["read"], 4 * entries * k / rates["dgemm"])
                 for k in widths)  # fmt: skip
    floor_modes = solves + products * mass_bytes / rates["read"]
    return {
        "couple": t_couple, "reduce": t_reduce, "floor_factor": floor_factor,
        "floor_modes": floor_modes, "gflop": flops / 1e9, "factor_mb": factor_bytes / 1e6,
        "mass_mb": mass_bytes / 1e6, "solves": counts["solves"], "columns": sum(widths),
        "n": factor.perm.size,
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=24, help="new designs (default 24, ≥ 20)")
    ap.add_argument("--seed", type=int, default=11, help="the search's seed (default 11)")
    args = ap.parse_args()
    from crankfe.core.reduction.reuse import MANY_USES

    if args.designs < MANY_USES:
        ap.error(f"--designs must be at least {MANY_USES} (fewer keep the web cores factored)")
    rates = machine()
    print(f"machine (one thread): dpotrf 800 {rates['dpotrf'] / 1e9:.1f} GFlop/s, dgemm 1000 "
          f"{rates['dgemm'] / 1e9:.1f} GFlop/s, memory read {rates['read'] / 1e9:.1f} GB/s; "
          f"load {os.getloadavg()[0]:.1f}")  # fmt: skip
    timers = _Timers()
    count, per_design, stages, captured = designs(args.designs, args.seed, timers)
    rest = per_design - sum(stages.values())
    print(f"{count} new fan designs, one process: {per_design:.3f} s of CPU a design")
    for _, _, stage in STAGES:
        print(f"  {stage:32s} {1e3 * stages.get(stage, 0.0):7.1f} ms")
    print(f"  {'the rest':32s} {1e3 * rest:7.1f} ms")
    if not captured:
        print("no coupled half seen (no web core kept): nothing to set against the floor")
        return
    h = half_floor(captured, rates)
    print(f"one coupled half ({h['n']} free DOF, factor {h['factor_mb']:.1f} MB, "
          f"{h['gflop']:.2f} GFlop; {h['solves']} solves, {h['columns']} columns; "
          f"mass {h['mass_mb']:.1f} MB):")  # fmt: skip
    print(
        f"  coupling and factorisation {1e3 * h['couple']:6.1f} ms, floor "
        f"{1e3 * h['floor_factor']:5.1f} ms ({h['couple'] / h['floor_factor']:.1f}×)"
    )
    print(
        f"  static and fixed-interface modes {1e3 * h['reduce']:6.1f} ms, floor "
        f"{1e3 * h['floor_modes']:5.1f} ms ({h['reduce'] / h['floor_modes']:.1f}×)"
    )
    linear = sum(
        stages.get(s, 0.0)
        for s in (
            "coupling and factorisation",
            "static modes and Guyan blocks",
            "fixed-interface modes",
        )
    )
    at_floor = per_design - linear + 2 * (h["floor_factor"] + h["floor_modes"])
    print(f"a design: {per_design:.3f} s measured ({2 / per_design:.2f}/s on 2 cores at best); "
          f"{at_floor:.3f} s with both halves' linear algebra at its floor "
          f"({2 / at_floor:.2f}/s); 5/s needs ≤ {BUDGET:.2f} s")  # fmt: skip


if __name__ == "__main__":
    main()
