"""Craig–Bampton reduction of one symmetry half of a 3D part onto its master DOF, from
the factor of its free block (:mod:`crankfe.core.reduction.craig_bampton` makes the halves).

    u = [I 0; X Φ] [q_b; q],  X = −K_ff⁻¹ K_fb,  K_ff Φ = M_ff Φ Λ,  Φᵀ M_ff Φ = I,
    K_cb = diag(K_bb + K_bf X, Λ),   M_cb = [[Tᵀ M T, M_qbᵀ], [M_qb, I]],
    M_qb = Φᵀ (M_fb + M_ff X).

R. R. Craig, M. C. C. Bampton, "Coupling of substructures for dynamic analyses",
AIAA J. 6 (1968) 1313–1319.  K_ff is factorised once (:mod:`crankfe.core.reduction.multifrontal`);
the static modes X are one solve with all master columns, and the fixed-interface modes
come from a block Krylov subspace of K_ff⁻¹ M_ff with Rayleigh–Ritz (block Lanczos
without its three-term shortcut: every block is M-orthogonalised against all others),
which needs a few block solves where ARPACK's shift-invert needs one solve per Lanczos
vector.  Because Φ is a Ritz basis, Φᵀ K Φ = Λ and Φᵀ M Φ = I hold exactly, and the
reduction is a Rayleigh–Ritz projection onto span[T, Φ] whatever Φ's accuracy: what
matters is that the span holds the part's low modes, not that each φ is converged.  The
blocks stop once ‖K φ − λ M φ‖ ≤ 1e-2 λ ‖M φ‖ for every kept φ (λ then within about 1e-4,
its error being quadratic in the residual).  Measured on the seven validation cranks
(issue #8, session 6): stopping there instead of at 1e-4 with the Ritz values settled to
1e-8 takes 5 blocks instead of 7 and moves no free-free mode by more than 1e-6 %;
stopping at 5e-2 (4 blocks) by 4e-5 %.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp
from scipy.linalg import cholesky, eigh, solve_triangular

from crankfe.core.reduction.multifrontal import CholeskyFactor, factorize, ordering, permuted_lower

__all__ = ["Blocks", "HalfReduction", "Operator", "factor_free", "lowest_modes", "reduce_half"]

_RESIDUAL = 1e-2  # relative residual of the kept Ritz pairs (module docstring)
_MAX_BLOCKS = 12


class Operator(Protocol):
    """A symmetric matrix applied to blocks of vectors: sparse, or a sum of sparse parts
    (:class:`crankfe.core.reduction.operators.SparseSum`)."""

    @property
    def shape(self) -> tuple[int, int]: ...

    def __matmul__(self, X: np.ndarray) -> np.ndarray: ...

    def toarray(self) -> np.ndarray: ...


@dataclass(frozen=True)
class HalfReduction:
    """Kbb, Mbb (nm, nm): the Guyan part; lam (k,), Mqb (k, nm): the fixed-interface
    modes' eigenvalues and their mass coupling to the masters."""

    Kbb: np.ndarray
    Mbb: np.ndarray
    lam: np.ndarray
    Mqb: np.ndarray


def _m_orthonormal(
    W: np.ndarray, images: list[np.ndarray], V: np.ndarray, V_images: list[np.ndarray]
) -> tuple[np.ndarray, list[np.ndarray]]:
    """W made M-orthonormal and M-orthogonal to the M-orthonormal V (classical
    Gram–Schmidt, twice, then Cholesky QR), with its ``images`` A W under linear maps
    (M W first, then K W: known from the solve) carried along, V's in ``V_images``."""
    for _ in range(2):
        if V.shape[1]:
            c = V.T @ images[0]
            W = W - V @ c
            images = [A - AV @ c for A, AV in zip(images, V_images)]
        C = W.T @ images[0]
        R = cholesky(0.5 * (C + C.T), lower=False)
        W = solve_triangular(R, W.T, trans=1, lower=False).T
        images = [solve_triangular(R, A.T, trans=1, lower=False).T for A in images]
    return W, images


