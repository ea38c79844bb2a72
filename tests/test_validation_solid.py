"""crankfe against an independent solid model of the same crankshafts.

Reference: CalculiX 2.20 (C3D10 quadratic tetrahedra, gmsh meshes, free-free), run
by ``validation/solid_reference.py``; the frequencies and families are stored in
``validation/reference/<geometry>.json`` (regenerate with that script; see
validation/README.md).  Target of issue #2: each of the first 10 elastic free-free
modes within 3 % of the converged solid, with the same family (planar cranks).  The
solid converges slowly from above (sharp web/journal edges), so the check is made
against the best solid we have — the mesh graded at those edges where it was run
(``<geometry>.edge_refined.json``), else the finest uniform mesh — and against the
finest uniform mesh, an upper bound of the converged solid.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from crankfe.core.dynamics.modal import MIRROR_CLASS  # noqa: E402
from validation.compare import compare, reference_names  # noqa: E402

NAMES = reference_names()


@pytest.mark.parametrize("name", NAMES)
def test_first_ten_modes_match_solid_reference(name: str) -> None:
    """Every one of the first 10 elastic modes within 3 % of the solid, right family."""
    rows = compare(name)
    assert len(rows) == 10
    for r in rows:
        assert abs(r.error_best) < 0.03, f"{name} mode {r.mode}: {100 * r.error_best:+.2f} %"
        assert abs(r.error) < 0.03, f"{name} mode {r.mode} (uniform): {100 * r.error:+.2f} %"
        if r.family_solid is not None:  # the solid's family is a mirror class
            assert MIRROR_CLASS[r.family_beam] == r.family_solid, f"{name} mode {r.mode}"


def test_reference_set_is_not_empty() -> None:
    """At least two geometries of our own (issue #2 §7) are in the reference set."""
    assert len(NAMES) >= 2, NAMES


def test_i2_within_3_percent_of_the_extrapolated_graded_solid() -> None:
    """The graded I2 solids still move (0.2–0.5 % from 0.55 h to 0.4 h at the edges):
    against their extrapolation to zero edge size with the re-entrant-corner exponent
    (validation/edge_extrapolation.py, Williams 1952) every mode stays within 3 %."""
    from validation.edge_extrapolation import errors_against_extrapolation

    err = errors_against_extrapolation(1.09)
    assert np.all(np.abs(err) < 0.03), np.round(100 * err, 2)
