"""A core with a large boundary kept reduced by a study of many variants (issue 22 §5).

The fan web at h = t/2 has a core boundary (masters + separator) over 500 DOF: a study
of a few variants keeps it factored (tests/test_shaped_web.py), one of at least
``reuse.MANY_USES`` reduced, and its variants are then coupled to it.  Reference: the
direct condensation with its fixed-interface modes converged to a residual of 1e-9
(tests/test_reuse.py's ``assert_matches_direct``: Guyan blocks to 1e-10, modes to 1e-6).
The reduction's passes over the boundary's columns, a chunk at a time, give what a
single pass gives (to round-off); the coupled factor solves as SuperLU does.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.linalg import eigh
from test_reuse import _close, _tight, assert_matches_direct, one_process, reuse_spy  # noqa: F401

from crankfe.core.geometry.webshape import FanCounterweight, FanWeb
from crankfe.core.reduction import craig_bampton, reuse, twolevel, web

pytestmark = pytest.mark.usefixtures("one_process")

R, RJ, RP = 0.045, 0.028, 0.025
BASE = web.WebSpec(0.015, 0.045, -0.03, 0.05, R, RJ, RP, 0.008, 0.008, 0.0075,
                   210e9, 0.3, 7850.0, 6, 2, FanWeb(0.015, 0.034, 0.022, 0.027,
                   FanCounterweight(0.055, math.radians(60), 0.011)))  # fmt: skip


def _spec(radius: float, half_angle: float) -> web.WebSpec:
    shape = BASE.shape
    assert isinstance(shape, FanWeb) and shape.counterweight is not None
    cw = dataclasses.replace(shape.counterweight, radius=radius, half_angle=half_angle)
    return dataclasses.replace(BASE, shape=dataclasses.replace(shape, counterweight=cw))


def test_large_boundary_core_is_reduced_for_many_variants(monkeypatch) -> None:
    """With ``uses`` ≥ MANY_USES the fan web's core (boundary > 500 DOF) is kept
    reduced, the variant reuses it in both halves and matches the tight direct
    condensation; with fewer uses it is kept factored (the test in test_shaped_web.py)."""
    variant = _spec(0.06, 1.4)
    K_ref, M_ref = _tight(monkeypatch, variant)
    used = reuse_spy(monkeypatch)
    reuse.keep_cores(2, uses=reuse.MANY_USES)
    web.condensed_web.__wrapped__(BASE)
    kept = list(reuse._KEPT.values())
    assert len(kept) == 2 and all(isinstance(k, reuse.KeptReduced) for k in kept)
    assert all(k.core.boundary.size > craig_bampton._REDUCED_MAX_BOUNDARY for k in kept)
    K, M = web.condensed_web.__wrapped__(variant)
    assert used == [False, False, True, True]
    assert_matches_direct(K, M, K_ref, M_ref, BASE.n_modes)
    reuse.keep_cores(0)  # none kept: the next study starts afresh
    reuse.keep_cores(2, uses=reuse.MANY_USES - 1)
    web.condensed_web.__wrapped__(BASE)
    assert all(isinstance(k, reuse.KeptFactor) for k in reuse._KEPT.values())


def test_chunked_passes_equal_one_pass(monkeypatch) -> None:
    """A variant coupled to a core reduced in chunks of 101 boundary columns (out of step
    with everything: at least 5 on a boundary of over 500, the last one ragged) against
    one reduced in a single chunk: the superelements' Guyan
    blocks to 1e-10, their fixed-interface and free-free eigenvalues to 1e-9 (the
    same Rayleigh–Ritz basis but for round-off)."""
    variant = _spec(0.06, 1.4)

    def condensed(chunk: int) -> tuple[np.ndarray, np.ndarray]:
        monkeypatch.setattr(twolevel, "_CHUNK", chunk)
        reuse.keep_cores(0)
        reuse.keep_cores(2, uses=reuse.MANY_USES)
        web.condensed_web.__wrapped__(BASE)
        assert all(isinstance(k, reuse.KeptReduced) for k in reuse._KEPT.values())
        return web.condensed_web.__wrapped__(variant)

    (K0, M0), (K1, M1) = condensed(10**6), condensed(101)
    nb = K0.shape[0] - BASE.n_modes
    assert _close(K1[:nb, :nb], K0[:nb, :nb], 1e-10) and _close(M1[:nb, :nb], M0[:nb, :nb], 1e-10)
    assert np.allclose(np.diag(K1)[nb:], np.diag(K0)[nb:], rtol=1e-9, atol=0.0)
    ff0, ff1 = (eigh(K, M, eigvals_only=True)[6:] for K, M in ((K0, M0), (K1, M1)))
    assert np.abs(ff1 / ff0 - 1.0).max() <= 1e-9


def test_coupled_factor_solves_like_a_direct_one(monkeypatch) -> None:
    """A variant's coupled factor, the Ritz coordinates q in fronts of their own (K̂'s
    q block is diagonal: roots with no update), solves K_ff x = b to 1e-10 against
    SuperLU on the same matrix, as does the fallback with S ∪ q as one root front."""
    seen: list[tuple[object, ...]] = []
    free_factor = twolevel._free_factor

    def spy(*args: object) -> object:
        seen.append((list(args[0]), *args[1:]))  # type: ignore[call-overload]
        return free_factor(*args)  # type: ignore[arg-type]  # empties its list of entries

    reuse.keep_cores(2, uses=reuse.MANY_USES)
    web.condensed_web.__wrapped__(BASE)
    monkeypatch.setattr(twolevel, "_free_factor", spy)
    web.condensed_web.__wrapped__(_spec(0.06, 1.4))
    entries, n, nS, nD, coords_R = seen[0]
    assert isinstance(n, int) and isinstance(nS, int) and isinstance(nD, int)
    rows, cols, vals = entries  # type: ignore[misc]
    L = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))  # the lower triangle's entries
    ff = (L + L.T - sp.diags(L.diagonal())).tocsc()
    b = np.random.default_rng(3).standard_normal((ff.shape[0], 4))
    ref = sp.linalg.splu(ff).solve(b)
    split = free_factor(list(entries), n, nS, nD, coords_R)  # type: ignore[arg-type]
    assert nS < nD and all(f.update.size == 0 for f in split.fronts[-2:])
    one = free_factor(list(entries), n, nD, nD, coords_R)  # type: ignore[arg-type]
    for factor in (split, one):
        assert np.abs(factor.solve(b) - ref).max() <= 1e-10 * np.abs(ref).max()


def test_a_variants_halves_share_their_bricks_matrices(monkeypatch) -> None:
    """One process, the cores kept reduced: a variant's two symmetry halves are the same
    bricks, so their element matrices are computed once for both (issue 22 §5: ~0.06 s of
    a fan design's ~0.8 s of CPU), and each half's assembled matrices are handed to
    ``couple``, which empties the list (they go before the factorisation, not held
    through it).  Reference: the same variant with every request computed afresh (each
    half its own, as before), bit for bit."""
    variant = _spec(0.06, 1.4)
    reuse.keep_cores(2, uses=reuse.MANY_USES)
    web.condensed_web.__wrapped__(BASE)
    computed: list[int] = []
    handed: list[list[object]] = []
    element_matrices, couple = web._element_matrices, twolevel.couple

    def counting(mesh, spec, which=None):
        computed.append(0 if which is None else len(which))
        return element_matrices(mesh, spec, which)

    def watching(core, held, coords):
        handed.append(held)
        return couple(core, held, coords)

    monkeypatch.setattr(web, "_element_matrices", counting)
    monkeypatch.setattr(twolevel, "couple", watching)
    K, M = web.condensed_web.__wrapped__(variant)
    shared = len(computed)
    assert len(handed) == 2 and all(h == [] for h in handed)
    computed.clear()
    with monkeypatch.context() as m:
        m.setattr(craig_bampton._Matrices, "__call__", lambda self, which, keep=True,
                  uses=None: self._compute(which))  # fmt: skip
        K_own, M_own = web.condensed_web.__wrapped__(variant)
    # afresh: the union asked for up front, then each half (a stub's density check
    # computes its bricks again inside each): three times what sharing computed
    assert shared > 0 and len(computed) == 3 * shared
    assert np.array_equal(K, K_own) and np.array_equal(M, M_own)


def test_shared_bricks_matrices_go_after_their_last_use() -> None:
    """``_Matrices``: arrays kept for ``uses`` calls serve those (a subset of the bricks
    too) and are then let go, so the next request computes them again; arrays kept
    without a count serve every call."""
    calls: list[np.ndarray] = []

    def compute(which: np.ndarray) -> craig_bampton.ElementArrays:
        calls.append(which)
        K = np.arange(which.size, dtype=float)[:, None, None] * np.ones((1, 81, 81))
        return K, K[:, :27, :27], np.arange(which.size), np.ones(which.size)

    shared = craig_bampton._Matrices(compute)
    shared(np.arange(10), uses=2)
    first = shared(np.array([2, 5]), keep=False)
    assert len(calls) == 1 and np.array_equal(first[2], [2, 5])
    shared(np.arange(10), keep=False)
    assert len(calls) == 1
    shared(np.arange(10), keep=False)  # the third: let go after two
    assert len(calls) == 2
    kept = craig_bampton._Matrices(compute)
    kept(np.arange(4))
    for _ in range(3):
        kept(np.arange(4))
    assert len(calls) == 3
