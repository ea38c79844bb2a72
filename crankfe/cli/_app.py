"""The Typer application of ``crankfe``, its exit codes and the helpers every command uses.

The commands live in one module per group (:mod:`crankfe.cli.model`,
:mod:`crankfe.cli.firing`, :mod:`crankfe.cli.frf`), registered on :data:`app` when the
package :mod:`crankfe.cli` is imported.  Heavy modules (numpy, scipy, h5py, pydantic,
yaml, rich) are imported inside the commands so that ``crankfe --help`` starts fast.
Exit codes: 0 success, 2 bad input (one line ``file:line: key: what`` on stderr),
1 analysis failure, 3 a requirement failed (or ``crankfe diff``: beyond the tolerance),
130 interrupted.
"""

from __future__ import annotations

import contextlib
import functools
import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

# One BLAS thread unless the user says otherwise (set before numpy is imported): the
# condensation's many small dense kernels, and the sweep's worker processes, run several
# times slower with OpenBLAS's thread pool on a busy 2-core machine (measured: a 35-column
# solve of a web half 0.1 s single-threaded, 7 s with 2 threads under load).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
# crankfe uses no pydantic plugin: skip their entry-point scan (~10 ms of every start)
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

import typer  # noqa: E402

if TYPE_CHECKING:
    from collections.abc import Iterator

    from rich.console import Console

    from crankfe.api.results import Result
    from crankfe.api.study import Study

EXIT_ANALYSIS = 1
EXIT_INPUT = 2
EXIT_REQUIREMENT = 3

