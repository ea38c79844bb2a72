"""The two mirror-symmetry halves of a 3D part, assembled element by element.

A web with its stubs (and a cylinder segment) is symmetric about its τ = 0 plane
(local axis 3), and so are its ties.  With R the mirror (τ → −τ, u_τ → −u_τ) the
displacements split into the symmetric (R u = u) and antisymmetric (R u = −u)
subspaces, orthonormal bases T_s and T_a, and K, M are block-diagonal in them: two
independent problems of half the size (in-plane-like and out-plane-like).

Each half is assembled directly, without the full matrices: for a mirror pair of
elements e, e' = R(e), T_hᵀ K_e' T_h = T_hᵀ R K_e Rᵀ T_h = T_hᵀ K_e T_h (R T_h = ±T_h),
so only the elements with τ_centroid ≥ 0 are visited, those off the plane counted
twice.  An element whose DOF each map to one half-DOF (a scaled entry of T_h) goes
straight into coordinate form; the few touching tied nodes go through T_hᵀ K T_h.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = [
    "MirrorHalf",
    "assemble_half",
    "element_weights",
    "mirror_halves",
    "mirror_pairs",
    "whole_part",
]

NODE_SIGN = np.array([1.0, 1.0, -1.0])  # mirror sign of a node's (u1, u2, u3)


@dataclass(frozen=True)
class MirrorHalf:
    """One symmetry half: its master DOF (indices into the part's master list),
    T (3 n_nodes, n) with u = T q for q = [its masters, its free DOF], and the
    position of each free DOF (for the nested-dissection ordering)."""

    masters: np.ndarray
    T: sp.csr_matrix
    coords: np.ndarray


def _half_basis(
    mirror: np.ndarray, parity: np.ndarray, sign_class: float
) -> tuple[np.ndarray, sp.csc_matrix, np.ndarray]:
    """(masters, P, node of each free column) with [q_master, u_free] = P q_half.

    Node pairs (k, m = mirror(k) > k) give (e_k ± e_m)/√2 per component, a node on the
    plane its components of the right sign."""
    nm, nf = parity.size, mirror.size
    masters = np.flatnonzero(parity == sign_class)
    k = np.repeat(np.arange(nf), 3)
    comp = np.tile(np.arange(3), nf)
    m = mirror[k]
    sign = sign_class * NODE_SIGN[comp]
    on_plane = m == k
    keep = (m > k) | (on_plane & (sign > 0))
    k, comp, m, sign, on_plane = k[keep], comp[keep], m[keep], sign[keep], on_plane[keep]
    col = masters.size + np.arange(k.size)
    pair = ~on_plane
    h = np.sqrt(0.5)
    rows = np.concatenate([masters, nm + 3 * k + comp, nm + 3 * m[pair] + comp[pair]])
    cols = np.concatenate([np.arange(masters.size), col, col[pair]])
    vals = np.concatenate([np.ones(masters.size), np.where(pair, h, 1.0), h * sign[pair]])
    P = sp.csc_matrix((vals, (rows, cols)), shape=(nm + 3 * nf, masters.size + k.size))
    return masters, P, k


def mirror_pairs(pts: np.ndarray) -> np.ndarray:
    """Index of each point's mirror image (x, y, −z) among ``pts`` (n, 3); ValueError if
    some point has none within 1e-9 of the extent.

    Points are grouped by (x, y, |z|) on a grid of 1e-6 of the extent: a group is a
    mirror pair, or one point on the plane.  (A value within roundoff of a grid boundary
    would split a group: then the nearest image is searched exactly, scipy.spatial.)"""
    extent = max(float(np.ptp(pts, axis=0).max()), 1e-300)
    key = np.round(np.column_stack([pts[:, :2], np.abs(pts[:, 2])]) / (1e-6 * extent))
    order = np.lexsort(key.T[::-1])
    k = key[order]
    start = np.concatenate([[True], np.any(k[1:] != k[:-1], axis=1)])
    group = np.cumsum(start) - 1
    size = np.bincount(group)[group]
    j = np.arange(order.size)
    first = np.flatnonzero(start)[group]  # the group's first position in ``order``
    mirror = np.empty(pts.shape[0], dtype=np.int64)
    mirror[order] = order[np.where(size == 2, 2 * first + 1 - j, j)]
    gap = np.abs(pts[mirror] - pts * [1.0, 1.0, -1.0]).max(axis=1)
    if np.all(size <= 2) and np.all(gap <= 1e-9 * extent):
        return mirror
    from scipy.spatial import cKDTree

    dist, mirror = cKDTree(pts).query(pts * [1.0, 1.0, -1.0])
    if np.any(dist > 1e-9 * extent):
        raise ValueError("3D part mesh is not symmetric about its τ = 0 plane")
    return mirror


def mirror_halves(
    X: np.ndarray, G: sp.spmatrix, free: np.ndarray, parity: np.ndarray
) -> list[MirrorHalf]:
    """The symmetric and antisymmetric halves of a part with nodes X (local frame, τ =
    X[:, 2]), ties u = G [q_master, u_free] and master mirror parities ``parity``."""
    pts = X[free]
    mirror = mirror_pairs(pts)
    out = []
    for sign_class in (1.0, -1.0):
        masters, P, node = _half_basis(mirror, parity, sign_class)
        out.append(MirrorHalf(masters, (G @ P).tocsr(), pts[node]))
    return out


def whole_part(X: np.ndarray, G: sp.spmatrix, free: np.ndarray, parity: np.ndarray) -> MirrorHalf:
    """A part that is not mirror-symmetric as one "half": every master, u = G q."""
    coords = np.repeat(X[free], 3, axis=0)
    return MirrorHalf(np.arange(parity.size), sp.csr_matrix(G), coords)


def element_weights(X: np.ndarray, conn: np.ndarray) -> np.ndarray:
    """2 for an element off the plane on the τ > 0 side, 1 on the plane, 0 beyond."""
    tau = X[conn, 2].mean(axis=1)
    tol = 1e-9 * np.ptp(X, axis=0).max()
    w = np.where(tau > tol, 2.0, np.where(tau >= -tol, 1.0, 0.0))
    if np.count_nonzero(tau > tol) != np.count_nonzero(tau < -tol):
        raise ValueError("3D part mesh: elements are not in mirror pairs")
    return w


def _triplets(
    dofs: np.ndarray, blocks: np.ndarray, lower: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, values) of (81, 81) blocks at DOF dofs (n_e, 81), zeros dropped (and
    the upper triangle if ``lower``)."""
    rows = np.repeat(dofs.astype(np.int32), dofs.shape[1], axis=1).ravel()
    cols = np.tile(dofs.astype(np.int32), (1, dofs.shape[1])).ravel()
    data = blocks.ravel()
    keep = (data != 0.0) & (rows >= cols) if lower else data != 0.0
    return rows[keep], cols[keep], data[keep]


def _kron_eye3(Ms: np.ndarray) -> np.ndarray:
    """(n, 81, 81) blocks M_s ⊗ 1₃ of scalar (n, 27, 27) ones (DOF order node, component)."""
    n = Ms.shape[0]
    out = np.zeros((n, 27, 3, 27, 3))
    for i in range(3):
        out[:, :, i, :, i] = Ms
    return out.reshape(n, 81, 81)


_CHUNK = 128  # elements per batch of triplets (bounds the transient memory)


def assemble_half(
    conn: np.ndarray,
    weights: np.ndarray,
    element: tuple[np.ndarray, np.ndarray, np.ndarray],
    T: sp.csr_matrix,
    lower: bool = False,
) -> sp.csc_matrix:
    """T_hᵀ (Σ_e w_e K_e) T_h for elements conn (n_e, 27) with 3 DOF per node (its lower
    triangle alone if ``lower``: half the memory).

    element = (K_u, inverse, scale): distinct element matrices (n_u, 81, 81), or scalar
    ones (n_u, 27, 27) standing for K_s ⊗ 1₃ (a brick's mass), the matrix of each element
    and a factor per element (e.g. a mass density correction).
    """
    K_u, inverse, scale = element
    if K_u.shape[1] == 27:  # a scalar brick mass M_s: the element matrix is M_s ⊗ 1₃

        def E(k: np.ndarray) -> np.ndarray:
            return _kron_eye3(K_u[k])
    else:

        def E(k: np.ndarray) -> np.ndarray:
            return K_u[k]

    n = T.shape[1]
    dofs = (3 * conn[:, :, None] + np.arange(3)).reshape(conn.shape[0], 81)
    nnz = np.diff(T.indptr)
    first = np.minimum(T.indptr[:-1], max(T.indices.size - 1, 0))
    col = np.where(nnz == 1, T.indices[first], 0)
    coef = np.where(nnz == 1, T.data[first], 0.0)
    simple = np.all(nnz[dofs] <= 1, axis=1)
    w = weights * scale
    total = sp.csc_matrix((n, n))
    direct = np.flatnonzero(simple & (weights > 0.0))
    for e in np.array_split(direct, max(1, direct.size // _CHUNK)):
        c = coef[dofs[e]] * np.sqrt(w[e])[:, None]
        r, cc, v = _triplets(col[dofs[e]], E(inverse[e]) * c[:, :, None] * c[:, None, :], lower)
        total += sp.csc_matrix((v, (r, cc)), shape=(n, n))  # a chunk's triplets at a time
    tied = np.flatnonzero(~simple & (weights > 0.0))
    if tied.size:
        r, c, v = _triplets(dofs[tied], E(inverse[tied]) * w[tied, None, None], False)
        Kt = (T.T @ (sp.csr_matrix((v, (r, c)), shape=(T.shape[0],) * 2) @ T)).tocsc()
        total += sp.tril(Kt, format="csc") if lower else Kt
    total.sort_indices()
    return total
