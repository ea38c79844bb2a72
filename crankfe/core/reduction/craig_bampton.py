"""A 3D part's Craig–Bampton reduction by symmetry halves (the mirror plane's parities
split its masters), each half by :mod:`crankfe.core.reduction.halfmodes`, and, in a
study of counterweight variants, each half's unchanged core kept across the variants:
reduced (:mod:`crankfe.core.reduction.twolevel`) or factored
(:mod:`crankfe.core.reduction.reuse`), read from the persistent store when an earlier
process reduced it, and the changed bricks coupled to it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from crankfe.core.elements.mirror import (
    MirrorHalf,
    assemble_half,
    element_weights,
    mirror_halves,
    whole_part,
)
from crankfe.core.reduction.halfmodes import (
    Blocks,
    HalfReduction,
    factor_free,
    lowest_modes,
    reduce_half,
)
from crankfe.core.reduction.reuse import (
    Cut,
    KeptFactor,
    KeptHalf,
    KeptReduced,
    factorize_cut,
    keeps_cores,
    keeps_reduced,
    kept_half,
    padded,
    remember_half,
    varies,
)
from crankfe.core.runtime.parallel import run_pair

if TYPE_CHECKING:
    from crankfe.core.reduction.twolevel import ReducedCore

__all__ = ["Blocks", "HalfReduction", "lowest_modes", "reduce_half", "reduce_mirrored"]

_FORK_DOF = 8000  # halves at least this large go to two processes
# A core with at most this many boundary DOF (masters + separator) is kept reduced
# (crankfe.core.reduction.twolevel), a larger one factored.  Measured (issue #8, session 7, one
# process, benchmarks/bench_reuse.py): the I4 web's halves, 301 and 290 boundary DOF:
# the base web with reduced cores 4.9 s, factored 2.7 s; a variant 0.28 s against
# 1.20 s (the reduced cores ahead from the third variant); the fan web of
# cases/i4_fan.yaml, 833 and 808: 7.5 s a half against 1.6 s direct, its variants no
# cheaper, and the fan sweep of 6 variants took 19.8 s instead of 12.7 s.
_REDUCED_MAX_BOUNDARY = 500
# Up to this many, a core is kept reduced too by a study of many variants
# (crankfe.core.reduction.reuse.MANY_USES): measured (issue 22 §5, the fan web, one
# process), reducing its core costs ~3.5 s a half, and a variant then ~0.65 s of CPU
# against ~1.0 s factored, its peak memory ~15 MB against ~150 MB.
_LARGE_MAX_BOUNDARY = 2000


ElementArrays = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""(K_u, M_u, inverse, scale): distinct brick stiffnesses and masses (M_u (n_u, 27, 27)
scalar, the mass being M_s ⊗ 1₃, or (n_u, 81, 81)), the matrix of each brick and its
density factor."""
ElementMatrices = Callable[[np.ndarray], ElementArrays]
"""The :data:`ElementArrays` of the part's bricks ``which`` (ascending indices), in that
order: a part's element matrices computed only for the bricks its reduction uses."""


class _Matrices:
    """A part's element matrices, computed for the bricks asked for and kept while the
    part is reduced: a set of bricks within one already computed is served from it.  A
    counterweight variant coupled to a kept core asks only for its changed bricks
    (~1/4 of a fan web's); the core's are asked for only where a core is made."""

    def __init__(self, compute: ElementMatrices) -> None:
        self._compute = compute
        # (bricks, their arrays, the calls they still serve: None for as long as kept)
        self._known: list[tuple[np.ndarray, ElementArrays, list[int] | None]] = []

    def __call__(
        self, which: np.ndarray, keep: bool = True, uses: int | None = None
    ) -> ElementArrays:
        """The bricks ``which``'s arrays, kept for later calls unless ``keep`` is False
        (for the next ``uses`` calls only, if given: then let go)."""
        for k, (index, (K_u, M_u, inverse, scale), left) in enumerate(self._known):
            pos = np.minimum(np.searchsorted(index, which), max(index.size - 1, 0))
            if index.size and np.array_equal(index[pos], which):
                if left is not None:
                    left[0] -= 1
                    if left[0] <= 0:
                        del self._known[k]
                return K_u, M_u, inverse[pos], scale[pos]
        arrays = self._compute(which)
        if keep:
            self._known.append((which, arrays, None if uses is None else [uses]))
        return arrays


