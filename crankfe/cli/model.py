"""Commands on one model: ``check``, ``draw``, ``modal``, ``show``, ``schema``.

Registered on :data:`crankfe.cli._app.app`; heavy modules are imported inside the commands.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from ._app import (
    EXIT_ANALYSIS,
    CaseArg,
    OutOpt,
    ResultsArg,
    app,
    check_out,
    console,
    fail,
    guard,
    matrix,
    open_study,
    vec,
    written,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from crankfe.core.geometry.geometry import AnyWeb, Crankshaft, Throw
    from crankfe.core.model.model import FEModel


@app.command()
def check(case_file: CaseArg) -> None:
    """Validate a case file and print the model summary (no condensing, no solving)."""
    study = open_study(case_file)
    case = study.case
    with guard(case_file):
        model = study.layout  # every count of the full build
    from crankfe.core.geometry.crankmass import geometry_mass_properties

    crank = case.crankshaft
    exact = geometry_mass_properties(crank)
    n_webs = sum(p.kind == "web" for p in model.parts)
    n_seg = sum(p.kind == "segment" for p in model.parts)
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
    case = open_study(case_file).case
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        fail('draw needs matplotlib: pip install "crankfe[plot]"', EXIT_ANALYSIS)
    from crankfe.core.runtime.progress import stage

    with stage("drawing", detail=case_file.name):
        from crankfe.plots.shapes import draw_crank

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
    from .printing import print_modes

    check_out(out)
    study = open_study(case_file)
    with guard(case_file):
        result = study.modal()
    files = result.export(out)
    print_modes(result.info.case_title, result.modes)
    written(files)


@app.command()
def show(results_file: ResultsArg) -> None:
    """Print what a result file holds, by its kind: model and modes; the RMS table and
    ranking of a firing or run result; peaks and critical speeds of a run-up; the ranked
    variants of a sweep; the Table-1 view of a correlation; the report of an update."""
    import crankfe

    from .printing import print_result

    with guard(results_file):
        result = crankfe.open(results_file)
    print_result(result)


@app.command()
def schema() -> None:
    """Print the JSON Schema of a case file."""
    from crankfe.io.schema import json_schema

    typer.echo(json_schema())
