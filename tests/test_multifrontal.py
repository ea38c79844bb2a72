"""The condensation's linear algebra against independent references.

- multifrontal Cholesky (crankfe.core.reduction.multifrontal) against SciPy's SuperLU solve and a
  dense Cholesky, on a Q2 brick mesh and on a random SPD matrix with random positions
  (the ordering is only geometric: it must stay exact when the geometry says nothing);
- the block-Krylov fixed-interface modes (crankfe.core.reduction.halfmodes.lowest_modes)
  against LAPACK's dense generalized eigensolver;
- the half-by-half assembly (crankfe.core.elements.mirror) against Pᵀ K P of the fully assembled
  matrix (the definition of the symmetry halves), on a mirror-symmetric mesh with ties;
- a whole web condensation (Craig–Bampton) against the textbook formula evaluated
  densely on a small web.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from crankfe.core.elements.mirror import assemble_half, element_weights, mirror_halves
from crankfe.core.elements.solid import (
    BoxGrid,
    assemble_grid,
    hex27_distinct,
    structured_connectivity,
)
from crankfe.core.reduction import craig_bampton as cb
from crankfe.core.reduction import halfmodes
from crankfe.core.reduction import multifrontal as mf


def _clamped_block(n: tuple[int, int, int] = (4, 5, 3)):
    """Q2 brick block clamped on its x = 0 face: SPD K, M and the free DOF positions."""
    grid = BoxGrid(*(np.linspace(0.0, 0.01 * k, k + 1) for k in n))
    K, M = assemble_grid(grid, 210e9, 0.3, 7850.0)
    X = grid.node_coordinates()
    free = np.flatnonzero(X[:, 0] > 1e-12)
    dofs = (3 * free[:, None] + np.arange(3)).ravel()
    return K[dofs][:, dofs], M[dofs][:, dofs], np.repeat(X[free], 3, axis=0)


@pytest.mark.parametrize("leaf", [6, 30, 10_000])
def test_cholesky_solves_like_superlu(leaf: int) -> None:
    """Many-column solves equal SuperLU's to roundoff, for deep and flat trees."""
    K, _, coords = _clamped_block()
    B = np.random.default_rng(1).standard_normal((K.shape[0], 7))
    ref = spla.splu(sp.csc_matrix(K)).solve(B)
    F = mf.cholesky(K, coords, leaf=leaf)
    assert np.abs(F.solve(B) - ref).max() <= 1e-10 * np.abs(ref).max()
    assert np.abs(F.solve(B[:, 0]) - ref[:, 0]).max() <= 1e-10 * np.abs(ref).max()
    assert np.abs(F.matvec(ref) - B).max() <= 1e-8 * np.abs(B).max()


def test_cholesky_random_spd_and_random_positions() -> None:
    """Exact whatever the positions: a random sparse SPD matrix, random coordinates."""
    rng = np.random.default_rng(2)
    n = 600
    A = sp.random(n, n, density=0.01, random_state=3)
    A = (A @ A.T + sp.eye(n) * 0.5).tocsr()
    F = mf.cholesky(A, rng.random((n, 3)), leaf=20)
    b = rng.standard_normal(n)
    assert np.allclose(F.solve(b), np.linalg.solve(A.toarray(), b), rtol=0, atol=1e-9)


def test_cholesky_lower_triangle_input_and_fill() -> None:
    """The lower triangle alone gives the same factor; nested dissection fills less than
    the dense factor and no more than SuperLU's minimum-degree LU (L + U)."""
    K, _, coords = _clamped_block((6, 6, 3))
    perm, tree = mf.ordering(sp.tril(K), coords)
    F1 = mf.factorize(mf.permuted_lower(sp.tril(K), perm), perm, tree)
    F2 = mf.cholesky(K, coords)
    b = np.ones(K.shape[0])
    assert np.allclose(F1.solve(b), F2.solve(b), rtol=1e-12, atol=0)
    lu = spla.splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A")
    assert F2.nnz < K.shape[0] ** 2 / 2
    assert F2.nnz <= lu.L.nnz + lu.U.nnz


def test_cholesky_rejects_indefinite() -> None:
    K, _, coords = _clamped_block((3, 3, 3))
    with pytest.raises(np.linalg.LinAlgError):
        mf.cholesky(K - 2.0 * sp.eye(K.shape[0]) * K.diagonal().max(), coords)


