"""Commands on one model: ``check``, ``draw``, ``modal``, ``show``, ``schema``.

Registered on :data:`crankfe.cli._app.app`; heavy modules are imported inside the commands.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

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
    matrix,
    vec,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from crankfe.core.geometry.geometry import AnyWeb, Crankshaft, Throw
    from crankfe.core.model.model import FEModel


@app.command()
def check(case_file: CaseArg) -> None:
    """Validate a case file and print the model summary (no condensing, no solving)."""
    case = load(case_file)
    model = build(case, condense=False)  # the layout: every count of the full build
    from crankfe.core.geometry.crankmass import geometry_mass_properties

    crank = case.crankshaft
    exact = geometry_mass_properties(crank)
    n_webs = sum(se.name.startswith("web") for se in model.superelements)
    n_seg = len(model.superelements) - n_webs
    rows = matrix(exact.inertia)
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
        f"  CG              {vec(exact.cg)} m",
        f"  inertia at CG   {rows[0]} kg m²",
        *(f"                  {row}" for row in rows[1:]),
    ]
    lines += _web_lines(crank, exact.mass, float(exact.cg[0]))
    recip = _reciprocating(crank.throws)
    if recip:
        lines.append(f"  reciprocating   {recip}")
    kinds: dict[str, list[str]] = {}
    for p in model.named_points:
        kinds.setdefault(p.kind, []).append(p.name)
    lines += [f"  {kind + ' points':15} {' '.join(names)}" for kind, names in kinds.items()]
    typer.echo("\n".join(lines))  # not rich: its import alone is ~5 % of the budget


@app.command()
def draw(case_file: CaseArg, out: OutOpt = Path("results")) -> None:
    """Draw the crank as modelled: side view and each distinct web, dimensioned.

    Files: OUT/<case>_crank.png and OUT/<case>_crank.svg (atomically; nothing is solved).
    """
    check_out(out)
    case = load(case_file)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        fail('draw needs matplotlib: pip install "crankfe[plot]"', EXIT_ANALYSIS)
    from crankfe.core.runtime.progress import stage

    with stage("drawing", detail=case_file.name):
        from crankfe.plots_shapes import draw_crank

        files = draw_crank(case.crankshaft, out / f"{case.name}_crank", case.title or case.name)
    con = console()
    for path in files:
        con.print(f"wrote {path}", soft_wrap=True)


def _shape(web: AnyWeb) -> str:
    """A web's shape in a few words: ``rectangle``, ``fan, cw 85 mm ±70°``, ``outline, 6 edges``."""
    import math

    from crankfe.core.geometry.webshape import FanWeb, OutlineWeb

    if isinstance(web, FanWeb):
        cw = web.counterweight
        if cw is None:
            return "fan, no cw"
        return f"fan, cw {cw.radius * 1e3:.4g} mm ±{math.degrees(cw.half_angle):.4g}°"
    if isinstance(web, OutlineWeb):
        return f"outline, {len(web.vertices)} edges"
    return "rectangle"


def _web_lines(crank: Crankshaft, mass: float, x_cg: float) -> list[str]:
    """Per web: shape and exact mass properties (mass, axial and radial CG, static
    unbalance m·s_cg along its throw, its couple m·s_cg·(x − x_cg) about the shaft's CG),
    then the shaft's static and couple unbalance."""
    from crankfe.core.geometry.crankmass import placed_web_mass_properties
    from crankfe.core.geometry.geometry import web_placements
    from crankfe.core.geometry.webregion import web_local_mass_properties
    from crankfe.core.model.variants import unbalance

    r, rho = crank.crank_radius, crank.material.rho
    out = [f"  {'webs':15} {'shape':24} {'mass kg':>8} {'x_cg mm':>8} {'s_cg mm':>8} "
           f"{'m·s_cg kg m':>12} {'couple kg m²':>13}"]  # fmt: skip
    for k, wp in enumerate(web_placements(crank)):
        local = web_local_mass_properties(wp.web, r, rho)
        x = float(placed_web_mass_properties(wp, r, rho).cg[0])
        ms = local.mass * float(local.cg[1])
        out.append(f"  {'':15} {f'{k + 1} {_shape(wp.web)}':24} {local.mass:8.4f} "
                   f"{x * 1e3:8.2f} {local.cg[1] * 1e3:8.2f} {ms:12.4e} "
                   f"{ms * (x - x_cg):13.4e}")  # fmt: skip
    u = unbalance(crank)
    tiny = 1e-12 * mass * r  # the round-off of a balanced shaft
    static, couple = (v if abs(v) > tiny else 0.0 for v in (u.static, u.couple))
    out.append(f"  {'unbalance':15} static {static:.3g} kg m, couple {couple:.3g} kg m² "
               "(of the shaft, about its CG)")  # fmt: skip
    return out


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
    check_out(out)
    case = load(case_file)
    model = build(case)
    import numpy as np

    from crankfe.core.dynamics.modal import AnalysisError, solve_modes
    from crankfe.io.results import write_outputs

    try:
        result = solve_modes(model, case.modal, free=case.free)
    except AnalysisError as exc:
        fail(f"{case_file}: analysis failed: {exc}", EXIT_ANALYSIS)
    except (RuntimeError, ArithmeticError, np.linalg.LinAlgError) as exc:
        if os.environ.get("CRANKFE_DEBUG"):
            raise
        what = f"{type(exc).__name__}: {exc}"
        fail(f"{case_file}: analysis failed: {what} (CRANKFE_DEBUG=1 for a traceback)", 1)
    files = write_outputs(out, case, model, result)
    print_modes(case.title or case.name, result)
    con = console()
    for path in (files.h5, files.csv, files.markdown):
        con.print(f"wrote {path}", soft_wrap=True)


