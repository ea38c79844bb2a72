"""Counterweight variants coupled to the reduced, unchanged core of a part (issue #8 §2).

A counterweight variant changes a web half only beyond a cut
(:class:`crankfe.core.reduction.reuse.Cut`);
the rest of it, the core, is the same in every variant.  Its DOF split into the masters
b, the core's interior I (DOF of core bricks alone), the separator S (core DOF that the
changing bricks touch too) and the rest R (DOF of the changing bricks alone).  The core
is reduced once onto B = b ∪ S, with the interior's motion

    u_I = Ψ u_B + V q,   Ψ = −K_II⁻¹ K_IB,   Vᵀ K_II V = Λ,   Vᵀ M_II V = I,
    K̂ = diag(K_BB + K_IBᵀ Ψ, Λ),
    M̂ = [[M_BB + M_IBᵀ Ψ + Ψᵀ M_IB + Ψᵀ M_II Ψ,  Cᵀ], [C, I]],   C = Vᵀ (M_IB + M_II Ψ),

and every variant adds its changing bricks' K and M on [b, S, R] to (K̂, M̂) and is
condensed onto b by the ordinary Craig–Bampton reduction
(:func:`crankfe.core.reduction.craig_bampton.reduce_half`) of that small system: some 2 000 DOF
where the half has 15 000.  This is automated multilevel substructuring with two levels
(J. K. Bennighof, R. B. Lehoucq, "An automated multilevel substructuring method for
eigenspace computation in linear elastodynamics", SIAM J. Sci. Comput. 25 (2004)
2084–2106), the core's basis being Ψ plus Ritz vectors rather than its own eigenvectors.

What is exact: a static mode of the half satisfies K_II u_I = −K_IB u_B in the core, so it
lies in span Ψ, and the Guyan blocks K_bb, M_bb of every variant equal a direct
condensation to round-off.  What is approximate: the fixed-interface modes are a
Rayleigh–Ritz projection onto span[Ψ, V, R].  V is (1) the first Krylov block of the
boundary shapes' inertia, K_II⁻¹ (M_IB + M_II Ψ): the first-order dynamic correction of
every motion of B, and (2) a block Krylov space of K_II⁻¹ M_II from a seeded random block
(the core's own low modes), made M-orthonormal and diagonalised.  Measured on the I4 web
(issue #8, session 7; variants 0, −0.5 and −4 mm; reference: a direct condensation whose
modes are converged to a residual of 1e-9): the fixed-interface eigenvalues within 5e-8
and the superelement's free-free frequencies within 2.1e-7, where the production direct
condensation is within 1.6e-7.  Basis (1) alone left the half's eigenvalues 4e-2 off;
(2) alone (48 columns) the free-free frequencies 3e-4 off, and so did a random sketch of
(1) in 32–64 columns (0.5–2e-4).  When the boundary is large this costs more than it
saves (:mod:`crankfe.core.reduction.reuse` keeps such a core factored instead).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh

from crankfe.core.reduction.multifrontal import (
    CholeskyFactor,
    cholesky,
    factorize,
    ordering,
    permuted_lower,
)

__all__ = ["ReducedCore", "couple", "reduce_core", "separator"]

_RANDOM = 32  # columns of the random start block (the core's own low modes)
_BLOCKS = 3  # its Krylov blocks
_DEPENDENT = 1e-12  # basis directions below this M-norm (relative) are dropped


@dataclass(frozen=True)
class ReducedCore:
    """A part's core reduced onto its masters and separator.

    boundary: the half's DOF kept explicit, its n_masters masters first, then S;
    interior: the half's DOF eliminated (I); K, M: (K̂, M̂) on [boundary, q] (dense blocks
    held as CSR, the leading block of every variant's); n_prefix: the DOF count before
    the changing region (the same in every variant)."""

    boundary: np.ndarray
    n_masters: int
    interior: np.ndarray
    K: sp.csr_matrix
    M: sp.csr_matrix
    n_prefix: int

    #: the arrays of :meth:`to_arrays` (a persistent store keeps them)
    NAMES = ("boundary", "interior", "sizes", "K_data", "K_indices", "K_indptr", "M_data",
             "M_indices", "M_indptr")  # fmt: skip

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Every field as an array (CSR matrices by their three arrays)."""
        sizes = np.array([self.n_masters, self.n_prefix, self.K.shape[0]], dtype=np.int64)
        out = {"boundary": self.boundary, "interior": self.interior, "sizes": sizes}
        for name, A in (("K", self.K), ("M", self.M)):
            out |= {f"{name}_data": A.data, f"{name}_indices": A.indices,
                    f"{name}_indptr": A.indptr}  # fmt: skip
        return out

    @classmethod
    def from_arrays(cls, a: dict[str, np.ndarray]) -> ReducedCore:
        """The core of :meth:`to_arrays`, exactly."""
        n_masters, n_prefix, n = (int(v) for v in a["sizes"])

        def csr(name: str) -> sp.csr_matrix:
            parts = (a[f"{name}_data"], a[f"{name}_indices"], a[f"{name}_indptr"])
            return sp.csr_matrix(parts, shape=(n, n))

        return cls(a["boundary"], n_masters, a["interior"], csr("K"), csr("M"), n_prefix)

    def serves(self, S: np.ndarray, n_prefix: int) -> bool:
        """Whether a variant whose changing bricks touch the core DOF ``S`` can be coupled
        to this core: the same prefix and S within the boundary (touching I would need
        the core's interior)."""
        if n_prefix != self.n_prefix:
            return False
        return bool(np.isin(S, self.boundary[self.n_masters :], assume_unique=True).all())


