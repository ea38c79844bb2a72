"""Command ``crankfe diff A.h5 B.h5 [--rtol 1%]`` (issue 21): what moved between two
results of the same kind; exit 0 within the tolerance, 3 beyond it, 2 for files of
different kinds.

Registered on :data:`crankfe.cli._app.app`; the comparison is :mod:`crankfe.api.diff`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ._app import EXIT_INPUT, EXIT_REQUIREMENT, app, fail, guard

ResultA = Annotated[Path, typer.Argument(metavar="A", help="The reference result file (.h5).")]
ResultB = Annotated[Path, typer.Argument(metavar="B", help="The result file compared to A.")]
RtolOpt = Annotated[
    str, typer.Option("--rtol", help="Relative tolerance: 1% or 0.01.", show_default=True)
]
DiffJsonOpt = Annotated[
    str | None,
    typer.Option("--json", metavar="FILE",
                 help="Write the comparison as JSON (docs/ci.md); '-': on stdout."),
]  # fmt: skip
MdOpt = Annotated[Path | None, typer.Option("--md", metavar="FILE", help="Write the Markdown.")]


@app.command()
def diff(
    a: ResultA, b: ResultB, rtol: RtolOpt = "1%", json: DiffJsonOpt = None, md: MdOpt = None
) -> None:
    """Compare two results of the same kind: modes paired by MAC and their frequency
    shifts, RMS per load case and journal, run-up peaks and critical speeds, a sweep's
    RMS per variant and its best variant.  Prints Markdown; exit 0 within --rtol, 3
    beyond it, 2 for files of different kinds."""
    import json as jsonlib

    import crankfe
    from crankfe.api.diff import DiffError, compare, parse_rtol
    from crankfe.core.runtime.atomic import write_text

    from .gate import file_problem, step_summary
    from .interrupt import set_outcome

    for opt, path in (("--json", json), ("--md", md)):
        problem = None if path is None or str(path) == "-" else file_problem(Path(path))
        if problem is not None:
            fail(f"{path}:0: {opt}: {problem}", EXIT_INPUT)
    try:
        tol = parse_rtol(rtol)
    except ValueError as exc:
        fail(f"{rtol}:0: --rtol: {exc}", EXIT_INPUT)
    with guard(a):
        ra = crankfe.open(a)
    with guard(b):
        rb = crankfe.open(b)
    try:
        d = compare(ra, rb)
    except DiffError as exc:
        fail(f"{b}:0: (file): {exc}", EXIT_INPUT)
    code = EXIT_REQUIREMENT if d.beyond(tol) else 0
    set_outcome(code)
    text = d.markdown(tol, str(a), str(b))
    doc = jsonlib.dumps(d.as_dict(tol, str(a), str(b)), indent=2, ensure_ascii=False)
    if json not in (None, "-"):
        write_text(Path(json), doc + "\n")
    if md is not None:
        write_text(md, text)
    step_summary(text)
    typer.echo(doc if json == "-" else text.rstrip("\n"))
    raise typer.Exit(code)