def print_modes(title: str, result: object) -> None:
    """The elastic modes as a table that fits 80 columns: frequency, family (in / out /
    mixed) and kinetic-energy shares [%] (no block column without a block)."""
    import numpy as np
    from rich.table import Table

    from crankfe.io.tables import ENERGY_SHORT, FAMILY_SHORT, has_block

    r = result  # ModalResult or ResultSummary: same field names
    e = np.clip(100.0 * np.asarray(r.energy_fractions), 0.0, 100.0)  # type: ignore[attr-defined]
    n_e = 5 if has_block(r.energy_fractions) else 4  # type: ignore[attr-defined]
    caption = "family: in = in-plane, out = out-plane; kinetic energy shares %"
    table = Table(title=f"{title}: elastic modes", caption=caption)
    for col in ("mode", "f [Hz]", "family", *ENERGY_SHORT[:n_e]):
        table.add_column(col, justify="left" if col == "family" else "right", no_wrap=True)
    for i, f in enumerate(r.frequencies):  # type: ignore[attr-defined]
        fam = FAMILY_SHORT.get(r.families[i], r.families[i])  # type: ignore[attr-defined]
        table.add_row(str(i + 1), f"{f:.1f}", fam, *(f"{v:.1f}" for v in e[i, :n_e]))
    con = console()
    con.print(table)
    n_rigid = len(r.rigid_frequencies)  # type: ignore[attr-defined]
    if n_rigid:
        con.print(f"{n_rigid} rigid-body modes (reported apart)")
    con.print(f"orthogonality error {r.orthogonality_error:.2e}")  # type: ignore[attr-defined]


@app.command()
def show(results_file: ResultsArg) -> None:
    """Print what a result file holds: model and modes; the RMS table and ranking of a
    firing or run result; the ranked variants of a sweep."""
    from crankfe.io.results import read_summary
    from crankfe.io.results_firing import read_firing, result_kind

    from .firing import print_firing, print_sweep, stored_sweep

    if results_file.exists() and not results_file.is_file():  # a directory, pipe, device
        fail(f"{results_file}:0: (file): not a regular file", EXIT_INPUT)
    try:
        kind = result_kind(results_file)
        if kind == "sweep":
            print_sweep(stored_sweep(results_file))
            return
        s = read_summary(results_file)
        firing = read_firing(results_file) if kind == "firing" else None
    except FileNotFoundError:
        fail(f"{results_file}:0: (file): no such file", EXIT_INPUT)
    except (OSError, KeyError) as exc:
        fail(f"{results_file}:0: (file): not a crankfe result file ({exc})", EXIT_INPUT)
    con = console()
    from rich.text import Text

    con.print(Text.assemble((s.case_title, "bold"), f"  case {s.case_name}, {s.analysis}"))
    con.print(f"  written by crankfe {s.crankfe_version} at {s.created_utc} (units SI)")
    con.print(f"  model: {s.n_nodes} nodes, {s.n_beams} beam elements, "
              f"{s.n_superelements} superelements, {s.n_point_masses} point masses, "
              f"{s.n_springs} springs, {s.n_dof} DOF")  # fmt: skip
    con.print(f"  mass {s.mass:.6g} kg, CG {vec(s.cg)} m")
    con.print(f"  named points: {' '.join(s.named_points)}", soft_wrap=True)
    print_modes(s.case_title, s)
    if firing is not None:
        print_firing(s.case_title, firing)
    groups = sorted({d.split("/")[0] for d in s.datasets})
    con.print(f"groups: {', '.join(groups)} ({len(s.datasets)} datasets)", soft_wrap=True)


@app.command()
def schema() -> None:
    """Print the JSON Schema of a case file."""
    from crankfe.io.schema import json_schema

    typer.echo(json_schema())