def separator(K_changing: sp.spmatrix, n_masters: int, n_prefix: int) -> np.ndarray:
    """Free DOF before ``n_prefix`` (the core's numbering) that the changing bricks'
    matrix touches: the separator S."""
    A = sp.coo_matrix(K_changing)
    touched = np.zeros(A.shape[0], dtype=bool)
    touched[A.row[A.data != 0]] = True
    touched[A.col[A.data != 0]] = True
    dofs = np.flatnonzero(touched[:n_prefix])
    return dofs[dofs >= n_masters]


def _full(lower: sp.spmatrix) -> sp.csr_matrix:
    """The symmetric matrix of a lower triangle."""
    L = sp.csr_matrix(lower)
    return (L + L.T - sp.diags(L.diagonal())).tocsr()


def reduce_core(
    K_lower: sp.spmatrix, M: sp.spmatrix, n_masters: int, S: np.ndarray, coords: np.ndarray
) -> ReducedCore:
    """(K̂, M̂) of the core (module docstring) from its assembled matrices (K's lower
    triangle, M) on the first n_prefix DOF of the half, the masters first; ``coords``:
    the position of each free DOF (the nested dissection of K_II)."""
    L, M = sp.csr_matrix(K_lower), sp.csr_matrix(M)
    n = L.shape[0]
    boundary = np.concatenate([np.arange(n_masters), S])  # ascending: masters come first
    inner = np.ones(n, dtype=bool)
    inner[boundary] = False
    inner &= np.diff(L.indptr) > 0  # a core DOF has its diagonal; R's have none here
    interior = np.flatnonzero(inner)
    L_I, L_B, M_I = L[interior], L[boundary], M[interior]
    # K from its lower triangle L: K_IB = L_IB + L_BIᵀ; a block on ascending DOF of L
    # is the lower triangle of K's block
    K_IB_sparse = (L_I[:, boundary] + L_B[:, interior].T).tocsr()  # rows next to B only
    K_IB = K_IB_sparse.toarray()  # the solve's right side
    M_II, M_IB = M_I[:, interior], M_I[:, boundary]
    factor = cholesky(L_I[:, interior], coords[interior - n_masters])
    Psi = factor.solve(K_IB)
    Psi *= -1.0
    inertia = M_II @ Psi
    inertia += M_IB.toarray()
    K_BB = _full(L_B[:, boundary]).toarray() + K_IB_sparse.T @ Psi  # dense: 10× slower
    M_BB = M[boundary][:, boundary].toarray() + (M_IB.T @ Psi) + Psi.T @ inertia
    lam, C = _ritz_basis(factor, M_II, inertia)
    nb = boundary.size
    K_hat = np.zeros((nb + lam.size,) * 2)
    K_hat[:nb, :nb] = 0.5 * (K_BB + K_BB.T)
    K_hat[nb:, nb:] = np.diag(lam)
    M_hat = np.block([[0.5 * (M_BB + M_BB.T), C.T], [C, np.eye(lam.size)]])
    return ReducedCore(boundary, n_masters, interior, sp.csr_matrix(K_hat), sp.csr_matrix(M_hat), n)


