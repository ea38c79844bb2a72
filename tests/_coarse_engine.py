"""The bundled installed I4 with coarse Guyan webs (about 0.5 s to build), shared by the
gas-load and journal-frame tests: one undamped spring set per bearing at the journal's
centre, the block on zero mounts (a free engine) or no block (bearings to ground)."""

from __future__ import annotations

import dataclasses
from functools import cache
from pathlib import Path

from crankfe.core.model.assembly import assemble

ROOT = Path(__file__).resolve().parent.parent


@cache
def coarse_engine(block: bool = True):  # type: ignore[no-untyped-def]
    """(case, model, matrices) of the variant."""
    from crankfe.core.model.build import build_model
    from crankfe.io.case import load_case

    case = load_case(ROOT / "cases" / "i4_installed.yaml")
    brg = tuple(dataclasses.replace(b, n_sets=1, cy=0.0, cz=0.0) for b in case.supports.bearings)
    blk = case.supports.block
    zero = dict(kx=0.0, ky=0.0, kz=0.0, cx=0.0, cy=0.0, cz=0.0)
    blk = dataclasses.replace(blk, mounts=tuple(dataclasses.replace(m, **zero) for m in blk.mounts))
    supports = dataclasses.replace(case.supports, bearings=brg, block=blk if block else None)
    case = dataclasses.replace(case, supports=supports)
    mesh = dataclasses.replace(case.mesh, web_element_size=0.03, max_element_length=0.03,
                               web_modes=0)  # fmt: skip
    model = build_model(case.crankshaft, supports, mesh, case.points)
    return case, model, assemble(model)
