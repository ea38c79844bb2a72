"""Deformable section interfaces (crankfe.core.elements.interface) and what they do to the model.

References: the section fields are Legendre-type orthogonal polynomials on the disk
(L² inner product, exact Gauss–Legendre × trapezoid quadrature); the monotonicity
check is the Courant–Fischer minimax theorem (a Rayleigh–Ritz model on a larger
kinematic space has every eigenvalue lower or equal, mode by mode).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.elements.interface import (
    _disk_quadrature,
    extra_parity,
    interface_fields,
    interface_transform,
    n_extra,
)
from crankfe.core.geometry.geometry import local_frame
from crankfe.core.model.build import build_model
from crankfe.core.model.supports import MeshControl, Supports


@pytest.mark.parametrize("degree", [2, 3])
def test_shapes_are_orthonormal_and_orthogonal_to_rigid_motion(degree: int) -> None:
    """Mean over the unit disk of ψ_i·ψ_j is δ_ij, and of ψ_i·(rigid field) is 0."""
    pts, w = _disk_quadrature(degree)
    F = interface_fields(pts, 1.0, degree)  # (n, 3, 6 + n_extra)
    gram = np.einsum("n,nci,ncj->ij", w, F, F) / np.pi
    ne = n_extra(degree)
    assert ne == {2: 12, 3: 24}[degree]
    assert np.allclose(gram[6:, 6:], np.eye(ne), atol=1e-12)
    assert np.allclose(gram[:6, 6:], 0.0, atol=1e-12)


@pytest.mark.parametrize("angle,sense", [(0.0, 1.0), (np.pi, -1.0), (2.1, 1.0), (-0.7, -1.0)])
def test_transform_to_a_web_frame_is_exact_and_block_diagonal(angle: float, sense: float) -> None:
    """The same physical field, written in global and in a web's local axes: local
    fields at the local points equal Qᵀ (global fields) at the same points."""
    Q = local_frame(angle, sense)
    L = interface_transform(Q, 3)
    assert np.allclose(L[:3, :3], Q.T, atol=1e-12) and np.allclose(L[3:6, 3:6], Q.T, atol=1e-12)
    assert np.allclose(L[:6, 6:], 0.0, atol=1e-12) and np.allclose(L[6:, :6], 0.0, atol=1e-12)
    rng = np.random.default_rng(1)
    pts = rng.uniform(-0.7, 0.7, (40, 2))
    glob = np.column_stack([np.zeros(40), pts]) @ Q.T
    g = rng.normal(size=L.shape[0])
    u_global = interface_fields(glob[:, 1:], 1.0, 3) @ g
    u_local = interface_fields(pts, 1.0, 3) @ (L @ g)
    assert np.allclose(u_local, u_global @ Q, atol=1e-12)


def test_parities_split_evenly() -> None:
    """Under ζ → −ζ (u_ζ → −u_ζ) the 24 cubic shapes split 13 even / 11 odd.  By hand:
    of the 30 fields e_c η^a ζ^b (a + b ≤ 3), 16 are even (c = ax, η with b even:
    2 × 6; c = ζ with b odd: 4) and 14 odd; the rigid motions take 3 of each."""
    par = extra_parity(3)
    assert (par > 0).sum() == 13 and (par < 0).sum() == 11


def test_deformable_sections_lower_every_frequency() -> None:
    """Degree 3 contains the rigid sections' kinematics (same meshes, same
    fixed-interface modes), so each frequency is lower or equal (minimax), and the
    relaxation is a real one on this short-journal crank."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from validation.geometries import GEOMETRIES

    crank = GEOMETRIES["i2_twin"]
    f = {}
    for p in (1, 3):
        mesh = MeshControl(max_element_length=0.01, web_element_size=0.0075, interface_degree=p)
        res = solve_modes(build_model(crank, Supports(), mesh), ModalSettings(n_modes=8), free=True)
        f[p] = res.frequencies
    assert np.all(f[3] <= f[1] * (1 + 1e-9))
    assert np.max(1 - f[3] / f[1]) > 0.005
