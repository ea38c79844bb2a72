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
(:func:`crankfe.core.reduction.halfmodes.reduce_half`) of that small system: some 2 000 DOF
where the half has 15 000 (a block web; a fan web's: ~4 300 of ~16 500, S ~780 and q ~590
of them).  This is automated multilevel substructuring with two levels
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
(1) in 32–64 columns (0.5–2e-4).  When the boundary is large (a fan web's, ~840 DOF) the
reduction costs more than a few variants save (:mod:`crankfe.core.reduction.reuse` keeps
such a core factored unless many variants share it).  The passes over the boundary's
columns go a chunk at a time and hold one (n_I, n_B) array (:class:`_Core`); a variant's
coupled system is factorised with q apart from S (:func:`_free_factor`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh

from crankfe.core.reduction.multifrontal import (
    CholeskyFactor,
    cholesky,
    factorize,
    ordering,
)
from crankfe.core.reduction.operators import SparseSum, TrailingBlock

__all__ = ["ReducedCore", "SparseSum", "TrailingBlock", "couple", "reduce_core", "separator"]

_RANDOM = 32  # columns of the random start block (the core's own low modes)
_BLOCKS = 3  # its Krylov blocks
_DEPENDENT = 1e-12  # basis directions below this M-norm (relative) are dropped
_CHUNK = 64  # boundary columns a pass of reduce_core solves at once (128: +24 MB traced)
_Q_FRONT = 64  # DOF of each front of the core's Ritz coordinates q (_free_factor)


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

    @cached_property
    def lower_entries(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rows, cols, values) of K̂'s lower triangle (every variant's leading block)."""
        L = sp.tril(self.K, format="coo")
        return L.row.astype(np.int32), L.col.astype(np.int32), L.data  # int32: ~6 MB a fan half

    def free_mass(self, n: int) -> TrailingBlock:
        """M̂ without its masters' rows and columns, as the leading block of an (n, n)
        free block (every variant's), on M̂'s own arrays (a copy was ~9 MB a fan half)."""
        return TrailingBlock(self.M, self.n_masters, n)

    @cached_property
    def master_mass(self) -> tuple[np.ndarray, np.ndarray]:
        """M̂'s (free, master) and (master, master) blocks, dense."""
        nm = self.n_masters
        return self.M[nm:, :nm].toarray(), self.M[:nm, :nm].toarray()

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
    del K_lower  # peak memory: a caller that holds no other reference lets it go
    n = L.shape[0]
    boundary = np.concatenate([np.arange(n_masters), S])  # ascending: masters come first
    inner = np.ones(n, dtype=bool)
    inner[boundary] = False
    inner &= np.diff(L.indptr) > 0  # a core DOF has its diagonal; R's have none here
    interior = np.flatnonzero(inner)
    L_I, L_B = L[interior], L[boundary]
    # K from its lower triangle L: K_IB = L_IB + L_BIᵀ; a block on ascending DOF of L
    # is the lower triangle of K's block
    K_IB = (L_I[:, boundary] + L_B[:, interior].T).tocsc()  # rows next to B only
    K_BB, L_II = _full(L_B[:, boundary]).toarray(), L_I[:, interior]
    M_I, M_BB = M[interior], M[boundary][:, boundary].toarray()
    M_II, M_IB = M_I[:, interior].tocsr(), M_I[:, boundary].tocsc()
    del L, M, L_I, L_B, M_I  # only the blocks are needed
    core = _Core(cholesky(L_II, coords[interior - n_masters]), M_II, M_IB)
    del L_II, M_II, M_IB
    K_BB, M_BB, inertia = core.static(K_IB, K_BB, M_BB)
    del K_IB
    held = [inertia]
    del inertia  # peak memory: _ritz_basis lets the (n_I, n_B) block go once it is used
    lam, C = _ritz_basis(core, held)
    nb = boundary.size
    K_hat = np.zeros((nb + lam.size,) * 2)
    K_hat[:nb, :nb] = 0.5 * (K_BB + K_BB.T)
    K_hat[nb:, nb:] = np.diag(lam)
    M_hat = np.block([[0.5 * (M_BB + M_BB.T), C.T], [C, np.eye(lam.size)]])
    return ReducedCore(boundary, n_masters, interior, sp.csr_matrix(K_hat), sp.csr_matrix(M_hat), n)


def _chunks(n: int) -> list[slice]:
    return [slice(a, min(a + _CHUNK, n)) for a in range(0, n, _CHUNK)]


def _symmetric_from_upper(P: np.ndarray, chunks: list[slice]) -> np.ndarray:
    """The symmetric matrix whose blocks (i, j), chunk i ≤ chunk j, are those of P."""
    block = np.concatenate([np.full(c.stop - c.start, k) for k, c in enumerate(chunks)])
    upper = block[:, None] <= block[None, :]
    return np.where(upper, P, P.T)


@dataclass(frozen=True)
class _Core:
    """The factor of K_II, M_II and M_IB, for :func:`reduce_core`'s passes over the
    boundary's columns, ``_CHUNK`` at a time: a pass holds one (n_I, n_B) array (the
    inertia, then K_II⁻¹ of it in its place) where a whole-block version held five
    (on the fan web, 84 MB each)."""

    factor: CholeskyFactor
    M_II: sp.csr_matrix
    M_IB: sp.csc_matrix

    def static(
        self, K_IB: sp.csc_matrix, K_BB: np.ndarray, M_BB: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(K_BB + K_IBᵀ Ψ, M_BB + M_IBᵀ Ψ + Ψᵀ M_IB + Ψᵀ M_II Ψ, inertia = M_IB + M_II Ψ),
        Ψ = −K_II⁻¹ K_IB a chunk of columns at a time (never whole): with A = M_IBᵀ Ψ
        and P = inertiaᵀ Ψ = Ψᵀ M_II Ψ + A, the blocks of P at or above the diagonal
        are known when Ψ's chunk is, as are the inertia's chunks before it."""
        nb = K_IB.shape[1]
        chunks = _chunks(nb)
        inertia = np.empty((K_IB.shape[0], nb))
        A, P = np.empty((nb, nb)), np.zeros((nb, nb))
        K_BB = K_BB.copy()
        for c in chunks:
            Psi = self.factor.solve(K_IB[:, c].toarray())
            Psi *= -1.0
            K_BB[:, c] += K_IB.T @ Psi
            A[:, c] = self.M_IB.T @ Psi
            inertia[:, c] = self.M_IB[:, c].toarray()
            inertia[:, c] += self.M_II @ Psi
            P[: c.stop, c] = inertia[:, : c.stop].T @ Psi
        Q = _symmetric_from_upper(P - A, chunks)  # Ψᵀ M_II Ψ
        return K_BB, M_BB + A + A.T + Q, inertia

    def solved_in_place(self, B: np.ndarray) -> np.ndarray:
        """Bᵀ K_II⁻¹ B, and B overwritten by K_II⁻¹ B, a chunk at a time (the blocks at or
        above the diagonal: (K⁻¹ B)_iᵀ B_j for chunk i ≤ j, from the chunks solved so
        far and the one being solved)."""
        chunks = _chunks(B.shape[1])
        P = np.zeros((B.shape[1],) * 2)
        for c in chunks:
            X = self.factor.solve(B[:, c])
            P[: c.start, c] = B[:, : c.start].T @ B[:, c]  # B[:, :start] holds K⁻¹ B now
            P[c, c] = X.T @ B[:, c]
            B[:, c] = X
        return _symmetric_from_upper(P, chunks)


def _ritz_basis(core: _Core, held: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(Λ, C = Vᵀ inertia) of the basis V with Vᵀ K V = Λ, Vᵀ M V = I on
    span[K⁻¹ inertia, Krylov(K⁻¹ M, random)]; the inertia, ``held`` alone (emptied), is
    overwritten and let go, with the Krylov blocks, once the products the Gram matrices
    are made of are known (peak memory: ~89 MB a fan half, with the Krylov blocks'
    ~21 MB, before the dense eigenproblems).

    Every column is a solve, K x = w, so K V is known without a product with K; V itself
    is never formed, only its Gram matrices (the core's interior motion is not needed)."""
    M = core.M_II
    inertia = held.pop()
    H00 = core.solved_in_place(inertia)  # X₀ᵀ K X₀, X₀ = K⁻¹ inertia in its place
    s0 = _inverse_norms(inertia)
    V0 = inertia
    V0 *= s0  # KV0 = inertia s0 is not kept: H and G need only its products
    Vr, MVr, KVr0, scales = _krylov(core)
    G00 = np.empty_like(H00)
    for c in _chunks(V0.shape[1]):
        G00[:, c] = V0.T @ (M @ V0[:, c])
    G0r, Grr = V0.T @ MVr, Vr.T @ MVr
    H0r, Hrr = (
        _stiffness_products(G0r, V0.T @ KVr0, scales),
        _stiffness_products(Grr, Vr.T @ KVr0, scales),
    )
    del V0, inertia, Vr, MVr, KVr0  # only the products are needed now
    G = _gram(G00, G0r, Grr)
    H = _gram(H00 * s0[:, None] * s0[None, :], H0r, Hrr)
    del G00, H00
    w, U = np.linalg.eigh(G)
    keep = w > _DEPENDENT * w.max()
    A = U[:, keep] / np.sqrt(w[keep])
    lam, Y = eigh(A.T @ H @ A)
    # Vᵀ inertia = Vᵀ K X₀ = H[:, block 0] / s₀ (X₀ = K⁻¹ inertia; 0 where it is 0)
    H0 = H[:, : s0.size]
    return lam, (A @ Y).T @ np.divide(H0, s0, out=np.zeros_like(H0), where=s0 > 0.0)


def _krylov(core: _Core) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
    """(V_r, M V_r, K V_r's first block, each block's column scales) of the Krylov space
    of K⁻¹ M from a seeded random block, ``_BLOCKS`` blocks of ``_RANDOM`` columns, each
    scaled to unit norm: V_k = K⁻¹ W_k s_k, W_0 = M R, W_k = M V_(k-1), so K V_k = W_k s_k
    is M V_(k-1) s_k beyond the first (not kept: ~7 MB a fan half)."""
    factor, M = core.factor, core.M_II
    W = M @ np.random.default_rng(0).standard_normal((M.shape[0], _RANDOM))
    Vr, MVr = (np.empty((M.shape[0], _BLOCKS * _RANDOM)) for _ in range(2))
    KVr0, scales = W, []
    for k in range(_BLOCKS):
        c = slice(k * _RANDOM, (k + 1) * _RANDOM)
        s = _inverse_norms(X := factor.solve(W))
        Vr[:, c] = X * s
        if k == 0:
            KVr0 = W * s
        scales.append(s)
        MVr[:, c] = M @ Vr[:, c]
        W = MVr[:, c]
    return Vr, MVr, KVr0, scales


def _stiffness_products(
    MVr_products: np.ndarray, KVr0_products: np.ndarray, scales: list[np.ndarray]
) -> np.ndarray:
    """Uᵀ K V_r from Uᵀ K V_0 and Uᵀ M V_r (:func:`_krylov`): block k ≥ 1 is
    (Uᵀ M V_(k-1)) s_k."""
    blocks = [KVr0_products]
    for k in range(1, len(scales)):
        blocks.append(MVr_products[:, (k - 1) * _RANDOM : k * _RANDOM] * scales[k])
    return np.hstack(blocks)


def _inverse_norms(X: np.ndarray) -> np.ndarray:
    """1 / ‖column‖, 0 for a zero column (a boundary DOF no interior DOF is coupled to);
    ``_CHUNK`` columns at a time (a whole (n_I, n_B) block's squares were the core
    reduction's peak: 84 MB on a fan half)."""
    norm = np.concatenate([np.linalg.norm(X[:, c], axis=0) for c in _chunks(X.shape[1])])
    return np.divide(1.0, norm, out=np.zeros_like(norm), where=norm > 0.0)


def _gram(G00: np.ndarray, G0r: np.ndarray, Grr: np.ndarray) -> np.ndarray:
    """[V0 Vr]ᵀ A [V0 Vr] (A symmetric) from its three distinct blocks."""
    G = np.block([[G00, G0r], [G0r.T, Grr]])
    return 0.5 * (G + G.T)


def couple(
    core: ReducedCore, held: list[sp.spmatrix], coords: np.ndarray
) -> tuple[tuple[np.ndarray, np.ndarray], tuple[SparseSum, np.ndarray, np.ndarray], CholeskyFactor]:
    """The half reduced to [b | S | q | R] with the changing bricks' matrices ``held`` =
    [K's lower triangle, M] (the half's numbering, n DOF; the list is emptied, so they
    go once used, before the factorisation: ~8 MB a fan half) added to the core's: K's
    master blocks (K_fb, K_bb) (dense), M's (M_ff as the core's plus the bricks', M_fb,
    M_bb), and the Cholesky factor of K's free block [S | q | R];
    ``coords``: positions of the half's free DOF (the nested dissection of R).  K is
    never assembled whole: its lower triangle's entries go straight to the blocks and
    the factor (the core's dense S block alone is ~700 000 of them)."""
    K_lower, M = held
    held.clear()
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
    entries = list(_lower_entries(core, K_lower, where))
    del K_lower
    M_x = _renumbered(sp.csr_matrix(M), where, N)
    del M
    core_fb, core_bb = core.master_mass
    M_fb = M_x[nm:, :nm].toarray()
    M_fb[: n_core - nm] += core_fb
    M_blocks = (SparseSum((core.free_mass(N - nm), M_x[nm:, nm:])), M_fb,
                core_bb + M_x[:nm, :nm].toarray())  # fmt: skip
    del M_x
    nS = core.boundary.size - nm
    rows, cols, vals = entries
    blocks = _master_blocks(rows, cols, vals, nm, N)
    coupled = (rows >= nm) & (cols >= nm)  # the lower triangle: a free row's columns may be masters
    entries = [rows[coupled] - nm, cols[coupled] - nm, vals[coupled]]
    del rows, cols, vals, coupled  # peak memory: the free block's entries alone go on
    return blocks, M_blocks, _free_factor(entries, N - nm, nS, n_core - nm, coords[R - nm])


def _lower_entries(
    core: ReducedCore, K_lower: sp.spmatrix, where: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The coupled K's lower triangle as entries (rows, cols, values) on [b | S | q | R],
    the core's and the changing bricks' (renumbered by ``where``) side by side: a DOF
    both touch appears twice, summed where the entries are assembled."""
    A = sp.coo_matrix(K_lower)
    where = where.astype(np.int32)  # int32 entries: ~1.5 M of them on a fan half
    r, c = where[A.row], where[A.col]
    if (r < 0).any() or (c < 0).any():
        raise ValueError("twolevel: the changing bricks reach the core's interior")
    r, c = np.maximum(r, c), np.minimum(r, c)
    cr, cc, cv = core.lower_entries
    return np.concatenate([cr, r]), np.concatenate([cc, c]), np.concatenate([cv, A.data])


def _master_blocks(
    rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, nm: int, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """(K_fb, K_bb) of the lower triangle's entries on n DOF, the first nm the masters."""
    fb = np.zeros((n - nm, nm))
    bb = np.zeros((nm, nm))
    to_free = (rows >= nm) & (cols < nm)
    np.add.at(fb, (rows[to_free] - nm, cols[to_free]), vals[to_free])
    within = rows < nm
    np.add.at(bb, (rows[within], cols[within]), vals[within])
    return fb, bb + np.tril(bb, -1).T


def _renumbered(A: sp.csr_matrix, where: np.ndarray, N: int) -> sp.csr_matrix:
    """The changing bricks' matrix renumbered by ``where`` (which must cover every DOF
    it touches)."""
    A = A.tocoo()
    r, c = where[A.row], where[A.col]
    if (r < 0).any() or (c < 0).any():
        raise ValueError("twolevel: the changing bricks reach the core's interior")
    return sp.csr_matrix((A.data, (r, c)), shape=(N, N))


def _free_factor(
    entries: list[np.ndarray],
    n: int,
    nS: int,
    nD: int,
    coords_R: np.ndarray,
) -> CholeskyFactor:
    """Multifrontal Cholesky of K's free block [D = S ∪ q | R] (its lower triangle's
    ``entries`` [rows, cols, values], n DOF; the list is emptied, peak memory): R by
    nested dissection, first, then S (dense) as its root front, then q: K̂ is
    diag(K_BB, Λ) and the changing bricks reach no q, so K_qq = Λ couples to nothing and
    its fronts, blocks of ``_Q_FRONT`` DOF, are roots with no update (on the fan web,
    |S| ~ 800 and |q| ~ 900: a dense root front of S ∪ q cost ~10× the factorisation).
    A q block that is not diagonal (never, by construction) falls back to one root
    front of D."""
    rows, cols, vals = entries
    entries.clear()
    nR = n - nD
    if nR:
        in_R = (rows >= nD) & (cols >= nD)  # else the entry couples R to D, or is D's
        shape = (nR, nR)
        R_lower = sp.csr_matrix((vals[in_R], (rows[in_R] - nD, cols[in_R] - nD)), shape=shape)
        del in_R
        perm_R, tree = ordering(R_lower, coords_R)
        del R_lower
    else:
        perm_R, tree = np.zeros(0, dtype=np.int64), []
    children = set(range(len(tree))) - {c for _, _, kids in tree for c in kids}
    in_q = ((rows >= nS) & (rows < nD)) | ((cols >= nS) & (cols < nD))
    if np.any(in_q & (rows != cols)):  # q coupled beyond its diagonal
        nS = nD
    del in_q
    tree = [*tree, (nR, nR + nS, tuple(sorted(children)))]
    tree += [(a, min(a + _Q_FRONT, nR + nD), ()) for a in range(nR + nS, nR + nD, _Q_FRONT)]
    perm = np.concatenate([nD + perm_R, np.arange(nD)])
    inv = np.empty(n, dtype=np.int32)
    inv[perm] = np.arange(n, dtype=np.int32)
    r, c = inv[rows], inv[cols]
    del rows, cols
    lower = sp.csc_matrix((vals, (np.maximum(r, c), np.minimum(r, c))), shape=(n, n))
    del r, c, vals
    lower.sort_indices()
    return factorize(lower, perm, tree)
