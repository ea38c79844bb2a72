"""The ``crankfe`` command line: check, modal, show, schema.

Heavy modules (numpy, scipy, h5py, pydantic, yaml, rich) are imported inside the
commands so that ``crankfe --help`` starts fast.  Exit codes: 0 success, 2 bad input
(one line ``file:line: key: what`` on stderr), 1 analysis failure.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

# One BLAS thread unless the user says otherwise (set before numpy is imported): the
# condensation's many small dense kernels, and the sweep's worker processes, run several
# times slower with OpenBLAS's thread pool on a busy 2-core machine (measured: a 35-column
# solve of a web half 0.1 s single-threaded, 7 s with 2 threads under load).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import typer  # noqa: E402

if TYPE_CHECKING:
    from collections.abc import Sequence

    from rich.console import Console

    from crankfe.core.geometry import Throw
    from crankfe.core.model import FEModel
    from crankfe.io.case import Case

EXIT_ANALYSIS = 1
EXIT_INPUT = 2

app = typer.Typer(
    name="crankfe",
    help="Crankshaft vibration by 3D Timoshenko beam finite elements: modal analysis.",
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
ResultsArg = Annotated[
    Path, typer.Argument(metavar="RESULTS", help="A crankfe result file (.h5).", show_default=False)
]


def _version(value: bool) -> None:
    if value:
        from crankfe import __version__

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
    """Crankshaft vibration by 3D Timoshenko beam finite elements: modal analysis."""
    from crankfe.cli_progress import terminal_progress, wanted
    from crankfe.io.webcache import setup_cache

    if wanted(quiet):
        ctx.with_resource(terminal_progress())

    setup_cache(cache_dir, web_cache, no_cache)
    _use_cores(ctx)


def _use_cores(ctx: typer.Context) -> None:
    """The symmetry halves of a 3D part on two processes where there are two cores
    (CRANKFE_JOBS=1: one process), for this command only."""
    from crankfe.core.parallel import set_workers

    jobs = os.environ.get("CRANKFE_JOBS", "")
    set_workers(int(jobs) if jobs.isdigit() else min(2, os.cpu_count() or 1))
    ctx.call_on_close(lambda: set_workers(1))


def _fail(message: str, code: int) -> NoReturn:
    """Print ``message`` as one line on stderr (whitespace and line breaks collapsed)."""
    typer.echo(" ".join(message.split()), err=True)
    raise typer.Exit(code)


def _check_out(out: Path) -> None:
    """Exit 2 before any work if ``--out`` cannot be the output directory."""
    from crankfe.io.outpath import out_problem

    problem = out_problem(out)
    if problem is not None:
        _fail(f"{out}:0: --out: {problem}", EXIT_INPUT)


def _console() -> Console:
    """The console of results and tables: markup off, so user text (a case ``name:``, a
    variant name with ``[/]`` or ``[bold]``) prints as written, never as rich markup."""
    from rich.console import Console

    return Console(highlight=False, markup=False)


def _load(path: Path) -> Case:
    from crankfe.core.progress import stage

    with stage("reading", detail=path.name):  # most of it: importing pydantic, numpy
        from crankfe.io.case import CaseError, load_case

        try:
            return load_case(path)
        except CaseError as exc:
            error = str(exc)
    _fail(error, EXIT_INPUT)


def _build(case: Case, *, condense: bool = True) -> FEModel:
    """The case's FE model; ``condense=False``: its layout only (no web condensed)."""
    from crankfe.core.build import build_model
    from crankfe.core.geometry import GeometryError
    from crankfe.io.bounds import modes_problem

    try:
        model = build_model(
            case.crankshaft, case.supports, case.mesh, case.points, condense=condense
        )
    except GeometryError as exc:
        _fail(str(case.locate(exc)), EXIT_INPUT)
    too_many = modes_problem(case.modal.n_modes, model.n_dof, model.expected_rigid_modes)
    if too_many is not None:
        _fail(str(case.source.error(("analysis", "n_modes"), too_many)), EXIT_INPUT)
    return model


