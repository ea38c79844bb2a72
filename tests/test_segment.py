"""The condensed 3D cylinder segment (crankfe.core.reduction.segment) against exact elasticity.

A cylinder held at the rigid part of one end section (shapes free) and loaded at
the other by a resultant force or moment carries Saint-Venant's exact solutions:
uniform tension (δ = F L / E A), uniform torsion of a circle without warping
(φ = T L / G J, J = π R⁴ / 2) and pure bending (θ = M L / E I, tip deflection
M L² / 2 E I).  Their displacement fields are polynomials of degree ≤ 2, which the
Q2 bricks and the cubic section fields contain, so the only error left is the
mapped disk's geometry (~1e-4).  Reference: S. P. Timoshenko, J. N. Goodier, Theory
of Elasticity, 3rd ed. (1970), §§ 101, 104, 109.
"""

from __future__ import annotations

import numpy as np
import pytest

from crankfe.core.geometry.massprops import cylinder_properties
from crankfe.core.reduction.segment import CylinderSpec, condensed_cylinder

E, NU, RHO = 210e9, 0.3, 7850.0
R, L = 0.025, 0.05
SPEC = CylinderSpec(R, L, 0.0084, E, NU, RHO, 3)


def _tip_response(load: np.ndarray) -> np.ndarray:
    """(u₁, θ₁) under a resultant ``load`` (F, M) at section 1, section 0's rigid part
    fixed, every section shape free."""
    K, _ = condensed_cylinder(SPEC)
    free = np.arange(6, K.shape[0])
    f = np.zeros(K.shape[0])
    f[6:12] = load
    u = np.linalg.solve(K[np.ix_(free, free)], f[free])
    return u[:6]


def test_uniform_tension() -> None:
    u = _tip_response(np.array([1e5, 0, 0, 0, 0, 0]))
    assert u[0] == pytest.approx(1e5 * L / (E * np.pi * R**2), rel=1e-3)


def test_torsion_of_a_circle() -> None:
    G = E / (2 * (1 + NU))
    u = _tip_response(np.array([0, 0, 0, 100.0, 0, 0]))
    assert u[3] == pytest.approx(100.0 * L / (G * np.pi * R**4 / 2), rel=1e-3)


def test_pure_bending() -> None:
    EI = E * np.pi * R**4 / 4
    u = _tip_response(np.array([0, 0, 0, 0, 0, 100.0]))  # moment about z bends in x–y
    assert u[5] == pytest.approx(100.0 * L / EI, rel=1e-3)
    assert u[1] == pytest.approx(100.0 * L**2 / (2 * EI), rel=1e-3)


def test_rigid_sections_are_stiffer_in_tension() -> None:
    """With both sections rigid (p = 1) Poisson's contraction is held at the ends, so
    the segment is stiffer than E A / L (a kinematic constraint can only stiffen)."""
    K1, _ = condensed_cylinder(CylinderSpec(R, L, 0.0084, E, NU, RHO, 1))
    compliance = np.linalg.inv(K1[6:12, 6:12])[0, 0]  # section 0 fixed, section 1 loaded
    assert 1.0 / compliance > 1.001 * E * np.pi * R**2 / L


def test_mass_properties_are_exact() -> None:
    """Rigid-body mass matrix about section 0 equals the exact cylinder's."""
    from crankfe.core.geometry.massprops import rigid_body_vectors

    _, M = condensed_cylinder(SPEC)
    Rb = np.zeros((M.shape[0], 6))
    Rb[:12] = rigid_body_vectors(np.array([[0.0, 0, 0], [L, 0, 0]]), np.zeros(3))
    m6 = Rb.T @ M @ Rb
    ex = cylinder_properties(RHO, R, L, np.array([0.5 * L, 0, 0]))
    assert m6[0, 0] == pytest.approx(ex.mass, rel=1e-9)
    d = ex.cg
    i_exact = ex.inertia + ex.mass * (d @ d * np.eye(3) - np.outer(d, d))
    assert np.allclose(m6[3:, 3:], i_exact, rtol=1e-9, atol=1e-12)