def given(element: ElementArrays) -> ElementMatrices:
    """The :data:`ElementMatrices` of every brick's arrays, already computed."""
    K_u, M_u, inverse, scale = element

    def subset(which: np.ndarray) -> ElementArrays:
        return K_u, M_u, inverse[which], scale[which]

    return subset


@dataclass(frozen=True)
class _Bricks:
    """Bricks of a part: connectivity, mirror weights, their indices among the part's
    bricks and the part's element matrices (:class:`_Matrices`)."""

    conn: np.ndarray
    weights: np.ndarray
    index: np.ndarray
    matrices: _Matrices

    def subset(self, keep: np.ndarray) -> _Bricks:
        return replace(self, conn=self.conn[keep], weights=self.weights[keep],
                       index=self.index[keep])  # fmt: skip

    def mass(self, T: sp.csr_matrix, arrays: ElementArrays | None = None) -> sp.csc_matrix:
        """M of one half (from ``arrays`` when given)."""
        _, M_u, inverse, scale = arrays if arrays is not None else self.matrices(self.index)
        return assemble_half(self.conn, self.weights, (M_u, inverse, scale), T)

    def stiffness(self, T: sp.csr_matrix, arrays: ElementArrays | None = None) -> sp.csc_matrix:
        """Lower triangle of K of one half (from ``arrays`` when given)."""
        K_u, _, inverse, scale = arrays if arrays is not None else self.matrices(self.index)
        return assemble_half(self.conn, self.weights, (K_u, inverse, np.ones_like(scale)), T,
                             True)  # fmt: skip

    def once(self, T: sp.csr_matrix, first: int | None = None) -> list[sp.csc_matrix]:
        """[lower triangle of K, M] of one half (on its first ``first`` DOF), the element
        matrices computed for this call alone unless kept already (a core's: ~15 MB a fan
        half, not kept while the core is reduced; a variant's changed bricks, ~8 MB on a
        fan web, are kept for both halves by :func:`reduce_mirrored`, until the second
        has assembled its own)."""
        arrays = self.matrices(self.index, keep=False)
        K, M = self.stiffness(T, arrays), self.mass(T, arrays)
        del arrays
        if first is None:
            return [K, M]
        return [K[:first, :first], M[:first, :first]]


def _reduce_plain(bricks: _Bricks, half: MirrorHalf, n_modes: int) -> HalfReduction:
    """One half; each assembled matrix is let go once split (peak memory)."""
    nh = half.masters.size
    Mb = Blocks.split(bricks.mass(half.T), nh)
    factor, Kb = factor_free([bricks.stiffness(half.T)], nh, half.coords)
    return reduce_half(factor, Kb, Mb, n_modes)


def _changed_bricks(
    bricks: _Bricks, changed: np.ndarray, half: MirrorHalf, cut: Cut
) -> tuple[np.ndarray, int] | None:
    """(the bricks a variant changes in this half, the DOF count before its changed DOF):
    those reaching the changed part (``changed``) or a changed DOF through the half's
    ties; None when the changed DOF are not a suffix of the half's numbering (nothing
    to keep)."""
    nh = half.masters.size
    below = cut.below(half.coords)
    first = nh + (int(np.argmax(below)) if below.any() else below.size)
    if not np.all(below[first - nh :]):
        return None
    return changed | _reaching(bricks, half.T, first), first