def lowest_modes(
    M: Operator, factor: CholeskyFactor, n: int, seed: int = 0, residual: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Lowest n eigenpairs of K φ = λ M φ (K SPD, given by its factor): λ ascending,
    Φᵀ M Φ = I.

    Block Krylov space of K⁻¹ M from a seeded random block of n + 2 columns
    (reproducible, and never M-orthogonal to a mode by construction), grown until the
    residuals of the n lowest Ritz pairs are below ``residual`` (default ``_RESIDUAL``).
    Small problems go to LAPACK.  Raises ``np.linalg.LinAlgError`` if they do not converge.
    """
    if sp.issparse(M):
        M = sp.csr_matrix(M)
    b, N = n + 2, M.shape[0]
    if 20 * b >= N:  # too small for a Krylov space to pay off (or to exist): dense
        return _dense_modes(M, factor, n)
    KW = M @ np.random.default_rng(seed).standard_normal((N, b))
    W = factor.solve(KW)  # K W = KW: each block is a solve, so K V needs no product
    # the basis V, M V and K V in place, room for the 6 blocks a web half needs (grown
    # 4 blocks at a time beyond): no copies per block, and K φ = (K V) Y for the
    # residuals without another product with K
    room = 6 * b
    Vs, MVs, KVs = np.empty((N, room)), np.empty((N, room)), np.empty((N, room))
    W, (MW, KW) = _m_orthonormal(W, [M @ W, KW], Vs[:, :0], [MVs[:, :0], KVs[:, :0]])
    H = np.zeros((0, 0))  # Vᵀ K V
    for block in range(_MAX_BLOCKS):
        m = block * b
        if m + b > room:
            room += 4 * b
            Vs, MVs, KVs = (np.hstack([A, np.empty((N, 4 * b))]) for A in (Vs, MVs, KVs))
        H = np.block([[H, Vs[:, :m].T @ KW], [KW.T @ Vs[:, :m], W.T @ KW]])
        Vs[:, m : m + b], MVs[:, m : m + b], KVs[:, m : m + b] = W, MW, KW
        V, MV, KV = Vs[:, : m + b], MVs[:, : m + b], KVs[:, : m + b]
        lam, Y = eigh(0.5 * (H + H.T), subset_by_index=[0, n - 1])
        if _converged(MV @ Y, KV @ Y, lam, _RESIDUAL if residual is None else residual):
            phi = V @ Y
            idx = np.argmax(np.abs(phi), axis=0)
            return lam, phi * np.sign(phi[idx, np.arange(n)])  # largest entry positive
        W = factor.solve(MW)
        W, (MW, KW) = _m_orthonormal(W, [M @ W, MW], V, [MV, KV])
    raise np.linalg.LinAlgError("fixed-interface modes did not converge")


def _dense_modes(M: Operator, factor: CholeskyFactor, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The same eigenpairs of a small problem by LAPACK, K rebuilt from the factor's
    stored triangle."""
    K = factor.matvec(np.eye(M.shape[0]))
    lam, phi = eigh(0.5 * (K + K.T), M.toarray(), subset_by_index=[0, n - 1])
    idx = np.argmax(np.abs(phi), axis=0)
    return lam, phi * np.sign(phi[idx, np.arange(n)])


def _converged(Mphi: np.ndarray, Kphi: np.ndarray, lam: np.ndarray, tol: float) -> bool:
    """‖K φ − λ M φ‖ ≤ tol λ ‖M φ‖ for the Ritz pairs (λ, φ), given M φ and K φ."""
    res = np.linalg.norm(Kphi - Mphi * lam, axis=0)
    return bool(np.all(res <= tol * lam * np.linalg.norm(Mphi, axis=0)))


@dataclass(frozen=True)
class Blocks:
    """A symmetric matrix split at its first nm (master) DOF: ff sparse (or a sum of
    sparse parts), fb and bb dense."""

    ff: Operator
    fb: np.ndarray
    bb: np.ndarray

    @classmethod
    def split(cls, A: sp.spmatrix, nm: int, lower: bool = False) -> Blocks:
        """From A, or from its lower triangle if ``lower`` (ff then is one triangle too)."""
        A = sp.csr_matrix(A)
        bb = A[:nm, :nm].toarray()
        if lower:
            bb = bb + np.tril(bb, -1).T
        return cls(A[nm:, nm:], A[nm:, :nm].toarray(), bb)


def factor_free(
    holder: list[sp.spmatrix], nm: int, coords: np.ndarray
) -> tuple[CholeskyFactor, Blocks]:
    """Factor of K_ff and (K_fb, K_bb) of the lower triangle of K in ``holder``, which is
    emptied, so K can be let go before the numeric phase (the caller keeps no other
    reference)."""
    blocks = Blocks.split(holder.pop(), nm, lower=True)
    perm, tree = ordering(blocks.ff, coords)
    lower = permuted_lower(blocks.ff, perm)
    blocks = Blocks(sp.csr_matrix((0, 0)), blocks.fb, blocks.bb)
    return factorize(lower, perm, tree), blocks


def reduce_half(
    factor: CholeskyFactor, K: Blocks, M: Blocks, n_modes: int, residual: float | None = None
) -> HalfReduction:
    """Craig–Bampton pieces of one half from the factor of K_ff (modes to ``residual``)."""
    X = -factor.solve(K.fb)
    Kbb = K.bb + K.fb.T @ X
    MX = M.ff @ X
    Mbb = M.bb + M.fb.T @ X + X.T @ M.fb + X.T @ MX
    nm = K.bb.shape[0]
    if n_modes == 0:
        return HalfReduction(Kbb, Mbb, np.zeros(0), np.zeros((0, nm)))
    lam, phi = lowest_modes(M.ff, factor, n_modes, residual=residual)
    return HalfReduction(Kbb, Mbb, lam, phi.T @ (M.fb + MX))
