"""Commands ``crankfe firing``, ``crankfe sweep`` and ``crankfe run`` (issue #4).

Registered on :data:`crankfe.cli._app.app`; heavy modules are imported inside the commands.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer

from ._app import (
    EXIT_ANALYSIS,
    EXIT_INPUT,
    CaseArg,
    OutOpt,
    app,
    build,
    check_out,
    console,
    fail,
    load,
)

PlotOpt = Annotated[bool, typer.Option("--plots/--no-plots", help="Write PNG figures.")]


def single_thread_blas() -> None:
    """One BLAS thread per process: the matrices are small, threads only contend."""
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def _firing_study(case_file: Path):  # type: ignore[no-untyped-def]
    """(case, model, modal result, firing study); input problems exit 2, numerics 1."""
    import numpy as np

    from crankfe.core.dynamics.loads import LoadError
    from crankfe.core.dynamics.modal import AnalysisError, solve_modes
    from crankfe.studies.pipeline import journal_names, run_firing

    case = load(case_file)
    if case.load_cases is None:
        fail(f"{case_file}:0: load_cases: missing: add a load_cases section "
              "(docs/firing-and-sweep.md)", EXIT_INPUT)  # fmt: skip
    model = build(case)
    if case.load_cases.compare_point not in journal_names(model):
        key = ("load_cases", "compare_at")
        fail(str(case.source.error(key, "must name a main journal J1 … Jn")), EXIT_INPUT)
    try:
        modal = solve_modes(model, case.modal, free=case.free)
        study = run_firing(case, model)
    except LoadError as exc:
        fail(str(case.source.error(("load_cases", exc.key), exc.message)), EXIT_INPUT)
    except (AnalysisError, ArithmeticError, np.linalg.LinAlgError) as exc:
        fail(f"{case_file}: analysis failed: {type(exc).__name__}: {exc}", EXIT_ANALYSIS)
    if not np.all(np.isfinite(study.rms_table())):  # never a ranking of nan or inf
        fail(f"{case_file}: analysis failed: the RMS table is not finite", EXIT_ANALYSIS)
    return case, model, modal, study


def print_firing(title: str, study) -> None:  # type: ignore[no-untyped-def]
    """The RMS table (paper Fig. 8) and the ranking: highest load case and journal."""
    from rich.table import Table

    from crankfe.core.dynamics.quantities import UNITS

    q = study.loads.quantity
    table = Table(title=f"{title}: RMS {q} [{UNITS[q]}] at the main journals (radial)")
    table.add_column("load case")
    for j in study.journals:
        table.add_column(j, justify="right")
    for lc, row in zip(study.load_case_names, study.rms_table()):
        table.add_row(lc, *(f"{v:.4g}" for v in row))
    con = console()
    con.print(table)
    con.print(f"excitation: {study.excitation}; frame: {study.frame()}")
    hl = study.highest_load_case()
    con.print(f"highest load case at {study.loads.compare_point}: {hl}; "
              f"journal of highest RMS under {hl}: {study.highest_journal()}"
              f" (method {study.method})")  # fmt: skip


def have_matplotlib(importing: bool = True) -> bool:
    """Whether matplotlib is there: imported (an install that fails to import counts as
    missing), or, if not ``importing``, only found: its import (0.15 s) is then left to
    the process that draws, and :func:`_drawn` reports a failure."""
    from importlib.util import find_spec

    if find_spec("matplotlib") is None:
        console().print('plots skipped: matplotlib is not installed (pip install "crankfe[plot]")')
        return False
    if importing:
        try:
            import matplotlib  # noqa: F401
        except ImportError as exc:
            skip_plots(exc)
            return False
    return True


def _warm_plots() -> None:
    """Import what the figures need (matplotlib: 0.4 s), in :class:`Prepared`'s child."""
    import crankfe.plots_firing

    crankfe.plots_firing.pyplot()


