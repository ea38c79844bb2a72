"""Deformable section interfaces: where two 3D web models meet inside a journal or pin.

A rigid section (NASTRAN RBE2) at the mid-plane of a short journal or pin holds that
section plane and undeformed, which the real shaft does not: near the webs the
section warps and deforms in its plane.  Here the section's displacement field is

    u(η, ζ) = u₀ + θ × d  +  Σ_k a_k ψ_k(η, ζ),      (η, ζ) = d / R,

the rigid motion (u₀, θ) of the section centre plus the polynomial fields ψ_k of
degree ≤ p in each of the three components that are L²-orthogonal over the disk to
the rigid ones.  Both 3D models that share the section use the same field, so they
stay compatible to degree p; p = 1 is the rigid section.  As p grows the tie tends
to full continuity (a kinematic constraint, so frequencies converge from above).

(u₀, θ) are then the least-squares rigid motion of the section — what a beam node
carries — because the ψ_k are orthogonal to the rigid fields.

Components are (axial, η, ζ) in the section's own axes.  Each ψ_k has one parity
under the mirror ζ → −ζ (with u_ζ → −u_ζ), which the web's symmetric solver uses.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = [
    "RIGID_PARITY",
    "SUPPORTED_DEGREES",
    "extra_parity",
    "interface_fields",
    "interface_transform",
    "n_extra",
]

SUPPORTED_DEGREES = (1, 2, 3)  # extras 0, 12, 24: whole generalised nodes of 6 DOF
RIGID_PARITY = np.array([1.0, 1.0, -1.0, -1.0, -1.0, 1.0])  # (u_ax, u_η, u_ζ, θ_ax, θ_η, θ_ζ)


def n_extra(degree: int) -> int:
    """Number of deformation shapes ψ_k of degree ≤ p beyond the 6 rigid ones."""
    return 0 if degree <= 1 else 3 * (degree + 1) * (degree + 2) // 2 - 6


def _monomials(degree: int) -> list[tuple[int, int, int]]:
    """(component, a, b) of the fields e_c η^a ζ^b, a + b ≤ p."""
    return [(c, a, n - a) for n in range(degree + 1) for a in range(n, -1, -1) for c in range(3)]


def _parity(c: int, b: int) -> float:
    return (-1.0) ** b * (-1.0 if c == 2 else 1.0)


def _disk_quadrature(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 2) and weights of the unit disk, exact for polynomials of 2 p + 2."""
    g, w = np.polynomial.legendre.leggauss(degree + 3)
    r, wr = 0.5 * (g + 1.0), 0.25 * (w * (g + 1.0))  # ∫₀¹ f r dr
    n_phi = 4 * degree + 6
    phi = 2.0 * np.pi * np.arange(n_phi) / n_phi
    pts = np.stack([np.outer(r, np.cos(phi)).ravel(), np.outer(r, np.sin(phi)).ravel()], 1)
    return pts, np.outer(wr, np.full(n_phi, 2.0 * np.pi / n_phi)).ravel()


def _monomial_fields(pts: np.ndarray, degree: int) -> np.ndarray:
    """(n, 3, n_monomials) values of the fields e_c η^a ζ^b at points (η, ζ)."""
    mons = _monomials(degree)
    out = np.zeros((pts.shape[0], 3, len(mons)))
    for k, (c, a, b) in enumerate(mons):
        out[:, c, k] = pts[:, 0] ** a * pts[:, 1] ** b
    return out


def _rigid_coefficients(degree: int) -> np.ndarray:
    """(n_monomials, 6) rigid motions of the unit section in monomial coefficients:
    u₀ along each axis, then θ × (0, η, ζ) = (θ_η ζ − θ_ζ η, −θ_ax ζ, θ_ax η)."""
    index = {m: k for k, m in enumerate(_monomials(degree))}
    C = np.zeros((len(index), 6))
    for c in range(3):
        C[index[(c, 0, 0)], c] = 1.0
    C[index[(1, 0, 1)], 3], C[index[(2, 1, 0)], 3] = -1.0, 1.0
    C[index[(0, 0, 1)], 4] = 1.0
    C[index[(0, 1, 0)], 5] = -1.0
    return C


