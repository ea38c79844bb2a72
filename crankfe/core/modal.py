"""Modal analysis: K φ = ω² M φ by shift-invert Lanczos, rigid-body modes apart,
mode families (in-plane / out-plane), kinetic-energy fractions, effective masses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .massprops import MassProperties
from .model import FEModel
from .progress import stage

__all__ = ["AnalysisError", "ModalResult", "ModalSettings", "solve_modes"]

ENERGY_COMPONENTS = ("y-bending", "z-bending", "torsion", "axial", "block")


class AnalysisError(RuntimeError):
    """The analysis ran but its result is not trustworthy (e.g. not 6 rigid modes)."""


@dataclass(frozen=True)
class ModalSettings:
    """n_modes: number of elastic modes; f_max [Hz]: all elastic modes below it.

    With both set, the elastic modes below f_max, at most n_modes.  rigid_tol [Hz]:
    modes below it count as rigid-body modes in a free-free analysis.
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
    families: "in-plane" (x–y: ux, uy, θz), "out-plane" (x–z: uz, θx, θy) or
    "mixed" (a non-planar crank with no clear family).
    effective_mass: (n_modes, 6) modal effective mass [kg] in x, y, z and
    effective inertia [kg m²] about x, y, z through the CG of the whole model (engine
    block included); mass_properties: the crankshaft's own (with its rigid
    attachments, without reciprocating masses and block).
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


_GROUPS = {
    "y-bending": (1, 5),
    "z-bending": (2, 4),
    "torsion": (3,),
    "axial": (0,),
}
_IN_PLANE = (0, 1, 5)  # ux, uy, θz: symmetric about the x–y plane


def _eigs(
    K: sp.csc_matrix, M: sp.csc_matrix, k: int, sigma: float
) -> tuple[np.ndarray, np.ndarray]:
    """k eigenpairs of K φ = λ M φ nearest ``sigma`` (shift-invert Lanczos, ARPACK)."""
    from scipy.sparse.linalg import eigsh

    n = K.shape[0]
    if k >= n - 1:
        lam, vec = sla.eigh(K.toarray(), M.toarray())
        return lam[:k], vec[:, :k]
    v0 = np.ones(n) / np.sqrt(n)
    lam, vec = eigsh(K, k=k, M=M, sigma=sigma, which="LM", v0=v0)
    order = np.argsort(lam)
    return lam[order], vec[:, order]


def _dof_energy(shapes: np.ndarray, M: sp.csc_matrix, physical: np.ndarray) -> np.ndarray:
    """(n_dof, n_modes) kinetic-energy distribution φ ∘ (M φ) over the physical DOF
    (a web's modal amplitudes are left out: their energy belongs to no direction)."""
    return shapes * (M @ shapes) * physical[:, None]


def _group_fractions(energy: np.ndarray, dofs: tuple[int, ...]) -> np.ndarray:
    n = energy.shape[0] // 6
    e = energy.reshape(n, 6, -1)
    return e[:, list(dofs), :].sum(axis=(0, 1))


def energy_fractions(
    shapes: np.ndarray, M: sp.csc_matrix, physical: np.ndarray, block: np.ndarray | None = None
) -> np.ndarray:
    """(n_modes, 5) fractions in y-bending, z-bending, torsion and axial motion of the
    shaft, and motion of the engine block (``block``: its DOF mask; a suspension mode
    of the block on its mounts shows up there, not as shaft bending)."""
    e = _dof_energy(shapes, M, physical)
    in_block = np.zeros(e.shape[0], dtype=bool) if block is None else block
    shaft = e * ~in_block[:, None]
    frac = np.stack([_group_fractions(shaft, g) for g in _GROUPS.values()], axis=1)
    frac = np.hstack([frac, e[in_block].sum(axis=0)[:, None]])
    return frac / frac.sum(axis=1, keepdims=True)


def _block_dofs(model: FEModel) -> np.ndarray:
    """(n_dof,) mask of the engine block's DOF."""
    mask = np.zeros((model.n_nodes, 6), dtype=bool)
    mask[[pm.node for pm in model.point_masses if pm.part == "block"]] = True
    return mask.ravel()