def _reduce_cut(
    bricks: _Bricks,
    split: tuple[np.ndarray, int] | None,
    half: MirrorHalf,
    n_modes: int,
    cut: Cut,
    key: object,
) -> tuple[HalfReduction, KeptHalf | None]:
    """One half with its core (the bricks not changed: ``split`` of
    :func:`_changed_bricks`) kept, or reused from the variant that kept one under
    ``key``.  A small boundary keeps the core reduced (:func:`_coupled`), a large
    one factored (:func:`_refactored`) unless the study has many variants (up to
    ``_LARGE_MAX_BOUNDARY``); see :mod:`crankfe.core.reduction.reuse`.  A core that an
    earlier process reduced is read from the persistent store (:func:`_stored_core`)
    before anything is assembled, and the core's element matrices are then never
    computed.

    The core is every brick that reaches no changed DOF (through the half's ties too).
    A kept core serves when the DOF count before the counterweight and the core's
    bricks (:func:`_signature`) are the same (and, reduced, when the changed bricks
    touch no DOF of its interior).  ``tests/test_reuse.py`` compares with a direct
    condensation."""
    from crankfe.core.reduction.twolevel import separator

    if split is None:
        return _reduce_plain(bricks, half, n_modes), None
    nh = half.masters.size
    changed, first = split
    below = cut.below(half.coords)
    core, changing = bricks.subset(~changed), bricks.subset(changed)
    signature = _signature(core, half.coords[: first - nh])
    held = changing.once(half.T)  # [K_x, M_x]: a coupled half lets them go once used
    S = separator(held[0], nh, first)
    previous = kept_half(key)
    if previous is not None and previous.signature != signature:
        previous = None
    if isinstance(previous, KeptReduced) and previous.core.serves(S, first):
        return _coupled(previous, held, half, n_modes)
    if isinstance(previous, KeptFactor) and previous.n_prefix == first:
        return _refactored(previous, held[0], held[1], half, below, n_modes)
    small = nh + S.size <= _REDUCED_MAX_BOUNDARY
    reducible = nh + S.size <= _LARGE_MAX_BOUNDARY
    core_id = (repr(key), signature, S, first)  # a reduced core's key in the store
    stored = _stored_core(core_id) if reducible else None
    if stored is not None:  # an earlier sweep's, whatever this one chose: see _stored_core
        return _coupled(KeptReduced(stored, signature), held, half, n_modes)
    if reducible and keeps_reduced(large=not small):
        core_held = core.once(half.T, first)
        kept = KeptReduced(_new_core(core_held, nh, S, half.coords, core_id), signature)
        return _coupled(kept, held, half, n_modes)
    K_c, M_c = core.once(half.T, first)
    first_variant = KeptFactor(None, K_c, M_c, signature)
    return _refactored(first_variant, held[0], held[1], half, below, n_modes)


def _stored_core(core_id: tuple[object, ...]) -> ReducedCore | None:
    """The reduced core an earlier process kept in the persistent store under
    ``core_id`` (part half, core bricks' digest, S, prefix), exactly its arrays; None
    without a store or entry.  A sweep over webs an earlier sweep reduced skips the
    reductions (~2.2 s a half), even with too few variants to reduce cores itself; its
    variants are then coupled to a reduced core, not factored, so its results can differ
    at the reduced form's accuracy (~1e-7) from those on an empty cache, as a resumed
    sweep's already could (fewer variants left, another form chosen)."""
    from crankfe.core.reduction.store import stored_arrays
    from crankfe.core.reduction.twolevel import ReducedCore

    hit = stored_arrays("reduced-core", core_id, ReducedCore.NAMES)
    return None if hit is None else ReducedCore.from_arrays(hit)