def _figures(draw: bool):  # type: ignore[no-untyped-def]
    """The process that will draw the figures, importing matplotlib from now on, on the
    core that is idle while this one reads and starts (here, later, if there is none).

    The modules of the results it is sent (unpickling them would import those), which
    this process needs too, are imported first (0.3 s: NumPy, SciPy), so that the child
    inherits them instead of importing them a second time."""
    from crankfe.core.runtime.parallel import Prepared

    if draw:
        from crankfe.studies import pipeline, sweep  # noqa: F401  (the child inherits them)
    return Prepared(_warm_plots, enabled=draw)


def _drawn(drawing) -> list[Path]:  # type: ignore[no-untyped-def]
    """The figures started on ``drawing`` (waited for as the "plots" stage when a child
    draws them), recorded here as written (the interrupt message lists them); a
    matplotlib that is installed but cannot be imported skips them, as a missing one."""
    from crankfe.core.runtime.atomic import record
    from crankfe.core.runtime.progress import stage

    try:
        if drawing.remote:
            with stage("plots"):
                paths = drawing.result()
        else:
            paths = drawing.result()
    except ImportError as exc:
        return skip_plots(exc)
    for path in paths:
        record(path)
    return paths  # type: ignore[no-any-return]


def skip_plots(exc: ImportError) -> list[Path]:
    """No figures: matplotlib is installed but its import fails (said on stdout)."""
    console().print(f"plots skipped: matplotlib cannot be imported: {exc}", soft_wrap=True)
    return []


def _plots(study, out: Path, stem: str) -> list[Path]:  # type: ignore[no-untyped-def]
    """Figs. 7 and 8 (the caller has checked that matplotlib is there)."""
    from crankfe.core.runtime.progress import stage

    with stage("plots", total=2) as s:
        from crankfe.plots_firing import plot_comparison, plot_journal_rms

        written = [plot_comparison(study, out / f"{stem}_fig7_load_cases.png")]
        s.advance()
        written.append(plot_journal_rms(study, out / f"{stem}_fig8_journal_rms.png"))
        s.advance()
    return written


@app.command()
def firing(case_file: CaseArg, out: OutOpt = Path("results"), plots: PlotOpt = True) -> None:
    """Firing load cases: response PSD and RMS at every main journal (paper Figs. 7-8).

    Files: OUT/<case>_firing.h5, _rms.csv, _rms.md and PNG figures.
    """
    from crankfe.io.results_firing import write_firing_outputs

    check_out(out)
    draw = plots and have_matplotlib(importing=False)
    with _figures(draw) as drawing:
        case, model, modal, study = _firing_study(case_file)
        if draw:
            drawing.start(_plots, study, out, f"{case.name}_firing")
        files = write_firing_outputs(out, case, model, modal, study)
        print_firing(case.title or case.name, study)
        written = [files.h5, files.csv, files.markdown, *(_drawn(drawing) if draw else [])]
    for path in written:
        console().print(f"wrote {path}", soft_wrap=True)


WorkersOpt = Annotated[int, typer.Option("--workers", "-j", min=1, help="Local worker processes.")]
SchedOpt = Annotated[
    str | None,
    typer.Option("--scheduler", help="dask.distributed scheduler address, tcp://host:port."),
]
SweepArg = Annotated[
    Path, typer.Argument(metavar="SWEEP", help="Sweep file (YAML).", show_default=False)
]


@app.command()
def sweep(
    sweep_file: SweepArg,
    out: OutOpt = Path("results"),
    workers: WorkersOpt = 1,
    scheduler: SchedOpt = None,
    plots: PlotOpt = True,
) -> None:
    """Counterweight sweep: RMS at the target journal per variant, ranked (paper Fig. 10).

    Resumable: OUT/<sweep>.h5 holds every finished variant; a rerun skips them.
    """
    single_thread_blas()
    if workers > max(64, 4 * (os.cpu_count() or 1)):
        fail(f"{sweep_file}:0: --workers: at most {max(64, 4 * (os.cpu_count() or 1))} processes, "
              f"got {workers}", EXIT_INPUT)  # fmt: skip
    check_out(out)
    draw = plots and have_matplotlib(importing=False)
    with _figures(draw) as drawing:
        _sweep(sweep_file, out, workers, scheduler, drawing if draw else None)