def test_lowest_modes_match_dense_eigh() -> None:
    """Block Krylov Rayleigh–Ritz against LAPACK's generalized eigenpairs: the residuals
    ‖K φ − λ M φ‖ / (λ ‖M φ‖) are below the 1e-2 the solver stops at (computed here from
    K and M, not from the factor); the Ritz values are upper bounds of the exact ones
    (Poincaré, Rayleigh–Ritz) and within 1e-4 of them (error quadratic in the residual);
    Φᵀ M Φ = I and Φᵀ K Φ = Λ exactly."""
    K, M, coords = _clamped_block()
    F = mf.cholesky(K, coords)
    lam, phi = halfmodes.lowest_modes(M, F, 6)
    ref = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, 5])
    Mphi = M @ phi
    res = np.linalg.norm(K @ phi - Mphi * lam, axis=0) / (lam * np.linalg.norm(Mphi, axis=0))
    assert res.max() <= 1e-2
    assert np.all(lam >= ref * (1 - 1e-12)) and np.all(lam <= ref * (1 + 1e-4))
    assert np.allclose(phi.T @ (M @ phi), np.eye(6), atol=1e-10)
    assert np.allclose(phi.T @ (K @ phi), np.diag(lam), rtol=0, atol=1e-9 * lam.max())


def _tied_symmetric_block():
    """A block symmetric about z = 0 whose x = 0 face nodes follow a rigid master node."""
    from crankfe.core.elements.interface import RIGID_PARITY
    from crankfe.core.elements.ties import Tie, tie_matrix
    from crankfe.core.reduction.web import _rigid_rows

    grid = BoxGrid(np.linspace(0, 0.03, 4), np.linspace(0, 0.02, 3), np.linspace(-0.02, 0.02, 5))
    X = grid.node_coordinates()
    conn = structured_connectivity(grid.shape)
    face = np.flatnonzero(X[:, 0] < 1e-12)
    tie = Tie(face, _rigid_rows(X[face]), np.arange(6))
    G, free = tie_matrix(X.shape[0], [tie], [], 6)
    return X, conn, G, free, RIGID_PARITY


def test_half_assembly_equals_projected_full_matrix() -> None:
    """Each half, assembled element by element (the τ ≥ 0 elements only), equals
    T_hᵀ K T_h of the fully assembled stiffness and mass (T_h = G P_h); the mass also
    from its scalar brick form."""
    X, conn, G, free, parity = _tied_symmetric_block()
    K_u, M_u, inverse = hex27_distinct(X[conn], 210e9, 0.3, 7850.0)
    w, ones = element_weights(X, conn), np.ones(conn.shape[0])
    halves = mirror_halves(X, G, free, parity)
    assert sum(h.T.shape[1] for h in halves) == G.shape[1]  # the halves span the space
    scalar_mass = np.ascontiguousarray(M_u[:, 0::3, 0::3])  # M = M_s ⊗ 1₃, given as M_s
    for E_u, ref_u in ((K_u, K_u), (M_u, M_u), (scalar_mass, M_u)):
        full = _scatter(conn, ref_u[inverse], X.shape[0])
        for h in halves:
            ref = (h.T.T @ full @ h.T).toarray()
            got = assemble_half(conn, w, (E_u, inverse, ones), h.T).toarray()
            low = assemble_half(conn, w, (E_u, inverse, ones), h.T, lower=True).toarray()
            assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()
            assert np.abs(low - np.tril(ref)).max() <= 1e-12 * np.abs(ref).max()
    K = _scatter(conn, K_u[inverse], X.shape[0])
    cross = halves[0].T.T @ K @ halves[1].T  # symmetric and antisymmetric decouple
    assert abs(cross).max() <= 1e-12 * abs(K).max()


def _scatter(conn: np.ndarray, Ke: np.ndarray, n_nodes: int) -> sp.csr_matrix:
    """Plain global assembly of element matrices Ke (n_e, 81, 81)."""
    dofs = (3 * conn[:, :, None] + np.arange(3)).reshape(-1, 81)
    rows = np.repeat(dofs, 81, axis=1).ravel()
    cols = np.tile(dofs, (1, 81)).ravel()
    return sp.csr_matrix((Ke.ravel(), (rows, cols)), shape=(3 * n_nodes,) * 2)


def test_mirrored_craig_bampton_equals_dense_formula() -> None:
    """reduce_mirrored (halves, multifrontal, Krylov) = Craig–Bampton done densely on the
    whole tied block: the same Guyan K_bb, M_bb, and the fixed-interface eigenvalues
    to the Krylov solver's tolerance."""
    X, conn, G, free, parity = _tied_symmetric_block()
    K_u, M_u, inverse = hex27_distinct(X[conn], 210e9, 0.3, 7850.0)
    scale = np.ones(conn.shape[0])
    Kc, Mc = cb.reduce_mirrored(X, conn, (K_u, M_u, inverse, scale), (G, free, parity), 4)
    K = G.T @ _scatter(conn, K_u[inverse], X.shape[0]) @ G
    M = G.T @ _scatter(conn, M_u[inverse], X.shape[0]) @ G
    K, M = K.toarray(), M.toarray()
    Kff, Kfb = K[6:, 6:], K[6:, :6]
    Xs = -np.linalg.solve(Kff, Kfb)
    T = np.vstack([np.eye(6), Xs])
    assert np.allclose(Kc[:6, :6], T.T @ K @ T, rtol=0, atol=1e-9 * np.abs(Kc).max())
    assert np.allclose(Mc[:6, :6], T.T @ M @ T, rtol=0, atol=1e-9 * np.abs(Mc[:6, :6]).max())
    lam = sla.eigh(Kff, M[6:, 6:], eigvals_only=True, subset_by_index=[0, 3])
    # fixed-interface modes: Ritz values, upper bounds within 1e-4 (the solver stops at
    # relative residuals of 1e-2; see test_lowest_modes_match_dense_eigh)
    ritz = np.diag(Kc)[6:]
    assert np.all(ritz >= lam * (1 - 1e-12)) and np.all(ritz <= lam * (1 + 1e-4))
    assert np.allclose(Mc[6:, 6:], np.eye(4), atol=1e-10)


