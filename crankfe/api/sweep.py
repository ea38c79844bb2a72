"""Counterweight sweeps from a sweep file (paper §5.4, Figs. 9–10), resumable."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from crankfe.core.model.variants import SweepPlan

from .results import ResultInfo, SweepResults

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import SweepResult, VariantResult

__all__ = ["load_sweep", "sweep"]


def load_sweep(path: str | Path, warn: Callable[[str], None] | None = None) -> SweepPlan:
    """The sweep file ``path`` with its base case, every variant checked before any runs
    (:class:`crankfe.CaseError` on bad input); ``warn`` receives the case's warnings."""
    from crankfe.io.case import CaseError
    from crankfe.io.sweep_check import plan_problem
    from crankfe.io.sweep_plan import load_plan
    from crankfe.studies.sweep import context

    p = Path(path)
    plan = load_plan(p)
    try:
        context(plan)
    except (KeyError, ValueError) as exc:
        raise CaseError(str(p), 0, "load_case", str(exc)) from None
    for line in plan.case.warnings:
        if warn is not None:
            warn(line)
    problem = plan_problem(plan, plan.case)
    if problem is not None:
        raise problem
    return plan


def sweep(
    plan: SweepPlan | str | Path,
    out: str | Path = "results",
    workers: int = 1,
    scheduler: str | None = None,
    on_variant: Callable[[VariantResult], None] | None = None,
) -> SweepResults:
    """Run every variant not yet in ``out/<sweep>.h5`` (on ``workers`` local processes
    or a dask ``scheduler``), recording each as it finishes; ``on_variant`` sees each."""
    import json

    from crankfe.core.dynamics.quantities import UNITS
    from crankfe.io.results_firing import SweepStore
    from crankfe.studies.sweep import context, run_sweep

    plan = plan if isinstance(plan, SweepPlan) else load_sweep(plan)
    q = context(plan).quantity
    path = Path(out) / f"{plan.path.stem}.h5"
    attrs: dict[str, object] = {
        "sweep_file": str(plan.path),
        "base_case": str(plan.base_case),
        "target": plan.target,
        "load_case": plan.load_case,
        "plan_name": plan.name,
        "quantity": q,
        "rms_units": UNITS[q],  # a file of crankfe 0.2.0: "unit"
        "requirements": json.dumps([r.name for r in plan.requirements]),
    }
    store = SweepStore(path, attrs)
    result = run_sweep(plan, store, workers, scheduler, on_variant)
    analysis = f"counterweight sweep of {plan.base_case}"
    info = ResultInfo("sweep", result.plan_name, result.plan_name, analysis, source=path)
    return SweepResults(info, result, _export=lambda out: _export(result, path, Path(out)))


def _export(result: SweepResult, h5: Path, out: Path) -> list[Path]:
    """The sweep's HDF5 file (written as each variant finished) and its ranked table,
    ``<sweep>_ranking.md`` (Fig. 10 as a table)."""
    from crankfe.core.runtime.atomic import write_text
    from crankfe.io.results_firing import sweep_markdown

    out.mkdir(parents=True, exist_ok=True)
    copy = out / h5.name
    if copy.resolve() != h5.resolve():
        from crankfe.io.results import staged

        with staged([copy]) as (tmp,):
            shutil.copyfile(h5, tmp)
    md = out / f"{h5.stem}_ranking.md"
    write_text(md, sweep_markdown(result))
    return [copy, md]
