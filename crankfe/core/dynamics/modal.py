"""Modal analysis: K φ = ω² M φ with the known rigid-body modes deflated exactly,
solved densely (LAPACK); mode families (in-plane, out-plane, torsion, axial, mixed),
kinetic-energy fractions, effective masses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from crankfe.core.dynamics.errors import AnalysisError
from crankfe.core.geometry.massprops import MassProperties
from crankfe.core.model.model import FEModel

if TYPE_CHECKING:
    from crankfe.core.model.assembly import SystemMatrices
from crankfe.core.runtime.progress import stage

__all__ = [
    "BLOCK_SHARE",
    "FAMILIES",
    "MIRROR_CLASS",
    "AnalysisError",
    "ModalResult",
    "ModalSettings",
    "classify",
    "crank_modes",
    "energy_fractions",
    "first_crank_mode",
    "rigid_shapes",
    "solve_modes",
]

ENERGY_COMPONENTS = ("y-bending", "z-bending", "torsion", "axial", "block")
_ENERGY_INDEX = {name: i for i, name in enumerate(ENERGY_COMPONENTS)}
#: a mode with at least this share of its kinetic energy in the engine block is the
#: block's own, on its mounts (installed cases: the first six, ~15–35 Hz), not the crank's
BLOCK_SHARE = 0.5


@dataclass(frozen=True)
class ModalSettings:
    """n_modes: number of elastic modes; f_max [Hz]: all elastic modes below it.

    With both set, the elastic modes below f_max, at most n_modes.  rigid_tol [Hz]: the
    rigid-body modes are known and deflated exactly; an elastic mode below rigid_tol
    is a mechanism (unconnected part, missing support) and stops the analysis.
    """

    n_modes: int | None = 10
    f_max: float | None = None
    rigid_tol: float = 1.0


@dataclass(frozen=True)
class ModalResult:
    """Elastic modes in ascending frequency, mass-normalised (φᵀ M φ = I).

    energy_fractions: (n_modes, 5) kinetic-energy fractions in y-bending
    (uy, θz), z-bending (uz, θy), torsion (θx) and axial (ux) motion of the shaft, and
    in the engine block's motion (installed cases).
    families: "torsion" or "axial" (θx or ux holds ≥ 60 % of the energy), else
    "in-plane" (x–y: ux, uy, θz), "out-plane" (x–z: uz, θx, θy) or "mixed" (a
    non-planar crank with no clear family): :func:`classify`.
    effective_mass: (n_modes, 6) modal effective mass [kg] in x, y, z and
    effective inertia [kg m²] about x, y, z through the CG of the whole model (engine
    block included; :func:`~crankfe.core.model.assembly.decoupled_rigid_fields`);
    mass_properties: the crankshaft's own (with its rigid attachments, without the
    reciprocating and rotating masses and the block).
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    families: tuple[str, ...]
    energy_fractions: np.ndarray
    effective_mass: np.ndarray
    rigid_frequencies: np.ndarray
    rigid_shapes: np.ndarray
    orthogonality_error: float
    mass_properties: MassProperties
    free: bool

    @property
    def n_modes(self) -> int:
        return int(self.frequencies.size)

    def first_crank_mode(self) -> tuple[int, float] | None:
        """(index, frequency [Hz]) of the crankshaft's first elastic mode
        (:func:`first_crank_mode`), None if no mode solved is the crank's."""
        return first_crank_mode(self.frequencies, self.energy_fractions)


def crank_modes(energy_fractions: np.ndarray) -> np.ndarray:
    """Whether each mode is the crankshaft's: less than :data:`BLOCK_SHARE` of its kinetic
    energy in the engine block's motion (every mode of a model without a block)."""
    e = np.asarray(energy_fractions, dtype=float)
    e = e.reshape(e.shape[0], -1) if e.size else e.reshape(e.shape[0], len(ENERGY_COMPONENTS))
    col = _ENERGY_INDEX["block"]
    if e.shape[1] <= col:
        return np.ones(e.shape[0], dtype=bool)
    return e[:, col] < BLOCK_SHARE


