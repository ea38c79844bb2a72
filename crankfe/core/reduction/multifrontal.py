"""Sparse Cholesky of the 3D parts' stiffness: geometric nested dissection, multifrontal.

Why: the condensation of a web superelement needs K_ff⁻¹ applied to some 60 columns
(the static modes) and to the shift-invert iterates of its fixed-interface modes.
SuperLU (scipy) factorises these SPD matrices as a general LU, with a minimum-degree
ordering and one right-hand side at a time (issue #8: 1.5 s per web half, 18 ms per
column).  The meshes are structured and we know every DOF's position, so a *geometric*
nested dissection (A. George, "Nested dissection of a regular finite element mesh",
SIAM J. Numer. Anal. 10 (1973) 345–363) gives small separators, and the multifrontal
method (I. S. Duff, J. K. Reid, ACM TOMS 9 (1983) 302–325; J. W. H. Liu, SIAM Review
34 (1992) 82–109) turns the factorisation and the many-column solves into dense BLAS-3
work on a few hundred fronts.

Per front t with pivots p(t) (a contiguous range of the new order) and update rows u(t):

    F = [A_pp  ·  ] + Σ_children U_c,    F_pp = L₁₁ L₁₁ᵀ,   L₂₁ = F_up L₁₁⁻ᵀ,
        [A_up  0  ]                      U_t = F_uu − L₂₁ L₂₁ᵀ  (passed to the parent),

only lower triangles are kept.  The matrix must be symmetric positive definite (a
stiffness with its rigid motions held): a failed pivot raises ``np.linalg.LinAlgError``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import blas, lapack

__all__ = [
    "CholeskyFactor",
    "cholesky",
    "factorize",
    "nested_dissection",
    "ordering",
    "permuted_lower",
]

_LEAF = 128  # DOF below which a region is not split further
_MATVEC_MAX = 2000  # DOF up to which a factor keeps its matrix for products (CholeskyFactor.of)


@dataclass(frozen=True)
class _Front:
    start: int  # pivots are new indices start … stop − 1
    stop: int
    update: np.ndarray  # sorted new indices > stop − 1 coupled to the pivots
    children: tuple[int, ...]


def _split(pattern: sp.csr_matrix, coords: np.ndarray) -> tuple[np.ndarray, ...] | None:
    """Split a region in (A, B, separator) by a plane normal to its longest extent.

    Candidate planes are the distinct coordinates in the middle half of that extent; the
    separator is every vertex of B = {x ≥ c} coupled to A = {x < c} (its smallest
    neighbour coordinate is below c), and the candidate with the smallest separator
    wins: on a mesh, a plane of nodes on element boundaries.
    """
    axis = int(np.argmax(np.ptp(coords, axis=0)))
    x = coords[:, axis]
    lo, hi = np.quantile(x, [0.25, 0.75])
    cands = np.unique(np.round(x[(x > lo) & (x <= hi)], 12))
    if cands.size == 0:
        return None
    lowest = np.minimum.reduceat(x[pattern.indices], pattern.indptr[:-1])
    c = cands[:, None] - 1e-12
    sizes = np.count_nonzero((x >= c) & (lowest < c), axis=1)
    cut = cands[int(np.argmin(sizes))] - 1e-12
    in_a = x < cut
    sep = ~in_a & (lowest < cut)
    return np.flatnonzero(in_a), np.flatnonzero(~in_a & ~sep), np.flatnonzero(sep)


def nested_dissection(
    pattern: sp.csr_matrix, coords: np.ndarray, leaf: int
) -> list[tuple[np.ndarray, tuple[int, ...]]]:
    """Geometric nested dissection of the graph ``pattern`` (CSR, every vertex its own
    neighbour) with vertex positions ``coords`` (n, 3).  Returns the tree as
    [(vertices eliminated there, children)] in postorder (children first)."""
    tree: list[tuple[np.ndarray, tuple[int, ...]]] = []

    def visit(idx: np.ndarray, sub: sp.csr_matrix) -> int:
        parts = _split(sub, coords[idx]) if idx.size > leaf else None
        kids: list[int] = []
        if parts is not None and parts[2].size < idx.size:
            for side in parts[:2]:
                if side.size:
                    kids.append(visit(idx[side], sub[side][:, side]))
            idx = idx[parts[2]]
        tree.append((idx, tuple(kids)))
        return len(tree) - 1

    visit(np.arange(pattern.shape[0]), pattern)
    return tree


def _dof_tree(
    A: sp.csr_matrix, coords: np.ndarray, leaf: int
) -> tuple[np.ndarray, list[tuple[int, int, tuple[int, ...]]]]:
    """Nested dissection on the mesh nodes (DOF at one position form a node), expanded to
    DOF: the new order (perm[new] = old) and [(pivot start, stop, children)]."""
    _, node, counts = np.unique(
        np.round(coords, 12), axis=0, return_inverse=True, return_counts=True
    )
    node = node.ravel()
    rows = np.repeat(node.astype(np.int32), np.diff(A.indptr))
    ones = np.ones(rows.size, dtype=np.int8)
    pattern = sp.csr_matrix((ones, (rows, node[A.indices])), shape=(counts.size,) * 2)
    pattern = (pattern + pattern.T).tocsr()  # A may be given by one triangle
    del rows, ones
    centres = np.zeros((counts.size, 3))
    centres[node] = coords
    dofs = np.split(np.argsort(node, kind="stable"), np.cumsum(counts)[:-1])
    perm, tree, count = [], [], 0
    for members, kids in _node_dissection(pattern, centres, max(1, leaf // 3)):
        block = np.concatenate([dofs[k] for k in members]) if members.size else members
        perm.append(block)
        tree.append((count, count + block.size, kids))
        count += block.size
    return np.concatenate(perm), tree


_DISSECTIONS: dict[bytes, list[tuple[np.ndarray, tuple[int, ...]]]] = {}


def _node_dissection(
    pattern: sp.csr_matrix, centres: np.ndarray, leaf: int
) -> list[tuple[np.ndarray, tuple[int, ...]]]:
    """:func:`nested_dissection` of a node graph, the last two kept by a digest of the
    graph and positions: the two mirror halves of a part have the same nodes and node
    graph (only the DOF on the mirror plane differ), so a part solved in one process
    dissects it once."""
    import hashlib

    h = hashlib.sha1(np.ascontiguousarray(centres).tobytes())
    for a in (pattern.indptr, pattern.indices):
        h.update(np.ascontiguousarray(a, dtype=np.int64).tobytes())
    key = h.digest() + leaf.to_bytes(4, "little")
    if key not in _DISSECTIONS:
        while len(_DISSECTIONS) >= 2:
            _DISSECTIONS.pop(next(iter(_DISSECTIONS)))
        _DISSECTIONS[key] = nested_dissection(pattern, centres, leaf)
    return _DISSECTIONS[key]


def symbolic_factor(
    lower: sp.csc_matrix,
    tree: list[tuple[int, int, tuple[int, ...]]],
    known: list[_Front] | None = None,
) -> list[_Front]:
    """Update rows of every front: its pivots' rows in A plus its children's updates
    (the first fronts may be ``known`` already)."""
    fronts: list[_Front] = list(known or [])
    for start, stop, kids in tree[len(fronts) :]:
        rows = [lower.indices[lower.indptr[start] : lower.indptr[stop]]]
        rows += [fronts[c].update for c in kids]
        u = np.unique(np.concatenate(rows))
        if u.size and u[0] < start:  # a coupling the separators missed: not a valid tree
            raise ValueError("multifrontal: the nested dissection does not separate A")
        fronts.append(_Front(start, stop, u[u >= stop], kids))
    return fronts


@dataclass(frozen=True)
class CholeskyFactor:
    """P A Pᵀ = L Lᵀ held front by front; :meth:`solve` applies A⁻¹ to many columns."""

    perm: np.ndarray
    fronts: tuple[_Front, ...]
    L11: tuple[np.ndarray, ...]
    L21: tuple[np.ndarray, ...]
    lower: sp.csc_matrix | None  # lower triangle of P A Pᵀ, for products with A (small A)
    diagonal: np.ndarray  # its diagonal

    @classmethod
    def of(
        cls,
        perm: np.ndarray,
        fronts: tuple[_Front, ...],
        L: tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]],
        lower: sp.csc_matrix,
    ) -> CholeskyFactor:
        """The factor (L11, L21) = L of ``lower`` = tril(P A Pᵀ), which it keeps for
        :meth:`matvec` only if A is small (a few MB a web half otherwise, never used:
        products with a large A are not asked of its factor)."""
        kept = lower if lower.shape[0] <= _MATVEC_MAX else None
        return cls(perm, fronts, *L, kept, lower.diagonal())

    @property
    def shape(self) -> tuple[int, int]:
        return (self.perm.size, self.perm.size)

    @property
    def nnz(self) -> int:
        """Entries of L (dense fronts)."""
        return sum(a.size // 2 + b.size for a, b in zip(self.L11, self.L21))

    def matvec(self, v: np.ndarray) -> np.ndarray:
        """A v for v of shape (n,) or (n, k), from the stored lower triangle (a small A's:
        :meth:`of`)."""
        if self.lower is None:
            raise ValueError(f"a factor of {self.perm.size} DOF keeps no matrix for products")
        y = v[self.perm]
        out = self.lower @ y
        out += self.lower.T @ y
        d = self.diagonal
        out -= d[:, None] * y if y.ndim == 2 else d * y
        x = np.empty_like(out)
        x[self.perm] = out
        return x

    def solve(self, b: np.ndarray) -> np.ndarray:
        """A⁻¹ b for b of shape (n,) or (n, k)."""
        vec = b.ndim == 1
        # a fancy index copies already (a second copy was the core reduction's peak)
        y = np.ascontiguousarray(b.reshape(b.shape[0], -1)[self.perm], dtype=np.float64)
        for f, l11, l21 in zip(self.fronts, self.L11, self.L21):
            yp = blas.dtrsm(1.0, l11, y[f.start : f.stop], lower=1)
            y[f.start : f.stop] = yp
            if f.update.size:
                y[f.update] -= l21 @ yp
        for f, l11, l21 in zip(self.fronts[::-1], self.L11[::-1], self.L21[::-1]):
            yp = y[f.start : f.stop]
            if f.update.size:
                yp -= l21.T @ y[f.update]
            y[f.start : f.stop] = blas.dtrsm(1.0, l11, yp, lower=1, trans_a=1)
        x = np.empty_like(y)
        x[self.perm] = y
        return x[:, 0] if vec else x


def _front_matrix(
    lower: sp.csc_matrix, f: _Front, updates: dict[int, np.ndarray], fronts: list[_Front]
) -> np.ndarray:
    """Dense lower triangle of front f: A's pivot columns plus the children's updates."""
    index = np.concatenate([np.arange(f.start, f.stop), f.update])
    F = np.zeros((index.size, index.size), order="F")
    a, b = lower.indptr[f.start], lower.indptr[f.stop]
    cols = np.repeat(np.arange(f.stop - f.start), np.diff(lower.indptr[f.start : f.stop + 1]))
    F[np.searchsorted(index, lower.indices[a:b]), cols] = lower.data[a:b]
    for c in f.children:
        if c in updates:  # a child coupled to nothing later (a separate block) has none
            _extend_add(F, np.searchsorted(index, fronts[c].update), updates.pop(c))
    return F


def _extend_add(F: np.ndarray, pos: np.ndarray, U: np.ndarray) -> None:
    """F[pos, pos] += U on the lower triangle.  A child's update rows mostly land in a
    few contiguous runs of the parent front: then block slices (memory-speed copies)
    replace the gather/scatter of fancy indexing."""
    cut = np.flatnonzero(np.diff(pos) != 1) + 1
    starts, ends = np.concatenate([[0], cut]), np.concatenate([cut, [pos.size]])
    if starts.size**2 * 64 > pos.size**2:
        F[np.ix_(pos, pos)] += U
        return
    for a, (j0, j1) in enumerate(zip(starts, ends)):
        cj = pos[j0]
        for i0, i1 in zip(starts[a:], ends[a:]):
            ci = pos[i0]
            F[ci : ci + i1 - i0, cj : cj + j1 - j0] += U[i0:i1, j0:j1]


def permuted_lower(A: sp.csr_matrix, perm: np.ndarray) -> sp.csc_matrix:
    """Lower triangle of P A Pᵀ (CSC, sorted), built from A's lower triangle alone (A
    may be given as its lower triangle)."""
    A = sp.csr_matrix(A)
    row = np.repeat(np.arange(A.shape[0], dtype=np.int32), np.diff(A.indptr))
    low = A.indices <= row
    inv = np.empty(perm.size, dtype=np.int32)
    inv[perm] = np.arange(perm.size, dtype=np.int32)
    r, c = inv[row[low]], inv[A.indices[low]]
    del row
    lower = sp.csc_matrix((A.data[low], (np.maximum(r, c), np.minimum(r, c))), shape=A.shape)
    lower.sort_indices()
    return lower


def ordering(
    A: sp.spmatrix, coords: np.ndarray, leaf: int = _LEAF
) -> tuple[np.ndarray, list[tuple[int, int, tuple[int, ...]]]]:
    """Nested-dissection order and elimination tree of A (or its lower triangle), whose
    DOF sit at ``coords``."""
    return _dof_tree(sp.csr_matrix(A), coords, leaf)


def factorize(
    lower: sp.csc_matrix, perm: np.ndarray, tree: list[tuple[int, int, tuple[int, ...]]]
) -> CholeskyFactor:
    """Numeric multifrontal factorisation of ``lower`` = tril(P A Pᵀ) (see
    :func:`permuted_lower`) along the elimination ``tree`` of :func:`ordering`."""
    fronts = symbolic_factor(lower, tree)
    L11, L21, _ = factor_range(lower, fronts, 0, len(fronts), {})
    return CholeskyFactor.of(perm, tuple(fronts), (tuple(L11), tuple(L21)), lower)


def factor_range(
    lower: sp.csc_matrix, fronts: list[_Front], lo: int, hi: int, updates: dict[int, np.ndarray]
) -> tuple[list[np.ndarray], list[np.ndarray], dict[int, np.ndarray]]:
    """Factor fronts lo … hi − 1 (a subtree in postorder, or the rest), consuming the
    update matrices of their children from ``updates`` and leaving their own there."""
    L11, L21 = [], []
    for t in range(lo, hi):
        f = fronts[t]
        F = _front_matrix(lower, f, updates, fronts)
        p = f.stop - f.start
        if p and p == F.shape[0]:  # no update (a root): in place, F is its own factor
            l11, info = lapack.dpotrf(F, lower=1, clean=1, overwrite_a=1)
        else:
            l11, info = lapack.dpotrf(F[:p, :p], lower=1, clean=1) if p else (F[:0, :0], 0)
        if info != 0:
            raise np.linalg.LinAlgError("multifrontal Cholesky: matrix not positive definite")
        l21 = blas.dtrsm(1.0, l11, F[p:, :p], side=1, lower=1, trans_a=1) if p else F[p:, :0]
        if f.update.size:
            U = np.asfortranarray(F[p:, p:])
            if p:
                U = blas.dsyrk(-1.0, l21, beta=1.0, c=U, lower=1, overwrite_c=1)
            updates[t] = U  # lower triangle (the upper one is never read)
        del F
        L11.append(l11)
        L21.append(np.ascontiguousarray(l21))
    return L11, L21, updates


def cholesky(A: sp.spmatrix, coords: np.ndarray, leaf: int = _LEAF) -> CholeskyFactor:
    """Multifrontal Cholesky of the SPD matrix A (n, n) whose DOF sit at ``coords`` (n, 3)."""
    perm, tree = ordering(A, coords, leaf)
    return factorize(permuted_lower(A, perm), perm, tree)
