"""What a study keeps between the variants of a part that changes beyond a cut (issue #8 §2).

A counterweight variant changes a web only on the counterweight side of its journal
boss; the rest of the web, its core, is the same in every variant.  :class:`Cut` says
where a part changes; a sweep turns keeping on (:func:`keep_cores`) and each half of a
cut part then keeps its core in one of two forms:

* reduced onto the masters and the separator (:class:`KeptReduced`,
  :mod:`crankfe.core.reduction.twolevel`): later variants couple their changed bricks to it, a
  system of some 2 000 DOF; the modes equal a direct condensation's to ~1e-7;
* factored (:class:`KeptFactor`): ordered [core interior c | changed region r |
  separator s], the matrix and its Cholesky factor are

    P A Pᵀ = [A_cc  0     A_csᵀ]      L = [L_cc              ]
             [0     A_rr  A_rsᵀ]          [0     L_rr        ]
             [A_cs  A_rs  A_ss ]          [L_sc  L_sr  L_ss  ],

  and the elimination of c is a subtree of the multifrontal tree
  (:mod:`crankfe.core.reduction.multifrontal`) whose fronts depend on the core's columns
  [A_cc; A_cs] alone.  :class:`KeptCore` holds those fronts and the core's update
  −L_sc L_scᵀ to the separator; a later matrix reuses them when its core DOF sit at the
  same positions and its core columns have the same pattern and values equal to
  round-off, so a variant factorises only its changed region and the separator, and
  its condensation is exact.  A. George, SIAM J. Numer. Anal. 10 (1973) 345–363 (the
  dissection by a plane); J. W. H. Liu, SIAM Review 34 (1992) 82–109 (fronts and update
  matrices).

Which form a core takes is chosen by :mod:`crankfe.core.reduction.craig_bampton` from the size of
its boundary (the reduced core costs two solves with that many columns), and by the
study: :func:`keep_cores` ``reduced`` (whether enough geometries share the cores),
``uses`` (how many: a large boundary is reduced only for :data:`MANY_USES` or more) and
:func:`sharing_variant` (whether the variant being condensed shares them).  A reduced
core that an earlier sweep left in the persistent store is used whatever the study
chose (:func:`crankfe.core.reduction.craig_bampton._stored_core`).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

if TYPE_CHECKING:  # the factorisation is imported where it is used
    from crankfe.core.reduction.multifrontal import CholeskyFactor, _Front
    from crankfe.core.reduction.twolevel import ReducedCore

__all__ = [
    "MANY_USES",
    "Cut",
    "KeptCore",
    "KeptFactor",
    "KeptHalf",
    "KeptReduced",
    "any_kept",
    "factorize_cut",
    "keep_cores",
    "keeps_cores",
    "keeps_reduced",
    "kept_half",
    "padded",
    "remember_half",
    "sharing_variant",
    "varies",
]


_SAME = 1e-12  # core columns equal to this fraction of their largest entry: reused


@dataclass(frozen=True)
class KeptCore:
    """The factored core of a matrix split by a cut (see the module docstring).

    coords: positions of the core and separator DOF, in their original relative order
    (a later matrix must have the same); rank: the core's elimination order among them;
    tree, fronts, L11, L21: its subtree, separator rows numbered n_c + j; update: the
    core's update to the separator; indptr, indices, data: its columns of tril(P A Pᵀ)."""

    coords: np.ndarray
    n_core: int
    rank: np.ndarray
    tree: tuple[tuple[int, int, tuple[int, ...]], ...]
    fronts: tuple[_Front, ...]
    L11: tuple[np.ndarray, ...]
    L21: tuple[np.ndarray, ...]
    update: np.ndarray | None
    indptr: np.ndarray
    indices: np.ndarray
    data: np.ndarray


def _separator(A: sp.csr_matrix, changed: np.ndarray) -> np.ndarray:
    """DOF outside ``changed`` coupled to a DOF in it (A symmetric, or its lower triangle)."""
    rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    cross = changed[rows] != changed[A.indices]
    sep = np.zeros(A.shape[0], dtype=bool)
    sep[rows[cross]] = True
    sep[A.indices[cross]] = True
    return sep & ~changed