@lru_cache(maxsize=8)
def _extra_coefficients(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """(n_monomials, n_extra) coefficients of ψ_k and their parities.

    Modified Gram–Schmidt in the disk L² product, parity class by parity class, the
    rigid fields first; ψ_k normalised to a mean square of 1 over the section.
    """
    mons = _monomials(degree)
    pts, w = _disk_quadrature(degree)
    F = _monomial_fields(pts, degree).reshape(-1, len(mons))
    gram = F.T @ (np.repeat(w, 3)[:, None] * F) / np.pi  # mean over the disk
    rigid = _rigid_coefficients(degree)
    cols, parities = [], []
    for parity in (1.0, -1.0):
        basis = [rigid[:, k] for k in range(6) if RIGID_PARITY[k] == parity]
        basis = [v / np.sqrt(v @ gram @ v) for v in basis]
        for k, (c, _a, b) in enumerate(mons):
            if _parity(c, b) != parity:
                continue
            v = np.eye(len(mons))[k]
            for q in basis:
                v = v - (q @ gram @ v) * q
            norm = np.sqrt(v @ gram @ v)
            if norm > 1e-8:
                basis.append(v / norm)
                cols.append(v / norm)
                parities.append(parity)
    assert len(cols) == n_extra(degree), (len(cols), degree)
    return np.array(cols).T, np.array(parities)


def extra_parity(degree: int) -> np.ndarray:
    """Mirror parity (±1) of each deformation shape ψ_k."""
    return np.zeros(0) if degree <= 1 else _extra_coefficients(degree)[1]


def interface_fields(offsets: np.ndarray, radius: float, degree: int) -> np.ndarray:
    """(n, 3, 6 + n_extra) section displacement per interface DOF at section points.

    offsets (n, 2): (η, ζ) positions relative to the section centre [m]; the first 6
    columns are the rigid motion (u₀, θ) of the centre, then the shapes ψ_k(d / R).
    """
    n = offsets.shape[0]
    R = np.zeros((n, 3, 6))
    R[:, :, :3] = np.eye(3)
    eta, zeta = offsets.T
    R[:, 0, 4], R[:, 0, 5] = zeta, -eta
    R[:, 1, 3], R[:, 2, 3] = -zeta, eta
    if degree <= 1:
        return R
    coef, _ = _extra_coefficients(degree)
    psi = _monomial_fields(offsets / radius, degree) @ coef
    return np.concatenate([R, psi], axis=2)


def interface_transform(Q: np.ndarray, degree: int) -> np.ndarray:
    """(6 + n_extra)² matrix L with local interface DOF = L @ global interface DOF.

    Q (3, 3): columns the local axes (axial, η, ζ) in global coordinates, the first
    along ±x.  Global interface DOF use the global axes (x, y, z) and the global
    section coordinates (y, z).  The polynomial space is invariant under the section's
    rotations and reflections, so L is exact; it is block-diagonal, diag(Qᵀ, Qᵀ, L_ψ),
    because the ψ_k are orthogonal to the rigid fields in an invariant inner product.
    """
    pts, _ = _disk_quadrature(max(degree, 1))
    local3 = np.column_stack([np.zeros(len(pts)), pts])
    glob = local3 @ Q.T  # global positions of the same points
    F_local = interface_fields(pts, 1.0, degree)
    F_global = np.einsum("ji,njk->nik", Q, interface_fields(glob[:, 1:], 1.0, degree))
    m = F_local.shape[2]
    L, *_ = np.linalg.lstsq(F_local.reshape(-1, m), F_global.reshape(-1, m), rcond=None)
    return L
