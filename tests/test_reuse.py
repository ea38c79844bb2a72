"""Counterweight variants coupled to a kept, reduced core (crankfe.core.reduction.twolevel, .reuse).

The reference is always the same web condensed directly (:func:`crankfe.core.reduction.web.
condensed_web` with nothing kept: the whole half factorised, checked in turn against
SuperLU and dense formulas in tests/test_multifrontal.py), its fixed-interface modes
converged tightly.  What theory says of the two-level reduction (Craig–Bampton of the
core onto masters + separator, then of the half): the static modes of the half lie in
the span of the core's constraint modes, so the Guyan blocks are exact (to round-off);
the fixed-interface modes are a Rayleigh–Ritz projection, so each eigenvalue bounds the
exact one from above (Courant–Fischer; B. N. Parlett, *The Symmetric Eigenvalue
Problem*, SIAM 1998, §11.4).  J. K. Bennighof, R. B. Lehoucq, SIAM J. Sci. Comput. 25
(2004) 2084–2106 (multilevel substructuring).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import eigh

from crankfe.core.elements.solid import BoxGrid, assemble_grid
from crankfe.core.reduction import craig_bampton, halfmodes, reuse, twolevel, web
from crankfe.core.runtime.parallel import set_workers

SPEC = web.WebSpec(0.015, 0.045, -0.03, 0.05, 0.03, 0.02, 0.015, 0.008, 0.008, 0.01,
                   210e9, 0.3, 7850.0, n_modes=4, interface_degree=2)  # fmt: skip


@pytest.fixture
def one_process():
    set_workers(1)
    yield
    set_workers(1)
    reuse.keep_cores(0)


def reuse_spy(monkeypatch) -> list[bool]:
    """Whether each half condensed from now on reused a core kept by an earlier variant
    (True) or kept a new one (False), in order: coupled to a reduced core, or
    factorised with a factored one's fronts."""
    used: list[bool] = []
    fresh: list[bool] = []
    reduce_core, couple, factorize_cut = twolevel.reduce_core, twolevel.couple, reuse.factorize_cut

    def spy_factor(*args, **kwargs):
        out = factorize_cut(*args, **kwargs)
        used.append(out[2])
        return out

    def spy_core(*args, **kwargs):
        fresh.append(True)
        return reduce_core(*args, **kwargs)

    def spy_couple(*args, **kwargs):
        used.append(not fresh)
        fresh.clear()
        return couple(*args, **kwargs)

    monkeypatch.setattr(twolevel, "reduce_core", spy_core)
    monkeypatch.setattr(twolevel, "couple", spy_couple)
    monkeypatch.setattr(craig_bampton, "factorize_cut", spy_factor)
    return used


def _tight(monkeypatch, spec: web.WebSpec) -> tuple[np.ndarray, np.ndarray]:
    """The direct condensation with its fixed-interface modes converged to 1e-9."""
    with monkeypatch.context() as m:
        m.setattr(halfmodes, "_RESIDUAL", 1e-9)
        return web.condensed_web.__wrapped__(spec)


def _close(A: np.ndarray, B: np.ndarray, tol: float) -> bool:
    return bool(np.abs(A - B).max() <= tol * np.abs(B).max())


def _free_free(K: np.ndarray, M: np.ndarray) -> np.ndarray:
    return eigh(K, M, eigvals_only=True)[6:]


def assert_matches_direct(
    K: np.ndarray, M: np.ndarray, K_ref: np.ndarray, M_ref: np.ndarray, n_modes: int
) -> None:
    """The Guyan blocks equal the direct condensation's to 1e-10, each fixed-interface
    eigenvalue bounds the direct (tightly converged) one from above (to round-off, 1e-10)
    and lies within 1e-6 of it, and the superelement's free-free eigenvalues are within 1e-6."""
    nb = K.shape[0] - n_modes
    assert _close(K[:nb, :nb], K_ref[:nb, :nb], 1e-10)
    assert _close(M[:nb, :nb], M_ref[:nb, :nb], 1e-10)
    lam, lam_ref = np.diag(K)[nb:], np.diag(K_ref)[nb:]
    # from above up to round-off: the two-level path's eigenvalues came out down to
    # 2.8e-12 below the direct ones on the fan core (another BLAS build than the one
    # this was first run on passed at 1e-12); a basis that is no Ritz subspace would be
    # off by far more than 1e-10, the truncation shows above by up to 1e-6
    assert np.all(lam >= lam_ref * (1.0 - 1e-10)), (lam / lam_ref - 1.0).tolist()
    assert np.all(lam <= lam_ref * (1.0 + 1e-6))
    ff, ff_ref = _free_free(K, M), _free_free(K_ref, M_ref)
    assert np.abs(ff / ff_ref - 1.0).max() <= 1e-6