def _subtree(
    A: sp.csr_matrix, coords: np.ndarray, idx: np.ndarray, leaf: int
) -> tuple[np.ndarray, list[tuple[int, int, tuple[int, ...]]]]:
    """Nested-dissection order (positions in ``idx``) and tree of A restricted to idx."""
    if idx.size == 0:
        return idx, []
    from crankfe.core.reduction.multifrontal import ordering

    return ordering(A[idx][:, idx], coords[idx], leaf)


def _join(
    core: list[tuple[int, int, tuple[int, ...]]],
    rest: list[tuple[int, int, tuple[int, ...]]],
    n_core: int,
    n: int,
    n_sep: int,
) -> list[tuple[int, int, tuple[int, ...]]]:
    """[core subtree, changed-region subtree (shifted), separator as the root]."""
    k = len(core)
    shifted = [(a + n_core, b + n_core, tuple(c + k for c in kids)) for a, b, kids in rest]
    roots = ([k - 1] if core else []) + ([k + len(rest) - 1] if rest else [])
    return [*core, *shifted, (n - n_sep, n, tuple(roots))]


def _core_columns(lower: sp.csc_matrix, n_core: int, shift: int) -> tuple[np.ndarray, ...]:
    """The core's columns of tril(P A Pᵀ), separator rows renumbered n_c + j."""
    end = lower.indptr[n_core]
    rows = lower.indices[:end].astype(np.int64)
    rows[rows >= n_core] -= shift
    return lower.indptr[: n_core + 1].copy(), rows, lower.data[:end].copy()


def _matches(kept: KeptCore, cols: tuple[np.ndarray, ...]) -> bool:
    indptr, indices, data = cols
    if not (np.array_equal(indptr, kept.indptr) and np.array_equal(indices, kept.indices)):
        return False
    scale = float(np.abs(kept.data).max()) if kept.data.size else 0.0
    return bool(np.all(np.abs(data - kept.data) <= _SAME * scale))


def _shift_fronts(fronts: tuple[_Front, ...], n_core: int, shift: int) -> list[_Front]:
    out = []
    for f in fronts:
        u = f.update.copy()
        u[u >= n_core] += shift
        out.append(replace(f, update=u))
    return out


def factorize_cut(
    A: sp.spmatrix,
    coords: np.ndarray,
    changed: np.ndarray,
    kept: KeptCore | None = None,
    leaf: int = 128,
) -> tuple[CholeskyFactor, KeptCore, bool]:
    """Cholesky factor of the SPD A (or its lower triangle) ordered [core | changed |
    separator], reusing ``kept`` if its core is this matrix's; returns (factor, the
    core to keep, whether it was reused)."""
    from crankfe.core.reduction.multifrontal import (
        CholeskyFactor,
        factor_range,
        permuted_lower,
        symbolic_factor,
    )

    A = sp.csr_matrix(A)
    n = A.shape[0]
    sep = _separator(A, changed)
    core_idx = np.flatnonzero(~changed & ~sep)
    sep_idx, rest_idx = np.flatnonzero(sep), np.flatnonzero(changed)
    near = np.concatenate([core_idx, sep_idx])
    same_geometry = (
        kept is not None
        and kept.n_core == core_idx.size
        and kept.coords.shape == (near.size, 3)
        and np.allclose(kept.coords, coords[near], rtol=0.0, atol=1e-12)
    )
    if same_geometry:
        assert kept is not None
        order_c, tree_c = kept.rank, list(kept.tree)
    else:
        order_c, tree_c = _subtree(A, coords, core_idx, leaf)
    order_r, tree_r = _subtree(A, coords, rest_idx, leaf)
    perm = np.concatenate([core_idx[order_c], rest_idx[order_r], sep_idx])
    tree = _join(tree_c, tree_r, core_idx.size, n, sep_idx.size)
    lower = permuted_lower(A, perm)
    shift = n - sep_idx.size - core_idx.size
    cols = _core_columns(lower, core_idx.size, shift)
    reused = same_geometry and kept is not None and _matches(kept, cols)
    k = len(tree_c)
    if reused:
        assert kept is not None
        fronts = symbolic_factor(lower, tree, _shift_fronts(kept.fronts, kept.n_core, shift))
        updates = {} if kept.update is None else {k - 1: kept.update}
        L11, L21 = list(kept.L11), list(kept.L21)
    else:
        fronts = symbolic_factor(lower, tree)
        L11, L21, updates = factor_range(lower, fronts, 0, k, {})
        kept = _keep(coords[near], core_idx.size, order_c, tree_c, fronts[:k], L11, L21,
                     updates.get(k - 1), cols, shift)  # fmt: skip
    a, b, _ = factor_range(lower, fronts, k, len(fronts), updates)
    factor = CholeskyFactor.of(perm, tuple(fronts), ((*L11, *a), (*L21, *b)), lower)
    return factor, kept, reused


