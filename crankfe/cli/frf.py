"""Commands ``frf``, ``correlate``, ``update`` and ``plot`` (on :data:`crankfe.cli._app.app`).

Heavy modules are imported inside the commands (``crankfe --help`` stays fast).
Exit codes as everywhere: 0 success, 2 bad input (one line, nothing written), 1 analysis failure.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ._app import (
    EXIT_ANALYSIS,
    EXIT_INPUT,
    CaseArg,
    OutOpt,
    ResultsArg,
    app,
    build,
    check_out,
    console,
    fail,
    load,
    study_error,
)

if TYPE_CHECKING:
    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.model.model import FEModel
    from crankfe.io.case import Case
    from crankfe.io.testdata import TestData

TestOpt = Annotated[Path, typer.Option("--test", "-t", help="Test data: .yaml, .csv, .uff/.unv.")]
NoPlots = Annotated[bool, typer.Option("--no-plots", help="Skip the PNG/SVG figures.")]


def _solve(case: Case, model: FEModel, n_modes: int | None = None) -> ModalResult:
    from crankfe.core.dynamics.modal import AnalysisError, ModalSettings, solve_modes

    settings = case.modal if n_modes is None else ModalSettings(n_modes, None, case.modal.rigid_tol)
    try:
        return solve_modes(model, settings, free=case.free)
    except (AnalysisError, RuntimeError, ArithmeticError) as exc:
        fail(f"{case.path}: analysis failed: {exc}", EXIT_ANALYSIS)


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
) -> None:
    """Frequency responses: OUT/<case>_frf.h5 (/frf), _frf.csv, plots (in-plane, out-plane)."""
    if method not in (None, "auto", "modal", "direct"):
        fail(f"--method: must be modal, direct or auto, got {method!r}", EXIT_INPUT)
    check_out(out)
    case = load(case_file)
    model = build(case)
    from crankfe.io.results_frf import write_frf_outputs
    from crankfe.studies.frf import run_frf
    from crankfe.studies.inputs import InputError

    try:
        study = run_frf(case, model, method)
    except InputError as exc:
        fail(study_error(case, exc), EXIT_INPUT)
    except ValueError as exc:
        fail(f"{case_file}: {exc}", EXIT_INPUT)
    files = write_frf_outputs(out, case, model, study)
    con = console()
    con.print(
        f"FRF {study.method} ({study.method_reason}); {study.frf.frequencies.size} "
        f"frequencies, {len(study.frf.outputs)} outputs × {len(study.frf.inputs)} inputs"
    )
    written = [files.h5, files.csv]
    if uff:
        written.append(_write_frf_uff(out / f"{case.name}_frf.uff", model, study))
    if not no_plots:
        written += _draw_result(files.h5, out)
    for p in written:
        con.print(f"wrote {p}", soft_wrap=True)


def _write_frf_uff(path: Path, model: FEModel, study: object) -> Path:
    """UFF 2411 (all named points), 55 (modes at the outputs), 58 (accelerance, input 1)."""
    import numpy as np

    from crankfe.io.testdata import MeasuredFRF
    from crankfe.io.testdata_uff import write_uff

    r = study.frf  # type: ignore[attr-defined]
    pts = {p.name: np.asarray(model.nodes)[p.node] for p in model.named_points}
    acc = MeasuredFRF(r.frequencies, r.accelerance[:, :, 0], r.outputs, r.inputs[0], "accelerance")
    modes = study.modes  # type: ignore[attr-defined]
    write_uff(path, pts, r.outputs, modes.frequencies, _shapes_at(study), acc)
    return path


def _shapes_at(study: object):  # type: ignore[no-untyped-def]
    """FE mode shapes at the FRF output DOF (rows of study.frf.outputs)."""
    import numpy as np

    rows = list(study.output_dofs)  # type: ignore[attr-defined]
    return np.asarray(study.modes.shapes)[rows]  # type: ignore[attr-defined]


def _draw_result(h5: Path, out: Path) -> list[Path]:
    from crankfe.core.runtime.progress import stage

    with stage("plots"):
        from crankfe.studies.drawing import draw_result

        return draw_result(h5, out)


@app.command()
def plot(
    results_file: ResultsArg,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="Output directory (default: next to the file)."),
    ] = None,
) -> None:
    """Redraw the figures of a result file: mode shapes and FRFs; Figs. 7-8 of a firing or
    run result; Fig. 10 of a sweep."""
    if not results_file.is_file():
        fail(f"{results_file}:0: (file): no such file", EXIT_INPUT)
    where = out or results_file.parent
    check_out(where)
    from crankfe.io.results import read_summary
    from crankfe.io.results_firing import read_firing, result_kind

    from .firing import firing_figures, plot_sweep_file

    try:
        kind = result_kind(results_file)
        if kind == "sweep":
            paths = plot_sweep_file(results_file, where)
        else:
            read_summary(results_file)  # a result file? (before matplotlib is imported)
            paths = _draw_result(results_file, where)
            if kind == "firing":
                paths += firing_figures(read_firing(results_file), where, results_file.stem)
    except (OSError, KeyError) as exc:
        fail(f"{results_file}:0: (file): not a crankfe result file ({exc})", EXIT_INPUT)
    con = console()
    for p in paths:
        con.print(f"wrote {p}", soft_wrap=True)


def _read_test(case: Case, model: FEModel | None, path: Path) -> TestData | None:
    """The test data (UFF needs the model's named points: None until ``model`` is given)."""
    if model is None and path.suffix.lower() in (".uff", ".unv"):
        return None
    import numpy as np

    from crankfe.io.case import CaseError
    from crankfe.io.testdata import read_test

    pts = {} if model is None else {p.name: np.asarray(model.nodes)[p.node]
                                    for p in model.named_points}  # fmt: skip
    try:
        return read_test(path, pts)
    except CaseError as exc:
        fail(str(exc), EXIT_INPUT)


def _case_and_test(case_file: Path, test: Path, out: Path) -> tuple[Case, FEModel, TestData]:
    """The case, its model and the test data; --out and a bad test file fail before the
    build."""
    check_out(out)
    case = load(case_file)
    data = _read_test(case, None, test)
    model = build(case)
    data = data or _read_test(case, model, test)
    assert data is not None
    return case, model, data


@app.command()
def correlate(
    case_file: CaseArg, test: TestOpt, out: OutOpt = Path("results"), no_plots: NoPlots = False
) -> None:
    """Test/analysis correlation: Table-1 view, MAC and pairing; modes identified from FRFs."""
    case, model, data = _case_and_test(case_file, test, out)
    from crankfe.studies.correlate_run import run_correlation, write_correlation
    from crankfe.studies.inputs import InputError

    modes = _solve(case, model, max(case.modal.n_modes or 10, 2 * max(data.n_modes, 10)))
    try:
        res = run_correlation(model, modes, data, str(test))
    except InputError as exc:
        fail(study_error(case, exc), EXIT_INPUT)
    for line in res.notes:
        typer.echo(line)
    from crankfe.core.runtime.progress import stage

    with stage("writing", detail="tables" if no_plots else "tables and plots"):
        paths = write_correlation(out, case.name, res, plots=not no_plots)
    console().print(res.table_markdown)
    for p in paths:
        console().print(f"wrote {p}", soft_wrap=True)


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
    max_evals: Annotated[int, typer.Option(help="Limit on model evaluations.")] = 12,
) -> None:
    """Update case parameters to the test frequencies; writes <case>_updated.yaml + table."""
    case, _, data = _case_and_test(case_file, test, out)  # the model: for UFF point names
    from crankfe.io.case import CaseError
    from crankfe.io.update_case import check_params, frequencies, write_update
    from crankfe.studies.update import run_update
    from crankfe.studies.update_report import report

    try:
        params = check_params(case, param)
        at = frequencies(case, params, 2 * data.n_modes)
        res = run_update(at, params, data, max_nfev=max_evals, log=typer.echo)
    except CaseError as exc:
        fail(str(exc), EXIT_INPUT)
    text = report(case.name, res)
    typer.echo(text)
    for p in write_update(out, case, params, res.values, text):
        console().print(f"wrote {p}", soft_wrap=True)
