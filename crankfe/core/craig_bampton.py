"""Craig–Bampton reduction of one symmetry half of a 3D part onto its master DOF.

    u = [I 0; X Φ] [q_b; q],  X = −K_ff⁻¹ K_fb,  K_ff Φ = M_ff Φ Λ,  Φᵀ M_ff Φ = I,
    K_cb = diag(K_bb + K_bf X, Λ),   M_cb = [[Tᵀ M T, M_qbᵀ], [M_qb, I]],
    M_qb = Φᵀ (M_fb + M_ff X).

R. R. Craig, M. C. C. Bampton, "Coupling of substructures for dynamic analyses",
AIAA J. 6 (1968) 1313–1319.  K_ff is factorised once (:mod:`crankfe.core.multifrontal`);
the static modes X are one solve with all master columns, and the fixed-interface modes
come from a block Krylov subspace of K_ff⁻¹ M_ff with Rayleigh–Ritz (block Lanczos
without its three-term shortcut: every block is M-orthogonalised against all others),
which needs a few block solves where ARPACK's shift-invert needs one solve per Lanczos
vector.  Because Φ is a Ritz basis, Φᵀ K Φ = Λ and Φᵀ M Φ = I hold exactly; the
residuals ‖K φ − λ M φ‖ ≤ 1e-6 λ ‖M φ‖ make λ correct to about 1e-12 (its error
is quadratic in the residual).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import cholesky, eigh, solve_triangular

from .mirror import assemble_half, element_weights, mirror_halves
from .multifrontal import CholeskyFactor
from .multifrontal import cholesky as sparse_cholesky

__all__ = ["HalfReduction", "lowest_modes", "reduce_half", "reduce_mirrored"]

_RESIDUAL = 1e-6
_MAX_BLOCKS = 12


@dataclass(frozen=True)
class HalfReduction:
    """Kbb, Mbb (nm, nm): the Guyan part; lam (k,), Mqb (k, nm): the fixed-interface
    modes' eigenvalues and their mass coupling to the masters."""

    Kbb: np.ndarray
    Mbb: np.ndarray
    lam: np.ndarray
    Mqb: np.ndarray


def _m_orthonormal(W: np.ndarray, V: np.ndarray | None, MV: np.ndarray | None, M) -> np.ndarray:
    """W made M-orthonormal and M-orthogonal to the M-orthonormal V (CGS, twice)."""
    for _ in range(2):
        if V is not None:
            W = W - V @ (MV.T @ W)
        C = W.T @ (M @ W)
        R = cholesky(0.5 * (C + C.T), lower=False)
        W = solve_triangular(R, W.T, trans=1, lower=False).T
    return W


def lowest_modes(
    K: sp.spmatrix, M: sp.spmatrix, factor: CholeskyFactor, n: int, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """Lowest n eigenpairs of K φ = λ M φ (K SPD, factorised): λ ascending, Φᵀ M Φ = I.

    Block Krylov space of K⁻¹ M from a seeded random block of 2n columns
    (reproducible, and never M-orthogonal to a mode by construction).  Raises
    ``np.linalg.LinAlgError`` if the residuals do not converge.
    """
    K, M = sp.csr_matrix(K), sp.csr_matrix(M)
    b = 2 * n
    rng = np.random.default_rng(seed)
    W = _m_orthonormal(factor.solve(M @ rng.standard_normal((K.shape[0], b))), None, None, M)
    V, MV, KV = W, M @ W, K @ W
    for _ in range(_MAX_BLOCKS):
        W = _m_orthonormal(factor.solve(MV[:, -b:]), V, MV, M)
        V, MV, KV = np.hstack([V, W]), np.hstack([MV, M @ W]), np.hstack([KV, K @ W])
        lam, Y = eigh(V.T @ KV, V.T @ MV)
        lam, Y = lam[:n], Y[:, :n]
        phi = V @ Y
        Mphi = MV @ Y
        res = np.linalg.norm(KV @ Y - Mphi * lam, axis=0)
        if np.all(res <= _RESIDUAL * lam * np.linalg.norm(Mphi, axis=0)):
            idx = np.argmax(np.abs(phi), axis=0)
            phi *= np.sign(phi[idx, np.arange(n)])  # sign convention: largest entry positive
            return lam, phi
    raise np.linalg.LinAlgError("fixed-interface modes did not converge")


def reduce_half(
    K: sp.spmatrix, M: sp.spmatrix, nm: int, coords: np.ndarray, n_modes: int
) -> HalfReduction:
    """Craig–Bampton pieces of one half: masters are the first nm DOF of K and M, the
    free DOF sit at ``coords`` (n − nm, 3) for the factorisation's ordering."""
    K, M = sp.csc_matrix(K), sp.csc_matrix(M)
    Kff, Mff = K[nm:, nm:], M[nm:, nm:]
    Kfb, Mfb = K[nm:, :nm].toarray(), M[nm:, :nm].toarray()
    factor = sparse_cholesky(Kff, coords)
    X = -factor.solve(Kfb)
    Kbb = K[:nm, :nm].toarray() + Kfb.T @ X
    MX = Mff @ X
    Mbb = M[:nm, :nm].toarray() + Mfb.T @ X + X.T @ Mfb + X.T @ MX
    if n_modes == 0:
        return HalfReduction(Kbb, Mbb, np.zeros(0), np.zeros((0, nm)))
    lam, phi = lowest_modes(Kff, Mff, factor, n_modes)
    return HalfReduction(Kbb, Mbb, lam, phi.T @ (Mfb + MX))


def reduce_mirrored(
    X: np.ndarray,
    conn: np.ndarray,
    element: tuple[np.ndarray, ...],
    ties: tuple[sp.spmatrix, np.ndarray, np.ndarray],
    n_modes: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Craig–Bampton (K, M) on the masters + n_modes of a mirror-symmetric part (n_modes
    = 0: Guyan), solved on its two symmetry halves (:mod:`crankfe.core.mirror`).

    element = (K_u, M_u, inverse, scale): distinct brick matrices, the shape of each
    brick and its density factor; ties = (G, free,
    parity): u = G [q_master, u_free] and the masters' mirror parities."""
    K_u, M_u, inverse, scale = element
    G, free, parity = ties
    nm = parity.size
    weights = element_weights(X, conn)
    ones = np.ones_like(scale)
    Kc, Mc = np.zeros((nm, nm)), np.zeros((nm, nm))
    lams, couplings = [], []
    for half in mirror_halves(X, G, free, parity):
        Kh = assemble_half(conn, weights, (K_u, inverse, ones), half.T)
        Mh = assemble_half(conn, weights, (M_u, inverse, scale), half.T)
        r = reduce_half(Kh, Mh, half.masters.size, half.coords, n_modes)
        ix = np.ix_(half.masters, half.masters)
        Kc[ix], Mc[ix] = r.Kbb, r.Mbb
        full = np.zeros((r.lam.size, nm))
        full[:, half.masters] = r.Mqb
        lams.append(r.lam)
        couplings.append(full)
    if n_modes > 0:
        lam = np.concatenate(lams)
        keep = np.argsort(lam, kind="stable")[:n_modes]
        Mqb = np.vstack(couplings)[keep]
        zero = np.zeros((nm, keep.size))
        Kc = np.block([[Kc, zero], [zero.T, np.diag(lam[keep])]])
        Mc = np.block([[Mc, Mqb.T], [Mqb, np.eye(keep.size)]])
    return 0.5 * (Kc + Kc.T), 0.5 * (Mc + Mc.T)