def test_variant_coupled_to_kept_core_matches_direct_condensation(one_process, monkeypatch) -> None:
    """condensed_web of a counterweight variant (s_min 15 mm longer) coupled to the core
    kept from the base web: both halves reuse it; the Guyan blocks equal the direct
    condensation's to 1e-10, each fixed-interface eigenvalue bounds the direct one from
    above and lies within 1e-6 of it, and the superelement's free-free eigenvalues (its
    flexible modes, the 4 fixed-interface modes coupled in) are within 1e-6."""
    used = reuse_spy(monkeypatch)
    variant = dataclasses.replace(SPEC, s_min=SPEC.s_min - 0.015)
    K_ref, M_ref = _tight(monkeypatch, variant)
    reuse.keep_cores(2)
    web.condensed_web.__wrapped__(SPEC)
    K, M = web.condensed_web.__wrapped__(variant)
    assert used == [False, False, True, True]
    assert_matches_direct(K, M, K_ref, M_ref, SPEC.n_modes)


def test_kept_core_serves_only_separators_inside_its_boundary(one_process) -> None:
    """A kept core is coupled only to changed bricks that touch its boundary (masters and
    separator) and nothing of its interior, with the same DOF before the counterweight."""
    reuse.keep_cores(2)
    web.condensed_web.__wrapped__(SPEC)
    kept = next(iter(reuse._KEPT.values())).core
    S = kept.boundary[kept.n_masters :]
    assert kept.serves(S, kept.n_prefix) and kept.serves(S[:5], kept.n_prefix)
    assert not kept.serves(S, kept.n_prefix + 3)
    assert not kept.serves(np.append(S, kept.interior[0]), kept.n_prefix)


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


def test_variant_with_factored_core_equals_direct_condensation(one_process, monkeypatch) -> None:
    """A core kept factored (the path of a large boundary, forced here) is reused by
    both halves of the variant, whose condensation then equals a direct one to 1e-12:
    the factor is the same matrix's."""
    used = reuse_spy(monkeypatch)
    monkeypatch.setattr(craig_bampton, "_REDUCED_MAX_BOUNDARY", 0)
    variant = dataclasses.replace(SPEC, s_min=SPEC.s_min - 0.015)
    K_ref, M_ref = web.condensed_web.__wrapped__(variant)
    reuse.keep_cores(2)
    web.condensed_web.__wrapped__(SPEC)
    K, M = web.condensed_web.__wrapped__(variant)
    assert used == [False, False, True, True]
    assert _close(K, K_ref, 1e-12) and _close(M, M_ref, 1e-12)


def test_sweep_results_are_kept_apart_from_direct_ones(one_process, monkeypatch) -> None:
    """With keeping off (every command but a sweep) a web is condensed directly: no core
    is reduced or kept.  A web condensed while cores are kept (coupled: equal to a
    direct condensation to ~1e-7, not bit for bit) is stored under a key of its own and
    forgotten by the in-process cache when keeping ends, so a later command gets the
    direct result whatever ran before; a segment (no cut, always direct) keeps its key."""
    from crankfe.core.reduction import store
    from crankfe.core.reduction.segment import CylinderSpec

    used = reuse_spy(monkeypatch)
    segment = CylinderSpec(0.02, 0.03, 0.006, 210e9, 0.3, 7850.0, 2)
    direct_key, segment_key = store.spec_key(SPEC), store.spec_key(segment)
    K_direct, _ = web.condensed_web(SPEC)
    assert used == [] and not reuse._KEPT
    reuse.keep_cores(2)
    assert store.spec_key(SPEC) != direct_key and store.spec_key(segment) == segment_key
    K_coupled, _ = web.condensed_web(SPEC)
    assert used == [False, False] and not np.array_equal(K_coupled, K_direct)
    reuse.keep_cores(0)
    assert store.spec_key(SPEC) == direct_key
    assert np.array_equal(web.condensed_web(SPEC)[0], K_direct)