def test_cholesky_disconnected_blocks() -> None:
    """Two separate meshes (block-diagonal A) and a diagonal A: children with nothing to
    pass up are fine."""
    K, _, coords = _clamped_block((3, 3, 3))
    A = sp.block_diag([K, K]).tocsr()
    far = np.vstack([coords, coords + np.array([1.0, 0.0, 0.0])])
    b = np.random.default_rng(4).standard_normal(A.shape[0])
    ref = spla.splu(sp.csc_matrix(A)).solve(b)
    assert np.allclose(mf.cholesky(A, far, leaf=6).solve(b), ref, rtol=1e-10, atol=0)
    D = sp.diags(np.arange(1.0, 41.0)).tocsr()
    x = mf.cholesky(D, np.random.default_rng(5).random((40, 3)), leaf=4).solve(np.ones(40))
    assert np.allclose(x, 1.0 / np.arange(1.0, 41.0))


def test_lowest_modes_of_a_small_problem() -> None:
    """A chain far smaller than the Krylov block would need: the dense path gives
    LAPACK's eigenpairs (the block method's Gram matrix would be singular there)."""
    n = 12
    K = sp.diags([2.0 * np.ones(n), -np.ones(n - 1), -np.ones(n - 1)], [0, 1, -1]).tocsr()
    M = sp.eye(n).tocsr()
    F = mf.cholesky(K, np.column_stack([np.arange(n), np.zeros(n), np.zeros(n)]), leaf=4)
    lam, phi = halfmodes.lowest_modes(M, F, 6)
    ref = sla.eigh(K.toarray(), eigvals_only=True, subset_by_index=[0, 5])
    assert np.allclose(lam, ref, rtol=1e-12, atol=0)
    assert np.allclose(phi.T @ phi, np.eye(6), atol=1e-12)


def test_cholesky_nodes_coupled_through_one_component() -> None:
    """Nodes of 3 DOF coupled to their neighbours only through their 2nd components (a
    node graph read from the 1st components alone would miss every edge): still exact."""
    rng = np.random.default_rng(6)
    nodes = 60
    grid = np.column_stack([np.arange(nodes) % 6, np.arange(nodes) // 6, np.zeros(nodes)])
    blocks = [sp.csr_matrix(np.eye(3) * 4.0 + 0.5) for _ in range(nodes)]
    A = sp.block_diag(blocks).tolil()
    for i in range(nodes):
        for j in range(nodes):
            if i < j and np.abs(grid[i] - grid[j]).sum() == 1:
                A[3 * i + 1, 3 * j + 1] = A[3 * j + 1, 3 * i + 1] = -1.0
    A = A.tocsr()
    b = rng.standard_normal(A.shape[0])
    x = mf.cholesky(A, np.repeat(grid, 3, axis=0), leaf=6).solve(b)
    assert np.allclose(A @ x, b, rtol=0, atol=1e-10)


def test_mirror_pairs_against_brute_force() -> None:
    """Each point's mirror image (x, y, −z), found by grouping on a grid, equals the
    brute-force nearest image (all pairwise distances), also for values straddling a
    grid boundary (the exact fallback) and points on the plane; no image is an error."""
    from crankfe.core.elements.mirror import mirror_pairs

    rng = np.random.default_rng(5)
    P = rng.random((40, 3))
    P[1, 2] = 1.0  # z ∈ [−1, 1], x, y ∈ [0, 1]: extent 2, grouping grid 2e-6
    P[0, 2] = 1e-6  # |z| half a grid step: its image, off by roundoff, rounds apart
    on_plane = np.array([[0.3, 0.7, 0.0], [0.9, 0.1, 0.0]])
    pts = np.vstack([P, P * [1.0, 1.0, -1.0], on_plane])
    pts[40, 2] = -1e-6 * (1.0 + 1e-15)
    image = pts * [1.0, 1.0, -1.0]
    brute = np.argmin(((pts[None, :, :] - image[:, None, :]) ** 2).sum(axis=2), axis=1)
    assert np.array_equal(mirror_pairs(pts), brute)
    with pytest.raises(ValueError, match="not symmetric"):
        mirror_pairs(rng.random((10, 3)))
