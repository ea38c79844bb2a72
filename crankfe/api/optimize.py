"""Counterweight optimisation from an optimisation file (issue 22), resumable."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from crankfe.core.model.design import OptimizeProblem

from .results import OptimizeResults, ResultInfo

if TYPE_CHECKING:
    from crankfe.core.model.design import ComparisonRow, Evaluation, OptimizeRun

__all__ = ["load_optimize", "optimize"]


def load_optimize(path: str | Path, warn: Callable[[str], None] | None = None) -> OptimizeProblem:
    """The optimisation file ``path`` with its base case, checked before anything runs
    (:class:`crankfe.CaseError` on bad input); ``warn`` receives the case's warnings."""
    from crankfe.io.case import CaseError
    from crankfe.io.schema_optimize import load_problem
    from crankfe.studies.optimize_eval import context

    problem = load_problem(path)
    try:
        context(problem)
    except (KeyError, ValueError) as exc:
        raise CaseError(str(path), 0, "objective", str(exc)) from None
    for line in problem.case.warnings:
        if warn is not None:
            warn(line)
    return problem


def optimize(
    problem: OptimizeProblem | str | Path,
    out: str | Path = "results",
    workers: int = 1,
    scheduler: str | None = None,
    on_evaluation: Callable[[Evaluation], None] | None = None,
) -> OptimizeResults:
    """Search ``problem`` (on ``workers`` local processes or a dask ``scheduler``),
    recording every evaluation in ``out/<name>.h5`` as it finishes; a rerun replays the
    recorded ones.  ``on_evaluation`` sees each new evaluation."""
    from crankfe.io.results_optimize import OptimizeStore
    from crankfe.studies.optimize import run_compared

    problem = problem if isinstance(problem, OptimizeProblem) else load_optimize(problem)
    path = Path(out) / f"{problem.path.stem}.h5"
    store = OptimizeStore(path, problem)
    run, rows = run_compared(problem, store, workers, scheduler, on_evaluation)
    store.finish(run, rows)
    analysis = f"counterweight optimisation of {problem.base_case}"
    info = ResultInfo("optimize", problem.name, problem.name, analysis, source=path)
    return OptimizeResults(info, run, rows, _export=lambda o: _export(run, rows, path, Path(o)))


def _export(run: OptimizeRun, rows: tuple[ComparisonRow, ...], h5: Path, out: Path) -> list[Path]:
    """The HDF5 file (written as each evaluation finished), ``<name>_optimum.yaml`` (the
    base case at the optimum, ready to run) and ``<name>_optimize.md`` (the table)."""
    from crankfe.core.runtime.atomic import write_text
    from crankfe.io.optimum_case import optimum_case
    from crankfe.io.results_optimize import optimize_markdown

    copy = _copied(h5, out)
    yml, md = out / f"{h5.stem}_optimum.yaml", out / f"{h5.stem}_optimize.md"
    write_text(md, optimize_markdown(run, rows))
    if run.problem.case is None:  # a reopened run whose base case is no longer the same
        return [copy, md]
    write_text(yml, optimum_case(run.problem, run.optimum.x))
    return [copy, yml, md]


def _copied(h5: Path, out: Path) -> Path:
    """``h5`` copied into ``out`` (staged, renamed when whole), unless it is there."""
    from crankfe.io.results import staged

    out.mkdir(parents=True, exist_ok=True)
    copy = out / h5.name
    if copy.resolve() != h5.resolve():
        with staged([copy]) as (tmp,):
            shutil.copyfile(h5, tmp)
    return copy


def reopened_export(
    run: OptimizeRun, rows: tuple[ComparisonRow, ...], h5: Path, out: Path
) -> list[Path]:
    """A reopened result's files, as a fresh one's (:func:`_export`) when its
    optimisation file still loads to the same problem (the fingerprint: the base case's
    text, the variables' keys and webs, the objective, the limits); else the HDF5 file
    and the table alone, and a warning says why no optimum case was written."""
    import warnings
    from dataclasses import replace

    from crankfe.io.case import CaseError

    if not rows:  # a run not finished: no table, no optimum yet
        warnings.warn(f"{h5.name}: the run has not finished (status running): only its "
                      "HDF5 file is copied", stacklevel=4)  # fmt: skip
        return [_copied(h5, out)]
    try:
        now = load_optimize(run.problem.path)
        why = "" if now.fingerprint == run.problem.fingerprint else (
            f"{run.problem.path.name} or its base case changed since the run")  # fmt: skip
    except (CaseError, OSError) as exc:
        now, why = None, str(exc)
    if now is None or why:
        warnings.warn(f"{h5.name}: no optimum case written: {why}", stacklevel=4)
        return _export(run, rows, h5, out)
    return _export(replace(run, problem=replace(run.problem, case=now.case)), rows, h5, out)