def _new_core(
    held: list[sp.csc_matrix],
    n_masters: int,
    S: np.ndarray,
    coords: np.ndarray,
    core_id: tuple[object, ...],
) -> ReducedCore:
    """The core, its assembled (K's lower triangle, M) in ``held`` (emptied: the
    reduction lets them go once split), reduced onto the masters and S
    (:func:`crankfe.core.reduction.twolevel.reduce_core`), and kept in the persistent
    store (if any) for :func:`_stored_core`."""
    from crankfe.core.reduction.store import keep_arrays
    from crankfe.core.reduction.twolevel import reduce_core

    core = reduce_core(held.pop(0), held.pop(0), n_masters, S, coords)
    keep_arrays("reduced-core", core_id, core.to_arrays())
    return core


def _coupled(
    kept: KeptReduced, held: list[sp.csc_matrix], half: MirrorHalf, n_modes: int
) -> tuple[HalfReduction, KeptHalf]:
    """The half: its changed bricks (``held`` = [K_x, M_x], emptied: let go once
    coupled, not held through the factorisation) coupled to the reduced core (modes of
    the coupled system, small, converged to 1e-4 at little cost)."""
    from crankfe.core.reduction.twolevel import couple

    (fb, bb), M, factor = couple(kept.core, held, half.coords)
    Kb, Mb = Blocks(sp.csr_matrix((0, 0)), fb, bb), Blocks(*M)
    return reduce_half(factor, Kb, Mb, n_modes, 1e-4), kept


def _refactored(
    kept: KeptFactor,
    K_x: sp.csc_matrix,
    M_x: sp.csc_matrix,
    half: MirrorHalf,
    below: np.ndarray,
    n_modes: int,
) -> tuple[HalfReduction, KeptHalf]:
    """The half factorised with the kept core's fronts where they still hold
    (:func:`crankfe.core.reduction.reuse.factorize_cut`; ``kept.core`` None: a first variant),
    exact."""
    nh, n = half.masters.size, half.T.shape[1]
    M = padded(kept.mass, n) + M_x
    K = padded(kept.stiffness, n) + K_x
    blocks = Blocks.split(K, nh, lower=True)
    factor, core, _ = factorize_cut(blocks.ff, half.coords, below, kept.core)
    Kb = Blocks(sp.csr_matrix((0, 0)), blocks.fb, blocks.bb)
    del K, blocks
    reduction = reduce_half(factor, Kb, Blocks.split(M, nh), n_modes)
    return reduction, replace(kept, core=core)


def _reaching(bricks: _Bricks, T: sp.csr_matrix, first: int) -> np.ndarray:
    """Bricks with a DOF that reaches a changed DOF (index ≥ ``first`` of the half) through
    the half's map T: besides those with a node in the changed part, a brick whose node
    is tied (a hanging node where the counterweight's grid meets the core's) to one."""
    reach = np.diff(sp.csr_matrix(T)[:, first:].indptr) > 0  # part DOF feeding the suffix
    dofs = 3 * bricks.conn[:, :, None] + np.arange(3)
    return np.any(reach[dofs.reshape(bricks.conn.shape[0], -1)], axis=1)


def _signature(bricks: _Bricks, coords: np.ndarray) -> bytes:
    """Digest of the core: its bricks' nodes and mirror weights, and the positions
    ``coords`` of the DOF before the counterweight (a kept core's assembled matrices are
    reused only for the very same bricks on the very same nodes; their element matrices
    and density factors follow from those and the key it was kept under, and are not
    computed to make it)."""
    import hashlib

    h = hashlib.sha1(np.ascontiguousarray(bricks.conn).tobytes())
    for a in (bricks.weights, np.round(coords, 12)):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


