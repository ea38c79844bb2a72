"""Command ``crankfe runup`` (issue 10): harmonic response over a range of engine speeds.

Registered on :data:`crankfe.cli.app`; heavy modules are imported inside the command.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ._app import CaseArg, JsonOpt, JunitOpt, OutOpt, app, check_out, exported, guard, open_study

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import RunupStudy

PlotOpt = Annotated[bool, typer.Option("--plots/--no-plots", help="Write PNG figures.")]


def _runup_plots(s: RunupStudy, out: Path, stem: str, case: str = "") -> list[Path]:
    from crankfe.cli.firing import have_matplotlib

    if not have_matplotlib():
        return []
    from crankfe.api.figures import runup_figures
    from crankfe.core.runtime.progress import stage

    with stage("plots"):
        return runup_figures(s, out, stem, case)


@app.command()
def runup(
    case_file: CaseArg, out: OutOpt = Path("results"), plots: PlotOpt = True,
    junit: JunitOpt = None, json: JsonOpt = None,
) -> None:  # fmt: skip
    """Run-up: harmonic response to the pressure trace's orders at every engine speed of
    load_cases.runup, order cuts, Campbell diagram and critical speeds, waterfall; judge
    the frequency, Campbell-margin and peak requirements (exit 3 if one fails).

    Files: OUT/<case>_runup.h5 (/runup), _runup_rms.csv, _critical_speeds.csv, _runup.md,
    PNG figures.
    """
    from crankfe.cli.firing import single_thread_blas

    from .gate import ci_options, finish
    from .printing import print_runup

    ci = ci_options(junit, json)

    single_thread_blas()
    check_out(out)
    study = open_study(case_file)
    with guard(case_file):
        result = study.runup()
    files = exported(result, out, case_file)
    files += _runup_plots(result.runup, out, f"{study.case.name}_runup", study.case.name) \
        if plots else []  # fmt: skip
    finish("runup", study.case.name, result, result.requirements, files, ci,
           lambda: print_runup(result.info.case_title, result.runup))  # fmt: skip