@pytest.mark.parametrize("study, variant", [(False, True), (True, False)])
def test_cores_kept_factored_when_not_shared(one_process, study: bool, variant: bool) -> None:
    """A small boundary's core is kept factored when the study's geometries rarely share
    cores (keep_cores(n, reduced=False)) or when the variant has a core of its own (a
    thickness change: sharing_variant(False)), for every web condensed after the say,
    not only the first (keeping a half once reset it); keep_cores resets the variant's
    say."""
    reuse.keep_cores(4, reduced=study)
    reuse.sharing_variant(variant)
    for spec in (SPEC, dataclasses.replace(SPEC, thickness=SPEC.thickness + 0.002)):
        web.condensed_web.__wrapped__(spec)
    kept = list(reuse._KEPT.values())
    assert len(kept) == 4 and all(isinstance(k, reuse.KeptFactor) for k in kept)
    reuse.keep_cores(0)
    reuse.keep_cores(2)
    assert reuse.keeps_reduced()


def test_kept_halves_are_bounded_oldest_first(one_process) -> None:
    """keep_cores(n) keeps the last n halves remembered: an older one is dropped as a
    newer one comes, and the study's say outlives the keeping of halves."""
    reuse.keep_cores(2, reduced=False)
    halves = [reuse.KeptReduced(None, bytes([k])) for k in range(3)]  # type: ignore[arg-type]
    for k, half in enumerate(halves):
        reuse.remember_half(("web", k), half)
    assert list(reuse._KEPT) == [("web", 1), ("web", 2)]
    assert reuse.kept_half(("web", 0)) is None and reuse.kept_half(("web", 2)) is halves[2]
    assert not reuse.keeps_reduced()


def test_reduced_cores_persist_in_the_store_exactly(one_process, monkeypatch, tmp_path) -> None:
    """A reduced core kept in the persistent store (crankfe.io.webcache) by one sweep
    serves the next process's variants without a reduction, also in a sweep with too
    few variants to reduce cores itself (keep_cores(reduced=False)), and the variant is
    then bit for bit what it is with the core computed afresh (the store returns the
    very arrays, checksummed: ReducedCore.to_arrays / from_arrays give every field back
    exactly)."""
    from crankfe.core.reduction import store
    from crankfe.io.webcache import DirectoryWebStore

    variant = dataclasses.replace(SPEC, s_min=SPEC.s_min - 0.015)
    ids: list[tuple] = []
    new_core = craig_bampton._new_core
    monkeypatch.setattr(craig_bampton, "_new_core", lambda *a: ids.append(a[-1]) or new_core(*a))
    store.use_store(DirectoryWebStore(tmp_path / "cache"))
    try:
        reuse.keep_cores(2)
        web.condensed_web.__wrapped__(SPEC)  # reduces both cores: into the store
        core = next(iter(reuse._KEPT.values())).core
        K_fresh, M_fresh = web.condensed_web.__wrapped__(variant)  # coupled to them
        assert len(list((tmp_path / "cache").glob("*.npz"))) == 2  # one core per half
        reuse.keep_cores(0)  # "the next process": nothing kept in memory
        used = reuse_spy(monkeypatch)
        monkeypatch.setattr(twolevel, "reduce_core", lambda *a: pytest.fail("reduced again"))
        reuse.keep_cores(2, reduced=False)
        K, M = web.condensed_web.__wrapped__(variant)
        # a core is found only under its own key: not another material's, half, S, prefix
        id0, S, first = ids[0], ids[0][2], ids[0][3]  # (half's key, digest, S, prefix)
        assert id0[0] == repr((web.sweep_cut(SPEC).key, 0)) and len(ids) == 2
        assert all(craig_bampton._stored_core(i) is not None for i in ids)
        aluminium = repr((web.sweep_cut(dataclasses.replace(SPEC, E=70e9)).key, 0))
        for wrong in (
            (aluminium, *id0[1:]),
            (ids[1][0], *id0[1:]),  # the other half's key
            (id0[0], id0[1], S[:-1], first),
            (id0[0], id0[1], S, first + 1),
        ):
            assert craig_bampton._stored_core(wrong) is None
    finally:
        store.use_store(None)
    assert used == [True, True]  # both halves coupled to a core not reduced here, none
    # factorised (reuse_spy would have recorded factorize_cut)
    assert np.array_equal(K, K_fresh) and np.array_equal(M, M_fresh)
    back = twolevel.ReducedCore.from_arrays(core.to_arrays())
    assert set(core.to_arrays()) == set(twolevel.ReducedCore.NAMES)
    assert (back.n_masters, back.n_prefix) == (core.n_masters, core.n_prefix)
    assert np.array_equal(back.boundary, core.boundary)
    assert np.array_equal(back.interior, core.interior)
    assert (back.K != core.K).nnz == 0 and (back.M != core.M).nnz == 0