def _keep(
    coords: np.ndarray,
    n_core: int,
    rank: np.ndarray,
    tree: list[tuple[int, int, tuple[int, ...]]],
    fronts: list[_Front],
    L11: list[np.ndarray],
    L21: list[np.ndarray],
    update: np.ndarray | None,
    cols: tuple[np.ndarray, ...],
    shift: int,
) -> KeptCore:
    return KeptCore(coords, n_core, rank, tuple(tree), tuple(_shift_fronts(tuple(fronts), n_core,
                    -shift)), tuple(L11), tuple(L21), update, *cols)  # fmt: skip


@dataclass(frozen=True)
class Cut:
    """Where a part changes between the variants of a study: points with coordinate
    ``axis`` below ``value`` and, if ``radius`` > 0, farther than ``radius`` from the
    part's axis 0 (a fan web's counterweight side outside its journal boss); ``key``
    names what is the same in all of them (the core)."""

    key: object
    axis: int
    value: float
    radius: float = 0.0

    def below(self, points: np.ndarray) -> np.ndarray:
        """Whether each point (..., 3) lies in the changing part."""
        out = points[..., self.axis] < self.value
        if self.radius > 0.0:
            out &= np.hypot(points[..., 1], points[..., 2]) > self.radius
        return out

    def touches(self, elements: np.ndarray) -> np.ndarray:
        """Whether each element (its nodes, (n_e, k, 3)) reaches into the changing part.

        A node there, or, with a radius, a point of the element's box on the changing
        side of the plane farther than the radius from the axis: a brick across the
        plane whose nodes all lie inside the circle or on the plane's other side can
        still reach out there (its corner on the plane), and its integration over the
        part's shape then depends on what changes."""
        out = np.any(self.below(elements), axis=1)
        if self.radius > 0.0:
            a, b = self.axis, 3 - self.axis  # the in-plane axes 1 and 2
            lo, hi = elements.min(axis=1), elements.max(axis=1)
            near_side = np.minimum(hi[:, a], self.value)
            far_a = np.maximum(np.abs(lo[:, a]), np.abs(near_side))
            far_b = np.maximum(np.abs(lo[:, b]), np.abs(hi[:, b]))
            out |= (lo[:, a] < self.value) & (np.hypot(far_a, far_b) > self.radius)
        return out


@dataclass(frozen=True)
class KeptReduced:
    """A core reduced onto its masters and separator, and the digest of its bricks
    (:func:`crankfe.core.reduction.craig_bampton._signature`) that it is valid for."""

    core: ReducedCore
    signature: bytes


@dataclass(frozen=True)
class KeptFactor:
    """A factored core (None until the first variant is factorised), and the core
    elements' assembled matrices (lower triangle of K, and M) in the part's numbering,
    whose first ``n_prefix`` DOF are the same in every variant."""

    core: KeptCore | None
    stiffness: sp.csc_matrix
    mass: sp.csc_matrix
    signature: bytes

    @property
    def n_prefix(self) -> int:
        return self.stiffness.shape[0]


KeptHalf = KeptReduced | KeptFactor


