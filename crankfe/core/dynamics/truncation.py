"""What a modal response keeps of the modes left out, and how it is evaluated fast.

Residual vectors (:func:`residual_vectors`): the static shapes of the inputs and the
dashpots less the kept modes, appended to the modal basis as pseudo-modes (modal
truncation augmentation: J. M. Dickens, J. M. Nakagawa, M. J. Wittbrodt, "A critique of
mode acceleration and modal truncation augmentation methods", Comput. Struct. 62 (1997)
985–998; MSC Nastran's RESVEC with APPLOD and ADAMP).

The receptance of the reduced damped system through its poles (:func:`pole_basis`):

A reduced system q over an M-orthonormal basis Ψ with Z(s) = s² 1 + s Ĉ + diag(κ)
(s = iω; :func:`crankfe.core.dynamics.frf.frf_modal`'s coupled form) has the companion
matrix A = [[0, 1], [−diag(κ), −Ĉ]] = V diag(s_k) V⁻¹, and Z(s)⁻¹ = V₁ diag(1/(s − s_k)) W₂
(V₁ the top half of V, W₂ the right half of V⁻¹; F. Tisseur, K. Meerbergen, "The quadratic
eigenvalue problem", SIAM Rev. 43 (2001) 235–286, §3): one eigensolution, then one
product per frequency instead of a dense solve.  A rigid mode no damping reaches (κ = 0
and its row of Ĉ zero) is a double pole at 0, a Jordan block: it is kept out of A and
added as the exact −ψψᵀ/ω².
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfe.core.dynamics.modal import ModalResult
from crankfe.core.model.assembly import SystemMatrices

__all__ = ["PoleBasis", "pole_basis", "residual_vectors"]


@dataclass(frozen=True)
class PoleBasis:
    """H(ω) = Σ_k P_k / (iω − s_k) − F/ω²: poles s_k (2m,), P (2m, n_out·n_in) the
    residues at the chosen outputs and inputs, F (n_out, n_in) the undamped rigid modes'
    ψ_o ψ_iᵀ."""

    poles: np.ndarray
    residues: np.ndarray
    free: np.ndarray

    def receptance(self, w: np.ndarray) -> np.ndarray:
        """H (f, n_out, n_in) at circular frequencies w > 0."""
        H = (1.0 / (1j * w[:, None] - self.poles[None])) @ self.residues
        H = H.reshape(w.size, *self.free.shape)
        return H - self.free[None] / (w**2)[:, None, None]


def pole_basis(po: np.ndarray, pi: np.ndarray, kappa: np.ndarray, Ct: np.ndarray) -> PoleBasis:
    """The :class:`PoleBasis` of Z(s) = s² 1 + s Ct + diag(kappa) between the basis' rows
    at the outputs ``po`` (n_out, m) and at the inputs ``pi`` (n_in, m)."""
    scale = max(float(np.abs(Ct).max(initial=0.0)), 1e-300)
    free = (kappa == 0) & (np.abs(Ct).max(axis=1, initial=0.0) <= 1e-14 * scale)
    keep, m = np.flatnonzero(~free), int(np.sum(~free))
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-np.diag(kappa[keep]), -Ct[np.ix_(keep, keep)]]])  # fmt: skip
    poles, V = np.linalg.eig(A)
    L = po[:, keep] @ V[:m]
    R = np.linalg.solve(V, np.vstack([np.zeros((m, pi.shape[0])), pi[:, keep].T]))
    residues = (L.T[:, :, None] * R[:, None, :]).reshape(2 * m, -1)
    return PoleBasis(poles, residues, po[:, free] @ pi[:, free].T)


def residual_vectors(
    mats: SystemMatrices,
    modes: ModalResult,
    inputs: np.ndarray,
    dashpots: bool = True,
    shift_hz: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Pseudo-modes of the truncated modes: (frequencies [Hz], shapes (n, k)).

    X = (K − σM)⁻¹ P [E, B]: the static shapes of unit loads at the inputs (E) and at
    the dashpots (B, C = B Bᵀ, when ``damping.discrete``), P = 1 − M Φ₀ Φ₀ᵀ removing the
    rigid modes from the load (inertia relief); X made M-orthogonal to the kept modes
    (twice, classical Gram–Schmidt), then Rayleigh–Ritz in its span: Xᵀ K X y = λ Xᵀ M X y,
    dependent directions dropped (:func:`_ritz`).
    The pseudo-modes are M-orthonormal, K-orthogonal to each other and to the kept
    modes (Φᵀ K X = Λ Φᵀ M X = 0), and lie above the kept ones (min-max theorem).
    """
    n = mats.K.shape[0]
    E = np.zeros((n, np.size(inputs)))
    E[np.atleast_1d(inputs), np.arange(np.size(inputs))] = 1.0
    if dashpots and mats.C.nnz:
        C = mats.C.tocsc()
        s = np.flatnonzero(np.diff(C.indptr) > 0)
        c, Q = np.linalg.eigh(C[s][:, s].toarray())
        B = np.zeros((n, int(np.sum(c > 1e-12 * c.max()))))
        B[s] = Q[:, c > 1e-12 * c.max()]
        E = np.hstack([E, B])
    basis = np.hstack([modes.rigid_shapes.reshape(n, -1), modes.shapes])
    if modes.rigid_shapes.size:
        rig = modes.rigid_shapes.reshape(n, -1)
        E = E - mats.M @ (rig @ (rig.T @ E))
    from scipy.sparse.linalg import splu

    X = splu((mats.K + (2.0 * np.pi * shift_hz) ** 2 * mats.M).tocsc()).solve(E)
    X = X / np.sqrt(np.maximum(np.einsum("ij,ij->j", X, mats.M @ X), 1e-300))
    for _ in range(2):
        X = X - basis @ (basis.T @ (mats.M @ X))
    return _ritz(mats, X)


def _ritz(mats: SystemMatrices, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rayleigh–Ritz in span(X) (columns of M-norm 1 before the kept modes were taken
    out): (frequencies [Hz], M-orthonormal shapes).  A direction that kept less than
    1e-10 of its norm lay in the kept modes' span: dropped (the projection's round-off is
    ~1e-15; a real residual, high in frequency, may keep 1e-7 of its M-norm)."""
    mu, Q = np.linalg.eigh(X.T @ (mats.M @ X))
    keep = mu > 1e-20
    T = X @ (Q[:, keep] / np.sqrt(mu[keep]))
    Kr = T.T @ (mats.K @ T)
    lam, Y = np.linalg.eigh(0.5 * (Kr + Kr.T))
    return np.sqrt(np.maximum(lam, 0.0)) / (2.0 * np.pi), T @ Y