def first_crank_mode(
    frequencies: np.ndarray, energy_fractions: np.ndarray
) -> tuple[int, float] | None:
    """(index, frequency [Hz]) of the first elastic mode that is the crankshaft's
    (:func:`crank_modes`): an installed crank's first modes are the engine block
    rocking and bouncing on its mounts, which say nothing of the crank's stiffness."""
    crank = np.flatnonzero(crank_modes(energy_fractions))
    if not crank.size:
        return None
    k = int(crank[0])
    return k, float(np.asarray(frequencies)[k])


_GROUPS = {
    "y-bending": (1, 5),
    "z-bending": (2, 4),
    "torsion": (3,),
    "axial": (0,),
}
_IN_PLANE = (0, 1, 5)  # ux, uy, θz: symmetric about the x–y plane
_OUT_PLANE = (2, 3, 4)  # uz, θx, θy: antisymmetric

FAMILIES = ("in-plane", "out-plane", "torsion", "axial", "mixed")
#: the mirror class (about the x–y plane) of each family on a planar crank: θx is
#: antisymmetric under z → −z (a torsion mode is out-plane), ux symmetric (in-plane)
MIRROR_CLASS = {"in-plane": "in-plane", "out-plane": "out-plane", "torsion": "out-plane",
                "axial": "in-plane", "mixed": "mixed"}  # fmt: skip
PLANE_SHARE = 0.9  # in-plane share ≥ 0.9: in-plane; ≤ 0.1: out-plane
DOMINANT_SHARE = 0.6  # torsion (axial) share ≥ 0.6: a torsion (axial) mode


def _quadratic(shapes: np.ndarray, M: sp.csc_matrix, mask: np.ndarray) -> np.ndarray:
    """(n_modes,) φ_Sᵀ M_SS φ_S over the DOF set S = ``mask``: the kinetic energy (×2/ω²)
    of the mode's motion in S alone.  M_SS, a principal submatrix of the positive
    definite M, is positive semi-definite, so every value is ≥ 0 (the product φ ∘ (M φ)
    per DOF is not: its cross terms with the other DOF gave −0.17 % on i4_fan)."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return np.zeros(shapes.shape[1])
    sub = shapes[idx]
    return np.maximum(np.einsum("ij,ij->j", sub, M[idx][:, idx] @ sub), 0.0)


def energy_fractions(
    shapes: np.ndarray, M: sp.csc_matrix, component: np.ndarray, block: np.ndarray | None = None
) -> np.ndarray:
    """(n_modes, 5) fractions in y-bending, z-bending, torsion and axial motion of the
    shaft, and motion of the engine block (``block``: its DOF mask; a suspension mode
    of the block on its mounts shows up there, not as shaft bending).  ``component``:
    :meth:`crankfe.core.model.dofmap.DofMap.component`.

    Each group's share is E_g / Σ E_g with E_g = φ_gᵀ M_gg φ_g (:func:`_quadratic`: the
    group's DOF alone, the mass coupling between groups left out), so it lies in [0, 1]
    and the five sum to 1 exactly.  A web's modal amplitudes carry no direction: left
    out."""
    in_block = np.zeros(component.size, dtype=bool) if block is None else block
    shaft = ~in_block
    cols = [_quadratic(shapes, M, shaft & np.isin(component, g)) for g in _GROUPS.values()]
    cols.append(_quadratic(shapes, M, in_block & (component >= 0)))
    e = np.stack(cols, axis=1)
    total = e.sum(axis=1, keepdims=True)
    return np.divide(e, total, out=np.zeros_like(e), where=total > 0)


def directions(model: FEModel) -> np.ndarray:
    """(n_dof,) the DOF map's components (0 … 5: ux … θz, −1: an amplitude), a torsional
    damper's ring angle counted as θx: it is a rotation about the crank axis."""
    component = model.dofmap.component()
    for d in model.dampers:
        component[d.ring_dof(model.dofmap)] = 3
    return component


