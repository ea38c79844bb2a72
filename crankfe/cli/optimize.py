"""Command ``crankfe optimize`` (issue 22): the counterweight found by an optimiser."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ._app import (
    EXIT_INPUT,
    EXIT_REQUIREMENT,
    OutOpt,
    app,
    check_out,
    console,
    exported,
    fail,
    guard,
    written,
)
from .grid import Grid, emit

if TYPE_CHECKING:
    from crankfe.api.results import OptimizeResults

# the options of ``crankfe sweep`` (not imported from crankfe.cli.firing: printing, which
# shows a reopened optimisation with this module, is imported by that one)
WorkersOpt = Annotated[int, typer.Option("--workers", "-j", min=1, help="Local worker processes.")]
SchedOpt = Annotated[
    str | None,
    typer.Option("--scheduler", help="dask.distributed scheduler address, tcp://host:port."),
]
PlotOpt = Annotated[bool, typer.Option("--plots/--no-plots", help="Write PNG figures.")]
OptimizeArg = Annotated[
    Path,
    typer.Argument(metavar="FILE", help="Optimisation file (YAML, docs/optimize.md).",
                   show_default=False),
]  # fmt: skip


@app.command()
def optimize(
    optimize_file: OptimizeArg,
    out: OutOpt = Path("results"),
    workers: WorkersOpt = 1,
    scheduler: SchedOpt = None,
    plots: PlotOpt = True,
) -> None:
    """Counterweight optimisation: a seeded global search (differential evolution), then
    a bounded local refinement (COBYLA) with the constraints; the base case against the
    optimum (exit 3 if no evaluated design meets every limit).

    Resumable: OUT/<name>.h5 records every evaluation as it finishes; a rerun (also
    after kill -9) replays them and ends at the same optimum.  Files: OUT/<name>.h5,
    <name>_optimum.yaml (the base case at the optimum), <name>_optimize.md, figures.
    """
    from crankfe.api.optimize import load_optimize
    from crankfe.api.optimize import optimize as run
    from crankfe.core.runtime.progress import stage

    most = max(64, 4 * (os.cpu_count() or 1))
    if workers > most:
        fail(f"{optimize_file}:0: --workers: at most {most} processes, got {workers}", EXIT_INPUT)
    check_out(out)

    def warn(line: str) -> None:
        typer.echo(f"warning: {line}", err=True)

    with stage("reading", detail=optimize_file.name), guard(optimize_file):
        problem = load_optimize(optimize_file, warn)
    if scheduler:
        try:
            import distributed  # noqa: F401
        except ImportError:
            fail('--scheduler needs dask.distributed: pip install "crankfe[cluster]"', EXIT_INPUT)
    with guard(optimize_file):
        results = run(problem, out, workers, scheduler)
    files = exported(results, out, optimize_file)
    if plots:
        files += _figures(results, out)
    written(files)
    print_optimize(results)
    if not results.optimum.feasible:
        raise typer.Exit(EXIT_REQUIREMENT)


def _figures(results: OptimizeResults, out: Path) -> list[Path]:
    """The convergence and design-space figures (none, said so, without matplotlib)."""
    from crankfe.core.runtime.progress import stage

    try:
        from crankfe.api.figures import draw

        with stage("plots"):
            return draw(results, out)
    except ImportError as exc:
        console().print(f'plots skipped: matplotlib cannot be imported ({exc}); '
                        'pip install "crankfe[plot]"', soft_wrap=True)  # fmt: skip
        return []


def print_optimize(results: OptimizeResults) -> None:
    """The base against the optimum, the limits at the optimum, the search's count (a run
    not finished: its best design so far, no table)."""
    from crankfe.io.results_optimize import comparison_lines

    run = results.run
    p, o = run.problem, run.optimum
    con = console()
    done = results.status == "done"
    if done:
        columns = ("", "unit", "base", "optimum", "Δ %")
        grid = Grid(f"{p.name}: base case against the optimum", columns,
                    left=frozenset({"", "unit"}))  # fmt: skip
        for row in comparison_lines(results.comparison):
            grid.add(*row)
        emit(grid)
    else:
        con.print(f"{p.name}: not finished (status {results.status}: still running, or "
                  f"stopped; a rerun resumes it): {len(run.evaluations)} evaluations "
                  "recorded, the best so far below", soft_wrap=True)  # fmt: skip
    best = "optimum" if done else "best so far"
    if p.limits:
        limits = Grid(f"limits at the {best}", ("limit", "value", "bound", "margin %", ""),
                      left=frozenset({"limit", ""}))  # fmt: skip
        for lim, v, m in zip(p.limits, o.values, o.margins):
            limits.add(lim.name, f"{v:.6g} {lim.unit}", f"{lim.sense} {lim.limit:.6g}",
                       f"{100 * m:+.2f}", "ok" if m >= 0 else "FAIL")  # fmt: skip
        emit(limits)
    phases = [e.phase for e in run.evaluations]
    counts = ", ".join(f"{phases.count(ph)} {ph}" for ph in ("global", "local"))
    state = "feasible" if o.feasible else "INFEASIBLE: no evaluated design meets every limit"
    con.print(f"{best}: evaluation {o.index}, objective {o.objective:.6g} {p.objective_unit} "
              f"({state}); evaluations: {counts}", soft_wrap=True)  # fmt: skip