def _ritz_basis(
    factor: CholeskyFactor, M: sp.csr_matrix, inertia: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(Λ, C = Vᵀ inertia) of the basis V with Vᵀ K V = Λ, Vᵀ M V = I on
    span[K⁻¹ inertia, Krylov(K⁻¹ M, random)].

    Every column is a solve, K x = w, so K V is known without a product with K; V itself
    is never formed, only its Gram matrices (the core's interior motion is not needed)."""
    X = factor.solve(inertia)
    s0 = _inverse_norms(X)
    V0, KV0 = X * s0, inertia * s0
    MV0 = M @ V0
    W = M @ np.random.default_rng(0).standard_normal((M.shape[0], _RANDOM))
    blocks: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for _ in range(_BLOCKS):
        X = factor.solve(W)
        s = _inverse_norms(X)
        V = X * s
        blocks.append((V, W * s, M @ V))
        W = blocks[-1][2]
    Vr, KVr, MVr = (np.hstack(parts) for parts in zip(*blocks))
    G = _gram(V0, Vr, MV0, MVr)
    H = _gram(V0, Vr, KV0, KVr)
    w, U = np.linalg.eigh(G)
    keep = w > _DEPENDENT * w.max()
    A = U[:, keep] / np.sqrt(w[keep])
    lam, Y = eigh(A.T @ H @ A)
    # Vᵀ inertia = Vᵀ K X₀ = H[:, block 0] / s₀ (X₀ = K⁻¹ inertia; 0 where it is 0)
    H0 = H[:, : inertia.shape[1]]
    return lam, (A @ Y).T @ np.divide(H0, s0, out=np.zeros_like(H0), where=s0 > 0.0)


def _inverse_norms(X: np.ndarray) -> np.ndarray:
    """1 / ‖column‖, 0 for a zero column (a boundary DOF no interior DOF is coupled to)."""
    norm = np.linalg.norm(X, axis=0)
    return np.divide(1.0, norm, out=np.zeros_like(norm), where=norm > 0.0)


def _gram(V0: np.ndarray, Vr: np.ndarray, AV0: np.ndarray, AVr: np.ndarray) -> np.ndarray:
    """[V0 Vr]ᵀ A [V0 Vr] (A symmetric) from the products A V: its three distinct blocks."""
    G00, G0r, Grr = V0.T @ AV0, V0.T @ AVr, Vr.T @ AVr
    G = np.block([[G00, G0r], [G0r.T, Grr]])
    return 0.5 * (G + G.T)


def couple(
    core: ReducedCore, K_lower: sp.spmatrix, M: sp.spmatrix, coords: np.ndarray
) -> tuple[sp.csr_matrix, sp.csr_matrix, CholeskyFactor]:
    """(K, M) of the half reduced to [b | S | q | R] with the changing bricks' matrices
    (K's lower triangle, M: the half's numbering, n DOF) added to the core's, and the
    Cholesky factor of its free block [S | q | R]; ``coords``: positions of the half's
    free DOF (the nested dissection of R)."""
    n = K_lower.shape[0]
    nm, n_core = core.n_masters, core.K.shape[0]  # the core's coordinates: [b | S | q]
    rest = np.ones(n, dtype=bool)
    rest[core.boundary] = False
    rest[core.interior] = False
    R = np.flatnonzero(rest)
    N = n_core + R.size
    where = np.full(n, -1)
    where[core.boundary] = np.arange(core.boundary.size)
    where[R] = n_core + np.arange(R.size)
    K = _leading(core.K, N) + _renumbered(_full(K_lower), where, N)
    M_red = _leading(core.M, N) + _renumbered(sp.csr_matrix(M), where, N)
    return K, M_red, _free_factor(K, nm, n_core - nm, coords[R - nm])


def _leading(A: sp.csr_matrix, N: int) -> sp.csr_matrix:
    """A (m, m) as the leading block of an (N, N) matrix."""
    indptr = np.concatenate([A.indptr, np.full(N - A.shape[0], A.indptr[-1], A.indptr.dtype)])
    return sp.csr_matrix((A.data, A.indices, indptr), shape=(N, N))


def _renumbered(A: sp.csr_matrix, where: np.ndarray, N: int) -> sp.csr_matrix:
    """The changing bricks' matrix renumbered by ``where`` (which must cover every DOF
    it touches)."""
    A = A.tocoo()
    r, c = where[A.row], where[A.col]
    if (r < 0).any() or (c < 0).any():
        raise ValueError("twolevel: the changing bricks reach the core's interior")
    return sp.csr_matrix((A.data, (r, c)), shape=(N, N))


def _free_factor(K: sp.csr_matrix, nm: int, nD: int, coords_R: np.ndarray) -> CholeskyFactor:
    """Multifrontal Cholesky of K's free block [D = S ∪ q | R]: R by nested dissection,
    first, then D (dense) as the root front."""
    ff = K[nm:, nm:].tocsr()
    nR = ff.shape[0] - nD
    if nR:
        perm_R, tree = ordering(sp.tril(ff[nD:, nD:]).tocsr(), coords_R)
    else:
        perm_R, tree = np.zeros(0, dtype=np.int64), []
    children = set(range(len(tree))) - {c for _, _, kids in tree for c in kids}
    tree = [*tree, (nR, nR + nD, tuple(sorted(children)))]
    perm = np.concatenate([nD + perm_R, np.arange(nD)])
    return factorize(permuted_lower(ff, perm), perm, tree)