def _block_dofs(model: FEModel) -> np.ndarray:
    """(n_dof,) mask of the engine block's DOF."""
    return model.dofmap.node_mask([pm.node for pm in model.point_masses if pm.part == "block"])


def in_plane_share(shapes: np.ndarray, M: sp.csc_matrix, component: np.ndarray) -> np.ndarray:
    """(n_modes,) E_in / (E_in + E_out) over every displacement DOF (block included),
    E by :func:`_quadratic` on the in-plane (ux, uy, θz) and out-plane (uz, θx, θy) DOF.
    For a crank symmetric about the x–y plane it is exactly 0 or 1."""
    e_in = _quadratic(shapes, M, np.isin(component, _IN_PLANE))
    e_out = _quadratic(shapes, M, np.isin(component, _OUT_PLANE))
    total = e_in + e_out
    return np.divide(e_in, total, out=np.full_like(total, 0.5), where=total > 0)


def classify(fractions: np.ndarray, f_in: np.ndarray) -> tuple[str, ...]:
    """The family of every mode from its energy fractions (:func:`energy_fractions`)
    and in-plane share (:func:`in_plane_share`), first rule that holds:

    * "torsion" if θx motion holds ≥ ``DOMINANT_SHARE`` (60 %) of the kinetic energy,
    * "axial" if ux motion holds ≥ 60 %,
    * "in-plane" if the in-plane share is ≥ ``PLANE_SHARE`` (90 %),
      "out-plane" if it is ≤ 10 %,
    * else "mixed" (a non-planar crank's coupled mode).

    60 % is a clear majority (1.5 × all the rest); a crank's torsion mode keeps ~30 %
    in its pins' and webs' swing on the throw radius (uy, uz), which counts as bending.
    :data:`MIRROR_CLASS` gives a family's mirror class (test data name only those)."""
    t, a = _ENERGY_INDEX["torsion"], _ENERGY_INDEX["axial"]
    out = []
    for row, f in zip(fractions, f_in):
        if row[t] >= DOMINANT_SHARE:
            out.append("torsion")
        elif row[a] >= DOMINANT_SHARE:
            out.append("axial")
        else:
            out.append("in-plane" if f >= PLANE_SHARE else
                       "out-plane" if f <= 1 - PLANE_SHARE else "mixed")  # fmt: skip
    return tuple(out)


def orient_degenerate(
    lam: np.ndarray,
    shapes: np.ndarray,
    M: sp.csc_matrix,
    component: np.ndarray,
    rtol: float = 1e-6,
) -> np.ndarray:
    """Rotate each cluster of (near-)equal eigenvalues so its vectors are extremal in
    in-plane energy (a straight shaft: one pure y-, one pure z-bending mode), then fix
    signs: the largest-magnitude entry of every mode is positive."""
    out = shapes.copy()
    mask = np.isin(component, _IN_PLANE).astype(float)
    i = 0
    while i < lam.size:
        j = i + 1
        while j < lam.size and abs(lam[j] - lam[i]) <= rtol * max(abs(lam[i]), 1.0):
            j += 1
        if j - i > 1:
            block = out[:, i:j]
            P = block.T @ ((M @ block) * mask[:, None])
            _w, U = np.linalg.eigh(0.5 * (P + P.T))
            out[:, i:j] = block @ U[:, ::-1]
        i = j
    idx = np.argmax(np.abs(out), axis=0)
    out *= np.sign(out[idx, np.arange(out.shape[1])])
    return out