def _vec(v: object) -> str:
    """``(a, b, c)`` with round-off noise (below 1e-12 of the largest entry) shown as 0."""
    import numpy as np

    a = np.asarray(v, dtype=float).ravel()
    scale = float(np.max(np.abs(a))) if a.size and np.all(np.isfinite(a)) else 0.0
    a = np.where(np.abs(a) < 1e-12 * scale, 0.0, a)
    return "(" + ", ".join(f"{x:.6g}" for x in a) + ")"


def _matrix(m: object) -> list[str]:
    import numpy as np

    rows = np.asarray(m, dtype=float).reshape(3, 3)
    scale = float(np.max(np.abs(rows))) if np.all(np.isfinite(rows)) else 0.0
    rows = np.where(np.abs(rows) < 1e-12 * scale, 0.0, rows)
    return ["[" + "  ".join(f"{x:11.5g}" for x in row) + "]" for row in rows]


@app.command()
def check(case_file: CaseArg) -> None:
    """Validate a case file and print the model summary (no condensing, no solving)."""
    case = _load(case_file)
    model = _build(case, condense=False)  # the layout: every count of the full build
    from crankfe.core.massprops import geometry_mass_properties

    crank = case.crankshaft
    exact = geometry_mass_properties(crank)
    n_webs = sum(se.name.startswith("web") for se in model.superelements)
    n_seg = len(model.superelements) - n_webs
    rows = _matrix(exact.inertia)
    title = typer.style(case.title or case.name, bold=True)  # plain unless a terminal
    lines = [
        f"{title}  ({case_file}): valid",
        f"  boundary        {case.supports.kind}",
        f"  throws          {crank.n_throws}",
        f"  nodes           {model.n_nodes}",
        f"  beam elements   {model.n_beams}",
        f"  superelements   {len(model.superelements)} ({n_webs} webs, {n_seg} segments)",
        f"  point masses    {len(model.point_masses)}",
        f"  springs         {len(model.springs)}",
        f"  DOF             {model.n_dof}",
        f"  mass            {exact.mass:.6g} kg  (exact, geometry: {_mass_contents(model)})",
        f"  CG              {_vec(exact.cg)} m",
        f"  inertia at CG   {rows[0]} kg m²",
        *(f"                  {row}" for row in rows[1:]),
    ]
    recip = _reciprocating(crank.throws)
    if recip:
        lines.append(f"  reciprocating   {recip}")
    kinds: dict[str, list[str]] = {}
    for p in model.named_points:
        kinds.setdefault(p.kind, []).append(p.name)
    lines += [f"  {kind + ' points':15} {' '.join(names)}" for kind, names in kinds.items()]
    typer.echo("\n".join(lines))  # not rich: its import alone is ~5 % of the budget


def _reciprocating(throws: Sequence[Throw]) -> str:
    """The reciprocating masses at the pins, kept out of the crankshaft's mass
    properties ('' when there are none)."""
    at = [(f"P{i + 1}", t.reciprocating_mass) for i, t in enumerate(throws)]
    at = [(pin, m) for pin, m in at if m > 0.0]
    if not at:
        return ""
    if len({m for _, m in at}) == 1:
        where = f"{at[0][1]:.6g} kg at " + " ".join(pin for pin, _ in at)
    else:
        where = ", ".join(f"{m:.6g} kg at {pin}" for pin, m in at)
    total = sum(m for _, m in at)
    return f"{total:.6g} kg  ({where}, along y; not in the mass, CG, inertia above)"


def _mass_contents(model: FEModel) -> str:
    """What the crankshaft's mass properties include: the solid and its rigid
    attachments (lumped masses, added counterweights), as in ``geometry_mass_properties``."""
    n = sum(p.part == "crankshaft" for p in model.point_masses)
    return "solid" if n == 0 else f"solid + {n} attached mass{'es' if n > 1 else ''}"


