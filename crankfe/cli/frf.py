"""Commands ``frf``, ``correlate``, ``update`` and ``plot`` (on :data:`crankfe.cli._app.app`).

Heavy modules are imported inside the commands (``crankfe --help`` stays fast).
Exit codes as everywhere: 0 success, 2 bad input (one line, nothing written), 1 analysis
failure, 3 a requirement failed (frf).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ._app import (
    EXIT_INPUT,
    CaseArg,
    JsonOpt,
    JunitOpt,
    OutOpt,
    ResultsArg,
    app,
    check_out,
    console,
    exported,
    fail,
    guard,
    open_study,
    written,
)

if TYPE_CHECKING:
    from crankfe.api.results import Result

TestOpt = Annotated[Path, typer.Option("--test", "-t", help="Test data: .yaml, .csv, .uff/.unv.")]
NoPlots = Annotated[bool, typer.Option("--no-plots", help="Skip the PNG/SVG figures.")]


@app.command()
def frf(
    case_file: CaseArg,
    out: OutOpt = Path("results"),
    method: Annotated[
        str | None, typer.Option(help="modal | direct | auto (default: the case's frf.method).")
    ] = None,
    uff: Annotated[
        bool, typer.Option("--uff", help="Also write <case>_frf.uff (55 + 58).")
    ] = False,
    no_plots: NoPlots = False,
    junit: JunitOpt = None,
    json: JsonOpt = None,
) -> None:
    """Frequency responses: OUT/<case>_frf.h5 (/frf), _frf.csv, plots (in-plane, out-plane);
    judge the frequency requirements (exit 3 if one fails)."""
    if method not in (None, "auto", "modal", "direct"):
        fail(f"--method: must be modal, direct or auto, got {method!r}", EXIT_INPUT)
    from crankfe.api.analyses import write_frf_uff

    from .gate import ci_options, finish

    ci = ci_options(junit, json)

    check_out(out)
    study = open_study(case_file)
    with guard(case_file):
        result = study.frf(method)
    files = exported(result, out, case_file)
    d = result.frf
    if uff:
        files.append(write_frf_uff(out / f"{study.case.name}_frf.uff", study.model, result.study))
    if not no_plots:
        files += _draw(result, out, files[0].stem)
    line = (f"FRF {d.method} ({result.study.method_reason}); {d.frequencies.size} "
            f"frequencies, {len(d.outputs)} outputs × {len(d.inputs)} inputs")  # fmt: skip
    finish("frf", study.case.name, result, result.requirements, files, ci,
           lambda: console().print(line))  # fmt: skip


def _draw(result: Result, out: Path, stem: str | None = None) -> list[Path]:
    """Every figure of ``result`` (crankfe.api.figures), as the "plots" stage; none
    without matplotlib."""
    from crankfe.core.runtime.progress import stage

    from .firing import have_matplotlib

    if not have_matplotlib():
        return []
    with stage("plots"):
        from crankfe.api.figures import draw

        return draw(result, out, stem)


@app.command()
def plot(
    results_file: ResultsArg,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="Output directory (default: next to the file)."),
    ] = None,
) -> None:
    """Redraw the figures of a result file, by its kind: mode shapes and FRFs; Figs. 7-8
    of a firing or run result; RMS, order cuts, Campbell and waterfall of a run-up;
    Fig. 10 of a sweep; the MAC of a correlation; the errors of an update."""
    import crankfe

    from .firing import have_matplotlib

    if not results_file.is_file():
        fail(f"{results_file}:0: (file): no such file", EXIT_INPUT)
    where = out or results_file.parent
    check_out(where)
    with guard(results_file):
        result = crankfe.open(results_file)
    paths = _draw(result, where)
    if not paths and have_matplotlib(importing=False):
        console().print(f"nothing to draw: this {result.kind} result holds no figure's data "
                        "(a correlation without test shapes has no MAC)")  # fmt: skip
    written(paths)


@app.command()
def correlate(
    case_file: CaseArg, test: TestOpt, out: OutOpt = Path("results"), no_plots: NoPlots = False
) -> None:
    """Test/analysis correlation: Table-1 view, MAC and pairing; modes identified from FRFs."""
    from crankfe.api.testing import read_test
    from crankfe.core.runtime.progress import stage

    check_out(out)
    study = open_study(case_file)
    with guard(case_file):
        read_test(study, test, with_model=False)  # a bad test file fails before the build
        result = study.correlate(test)
    for line in result.notes:
        typer.echo(line)
    with stage("writing", detail="tables" if no_plots else "tables and plots"):
        files = exported(result, out, case_file)
        if not no_plots:
            from crankfe.api.figures import draw

            files += draw(result, out, f"{study.case.name}_correlation")
    console().print(result.markdown)
    written(files)


@app.command()
def update(
    case_file: CaseArg,
    test: TestOpt,
    param: Annotated[
        list[str],
        typer.Option(
            "--param", "-p", help="Case key to adjust, e.g. crankshaft.webs.thickness[=0.8x:1.2x]."
        ),
    ],
    out: OutOpt = Path("results"),
    max_evals: Annotated[
        int,
        typer.Option(
            help=(
                "Limit on model evaluations, all counted: an optimiser step costs one, and its "
                "Jacobian one per parameter (at least 1 + parameters)."
            )
        ),
    ] = 12,
) -> None:
    """Update case parameters to the test frequencies; writes <case>_updated.yaml + table."""
    check_out(out)
    study = open_study(case_file)
    with guard(case_file):
        result = study.update(test, param, max_evals, log=typer.echo)
    typer.echo(result.report)
    written(exported(result, out, case_file))