def _sweep(sweep_file: Path, out: Path, workers: int, scheduler: str | None, drawing) -> None:  # type: ignore[no-untyped-def]
    """The sweep command once its options are checked; Fig. 10 on ``drawing`` (None: no
    figure)."""
    from crankfe.core.dynamics.quantities import UNITS
    from crankfe.core.runtime.progress import stage

    error: str | None = None
    with stage("reading", detail=sweep_file.name):  # most of it: importing pydantic, numpy
        from crankfe.io.case import CaseError
        from crankfe.io.results_firing import SweepStore
        from crankfe.io.sweep_check import plan_problem
        from crankfe.io.sweep_plan import load_plan
        from crankfe.studies.sweep import context

        try:
            plan = load_plan(sweep_file)
            context(plan)
            for line in plan.case.warnings:
                typer.echo(f"warning: {line}", err=True)
            problem = plan_problem(plan, plan.case)  # every variant, before any
            if problem is not None:
                raise problem
        except CaseError as exc:
            error = str(exc)
        except (KeyError, ValueError) as exc:
            error = f"{sweep_file}:0: load_case: {exc}"
    if error is not None:
        fail(error, EXIT_INPUT)
    if scheduler:
        try:
            import distributed  # noqa: F401
        except ImportError:
            fail('--scheduler needs dask.distributed: pip install "crankfe[cluster]"', EXIT_INPUT)
    quantity = context(plan).quantity
    store = SweepStore(out / f"{sweep_file.stem}.h5", {"sweep_file": str(sweep_file),
                       "base_case": str(plan.base_case), "target": plan.target,
                       "load_case": plan.load_case, "plan_name": plan.name,
                       "quantity": quantity, "unit": UNITS[quantity]})  # fmt: skip
    result = _run(plan, store, workers, scheduler)
    _report_sweep(result, out, sweep_file.stem, drawing)
    if not any(r.ok for r in result.rows):
        raise typer.Exit(EXIT_ANALYSIS)


def _run(plan, store, workers: int, scheduler: str | None):  # type: ignore[no-untyped-def]
    """Run the sweep; a failed variant is reported (stdout) as it arrives."""
    from crankfe.studies.sweep import run_sweep

    def tell(r) -> None:  # type: ignore[no-untyped-def]
        if not r.ok:
            console().print(f"variant {r.name} failed: {r.error}", soft_wrap=True)

    return run_sweep(plan, store, workers, scheduler, tell)


def _report_sweep(result, out: Path, stem: str, drawing) -> None:  # type: ignore[no-untyped-def]
    from crankfe.core.runtime.atomic import write_text
    from crankfe.io.results_firing import sweep_markdown

    print_sweep(result)
    md = out / f"{stem}_ranking.md"
    write_text(md, sweep_markdown(result))
    con = console()
    con.print(f"wrote {out / (stem + '.h5')}\nwrote {md}", soft_wrap=True)
    if drawing is not None and result.best is not None:
        drawing.start(_sweep_figure, result, out / f"{stem}_fig10_variants.png")
        for png in _drawn(drawing):
            con.print(f"wrote {png}", soft_wrap=True)


def _sweep_figure(result, path: Path) -> list[Path]:  # type: ignore[no-untyped-def]
    """[Fig. 10] of a sweep (the list :func:`_drawn` takes)."""
    from crankfe.plots_firing import plot_sweep

    return [plot_sweep(result, path)]


def print_sweep(result) -> None:  # type: ignore[no-untyped-def]
    """The ranking (paper Fig. 10) as a table that fits 80 columns; long names wrap."""
    from rich.table import Table

    from crankfe.io.tables import unbalance_text

    table = Table(title=f"{result.plan_name}: RMS {result.quantity} at {result.target}, "
                        f"{result.load_case} [{result.unit}]",
                  caption="Δ: vs the original; U_s static [kg m], U_c couple [kg m²] "
                          "unbalance")  # fmt: skip
    for col in ("#", "variant", "RMS", "Δ %", "U_s", "U_c", "status"):
        left = col in ("variant", "status")
        table.add_column(col, justify="left" if left else "right", no_wrap=col != "variant",
                         overflow="fold", max_width=24 if col == "variant" else None)  # fmt: skip
    for rank, r, rel, status in _sweep_rows(result):
        table.add_row(rank, r.name, f"{r.rms:.5g}" if r.ok else "-", rel,
                      unbalance_text(r.static_unbalance), unbalance_text(r.couple_unbalance),
                      status)  # fmt: skip
    con = console()
    con.print(table)
    con.print(f"excitation: {result.excitation}; frame: {result.frame}", soft_wrap=True)
    best = result.best
    con.print(f"best variant: {best.name} ({best.rms:.5g} {result.unit})" if best
              else "no acceptable variant")  # fmt: skip