def rigid_shapes(model: FEModel) -> np.ndarray:
    """(n_dof, r) the model's known rigid-body shapes, r = ``expected_rigid_modes``:
    free-free (6) the unit translations and rotations; on radial bearings the spin about
    the crank axis x, and (2) the axial slide, of the crankshaft alone (engine block and
    generalised DOF held at 0); then the spin of every viscous damper's ring alone
    (no spring holds it).  K r = 0 holds for them exactly (up to round-off)."""
    from crankfe.core.model.assembly import rigid_body_fields

    rings = [d.ring_dof(model.dofmap) for d in model.dampers if d.viscous]
    free = np.zeros((model.n_dof, len(rings)))
    free[rings, np.arange(len(rings))] = 1.0  # a viscous damper's ring spinning alone
    r = model.expected_rigid_modes - len(rings)
    R = rigid_body_fields(model, np.zeros(3))
    if r != 6:
        R[_block_dofs(model)] = 0.0
        R = R[:, {0: [], 1: [3], 2: [0, 3]}[r]]
    return np.hstack([R, free])


def _m_orthonormal(R: np.ndarray, M: sp.csc_matrix) -> np.ndarray:
    """An M-orthonormal basis of span(R) (Cholesky of the Gram matrix RᵀMR)."""
    if R.shape[1] == 0:
        return R
    L = np.linalg.cholesky(R.T @ (M @ R))
    return sla.solve_triangular(L, R.T, lower=True).T


_SHIFT = -((2.0 * np.pi * 10.0) ** 2)  # σ [rad²/s²]: K − σM is positive definite


def _deflated_eigh(
    K: sp.csc_matrix, M: sp.csc_matrix, Q: np.ndarray, settings: ModalSettings
) -> tuple[np.ndarray, np.ndarray]:
    """Elastic eigenpairs (λ, mass-normalised φ) of K φ = λ M φ, the rigid shapes Q
    (M-orthonormal, K Q = 0) deflated exactly.

    Dense shift-invert: M' v = μ (K − σM) v with M' = M − (MQ)(MQ)ᵀ.  An elastic mode
    (Qᵀ M φ = 0) keeps M'φ = Mφ, so μ = 1/(λ − σ); a rigid mode has M'q = 0, μ = 0 — it
    is removed, not sorted out by a frequency threshold.  LAPACK ``?sygvx`` returns every
    μ above 1/(λ_max − σ) (all modes below f_max) or the largest n (the lowest n modes),
    none missed, and, the low modes having the largest μ, to their full relative accuracy
    (the stiff webs make cond(K) ~1e10: plain eigh(K, M) loses ~1e-6 on the block modes)."""
    Md = M.toarray()
    if Q.shape[1]:
        MQ = Md @ Q
        Md = Md - MQ @ MQ.T
    B = (K - _SHIFT * M).toarray()
    n, r = B.shape[0], Q.shape[1]
    if settings.f_max is not None:
        low = 1.0 / ((2.0 * np.pi * settings.f_max) ** 2 - _SHIFT)
        mu, v = sla.eigh(Md, B, subset_by_value=(low, np.inf), driver="gvx")
    else:
        # two more than asked: a degenerate pair straddling the cut is still oriented
        want = min((settings.n_modes if settings.n_modes is not None else 10) + 2, n - r)
        mu, v = sla.eigh(Md, B, subset_by_index=(n - want, n - 1), driver="gvx")
    mu, v = mu[::-1], v[:, ::-1]  # ascending frequency
    return 1.0 / mu + _SHIFT, v / np.sqrt(mu)


def _check_rigid(K: sp.csc_matrix, Q: np.ndarray, lam: np.ndarray, settings: ModalSettings,
                 free: bool) -> None:  # fmt: skip
    """The known rigid shapes must be free (‖K Q‖ at round-off of ‖K‖, no threshold in
    Hz), and no other mode may be: a mode below ``rigid_tol`` besides them is a
    mechanism (an unconnected part, a missing support)."""
    kind = "free-free" if free else "installed"
    scale = abs(K).max() * max(float(np.abs(Q).max(initial=0.0)), 1e-300)
    if Q.size and np.abs(K @ Q).max() > 1e-9 * scale:
        raise AnalysisError(f"{kind} model: a rigid-body motion is restrained (K r ≠ 0): "
                            "check the supports")  # fmt: skip
    extra = int(np.sum(np.sqrt(np.abs(lam)) / (2.0 * np.pi) < settings.rigid_tol))
    if extra:
        n_rigid = Q.shape[1]
        raise AnalysisError(
            f"{kind} model has {n_rigid + extra} rigid-body modes below "
            f"{settings.rigid_tol} Hz, expected {n_rigid}: "
            + ("the model is not connected" if free else "check the supports")
            + " (a real mode this low: lower analysis.rigid_tol)"
        )