def reduce_mirrored(
    X: np.ndarray,
    conn: np.ndarray,
    element: ElementArrays | ElementMatrices,
    ties: tuple[sp.spmatrix, np.ndarray, np.ndarray],
    n_modes: int,
    cut: Cut | None = None,
    mirrored: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """Craig–Bampton (K, M) on the masters + n_modes of a mirror-symmetric part (n_modes
    = 0: Guyan), solved on its two symmetry halves (:mod:`crankfe.core.elements.mirror`), on two
    processes when :mod:`crankfe.core.runtime.parallel` allows; a part that is not symmetric
    (``mirrored`` False) is solved whole.  With a ``cut`` (the nodes below
    it numbered last) and keeping on (:func:`crankfe.core.reduction.reuse.keep_cores`, a sweep),
    each half's unchanged core is reduced once, kept, and every variant's changed bricks
    are coupled to it (:mod:`crankfe.core.reduction.twolevel`).

    element: the bricks' :data:`ElementArrays`, or the :data:`ElementMatrices` that
    computes them for the bricks a half uses (a variant coupled to a kept core: its
    changed bricks alone); ties = (G, free, parity): u = G [q_master, u_free] and the
    masters' mirror parities."""
    G, free, parity = ties
    weights = element_weights(X, conn) if mirrored else np.ones(conn.shape[0])
    matrices = _Matrices(given(element) if isinstance(element, tuple) else element)
    bricks = _Bricks(conn, weights, np.arange(conn.shape[0]), matrices)
    halves = mirror_halves(X, G, free, parity) if mirrored else [whole_part(X, G, free, parity)]
    splits: list[tuple[np.ndarray, int] | None] | None = None
    if cut is not None and keeps_cores() and varies(cut.key):  # a part the study changes
        touched = cut.touches(X[conn])
        splits = [_changed_bricks(bricks, touched, half, cut) for half in halves]
    forks = len(halves) > 1 and halves[0].T.shape[1] >= _FORK_DOF and not _reducing(cut)
    # what every half will use, computed once, before the halves may go to two
    # processes (a new core's bricks are computed where it is made: one process,
    # _reducing); a variant's changed bricks (~8 MB on a fan web) serve both halves,
    # where computing them for each half let them go while the first was coupled but
    # cost ~0.06 s of a design's ~0.8 s of CPU (issue 22 §5, session 16)
    if splits is None or any(s is None for s in splits):
        matrices(bricks.index)
    elif len(halves) > 1 and not _reducing(cut):  # let go once the last half has its own
        union = np.flatnonzero(np.any([s[0] for s in splits if s is not None], axis=0))
        matrices(union, uses=len(halves))  # (a forked half is served from the fork's copy)

    def reduce(h: int) -> tuple[HalfReduction, KeptHalf | None]:
        if splits is None or cut is None:
            return _reduce_plain(bricks, halves[h], n_modes), None
        return _reduce_cut(bricks, splits[h], halves[h], n_modes, cut, (cut.key, h))

    pair: tuple[tuple[HalfReduction, KeptHalf | None], ...]
    if len(halves) == 1:
        pair = (reduce(0),)
    elif forks:
        pair = run_pair(lambda: reduce(0), lambda: reduce(1))
    else:  # a fork costs more than a small half (a cylinder segment)
        pair = (reduce(0), reduce(1))
    for h, (_, kept) in enumerate(pair):
        if kept is not None and cut is not None:  # kept: only with a cut
            remember_half((cut.key, h), kept)
    return _assembled(halves, [r for r, _ in pair], parity.size, n_modes)


def _reducing(cut: Cut | None) -> bool:
    """Whether the halves may reduce cores of a large boundary (a study of many variants
    keeps them reduced, and none is kept for this part yet): then one after the other,
    not on two processes, for the peak memory (~290 MB a fan web half's reduction,
    issue 22 §5) at the cost of ~3 s once."""
    return (cut is not None and keeps_cores() and varies(cut.key)
            and keeps_reduced(large=True) and kept_half((cut.key, 0)) is None)  # fmt: skip


def _assembled(
    halves: list[MirrorHalf], reductions: list[HalfReduction], nm: int, n_modes: int
) -> tuple[np.ndarray, np.ndarray]:
    """The part's (K, M): both halves' Guyan blocks and its n_modes lowest modes."""
    Kc, Mc = np.zeros((nm, nm)), np.zeros((nm, nm))
    lams, couplings = [], []
    for half, r in zip(halves, reductions):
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
