"""3D Timoshenko beam element: stiffness and consistent mass, vectorised over elements.

Two-node element, 6 DOF per node (ux, uy, uz, θx, θy, θz) (paper Eq. 1).  Bending uses
the interdependent interpolation of Friedman & Kosmatka, which is exact in statics and
gives the consistent mass (paper Eq. 5) including rotary inertia:

Z. Friedman, J. B. Kosmatka, "An improved two-node Timoshenko beam finite element",
Computers & Structures 47 (1993) 473–481.  Shear parameter Φ = 12 E I / (k G A L²).
Torsion and axial: linear shape functions; polar mass inertia ρ (Iy + Iz).
"""

from __future__ import annotations

import numpy as np

__all__ = ["bending_mass", "bending_stiffness", "local_matrices", "rotation_matrices"]


def bending_stiffness(EI: np.ndarray, L: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """(n, 4, 4) stiffness for DOF (v1, θ1, v2, θ2) with θ = dv/dx (x–y plane sign)."""
    c = EI / ((1.0 + phi) * L**3)
    L2 = L * L
    one = np.ones_like(L)
    k = _sym4(
        12 * one,
        6 * L,
        -12 * one,
        6 * L,
        (4 + phi) * L2,
        -6 * L,
        (2 - phi) * L2,
        12 * one,
        -6 * L,
        (4 + phi) * L2,
    )
    return k * c[:, None, None]


def _sym4(
    a11: np.ndarray,
    a12: np.ndarray,
    a13: np.ndarray,
    a14: np.ndarray,
    a22: np.ndarray,
    a23: np.ndarray,
    a24: np.ndarray,
    a33: np.ndarray,
    a34: np.ndarray,
    a44: np.ndarray,
) -> np.ndarray:
    rows = [
        [a11, a12, a13, a14],
        [a12, a22, a23, a24],
        [a13, a23, a33, a34],
        [a14, a24, a34, a44],
    ]
    return np.moveaxis(np.array(rows), -1, 0)


def bending_mass(rhoA: np.ndarray, rhoI: np.ndarray, L: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """(n, 4, 4) consistent translational + rotary mass for DOF (v1, θ1, v2, θ2)."""
    p, p2 = phi, phi * phi
    ct = rhoA * L / (1.0 + p) ** 2
    m11 = 13 / 35 + 7 * p / 10 + p2 / 3
    m12 = (11 / 210 + 11 * p / 120 + p2 / 24) * L
    m13 = 9 / 70 + 3 * p / 10 + p2 / 6
    m14 = -(13 / 420 + 3 * p / 40 + p2 / 24) * L
    m22 = (1 / 105 + p / 60 + p2 / 120) * L**2
    m24 = -(1 / 140 + p / 60 + p2 / 120) * L**2
    trans = _sym4(m11, m12, m13, m14, m22, -m14, m24, m11, -m12, m22) * ct[:, None, None]
    cr = rhoI / ((1.0 + p) ** 2 * L)
    r11 = 6 / 5 + 0 * p
    r12 = (1 / 10 - p / 2) * L
    r22 = (2 / 15 + p / 6 + p2 / 3) * L**2
    r24 = (-1 / 30 - p / 6 + p2 / 6) * L**2
    rot = _sym4(r11, r12, -r11, r12, r22, -r12, r24, r11, -r12, r22) * cr[:, None, None]
    return trans + rot


def _two_node(a: np.ndarray) -> np.ndarray:
    """(n, 2, 2) matrix a [[1, -1], [-1, 1]]."""
    return a[:, None, None] * np.array([[1.0, -1.0], [-1.0, 1.0]])


def _lumped_consistent(a: np.ndarray) -> np.ndarray:
    """(n, 2, 2) matrix a/6 [[2, 1], [1, 2]] (linear shape functions)."""
    return a[:, None, None] / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])


# local DOF indices: axial (0, 6), torsion (3, 9),
# x–y bending (uy, θz) = (1, 5, 7, 11), x–z bending (uz, −θy) = (2, 4, 8, 10)
_AX = np.array([0, 6])
_TOR = np.array([3, 9])
_XY = np.array([1, 5, 7, 11])
_XZ = np.array([2, 4, 8, 10])
_XZ_SIGN = np.array([1.0, -1.0, 1.0, -1.0])


def local_matrices(
    L: np.ndarray,
    E: float,
    G: float,
    rho: float,
    A: np.ndarray,
    Iy: np.ndarray,
    Iz: np.ndarray,
    J: np.ndarray,
    ky: np.ndarray,
    kz: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Element stiffness and mass (n, 12, 12) in local axes.

    Bending in x–y (about local z) uses Iz and shear coefficient ky; bending in x–z
    (about local y) uses Iy and kz.
    """
    n = L.size
    K = np.zeros((n, 12, 12))
    M = np.zeros((n, 12, 12))
    K[:, _AX[:, None], _AX] = _two_node(E * A / L)
    M[:, _AX[:, None], _AX] = _lumped_consistent(rho * A * L)
    K[:, _TOR[:, None], _TOR] = _two_node(G * J / L)
    M[:, _TOR[:, None], _TOR] = _lumped_consistent(rho * (Iy + Iz) * L)
    phi_z = 12.0 * E * Iz / (ky * G * A * L**2)
    K[:, _XY[:, None], _XY] = bending_stiffness(E * Iz, L, phi_z)
    M[:, _XY[:, None], _XY] = bending_mass(rho * A, rho * Iz, L, phi_z)
    phi_y = 12.0 * E * Iy / (kz * G * A * L**2)
    s = np.outer(_XZ_SIGN, _XZ_SIGN)
    K[:, _XZ[:, None], _XZ] = bending_stiffness(E * Iy, L, phi_y) * s
    M[:, _XZ[:, None], _XZ] = bending_mass(rho * A, rho * Iy, L, phi_y) * s
    return K, M


def rotation_matrices(p1: np.ndarray, p2: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rows = local (x, y, z) axes in global coordinates.

    Local x from node 1 to node 2; local y is ``ref`` made orthogonal to x.
    """
    ex = p2 - p1
    ex /= np.linalg.norm(ex, axis=1)[:, None]
    ey = ref - np.sum(ref * ex, axis=1)[:, None] * ex
    norm = np.linalg.norm(ey, axis=1)
    if np.any(norm < 1e-8):
        raise ValueError("beam orientation vector is parallel to the beam axis")
    ey /= norm[:, None]
    ez = np.cross(ex, ey)
    return np.stack([ex, ey, ez], axis=1)
