"""``crankfe export``: the case's model as NASTRAN bulk data (docs/nastran-export.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ._app import CaseArg, OutOpt, app, check_out, guard, open_study, written

__all__ = ["export"]

OffsetOpt = Annotated[int, typer.Option(min=0, help="Added to every grid id.")]
ElementOffsetOpt = Annotated[
    int, typer.Option(min=0, help="Added to every element, property and material id.")
]


@app.command()
def export(
    case_file: CaseArg, out: OutOpt = Path("results"), grid_offset: OffsetOpt = 0,
    element_offset: ElementOffsetOpt = 0,
) -> None:  # fmt: skip
    """Write the model as NASTRAN bulk data (SOL 103, large field, SI): OUT/<case>.bdf.

    Beams as CBAR, webs and 3D journal/pin segments as CHEXA20 with their ties as MPC,
    masses as CONM2, bearings and mounts as CELAS2; checked with MYSTRAN
    (validation/nastran.py)."""
    from crankfe.api.nastran import export_nastran

    check_out(out)
    study = open_study(case_file)
    with guard(case_file):
        path = export_nastran(study, out, grid_offset=grid_offset, element_offset=element_offset)
    written([path])
