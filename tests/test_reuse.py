"""Reuse of an unchanged core between counterweight variants (crankfe.core.reuse).

The reference is always the same matrix factorised or condensed from scratch, by the
plain path (nested dissection of the whole matrix, :func:`crankfe.core.multifrontal.cholesky`,
and :func:`crankfe.core.web.condensed_web` with nothing kept), checked in turn against
SuperLU and dense formulas in tests/test_multifrontal.py.  Block elimination: G. H. Golub,
C. F. Van Loan, *Matrix Computations*, 4th ed., §4.2 (the Cholesky factor of a leading
block does not depend on the rest of the matrix).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from crankfe.core import reuse, web
from crankfe.core.parallel import set_workers
from crankfe.core.solid import BoxGrid, assemble_grid


def _block(n_below: int, seed: int = 0):
    """Q2 brick block on x ∈ [−0.01 n_below/2, 0.03], clamped at x = 0.03: its part
    x < 0 (n_below elements long) is what a variant changes."""
    below = np.linspace(-0.005 * n_below, 0.0, n_below + 1)[:-1]
    grid = BoxGrid(np.concatenate([below, np.linspace(0.0, 0.03, 4)]),
                   np.linspace(0.0, 0.02, 3), np.linspace(0.0, 0.01, 2))  # fmt: skip
    K, _ = assemble_grid(grid, 210e9, 0.3, 7850.0)
    X = grid.node_coordinates()
    free = np.flatnonzero(X[:, 0] < 0.03 - 1e-12)
    dofs = (3 * free[:, None] + np.arange(3)).ravel()
    return sp.csr_matrix(K[dofs][:, dofs]), np.repeat(X[free], 3, axis=0)


def _solves(F, A: sp.csr_matrix) -> float:
    B = np.random.default_rng(4).standard_normal((A.shape[0], 3))
    ref = spla.splu(sp.csc_matrix(A)).solve(B)
    return float(np.abs(F.solve(B) - ref).max() / np.abs(ref).max())


def test_core_reused_only_where_it_is_the_same() -> None:
    """A longer changed region reuses the kept core and solves exactly; a change inside
    the core is detected (values compared) and refactorised, still exact."""
    A0, X0 = _block(2)
    F0, kept, reused0 = reuse.factorize_cut(sp.tril(A0), X0, X0[:, 0] < -1e-9)
    assert not reused0 and _solves(F0, A0) < 1e-10
    A1, X1 = _block(4)
    F1, _, reused1 = reuse.factorize_cut(sp.tril(A1), X1, X1[:, 0] < -1e-9, kept)
    assert reused1 and _solves(F1, A1) < 1e-10
    A2 = A1.tolil()
    inside = int(np.flatnonzero(X1[:, 0] > 0.015)[0])
    A2[inside, inside] *= 1.5
    A2 = sp.csr_matrix(A2)
    F2, _, reused2 = reuse.factorize_cut(sp.tril(A2), X1, X1[:, 0] < -1e-9, kept)
    assert not reused2 and _solves(F2, A2) < 1e-10


@pytest.fixture
def one_process():
    set_workers(1)
    yield
    set_workers(1)
    reuse.keep_cores(0)


def reuse_spy(monkeypatch) -> list[bool]:
    """Whether each half factorised from now on reused a kept core (appended in order)."""
    from crankfe.core import craig_bampton

    used: list[bool] = []

    def spy(*args, **kwargs):
        out = reuse.factorize_cut(*args, **kwargs)
        used.append(out[2])
        return out

    monkeypatch.setattr(craig_bampton, "factorize_cut", spy)
    return used


def test_web_variant_with_kept_core_equals_fresh_condensation(one_process, monkeypatch) -> None:
    """condensed_web of counterweight variants (s_min changed) with the base web's core
    kept (and reused: both halves, every variant) equals the same variants condensed
    from scratch (to 1e-12)."""
    used = reuse_spy(monkeypatch)
    spec = web.WebSpec(0.015, 0.045, -0.03, 0.05, 0.03, 0.02, 0.015, 0.008, 0.008, 0.01,
                       210e9, 0.3, 7850.0, n_modes=4, interface_degree=2)  # fmt: skip
    variants = [dataclasses.replace(spec, s_min=spec.s_min - d) for d in (0.015,)]
    fresh = [web.condensed_web.__wrapped__(v) for v in variants]
    reuse.keep_cores(2)
    web.condensed_web.__wrapped__(spec)
    assert len(reuse._KEPT) == 2 and used == [False, False]
    for v, (K_ref, M_ref) in zip(variants, fresh):
        K, M = web.condensed_web.__wrapped__(v)
        assert np.abs(K - K_ref).max() <= 1e-12 * np.abs(K_ref).max()
        assert np.abs(M - M_ref).max() <= 1e-12 * np.abs(M_ref).max()
    assert used[2:] == [True] * 2