def _sweep_rows(result):  # type: ignore[no-untyped-def]
    """(rank, row, change vs original, status) ranked first, then rejected and failed."""
    base = next((r.rms for r in result.rows if r.name == "original" and r.ok), None)
    ranked = {r.name: i + 1 for i, r in enumerate(result.ranked)}
    order = sorted(result.rows, key=lambda r: (r.name not in ranked, ranked.get(r.name, 0)))
    for r in order:
        rel = f"{100 * (r.rms / base - 1):+.2f}" if base and r.ok else "-"
        status = "ok" if r.name in ranked else "rejected" if r.ok else "failed"
        yield str(ranked.get(r.name, "-")), r, rel, status


@app.command()
def run(case_file: CaseArg, out: OutOpt = Path("results"), plots: PlotOpt = True) -> None:
    """The whole pipeline: modal, FRF, firing load cases and RMS; one HDF5, one summary.

    Files: OUT/<case>.h5 (/model /modal /frf /loads /response /rms), OUT/<case>_rms.csv,
    OUT/<case>_rms.md, PNG figures.
    """
    from crankfe.io.results_firing import write_firing_outputs

    check_out(out)
    draw = plots and have_matplotlib(importing=False)
    with _figures(draw) as drawing:  # the figures on a second core while the FRF runs
        case, model, modal, study = _firing_study(case_file)
        if draw:
            drawing.start(_plots, study, out, case.name)
        frf_group = _frf_writer(case, model)
        files = write_firing_outputs(out, case, model, modal, study, stem=case.name,
                                     extra=frf_group)  # fmt: skip
        figures = _drawn(drawing) if draw else []
    from .model import print_modes

    print_modes(case.title or case.name, modal)
    print_firing(case.title or case.name, study)
    written = [files.h5, files.csv, files.markdown, *figures]
    for path in written:
        console().print(f"wrote {path}", soft_wrap=True)


def _frf_writer(case, model):  # type: ignore[no-untyped-def]
    """A callable adding the issue-#3 /frf group (None if that code is not available)."""
    try:
        from crankfe.io.results_frf import write_frf_group
        from crankfe.studies.frf import run_frf
    except ImportError:
        return None
    study = run_frf(case, model)
    return lambda f: write_frf_group(f, study)


def stored_sweep(path: Path):  # type: ignore[no-untyped-def]
    """The :class:`SweepResult` of a sweep result file (OSError/KeyError if it is none)."""
    from crankfe.io.results_firing import read_sweep
    from crankfe.studies.sweep import SweepResult, VariantResult

    attrs, rows = read_sweep(path)
    variants = tuple(VariantResult(**r) for r in rows)  # type: ignore[arg-type]
    return SweepResult(str(attrs.get("plan_name", path.stem)), str(attrs.get("target", "?")),
                       str(attrs.get("load_case", "?")), str(attrs.get("quantity", "RMS")),
                       str(attrs.get("unit", "?")), variants)  # fmt: skip


def firing_figures(study, out: Path, stem: str) -> list[Path]:  # type: ignore[no-untyped-def]
    """Figs. 7 and 8 of a firing study (or of a stored one), [] without matplotlib."""
    return _plots(study, out, stem) if have_matplotlib() else []


def plot_sweep_file(path: Path, out: Path) -> list[Path]:
    """Fig. 10 of a stored sweep ([] without matplotlib or without a ranked variant)."""
    result = stored_sweep(path)
    if result.best is None or not have_matplotlib():
        return []
    from crankfe.plots_firing import plot_sweep

    return [plot_sweep(result, out / f"{path.stem}_fig10_variants.png")]
