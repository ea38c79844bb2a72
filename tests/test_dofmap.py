"""The DOF map (crankfe.core.model.dofmap): nodes of 6 displacement DOF and generalised nodes
of any number of amplitudes, so a web may keep any number of Craig–Bampton modes.

References: the map's arithmetic by hand; Rayleigh–Ritz monotonicity (Courant–Fischer:
enlarging the trial space can only lower each eigenvalue) for the web-mode count.
"""

from __future__ import annotations

import numpy as np
from test_modal import i2  # tests/ is on sys.path (no package), as for _hostile_inputs

from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.model.build import build_model
from crankfe.core.model.dofmap import DofMap
from crankfe.core.model.supports import MeshControl, Supports


def test_map_numbers_nodes_of_any_size() -> None:
    """Nodes 0, 2 of 6 DOF and node 1 of 4 amplitudes: DOF 0–5, 6–9, 10–15."""
    dm = DofMap.of(3, {1: 4})
    assert dm.n_dof == 16
    assert list(dm.dofs([2, 1])) == [10, 11, 12, 13, 14, 15, 6, 7, 8, 9]
    assert dm.dof(2, 1) == 11
    assert list(dm.component()) == [0, 1, 2, 3, 4, 5, -1, -1, -1, -1, 0, 1, 2, 3, 4, 5]
    assert list(np.flatnonzero(~dm.physical())) == [6, 7, 8, 9]
    assert list(dm.node_dofs(np.array([[0, 2]]))[0]) == [*range(6), *range(10, 16)]


def test_any_number_of_web_modes() -> None:
    """4, 7 and 9 fixed-interface modes per web (not multiples of 6): the model has
    exactly that many amplitudes per web, and each frequency falls as modes are added
    (Rayleigh–Ritz on a larger basis), up to 1e-8: the web modes are Ritz vectors of
    Krylov spaces of another block size each, converged to 1e-4 in λ (a basis not
    exactly nested; crankfe.core.reduction.craig_bampton)."""
    crank = i2()
    freqs = []
    for n in (4, 7, 9):
        mesh = MeshControl(0.01, web_element_size=0.015, web_modes=n)
        model = build_model(crank, Supports(), mesh)
        webs = [se for se in model.superelements if se.kind == "web"]
        sizes = [int(model.dofmap.sizes[se.nodes[-1]]) for se in webs]
        assert sizes == [n] * len(webs)
        freqs.append(solve_modes(model, ModalSettings(n_modes=6), free=True).frequencies)
    f4, f7, f9 = freqs
    assert np.all(f7 <= f4 * (1 + 1e-8)) and np.all(f9 <= f7 * (1 + 1e-8))
    assert np.all(f4 > f9)  # the modes do change the result