app = typer.Typer(
    name="crankfe",
    help="Crankshaft vibration by 3D Timoshenko beam finite elements: modal analysis, "
    "frequency responses, firing response, counterweight sweeps.  Exit codes: 0 done, "
    "1 analysis failed, 2 bad input, 3 a requirement failed (diff: beyond the tolerance), "
    "130 interrupted.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)

CaseArg = Annotated[
    Path,
    typer.Argument(
        metavar="CASE", help="YAML case file (see docs/case-format.md).", show_default=False
    ),
]
OutOpt = Annotated[Path, typer.Option("--out", "-o", help="Output directory.")]
JunitOpt = Annotated[
    Path | None,
    typer.Option("--junit", metavar="FILE", help="Write JUnit XML: one test case per requirement."),
]
JsonOpt = Annotated[
    str | None,
    typer.Option("--json", metavar="FILE",
                 help="Write the summary (key results, requirements) as JSON "
                 "(docs/ci.md); '-': on stdout, instead of the tables."),
]  # fmt: skip
ResultsArg = Annotated[
    Path, typer.Argument(metavar="RESULTS", help="A crankfe result file (.h5).", show_default=False)
]


def _version(value: bool) -> None:
    if value:
        from crankfe.version import __version__

        typer.echo(f"crankfe {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    ctx: typer.Context,
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
    cache_dir: Annotated[
        Path | None,
        typer.Option(
            "--cache-dir",
            help="Directory of the cache of condensed webs and segments "
            "[default: CRANKFE_CACHE_DIR, else the user cache directory].",
            show_default=False,
        ),
    ] = None,
    no_cache: Annotated[
        bool,
        typer.Option("--no-cache", help="Neither read nor write the cache (CRANKFE_NO_CACHE=1)."),
    ] = False,
    web_cache: Annotated[
        Path | None,
        typer.Option("--web-cache", help="Deprecated alias of --cache-dir.", hidden=True),
    ] = None,
    quiet: Annotated[
        bool,
        typer.Option(
            "--quiet",
            "-q",
            envvar="CRANKFE_QUIET",
            help="No progress display (shown on stderr only when it is a terminal).",
        ),
    ] = False,
) -> None:
    """Crankshaft vibration by 3D Timoshenko beam finite elements: modal analysis, FRF,
    firing response, counterweight sweeps.  Exit codes: 0 done, 1 analysis failed, 2 bad
    input, 3 a requirement failed (diff: beyond the tolerance), 130 interrupted."""
    from crankfe.cli.progress import terminal_progress, wanted
    from crankfe.io.webcache import setup_cache

    if wanted(quiet):
        ctx.with_resource(terminal_progress())

    setup_cache(cache_dir, web_cache, no_cache)
    _use_cores(ctx)


def _use_cores(ctx: typer.Context) -> None:
    """The symmetry halves of a 3D part on two processes where there are two cores
    (CRANKFE_JOBS=1: one process), for this command only."""
    from crankfe.core.runtime.parallel import set_workers

    jobs = os.environ.get("CRANKFE_JOBS", "")
    set_workers(int(jobs) if jobs.isdigit() else min(2, os.cpu_count() or 1))
    ctx.call_on_close(lambda: set_workers(1))


def fail(message: str, code: int) -> NoReturn:
    """Print ``message`` as one line on stderr (whitespace and line breaks collapsed) and
    exit with ``code``."""
    typer.echo(" ".join(message.split()), err=True)
    raise typer.Exit(code)


def check_out(out: Path) -> None:
    """Exit 2 before any work if ``--out`` cannot be the output directory."""
    from crankfe.io.outpath import out_problem

    problem = out_problem(out)
    if problem is not None:
        fail(f"{out}:0: --out: {problem}", EXIT_INPUT)


def console() -> Console:
    """The console of results and tables (stdout): no highlighting, and markup off, so
    user text (a case ``name:``, a variant name with ``[/]`` or ``[bold]``) prints as
    written, never as rich markup; off a terminal, no line is wrapped (tables:
    :func:`crankfe.cli.grid.emit`)."""
    con = _console_type()(highlight=False, markup=False)
    con.soft_wrap = not con.is_terminal  # a log keeps every line whole (issue 21)
    return con


@functools.cache
def _console_type() -> type[Console]:
    """rich's Console, but a closed pipe exits with the command's own code
    (:func:`crankfe.cli.interrupt.closed_pipe`), not rich's 1."""
    from rich.console import Console

    from .interrupt import closed_pipe

    class LogConsole(Console):
        def on_broken_pipe(self) -> None:
            closed_pipe()

    return LogConsole


def open_study(path: Path) -> Study:
    """The study of the case file ``path`` (its warnings on stderr); bad input exits 2.
    The cache is the one the root options set up."""
    from crankfe.core.runtime.progress import stage

    with stage("reading", detail=path.name):  # most of it: importing pydantic, numpy
        from crankfe.api.study import Study
        from crankfe.io.errors import CaseError

        try:
            study = Study.from_file(path, cache=None)
        except CaseError as exc:
            error = str(exc)
        else:
            for line in study.case.warnings:
                typer.echo(f"warning: {line}", err=True)
            return study
    fail(error, EXIT_INPUT)


@contextlib.contextmanager
def guard(what: Path) -> Iterator[None]:
    """Bad input (a case, test or result file) exits 2 with its one line; an analysis
    that failed exits 1 with ``what: analysis failed: why`` (CRANKFE_DEBUG=1: raised)."""
    from crankfe.core.dynamics.errors import AnalysisError
    from crankfe.io.errors import CaseError, ResultFileError

    try:
        yield
    except (CaseError, ResultFileError) as exc:
        fail(str(exc), EXIT_INPUT)
    except AnalysisError as exc:
        if os.environ.get("CRANKFE_DEBUG", "0") not in ("", "0"):
            raise
        cause = exc.__cause__
        hint = " (CRANKFE_DEBUG=1 for a traceback)" if cause is not None else ""
        fail(f"{what}: analysis failed: {exc}{hint}", EXIT_ANALYSIS)


def exported(result: Result, out: Path, what: Path) -> list[Path]:
    """The files of ``result`` written into ``out``; a write that fails (a full disk, a
    name taken by a directory) exits 1 with one line, nothing renamed into place."""
    try:
        return result.export(out)
    except OSError as exc:
        fail(f"{out}:0: (output): cannot write the results of {what}: {exc}", EXIT_ANALYSIS)


def written(paths: list[Path]) -> None:
    """``wrote PATH`` for every file written, on stdout."""
    con = console()
    for path in paths:
        con.print(f"wrote {path}", soft_wrap=True)


def vec(v: object) -> str:
    """``(a, b, c)`` with round-off noise (below 1e-12 of the largest entry) shown as 0."""
    import numpy as np

    a = np.asarray(v, dtype=float).ravel()
    scale = float(np.max(np.abs(a))) if a.size and np.all(np.isfinite(a)) else 0.0
    a = np.where(np.abs(a) < 1e-12 * scale, 0.0, a)
    return "(" + ", ".join(f"{x:.6g}" for x in a) + ")"


def matrix(m: object) -> list[str]:
    """A 3×3 matrix as three text rows, round-off noise (below 1e-12 of the largest) as 0."""
    import numpy as np

    rows = np.asarray(m, dtype=float).reshape(3, 3)
    scale = float(np.max(np.abs(rows))) if np.all(np.isfinite(rows)) else 0.0
    rows = np.where(np.abs(rows) < 1e-12 * scale, 0.0, rows)
    return ["[" + "  ".join(f"{x:11.5g}" for x in row) + "]" for row in rows]


#: First-generation threshold of the cyclic collector in the command-line process.  A
#: command allocates ~10^5 container objects while importing (pydantic, typer, the
#: schema), and the default 700 ran ~170 collections, 40 ms of a warm ``modal``.
GC_THRESHOLD_GEN0 = 10_000


def main() -> None:
    """Console-script entry point (Ctrl-C: exit 130 and what was kept, crankfe.cli.interrupt).

    The cyclic collector runs less often (:data:`GC_THRESHOLD_GEN0`; numeric work frees
    its arrays by reference count) and is frozen on the way out: the interpreter's
    final collections over every imported module's objects took 0.1 s of each command.
    Atexit handlers still run and every file is closed by its ``with``; what is skipped
    is the cycle search, so cyclic garbage left at exit is not finalised (crankfe holds
    nothing there that needs it)."""
    import gc

    from crankfe.cli.interrupt import run

    gc.set_threshold(GC_THRESHOLD_GEN0, *gc.get_threshold()[1:])
    try:
        run(app)
    finally:
        gc.freeze()
