"""NASTRAN export of a study's model: ``export_nastran(study, out)`` writes
``out/<case>.bdf`` (SOL 103 bulk data, :mod:`crankfe.io.nastran`; docs/nastran-export.md)."""

from __future__ import annotations

from pathlib import Path

from crankfe.api.study import Study
from crankfe.core.dynamics.errors import AnalysisError
from crankfe.io.nastran import DeckOptions, write_deck
from crankfe.version import __version__

__all__ = ["export_nastran"]


def export_nastran(
    study: Study, out: str | Path = ".", *, grid_offset: int = 0, element_offset: int = 0
) -> Path:
    """Write the study's model as NASTRAN bulk data to ``out/<case>.bdf`` and return its
    path.  EIGRL asks for the rigid-body modes plus the case's elastic modes (n_modes, or
    30 when the case gives a band).  A model with a part no card stands for (a fan or
    outline web's cut bricks, a spring askew to the axes) raises AnalysisError."""
    case = study.case
    n_elastic = case.modal.n_modes if case.modal.n_modes is not None else 30
    model = study.model
    options = DeckOptions(
        title=case.title or case.name,
        version=__version__,
        grid_offset=grid_offset,
        element_offset=element_offset,
        n_modes=model.expected_rigid_modes + n_elastic,
    )
    try:
        text = write_deck(model, options)
    except ValueError as error:
        raise AnalysisError(f"{case.name}: cannot export to NASTRAN: {error}") from error
    path = Path(out) / f"{case.name}.bdf"
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".bdf.tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return path