def padded(A: sp.csc_matrix, n: int) -> sp.csc_matrix:
    """A (m, m) as the leading block of an (n, n) matrix, without copying its entries."""
    m = A.shape[0]
    indptr = np.concatenate([A.indptr, np.full(n - m, A.indptr[-1], dtype=A.indptr.dtype)])
    return sp.csc_matrix((A.data, A.indices, indptr), shape=(n, n))


_KEPT: dict[object, KeptHalf] = {}
_LIMIT = [0]
_REDUCED = [True, True]  # the study's choice, the current variant's
_USES = [0]  # how many variants of the study will share the cores
_VARYING: list[frozenset[object] | None] = [None]  # the cut keys the study changes
#: a core whose boundary is large (a fan web's, ~840 DOF) is kept reduced only by a study
#: of at least this many sharing variants: reducing it costs ~3.5 s of CPU a half, and
#: saves ~0.35 s a variant against a factored core (issue 22 §5, docs/optimize.md)
MANY_USES = 20


def keep_cores(
    n: int, reduced: bool = True, uses: int = 0, varying: frozenset[object] | None = None
) -> None:
    """Keep the cores of the last ``n`` cut part halves (0, the default: none; a reduced
    web half's holds some 10 MB (a fan web's 13 MB), a factored one 60 MB (110 MB)).
    While on, the parts that have a cut are condensed with their kept cores (module
    docstring); ``reduced`` False keeps every new core factored (a study whose variants
    rarely share a core: a reduced core pays off from its third use, a factored one
    costs what a direct condensation does; a reduced core in the persistent store is
    still used); ``uses``: how many variants will share the cores (from
    :data:`MANY_USES` on, a core with a large boundary is kept reduced too); ``varying``:
    the keys of the cuts (:attr:`Cut.key`) whose parts the study changes (None: every
    cut part), the rest are condensed as they are
    (:func:`crankfe.core.model.placement.varying_cut_keys`)."""
    was = keeps_cores()
    _VARYING[0] = varying
    _LIMIT[0] = max(0, int(n))
    _REDUCED[:] = [bool(reduced), True]
    _USES[0] = int(uses)
    _trim()
    if keeps_cores() != was:
        _forget_condensed_webs()


def _trim() -> None:
    """Drop the oldest kept halves beyond the limit."""
    while len(_KEPT) > _LIMIT[0]:
        _KEPT.pop(next(iter(_KEPT)))


def _forget_condensed_webs() -> None:
    """Clear the in-process cache of condensed webs (if that module is loaded: this one
    must not import it, every web import would load the factorisation): a web condensed
    while cores are kept is not reused once they are not, nor the other way."""
    web = sys.modules.get(f"{__package__}.web")
    if web is not None:
        web.condensed_web.cache_clear()


def keeps_cores() -> bool:
    return _LIMIT[0] > 0


def varies(key: object) -> bool:
    """Whether the study changes the part cut under ``key`` (its core is worth keeping)."""
    chosen = _VARYING[0]
    return chosen is None or key in chosen


def keeps_reduced(large: bool = False) -> bool:
    """Whether a new core with a small boundary (``large``: a large one) is kept reduced
    (else factored)."""
    return _REDUCED[0] and _REDUCED[1] and (not large or _USES[0] >= MANY_USES)


def sharing_variant(shares: bool) -> None:
    """Say whether the variant about to be condensed keeps the base webs' cores (a web
    whose thickness changes has a core of its own, used once: kept factored)."""
    _REDUCED[1] = bool(shares)


def any_kept() -> bool:
    """Whether a core is kept (a study forks its workers once one is: they share it)."""
    return bool(_KEPT)


def kept_half(key: object) -> KeptHalf | None:
    return _KEPT.get(key)


def remember_half(key: object, half: KeptHalf) -> None:
    """Keep ``half`` under ``key`` (the oldest entry goes beyond the limit)."""
    if _LIMIT[0] == 0:
        return
    _KEPT.pop(key, None)
    _KEPT[key] = half
    _trim()  # not keep_cores: that would reset the study's and the variant's say
