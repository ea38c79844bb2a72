"""Where the 3D parts go (crankfe.core.model.placement): bookkeeping that the physics tests
rely on.  Found in review (session 2): a journal centre hidden inside a web stub moved
the bearing by a rigid lever and changed installed frequencies by up to 4.5 %; a
nanometre segment made K ill-conditioned; a free end face was held rigid."""

from __future__ import annotations

import math

import numpy as np

from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.elements.interface import n_extra
from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web, journal_spans
from crankfe.core.model.build import build_model
from crankfe.core.model.placement import reach_stations, web_size
from crankfe.core.model.supports import MeshControl, Supports

STEEL = Material(210e9, 0.3, 7850.0)
WEB = Web(0.015, 0.062, 0.025, 0.040)
MESH = MeshControl(0.01, 0.0075)


def _crank(journal_d=(0.045, 0.045, 0.045), lengths=(0.02, 0.02, 0.02), nose=True):
    th = tuple(Throw(math.radians(a), Cylinder(0.040, 0.022), WEB, WEB) for a in (0, 180))
    js = tuple(Cylinder(d, L) for d, L in zip(journal_d, lengths))
    kw = dict(nose=Cylinder(0.03, 0.035), flange=Cylinder(0.065, 0.016)) if nose else {}
    return Crankshaft(STEEL, 0.035, js, th, **kw)


def test_every_journal_centre_is_a_node() -> None:
    """Short end journals (12 mm against 30 mm inside): J1 and J3 sit at their centres."""
    crank = _crank(lengths=(0.012, 0.030, 0.012))
    model = build_model(crank, Supports(), MESH)
    for k, (a, c) in enumerate(journal_spans(crank)):
        node = model.point(f"J{k + 1}").node
        assert abs(model.nodes[node, 0] - 0.5 * (a + c)) < 1e-12, f"J{k + 1}"


def test_nearly_equal_journals_give_no_sliver() -> None:
    """Journals 2e-8 m apart in diameter: no segment shorter than h/20, and the six
    free-free rigid-body frequencies stay below 0.1 Hz."""
    crank = _crank(journal_d=(0.045, 0.04500002, 0.045), lengths=(0.02, 0.05, 0.02))
    for (js, ps), h in zip(reach_stations(crank, MESH), [web_size(MESH, 0.015)] * 4):
        for st in (js, ps):
            assert np.all(np.diff(st) >= 0.05 * h)
    res = solve_modes(build_model(crank, Supports(), MESH), ModalSettings(n_modes=2), free=True)
    assert np.all(np.abs(res.rigid_frequencies) < 0.1)


def test_free_end_face_keeps_its_shapes() -> None:
    """No nose or flange: the end journals are 3D to their free faces; those sections
    keep their shape amplitudes (a free face) instead of being held rigid."""
    model = build_model(_crank(nose=False), Supports(), MESH)
    ne = n_extra(MESH.interface_degree)
    on_beams = set(model.beam_nodes.ravel())
    x_ends = model.nodes[:, 0].min(), model.nodes[:, 0].max()
    ends = [
        n
        for n in range(model.n_nodes)
        if n not in model.generalised_nodes
        and n not in on_beams
        and min(abs(model.nodes[n, 0] - x) for x in x_ends) < 1e-12
        and np.allclose(model.nodes[n, 1:], 0.0)
    ]
    assert len(ends) == 2
    for n in ends:  # the section's shape amplitudes: generalised nodes placed at it
        at = [
            g
            for g in model.generalised_nodes
            if np.allclose(model.nodes[g], model.nodes[n], atol=1e-12)
        ]
        assert len(at) == 1 and model.dofmap.sizes[at[0]] == ne  # one entity of ne amplitudes
        assert any(set(at) <= set(se.nodes) and n in se.nodes for se in model.superelements)


def test_journal_a_hair_longer_than_its_diameter_leaves_no_beam_sliver() -> None:
    """Interior journal of length D + 2e-8 m: the 3D reach goes to its mid-plane
    instead of leaving a 2e-8 m beam, and the rigid-body frequencies stay below 0.1 Hz."""
    crank = _crank(lengths=(0.02, 0.045 + 2e-8, 0.02))
    model = build_model(crank, Supports(), MESH)
    lengths = np.linalg.norm(np.diff(model.nodes[model.beam_nodes], axis=1)[:, 0], axis=1)
    assert lengths.min() > 1e-4
    res = solve_modes(model, ModalSettings(n_modes=2), free=True)
    assert np.all(np.abs(res.rigid_frequencies) < 0.1)