def test_a_store_of_pairs_only_keeps_no_arrays() -> None:
    """A library user's store with get/put of (K, M) only: named arrays (a reduced core)
    are neither kept nor asked for, and nothing fails."""
    from crankfe.core.reduction import store

    class PairsOnly:
        def get(self, key):
            return None

        def put(self, key, K, M) -> None:
            raise AssertionError("a named-array entry put as a pair")

    store.use_store(PairsOnly())
    try:
        store.keep_arrays("reduced-core", ("web", 1), {"a": np.ones(3)})
        assert store.stored_arrays("reduced-core", ("web", 1), ("a",)) is None
    finally:
        store.use_store(None)


def test_a_part_the_study_does_not_change_keeps_no_core(one_process) -> None:
    """keep_cores(varying=keys): a cut part whose key the study does not change is
    condensed as it is, exactly the direct condensation, and keeps nothing (a reduced
    fan web core costs ~5 s of CPU a half for no variant); with its key in ``varying``
    both halves keep a core.  Reference: the same web condensed with nothing kept."""
    K_direct, _ = web.condensed_web.__wrapped__(SPEC)
    reuse.keep_cores(2, varying=frozenset())
    K_plain, _ = web.condensed_web.__wrapped__(SPEC)
    assert not reuse._KEPT and np.array_equal(K_plain, K_direct)
    cut = web.sweep_cut(SPEC)
    assert cut is not None
    reuse.keep_cores(2, varying=frozenset({cut.key}))
    web.condensed_web.__wrapped__(SPEC)
    assert len(reuse._KEPT) == 2


def test_varying_cut_keys_are_the_webs_the_variables_change() -> None:
    """cases/optimize_fan.yaml changes the fan counterweights of webs 1, 4, 5, 8: the
    cut key those webs share is the one varying key; the plain arms (webs 2, 3, 6, 7,
    no counterweight, one spec in every design) are not, nor is anything in a study
    whose designs are all the base."""
    from pathlib import Path

    import crankfe
    from crankfe.core.model.design import changes_at
    from crankfe.core.model.placement import varying_cut_keys, web_specs
    from crankfe.core.model.variants import apply_changes

    problem = crankfe.load_optimize(Path(__file__).parent.parent / "cases" / "optimize_fan.yaml")
    crank, mesh = problem.case.crankshaft, problem.case.mesh
    low = apply_changes(crank, changes_at(problem, tuple(v.lower for v in problem.variables)))
    keys = varying_cut_keys([crank, low], mesh)
    cuts = [web.sweep_cut(spec) for spec in web_specs(crank, mesh)]
    assert all(c is not None for c in cuts)
    changed = [c.key in keys for c in cuts if c is not None]
    assert changed == [True, False, False, True, True, False, False, True]
    assert len(keys) == 1
    assert varying_cut_keys([crank, crank], mesh) == frozenset()
