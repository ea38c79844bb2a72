"""The 27-node brick (crankfe.core.elements.solid): rigid-body null space, exact mass of a
parallelepiped, and the shape deduplication of hex27_matrices (translated copies get
the matrices of their own integration).  Reference: K.-J. Bathe, Finite Element
Procedures (2014), §5.3 — an isoparametric element represents rigid motions exactly.
"""

from __future__ import annotations

import numpy as np

from crankfe.core.elements.solid import _hex27_integrated, hex27_matrices

E, NU, RHO = 210e9, 0.3, 7850.0


def _brick(A: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """Nodes (27, 3) of the parallelepiped origin + A·[0, 1]³, Q2 node order."""
    g = np.array([(a, b, c) for a in (0, 0.5, 1) for b in (0, 0.5, 1) for c in (0, 0.5, 1)])
    return origin + g @ A.T


def test_rigid_motions_cost_no_energy_and_mass_is_exact() -> None:
    A = np.array([[0.01, 0.002, 0.0], [0.001, 0.012, 0.003], [0.0, 0.0015, 0.008]])
    X = _brick(A, np.zeros(3))[None]
    K, M = hex27_matrices(X, E, NU, RHO)
    d = X[0] - X[0].mean(axis=0)
    rigid = []
    for k in range(3):
        u = np.zeros((27, 3))
        u[:, k] = 1.0
        rigid.append(u.ravel())
        rigid.append(np.cross(np.eye(3)[k], d).ravel())
    R = np.array(rigid).T
    assert np.abs(K[0] @ R).max() < 1e-6 * np.abs(K[0]).max() * np.abs(R).max()
    ones = np.zeros(81)
    ones[0::3] = 1.0
    assert abs(ones @ M[0] @ ones / (RHO * abs(np.linalg.det(A))) - 1.0) < 1e-12


def test_translated_copies_share_their_own_integration() -> None:
    rng = np.random.default_rng(3)
    A = np.diag([0.01, 0.006, 0.004]) + 0.001 * rng.normal(size=(3, 3))
    B = np.diag([0.005, 0.009, 0.007])
    X = np.stack([_brick(A, np.zeros(3)), _brick(B, np.ones(3)), _brick(A, [0.3, -0.2, 5.0])])
    K, M = hex27_matrices(X, E, NU, RHO)
    K_ref, M_ref = _hex27_integrated(X, E, NU, RHO)
    assert np.allclose(K, K_ref, rtol=0, atol=1e-9 * np.abs(K_ref).max())
    assert np.allclose(M, M_ref, rtol=0, atol=1e-12 * np.abs(M_ref).max())
    assert not np.allclose(K[0], K[1])
