"""Commands ``crankfe firing``, ``crankfe sweep`` and ``crankfe run`` (issue #4).

Registered on :data:`crankfe.cli._app.app`; heavy modules are imported inside the commands.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ._app import (
    EXIT_ANALYSIS,
    EXIT_INPUT,
    CaseArg,
    JsonOpt,
    JunitOpt,
    OutOpt,
    app,
    check_out,
    console,
    exported,
    fail,
    guard,
    open_study,
)

if TYPE_CHECKING:
    from crankfe.api.results import FiringData, SweepResults
    from crankfe.api.study import Study
    from crankfe.core.dynamics.records import SweepResult, VariantResult
    from crankfe.core.runtime.parallel import Prepared

    from .gate import CI

PlotOpt = Annotated[bool, typer.Option("--plots/--no-plots", help="Write PNG figures.")]


def single_thread_blas() -> None:
    """One BLAS thread per process: the matrices are small, threads only contend."""
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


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
    import crankfe.plots.firing

    crankfe.plots.firing.pyplot()


def _figures(draw: bool) -> Prepared:
    """The process that will draw the figures, importing matplotlib from now on, on the
    core that is idle while this one reads and starts (here, later, if there is none).

    The modules of the results it is sent (unpickling them would import those), which
    this process needs too, are imported first (0.3 s: NumPy, SciPy), so that the child
    inherits them instead of importing them a second time."""
    from crankfe.core.runtime.parallel import Prepared

    if draw:
        from crankfe.studies import pipeline, sweep  # noqa: F401  (the child inherits them)
    return Prepared(_warm_plots, enabled=draw)


def _drawn(drawing: Prepared) -> list[Path]:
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
    assert isinstance(paths, list)  # what every drawing function returns
    written = [Path(p) for p in paths]
    for path in written:
        record(path)
    return written


def skip_plots(exc: ImportError) -> list[Path]:
    """No figures: matplotlib is installed but its import fails (said on stdout)."""
    console().print(f"plots skipped: matplotlib cannot be imported: {exc}", soft_wrap=True)
    return []


def _plots(firing: FiringData, out: Path, stem: str, case: str = "") -> list[Path]:
    """Figs. 7 and 8, titled with ``case`` (the caller has checked that matplotlib is
    there)."""
    from crankfe.api.figures import firing_figures
    from crankfe.core.runtime.progress import stage

    with stage("plots"):
        return firing_figures(firing, out, stem, case)


@app.command()
def firing(
    case_file: CaseArg, out: OutOpt = Path("results"), plots: PlotOpt = True,
    junit: JunitOpt = None, json: JsonOpt = None,
) -> None:  # fmt: skip
    """Firing load cases: response PSD and RMS at every main journal (paper Figs. 7-8);
    judge the RMS and bearing-force requirements (exit 3 if one fails).

    Files: OUT/<case>_firing.h5, _rms.csv, _rms.md and PNG figures.
    """
    from .gate import ci_options, finish
    from .printing import print_firing

    ci = ci_options(junit, json)

    check_out(out)
    draw = plots and have_matplotlib(importing=False)
    with _figures(draw) as drawing:
        study = open_study(case_file)
        with guard(case_file):
            result = study.firing()
        if draw:
            drawing.start(_plots, result.firing, out, f"{study.case.name}_firing", study.case.name)
        files = exported(result, out, case_file)
        files += _drawn(drawing) if draw else []
    finish("firing", study.case.name, result, result.requirements, files, ci,
           lambda: print_firing(result.info.case_title, result.table))  # fmt: skip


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
    junit: JunitOpt = None,
    json: JsonOpt = None,
) -> None:
    """Counterweight sweep: RMS at the target journal per variant, ranked (paper Fig. 10);
    judge the sweep file's requirements on every variant (exit 3 if no variant meets
    them all).

    Resumable: OUT/<sweep>.h5 holds every finished variant; a rerun skips them.
    """
    from .gate import ci_options

    ci = ci_options(junit, json)
    single_thread_blas()
    if workers > max(64, 4 * (os.cpu_count() or 1)):
        fail(f"{sweep_file}:0: --workers: at most {max(64, 4 * (os.cpu_count() or 1))} processes, "
              f"got {workers}", EXIT_INPUT)  # fmt: skip
    check_out(out)
    draw = plots and have_matplotlib(importing=False)
    with _figures(draw) as drawing:
        _sweep(sweep_file, out, workers, scheduler, drawing if draw else None, ci)


def _sweep(
    sweep_file: Path, out: Path, workers: int, scheduler: str | None, drawing: Prepared | None,
    ci: CI,
) -> None:  # fmt: skip
    """The sweep command once its options are checked; Fig. 10 on ``drawing`` (None: no
    figure)."""
    from crankfe.api.sweep import load_sweep, sweep
    from crankfe.core.runtime.progress import stage

    def warn(line: str) -> None:
        typer.echo(f"warning: {line}", err=True)

    with stage("reading", detail=sweep_file.name), guard(sweep_file):  # importing pydantic
        plan = load_sweep(sweep_file, warn)
    if scheduler:
        try:
            import distributed  # noqa: F401
        except ImportError:
            fail('--scheduler needs dask.distributed: pip install "crankfe[cluster]"', EXIT_INPUT)

    def tell(r: VariantResult) -> None:
        if not r.ok:
            console().print(f"variant {r.name} failed: {r.error}", soft_wrap=True)

    results = sweep(plan, out, workers, scheduler, tell)
    _report_sweep(results, out, drawing, ci, sweep_file.stem)


def sweep_exit_code(result: SweepResult) -> int:
    """1 when no variant finished; 3 when the sweep has requirements and no variant is
    acceptable (finished, within the limits, meeting every requirement: the ranking is
    empty); else 0 — a design search passes when it found a design that passes."""
    from ._app import EXIT_REQUIREMENT

    if not any(r.ok for r in result.rows):
        return EXIT_ANALYSIS
    return EXIT_REQUIREMENT if result.requirements and result.best is None else 0


def _report_sweep(
    results: SweepResults, out: Path, drawing: Prepared | None, ci: CI, name: str
) -> None:
    """The files written (Fig. 10 drawn on ``drawing``, None: no figure) and the CI
    summaries, then the ranking and the requirements per variant printed; the exit code
    of :func:`sweep_exit_code`."""
    from .gate import finish, print_sweep_requirements
    from .printing import print_sweep

    result = results.sweep
    files = exported(results, out, Path(results.info.case_name))  # the files first
    if drawing is not None and result.best is not None:
        stem = files[0].stem
        drawing.start(_sweep_figure, result, out / f"{stem}_fig10_variants.png")
        files += _drawn(drawing)

    def show() -> None:
        print_sweep(result)
        print_sweep_requirements(result)

    finish("sweep", name, results, None, files, ci, show, sweep_exit_code(result))


def _sweep_figure(result: SweepResult, path: Path) -> list[Path]:
    """[Fig. 10] of a sweep (the list :func:`_drawn` takes)."""
    from crankfe.plots.firing import plot_sweep

    return [plot_sweep(result, path)]


@app.command()
def run(
    case_file: CaseArg, out: OutOpt = Path("results"), plots: PlotOpt = True,
    junit: JunitOpt = None, json: JsonOpt = None,
) -> None:  # fmt: skip
    """The whole pipeline: modal, FRF, firing load cases and RMS; one HDF5, one summary;
    judge the frequency, RMS and bearing-force requirements (exit 3 if one fails).  A case
    without load_cases runs what it has (modal and FRF, their files as those commands
    write them) and says what it skipped.

    Files: OUT/<case>.h5 (/model /modal /frf /loads /response /rms), OUT/<case>_rms.csv,
    OUT/<case>_rms.md, PNG figures.
    """
    from .gate import ci_options, finish
    from .printing import print_firing, print_modes

    ci = ci_options(junit, json)

    check_out(out)
    draw = plots and have_matplotlib(importing=False)
    with _figures(draw) as drawing:  # the figures on a second core while the FRF runs
        study = open_study(case_file)
        if study.case.load_cases is None:
            return _without_loads(study, case_file, out, plots, ci)
        with guard(case_file):
            result = study.run()
        if draw:
            drawing.start(_plots, result.firing, out, study.case.name)
        files = exported(result, out, case_file)
        files += _drawn(drawing) if draw else []

    def show() -> None:
        print_modes(result.info.case_title, result.modes)
        print_firing(result.info.case_title, result.table)

    finish("run", study.case.name, result, result.requirements, files, ci, show)


SKIPPED = ("skipped: the firing load cases, RMS and Figs. 7-8: the case has no load_cases "
           "section (add one, e.g. load_cases: {bore: 86 mm, gas_pressure: 60 bar}; "
           "docs/firing-and-sweep.md)")  # fmt: skip


def _without_loads(study: Study, case_file: Path, out: Path, plots: bool, ci: CI) -> None:
    """``crankfe run`` on a case without load cases: modal and FRF (the files of
    ``crankfe modal`` and ``crankfe frf``), then what was skipped; exit 0 unless a
    frequency requirement fails."""
    from crankfe.core.runtime.progress import stage

    from .gate import finish
    from .printing import print_modes

    with guard(case_file):
        modal = study.modal()
        frf = study.frf()
    files = exported(modal, out, case_file)
    frf_files = exported(frf, out, case_file)
    files += frf_files
    if plots and have_matplotlib():
        from crankfe.api.figures import draw

        with stage("plots"):
            files += draw(frf, out, frf_files[0].stem)
    d = frf.frf

    def show() -> None:
        print_modes(modal.info.case_title, modal.modes)
        con = console()
        con.print(f"FRF {d.method}; {d.frequencies.size} frequencies, {len(d.outputs)} outputs "
                  f"× {len(d.inputs)} inputs", soft_wrap=True)  # fmt: skip
        con.print(SKIPPED, soft_wrap=True)

    finish("run", study.case.name, modal, modal.requirements, files, ci, show)