def solve_modes(
    model: FEModel, settings: ModalSettings, free: bool, mats: SystemMatrices | None = None
) -> ModalResult:
    """Solve the free (``free=True``, expects 6 rigid modes) or installed eigenproblem:
    the rigid-body shapes (:func:`rigid_shapes`) deflated exactly, the elastic modes
    by :func:`_deflated_eigh`.  ``mats``: the assembled matrices, if at hand."""
    from crankfe.core.model.assembly import assemble, model_mass_properties

    with stage("modes", detail=f"({model.n_dof} DOF)"):
        mats = assemble(model) if mats is None else mats
        K, M = mats.K, mats.M
        Q = _m_orthonormal(rigid_shapes(model), M)
        lam_r = np.einsum("ij,ij->j", Q, K @ Q)  # Rayleigh quotients, 0 up to round-off
        f_rigid = np.sqrt(np.abs(lam_r)) / (2.0 * np.pi)
        lam, vec = _deflated_eigh(K, M, Q, settings)
    _check_rigid(K, Q, lam, settings, free)
    f = np.sqrt(np.maximum(lam, 0.0)) / (2.0 * np.pi)
    component = directions(model)
    # orient degenerate clusters over every computed mode, before the list is cut,
    # so that a pair straddling the cut is still oriented
    vec = orient_degenerate(lam, vec, M, component)
    idx = np.arange(lam.size)
    if settings.n_modes is not None:
        idx = idx[: settings.n_modes]
    shapes = vec[:, idx]
    ortho = float(np.max(np.abs(shapes.T @ (M @ shapes) - np.eye(idx.size)), initial=0.0))
    fractions = energy_fractions(shapes, M, component, _block_dofs(model))
    return ModalResult(
        frequencies=f[idx],
        shapes=shapes,
        families=classify(fractions, in_plane_share(shapes, M, component)),
        energy_fractions=fractions,
        effective_mass=_effective_mass(model, shapes, M),
        rigid_frequencies=f_rigid,
        rigid_shapes=Q,
        orthogonality_error=ortho,
        mass_properties=model_mass_properties(model, M=_shaft_mass(model, M)),
        free=free,
    )


def _shaft_mass(model: FEModel, M: sp.csc_matrix) -> sp.csc_matrix:
    """M without the point masses that are not the crankshaft's (reciprocating masses,
    engine block): ``assemble(model, ("crankshaft",)).M`` without a second assembly."""
    from crankfe.core.model.assembly import node_dofs

    rows, cols, vals = [], [], []
    for pm in model.point_masses:
        if pm.part != "crankshaft":
            d = node_dofs(model, np.array([[pm.node]]))[0]
            block = pm.M()[0]
            rows.append(np.repeat(d, d.size))
            cols.append(np.tile(d, d.size))
            vals.append(block.ravel())
    if not rows:
        return M
    other = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=M.shape)  # fmt: skip
    return (M - other).tocsc()


def _effective_mass(model: FEModel, shapes: np.ndarray, M: sp.csc_matrix) -> np.ndarray:
    """(n_modes, 6) Γ² with Γ = Φᵀ M R, R the whole model's rigid fields (block
    included), the rotations about its CG: with directional point masses, each about the
    axis through which it moves no mass on the whole (the decoupled fields)."""
    from crankfe.core.model.assembly import decoupled_rigid_fields

    R = decoupled_rigid_fields(model, M)
    return (shapes.T @ (M @ R)) ** 2