def classify(
    shapes: np.ndarray, M: sp.csc_matrix, physical: np.ndarray, threshold: float = 0.9
) -> tuple[tuple[str, ...], np.ndarray]:
    """Family by the energy in the in-plane DOF (ux, uy, θz); returns (families, fraction).

    For a crank symmetric about the x–y plane the fraction is exactly 0 or 1.
    """
    e = _dof_energy(shapes, M, physical)
    f_in = _group_fractions(e, _IN_PLANE) / e.sum(axis=0)
    fam = tuple(
        "in-plane" if f >= threshold else "out-plane" if f <= 1 - threshold else "mixed"
        for f in f_in
    )
    return fam, f_in


def orient_degenerate(
    lam: np.ndarray,
    shapes: np.ndarray,
    M: sp.csc_matrix,
    physical: np.ndarray,
    rtol: float = 1e-6,
) -> np.ndarray:
    """Rotate each cluster of (near-)equal eigenvalues so its vectors are extremal in
    in-plane energy (a straight shaft: one pure y-, one pure z-bending mode), then fix
    signs: the largest-magnitude entry of every mode is positive."""
    out = shapes.copy()
    n = out.shape[0] // 6
    mask = np.zeros((n, 6))
    mask[:, list(_IN_PLANE)] = 1.0
    mask = mask.ravel() * physical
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


def _solve_enough(K, M, settings: ModalSettings, n_rigid: int) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs covering n_modes elastic modes and/or all modes below f_max."""
    sigma = -((2.0 * np.pi * 10.0) ** 2)
    want = settings.n_modes if settings.n_modes is not None else 10
    k = n_rigid + want + 2
    while True:
        k = min(k, K.shape[0] - 1)
        lam, vec = _eigs(K, M, k, sigma)
        f = np.sqrt(np.abs(lam)) / (2.0 * np.pi)
        if settings.f_max is None or f[-1] > settings.f_max or k >= K.shape[0] - 1:
            return lam, vec
        if settings.n_modes is not None and f.size - n_rigid > settings.n_modes:
            return lam, vec
        k *= 2


def solve_modes(model: FEModel, settings: ModalSettings, free: bool) -> ModalResult:
    """Solve the free (``free=True``, expects 6 rigid modes) or installed eigenproblem."""
    from .assembly import assemble, rigid_body_vectors
    from .massprops import model_mass_properties

    with stage("modes", detail=f"({model.n_dof} DOF)"):
        mats = assemble(model)
        K, M = mats.K, mats.M
        n_rigid = model.expected_rigid_modes
        lam, vec = _solve_enough(K, M, settings, n_rigid)
    f = np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * np.pi)
    rigid = np.abs(f) < settings.rigid_tol
    if int(rigid.sum()) != n_rigid or not np.all(rigid[:n_rigid]):
        kind = "free-free" if free else "installed"
        raise AnalysisError(
            f"{kind} model has {int(rigid.sum())} rigid-body modes below "
            f"{settings.rigid_tol} Hz, expected {n_rigid}: "
            + ("the model is not connected" if rigid.sum() > n_rigid else "check the supports")
        )
    physical = model.physical_dof_mask()
    elastic = np.flatnonzero(~rigid)
    # orient degenerate clusters over every computed mode, before the list is cut,
    # so that a pair straddling the cut is still oriented
    vec = vec.copy()
    vec[:, elastic] = orient_degenerate(lam[elastic], vec[:, elastic], M, physical)
    keep = ~rigid
    if settings.f_max is not None:
        keep &= f <= settings.f_max
    idx = np.flatnonzero(keep)
    if settings.n_modes is not None:
        idx = idx[: settings.n_modes]
    shapes = vec[:, idx]
    ortho = float(np.max(np.abs(shapes.T @ (M @ shapes) - np.eye(idx.size)), initial=0.0))
    families, _ = classify(shapes, M, physical)
    mp = model_mass_properties(model)
    about = model_mass_properties(model, parts=None).cg  # whole model, block included
    R = rigid_body_vectors(model.nodes, about)
    R[~physical] = 0.0
    gamma = shapes.T @ (M @ R)
    return ModalResult(
        frequencies=f[idx],
        shapes=shapes,
        families=families,
        energy_fractions=energy_fractions(shapes, M, physical, _block_dofs(model)),
        effective_mass=gamma**2,
        rigid_frequencies=f[rigid],
        rigid_shapes=vec[:, rigid],
        orthogonality_error=ortho,
        mass_properties=mp,
        free=free,
    )
