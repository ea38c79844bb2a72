"""Condensed parts of any elastic material from one condensation (issue #8).

A part of one homogeneous isotropic material has K = E K̂(ν) and M = ρ M̂, where K̂ and
M̂ depend on its geometry, mesh and Poisson's ratio only.  The Craig–Bampton pieces of
:mod:`crankfe.core.reduction.craig_bampton` then scale exactly: the static modes
X = −K_ff⁻¹ K_fb do not change, K_bb ∝ E and M_bb ∝ ρ; the fixed-interface modes,
normalised Φᵀ M_ff Φ = I, are Φ̂ / √ρ with Λ = (E/ρ) Λ̂, so M_qb = Φᵀ (M_fb + M_ff X)
∝ √ρ.  With e = E / E_ref and r = ρ / ρ_ref,

    K = [[e K_bb, 0], [0, (e/r) Λ]],   M = [[r M_bb, √r M_qbᵀ], [√r M_qb, I]].

A part is therefore condensed at the reference material (same ν) and scaled: parts that
differ in material only share one condensation, and a model update of E or ρ
(``crankfe update``) condenses nothing again.  The block Krylov eigensolver is
invariant under these scalings too (its start block is M times a seeded random block,
its stopping test relative), so the scaled part equals one condensed at (E, ρ) directly
to round-off (``tests/test_web_superelement.py``).  The reference is steel, the default
material, whose parts are used exactly as condensed.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Protocol, TypeVar

import numpy as np

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    class MaterialPart(DataclassInstance, Protocol):
        """A part's spec: a (frozen) dataclass with fields E and rho, among others."""

        @property
        def E(self) -> float: ...
        @property
        def rho(self) -> float: ...


__all__ = ["E_REF", "RHO_REF", "at_reference", "scaled"]

E_REF = 210e9  # Pa
RHO_REF = 7850.0  # kg/m³

S = TypeVar("S", bound="MaterialPart")


def at_reference(spec: S) -> S:
    """The part ``spec`` (a frozen dataclass with fields E and rho) made of the reference
    material, its Poisson's ratio kept."""
    return replace(spec, E=E_REF, rho=RHO_REF)


def scaled(
    K: np.ndarray, M: np.ndarray, n_modal: int, E: float, rho: float
) -> tuple[np.ndarray, np.ndarray]:
    """(K, M) of a part condensed at the reference material, for Young's modulus E and
    density rho; the last ``n_modal`` DOF are fixed-interface modal amplitudes."""
    e, r = E / E_REF, rho / RHO_REF
    if e == 1.0 and r == 1.0:
        return K, M
    nb = K.shape[0] - n_modal
    k = np.concatenate([np.full(nb, np.sqrt(e)), np.full(n_modal, np.sqrt(e / r))])
    m = np.concatenate([np.full(nb, np.sqrt(r)), np.ones(n_modal)])
    Ks, Ms = K * np.outer(k, k), M * np.outer(m, m)
    Ks.setflags(write=False)
    Ms.setflags(write=False)
    return Ks, Ms
