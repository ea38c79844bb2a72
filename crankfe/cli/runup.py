"""Command ``crankfe runup`` (issue 10): harmonic response over a range of engine speeds.

Registered on :data:`crankfe.cli.app`; heavy modules are imported inside the command.
"""

from __future__ import annotations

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


def _runup_study(case_file: Path):  # type: ignore[no-untyped-def]
    """(case, model, modes, run-up study); input problems exit 2, numerics 1."""
    import numpy as np

    from crankfe.core.dynamics.loads import LoadError
    from crankfe.core.dynamics.modal import AnalysisError
    from crankfe.studies.runup import run_runup, runup_modes

    case = load(case_file)
    if case.load_cases is None or case.load_cases.runup is None:
        fail(f"{case_file}:0: load_cases.runup: missing: add load_cases.runup: "
              "{rpm: {from: 800, to: 6500, step: 25}} (docs/firing-and-sweep.md)",
              EXIT_INPUT)  # fmt: skip
    model = build(case)
    try:
        modes = runup_modes(model, case.load_cases, case.free)
        study = run_runup(case, model, None, modes)
    except LoadError as exc:
        fail(str(case.source.error(("load_cases", exc.key), exc.message)), EXIT_INPUT)
    except (AnalysisError, ArithmeticError, np.linalg.LinAlgError) as exc:
        fail(f"{case_file}: analysis failed: {type(exc).__name__}: {exc}", EXIT_ANALYSIS)
    return case, model, modes, study


def _print_runup(title: str, s) -> None:  # type: ignore[no-untyped-def]
    from rich.table import Table

    from crankfe.core.dynamics.quantities import FRAMES, UNITS

    q = s.quantity
    t = s.table()
    table = Table(title=f"{title}: run-up {s.rpm[0]:g}–{s.rpm[-1]:g} rpm ({s.rpm.size} "
                        f"speeds × {s.orders.size} orders), {s.load_case}")  # fmt: skip
    for col in ("journal", f"peak RMS {q} [{UNITS[q]}]", "at rpm"):
        table.add_column(col, justify="left" if col == "journal" else "right")
    for ji, j in enumerate(s.journals):
        r = int(t[:, ji].argmax())
        table.add_row(j, f"{t[r, ji]:.4g}", f"{s.rpm[r]:g}")
    con = console()
    con.print(table)
    con.print(f"excitation: {s.excitation}; frame: {FRAMES[q]}", soft_wrap=True)
    j, rpm, _ = s.peak()
    crit = s.dominant_crossing()
    why = "" if crit is None else (
        f" (order {crit.order:g} × mode {crit.mode}, {crit.frequency:.1f} Hz {crit.family}, "
        f"critical at {crit.rpm:.0f} rpm)")  # fmt: skip
    con.print(f"{len(s.critical)} critical speeds in the range; peak at {j}, {rpm:g} rpm{why}",
              soft_wrap=True)  # fmt: skip


def _runup_plots(s, out: Path, stem: str) -> list[Path]:  # type: ignore[no-untyped-def]
    from crankfe.cli.firing import have_matplotlib

    if not have_matplotlib():
        return []
    from crankfe.core.runtime.progress import stage

    names = ("rms", "order_cuts", "campbell", "waterfall")
    written = []
    with stage("plots", total=len(names)) as st:
        from crankfe import plots_runup as pr

        for name, fn in zip(names, (pr.plot_runup_rms, pr.plot_order_cuts, pr.plot_campbell,
                                    pr.plot_waterfall)):  # fmt: skip
            written.append(fn(s, out / f"{stem}_{name}.png"))
            st.advance()
    return written


@app.command()
def runup(case_file: CaseArg, out: OutOpt = Path("results"), plots: PlotOpt = True) -> None:
    """Run-up: harmonic response to the pressure trace's orders at every engine speed of
    load_cases.runup, order cuts, Campbell diagram and critical speeds, waterfall.

    Files: OUT/<case>_runup.h5 (/runup), _runup_rms.csv, _critical_speeds.csv, _runup.md,
    PNG figures.
    """
    from crankfe.cli.firing import single_thread_blas

    single_thread_blas()
    check_out(out)
    from crankfe.io.results_runup import write_runup_outputs

    case, model, modes, study = _runup_study(case_file)
    files = write_runup_outputs(out, case, model, modes, study)
    _print_runup(case.title or case.name, study)
    written = [files.h5, files.csv, files.critical_csv, files.markdown]
    written += _runup_plots(study, out, f"{case.name}_runup") if plots else []
    for path in written:
        console().print(f"wrote {path}", soft_wrap=True)