@app.command()
def modal(case_file: CaseArg, out: OutOpt = Path("results")) -> None:
    """Modal analysis: write <case>.h5 and the mode tables into OUT.

    Files: OUT/<case>.h5, OUT/<case>_modes.csv, OUT/<case>_modes.md (atomically).
    """
    _check_out(out)
    case = _load(case_file)
    model = _build(case)
    import numpy as np

    from crankfe.core.modal import AnalysisError, solve_modes
    from crankfe.io.results import write_outputs

    try:
        result = solve_modes(model, case.modal, free=case.free)
    except AnalysisError as exc:
        _fail(f"{case_file}: analysis failed: {exc}", EXIT_ANALYSIS)
    except (RuntimeError, ArithmeticError, np.linalg.LinAlgError) as exc:
        if os.environ.get("CRANKFE_DEBUG"):
            raise
        what = f"{type(exc).__name__}: {exc}"
        _fail(f"{case_file}: analysis failed: {what} (CRANKFE_DEBUG=1 for a traceback)", 1)
    files = write_outputs(out, case, model, result)
    _print_modes(case.title or case.name, result)
    con = _console()
    for path in (files.h5, files.csv, files.markdown):
        con.print(f"wrote {path}", soft_wrap=True)


def _print_modes(title: str, result: object) -> None:
    from rich.table import Table

    from crankfe.io.tables import ENERGY_LABELS

    r = result  # ModalResult or ResultSummary: same field names
    table = Table(title=f"{title}: elastic modes")
    for col in ("mode", "f [Hz]", "family", *(f"{e} %" for e in ENERGY_LABELS)):
        table.add_column(col, justify="left" if col == "family" else "right")
    for i, f in enumerate(r.frequencies):  # type: ignore[attr-defined]
        energy = [f"{100 * v:.1f}" for v in r.energy_fractions[i]]  # type: ignore[attr-defined]
        table.add_row(str(i + 1), f"{f:.1f}", r.families[i], *energy)  # type: ignore[attr-defined]
    con = _console()
    con.print(table)
    n_rigid = len(r.rigid_frequencies)  # type: ignore[attr-defined]
    if n_rigid:
        con.print(f"{n_rigid} rigid-body modes (reported apart)")
    con.print(f"orthogonality error {r.orthogonality_error:.2e}")  # type: ignore[attr-defined]


@app.command()
def show(results_file: ResultsArg) -> None:
    """Print what a result file holds."""
    from crankfe.io.results import read_summary

    if results_file.exists() and not results_file.is_file():  # a directory, pipe, device
        _fail(f"{results_file}:0: (file): not a regular file", EXIT_INPUT)
    try:
        s = read_summary(results_file)
    except FileNotFoundError:
        _fail(f"{results_file}:0: (file): no such file", EXIT_INPUT)
    except (OSError, KeyError) as exc:
        _fail(f"{results_file}:0: (file): not a crankfe result file ({exc})", EXIT_INPUT)
    con = _console()
    from rich.text import Text

    con.print(Text.assemble((s.case_title, "bold"), f"  case {s.case_name}, {s.analysis}"))
    con.print(f"  written by crankfe {s.crankfe_version} at {s.created_utc} (units SI)")
    con.print(f"  model: {s.n_nodes} nodes, {s.n_beams} beam elements, "
              f"{s.n_superelements} superelements, {s.n_point_masses} point masses, "
              f"{s.n_springs} springs, {s.n_dof} DOF")  # fmt: skip
    con.print(f"  mass {s.mass:.6g} kg, CG {_vec(s.cg)} m")
    con.print(f"  named points: {' '.join(s.named_points)}", soft_wrap=True)
    _print_modes(s.case_title, s)
    con.print("datasets: " + ", ".join(s.datasets))


@app.command()
def schema() -> None:
    """Print the JSON Schema of a case file."""
    from crankfe.io.schema import json_schema

    typer.echo(json_schema())


def main() -> None:
    """Console-script entry point (Ctrl-C: exit 130 and what was kept, crankfe.cli_interrupt)."""
    from crankfe.cli_interrupt import run

    run(app)


import crankfe.cli_firing  # noqa: E402,F401
from crankfe import cli_frf  # noqa: E402,F401

if __name__ == "__main__":
    main()
