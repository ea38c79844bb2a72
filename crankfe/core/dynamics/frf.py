"""Frequency response functions: direct and modal superposition.

Receptance H(ω) = X/F [m/N] (or rad/N, m/(N m) …) between chosen DOF, from

    [K (1 + iη) + iω (C + αM + βK) − ω² M] x = f            (direct, paper Eq. 12)

solved exactly for the excitation columns only (in all n undamped modes, where
only the dashpots couple — :func:`frf_direct`), or by modal superposition

    H_oi(ω) = Σ_r φ_or φ_ir / (ω_r² − ω² + i(2 ζ_r ω_r ω + η ω_r²)) + R_oi

with R the residual flexibility of the modes above the band at a small shift σ:
R = [(K − σM)⁻¹ − Σ_r φ_r φ_rᵀ/(ω_r² − σ)]_oi (rigid-body modes included in the
sum).  Or, instead of R, residual vectors (``vectors=True``, :func:`residual_vectors`):
the static shapes of the inputs and of the dashpots less the kept modes, appended to
the basis as pseudo-modes, so that the dashpots couple them to the kept modes (what a
static R cannot: on the installed cases it is most of the truncation error).
Mobility = iω H, accelerance = −ω² H.  Reference: D. J. Ewins, *Modal Testing*, 2nd
ed. (2000), §2.6–2.7 (FRF forms, residual terms); J. M. Dickens, J. M. Nakagawa,
M. J. Wittbrodt, "A critique of mode acceleration and modal truncation augmentation
methods", *Comput. Struct.* 62 (1997) 985–998; MSC Nastran's RESVEC (APPLOD, ADAMP).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from crankfe.core.dynamics.modal import ModalResult
from crankfe.core.dynamics.truncation import PoleBasis, pole_basis, residual_vectors
from crankfe.core.model.assembly import SystemMatrices
from crankfe.core.model.dofmap import PointDof
from crankfe.core.model.model import FEModel
from crankfe.core.runtime.progress import stage

__all__ = [
    "Damping",
    "FRFResult",
    "ResponseBasis",
    "dof_index",
    "dof_label",
    "frf_direct",
    "frf_modal",
    "residual_vectors",
    "response_basis",
]


@dataclass(frozen=True)
class Damping:
    """Damping models, combined.

    modal_ratio: viscous ratio ζ for every mode (float) or per mode (tuple; the last
    value repeats); rayleigh: (α [1/s], β [s]) with C = αM + βK; loss_factor: η of
    structural damping K(1 + iη); discrete: include the model's dashpots (bearings,
    mounts; non-proportional: exact in the direct method only).
    """

    modal_ratio: float | tuple[float, ...] = 0.0
    rayleigh: tuple[float, float] | None = None
    loss_factor: float = 0.0
    discrete: bool = True

    def ratios(self, omega_r: np.ndarray) -> np.ndarray:
        """ζ_r of every mode: modal ratio plus the Rayleigh part α/(2ω) + βω/2."""
        n = omega_r.size
        if isinstance(self.modal_ratio, tuple):
            z = np.array([self.modal_ratio[min(k, len(self.modal_ratio) - 1)] for k in range(n)])
        else:
            z = np.full(n, float(self.modal_ratio))
        if self.rayleigh is not None:
            a, b = self.rayleigh
            with np.errstate(divide="ignore"):
                z = z + np.where(omega_r > 0, a / (2 * omega_r) + b * omega_r / 2, 0.0)
        return z


@dataclass(frozen=True)
class FRFResult:
    """Receptance H[f, out, in] (complex) at ``frequencies`` [Hz]."""

    frequencies: np.ndarray
    receptance: np.ndarray
    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    method: str

    @property
    def omega(self) -> np.ndarray:
        return 2.0 * np.pi * self.frequencies

    @property
    def mobility(self) -> np.ndarray:
        """iω H [m/(N s)]."""
        return 1j * self.omega[:, None, None] * self.receptance

    @property
    def accelerance(self) -> np.ndarray:
        """−ω² H [m/(N s²)], what an accelerometer over a force gauge measures."""
        return -(self.omega**2)[:, None, None] * self.receptance


def dof_index(model: FEModel, point: str, direction: str) -> int:
    """Global DOF of a named point and a direction (ux, uy, uz, rx, ry, rz; or x, y, z),
    through the DOF map (:meth:`crankfe.core.model.dofmap.DofMap.index`)."""
    return model.dofmap.index(PointDof(point, direction))


def dof_label(model: FEModel, dof: int) -> str:
    """The DOF map's label of a global DOF: "J2:uy" (the first named point on its node),
    "node 12:uz", "block:ux", "web3 mode 2" (:meth:`crankfe.core.model.dofmap.DofMap.label`)."""
    return model.dofmap.label(dof)


def _damping_matrix(mats: SystemMatrices, damping: Damping) -> sp.csc_matrix:
    C = mats.C if damping.discrete else sp.csc_matrix(mats.K.shape)
    if damping.rayleigh is not None:
        a, b = damping.rayleigh
        C = C + a * mats.M + b * mats.K
    return C.tocsc()


def frf_direct(
    model: FEModel,
    mats: SystemMatrices,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> FRFResult:
    """Exact FRF of Z(ω) = K (1 + iη) + iω (C + αM + βK) − ω² M (non-proportional damping).

    Modal damping ratios have no matrix form here and are ignored (use Rayleigh or
    a loss factor, or the modal method).  Solved with *all* n undamped modes (one dense
    eigh; Φᵀ M Φ = I, Φᵀ K Φ = Λ), in which every term but the dashpots is diagonal,
    D(ω) = (1 + iη) Λ + iω (α + βΛ) − ω².  The dashpots act on a few DOF s only and
    have low rank: Φᵀ C Φ = B Bᵀ with B = Φ_sᵀ Q c^½ from C_ss = Q c Qᵀ, so by the
    Woodbury identity

        H_oi = Φ_o D⁻¹ Φ_iᵀ − Φ_o D⁻¹ B (1 + iω G)⁻¹ iω Bᵀ D⁻¹ Φ_iᵀ,   G = Bᵀ D⁻¹ B,

    an r × r solve per frequency (r = number of dashpots): the same numbers as a sparse
    LU per frequency (to roundoff), some ten times faster.  The LU per frequency is used
    where some |D_r| < 1e-6 max(λ_r, ω²) (at an undamped mode or ω = 0, where the two
    Woodbury terms would cancel), and for everything when M is singular (a massless DOF).
    """
    from scipy.linalg import LinAlgError, eigh

    inputs, outputs = np.atleast_1d(inputs), np.atleast_1d(outputs)
    # M ψ = μ (K − σM) ψ with σ = −(2π f_max)²: K − σM is positive definite and every
    # mode in the band has |δλ/λ| ≲ ε (1 + λ/|σ|) ≤ 2ε (roundoff of the largest μ)
    sigma = -((2.0 * np.pi * max(float(np.max(frequencies, initial=1.0)), 1.0)) ** 2)
    try:
        mu, psi = eigh(mats.M.toarray(), (mats.K - sigma * mats.M).toarray(), check_finite=False)
    except LinAlgError:  # K − σM singular: a DOF with neither mass nor stiffness
        return _frf_direct_lu(model, mats, frequencies, inputs, outputs, damping)
    if mu.min() <= 1e-12 * mu.max():  # a massless DOF: no modal basis
        return _frf_direct_lu(model, mats, frequencies, inputs, outputs, damping)
    lam, phi = sigma + 1.0 / mu, psi / np.sqrt(mu)
    C = mats.C.tocsc() if damping.discrete else sp.csc_matrix(mats.K.shape)
    s = np.flatnonzero(np.diff(C.indptr) > 0)
    c, Q = np.linalg.eigh(C[s][:, s].toarray())  # C_ss = Q c Qᵀ, rank = number of dashpots
    keep = c > 1e-12 * max(float(c.max(initial=0.0)), 1e-300)
    terms = _SpectralTerms(
        lam, phi[outputs], phi[inputs], phi[s].T @ (Q[:, keep] * np.sqrt(c[keep]))
    )
    H = np.empty((frequencies.size, outputs.size, inputs.size), dtype=complex)
    near = terms.near_a_pole(2.0 * np.pi * frequencies, damping)
    with stage("FRF", total=frequencies.size, detail="direct") as progress:
        for k in range(0, frequencies.size, 64):
            chunk = np.arange(k, min(k + 64, frequencies.size))
            chunk = chunk[~near[chunk]]
            if chunk.size:
                H[chunk] = terms.receptance(2.0 * np.pi * frequencies[chunk], damping)
            progress.advance(min(64, frequencies.size - k))
    if np.any(near):  # the Woodbury terms would cancel there: the LU per frequency
        H[near] = _frf_direct_lu(
            model, mats, frequencies[near], inputs, outputs, damping
        ).receptance
    return FRFResult(frequencies, H, _labels(model, outputs), _labels(model, inputs), "direct")


@dataclass(frozen=True)
class _SpectralTerms:
    """The pieces of :func:`frf_direct`: eigenvalues λ (n,), Φ at the outputs and inputs,
    and B (n, r) with Φᵀ C Φ = B Bᵀ (r: the rank of the dashpots)."""

    lam: np.ndarray
    po: np.ndarray
    pi: np.ndarray
    B: np.ndarray

    def diagonal(self, w: np.ndarray, damping: Damping) -> np.ndarray:
        """D (f, n) = (1 + iη) λ + iω (α + βλ) − ω²: everything but the dashpots."""
        a, b = damping.rayleigh if damping.rayleigh is not None else (0.0, 0.0)
        lam = self.lam
        D = (1 + 1j * damping.loss_factor) * lam + 1j * w[:, None] * (a + b * lam)
        return D - (w**2)[:, None]

    def near_a_pole(self, w: np.ndarray, damping: Damping) -> np.ndarray:
        """Frequencies where some |D_r| < 1e-6 max(|λ_r|, ω²) (an undamped mode hit, or
        ω = 0 with rigid modes): the two Woodbury terms, each ~1/D_r, would cancel to
        roundoff there (the error grows as ε/|D_r|)."""
        near = np.zeros(w.size, dtype=bool)
        for k in range(0, w.size, 256):
            ww = w[k : k + 256]
            D = np.abs(self.diagonal(ww, damping))
            scale = np.maximum(np.abs(self.lam)[None, :], (ww**2)[:, None])
            near[k : k + 256] = np.any(1e-6 * scale >= D, axis=1) | (ww <= 0.0)
        return near

    def receptance(self, w: np.ndarray, damping: Damping) -> np.ndarray:
        """H (f, o, i) at circular frequencies w, by the Woodbury identity
        (D + iω B Bᵀ)⁻¹ = D⁻¹ − D⁻¹ B (1 + iω Bᵀ D⁻¹ B)⁻¹ iω Bᵀ D⁻¹."""
        B, r = self.B, self.B.shape[1]
        Dinv = 1.0 / self.diagonal(w, damping)  # away from its zeros (near_a_pole)
        Dpi = self.pi.T[None] * Dinv[:, :, None]  # (f, n, i)
        h = self.po @ Dpi
        if r:
            G = _b_dinv_b(B, Dinv)
            iw = 1j * w[:, None, None]
            Z = np.linalg.solve(np.eye(r) + iw * G, iw * (B.T @ Dpi))  # (f, r, i)
            h -= self.po @ (Dinv[:, :, None] * (B @ Z))  # Φ_o D⁻¹ (B Z): no (f, n, r) array
        return h


def _b_dinv_b(B: np.ndarray, Dinv: np.ndarray) -> np.ndarray:
    """G (f, r, r) = Bᵀ diag(Dinv_f) B for every row f of Dinv (f, n), as one real product
    of [Re Dinv; Im Dinv] with the rows b_k b_kᵀ (4× less work than a complex product)."""
    f, r = Dinv.shape[0], B.shape[1]
    BB = (B[:, :, None] * B[:, None, :]).reshape(B.shape[0], -1)
    P = np.concatenate([Dinv.real, Dinv.imag]) @ BB
    return (P[:f] + 1j * P[f:]).reshape(f, r, r)


def _frf_direct_lu(
    model: FEModel,
    mats: SystemMatrices,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> FRFResult:
    """The same FRF by a sparse complex LU per frequency (never an inverse)."""
    from scipy.sparse.linalg import splu

    inputs, outputs = np.atleast_1d(inputs), np.atleast_1d(outputs)
    K = (mats.K * (1.0 + 1j * damping.loss_factor)).tocsc()
    C = _damping_matrix(mats, damping)
    F = np.zeros((K.shape[0], inputs.size), dtype=complex)
    F[inputs, np.arange(inputs.size)] = 1.0
    H = np.empty((frequencies.size, outputs.size, inputs.size), dtype=complex)
    with stage("FRF", total=frequencies.size, detail="direct") as s:
        for k, f in enumerate(frequencies):
            w = 2.0 * np.pi * f
            Z = (K - w * w * mats.M + 1j * w * C).tocsc()
            H[k] = splu(Z).solve(F)[outputs]
            s.advance()
    return FRFResult(frequencies, H, _labels(model, outputs), _labels(model, inputs), "direct")


def _labels(model: FEModel, dofs: np.ndarray) -> tuple[str, ...]:
    return model.dofmap.labels(dofs)


def residual_flexibility(
    mats: SystemMatrices,
    modes: ModalResult,
    inputs: np.ndarray,
    outputs: np.ndarray,
    shift_hz: float = 1.0,
) -> np.ndarray:
    """Σ_{r not kept} φ_r φ_rᵀ/(λ_r − σ) at the in/out DOF, σ = −(2π f)².

    Computed as (K − σM)⁻¹ P e − Σ_kept φ_r φ_rᵀ e/(λ_r − σ), where P = 1 − M Φ₀ Φ₀ᵀ
    removes the rigid-body modes Φ₀ from the load first (inertia relief), so that no
    large rigid-body terms cancel.
    """
    from scipy.sparse.linalg import splu

    sigma = -((2.0 * np.pi * shift_hz) ** 2)
    E = np.zeros((mats.K.shape[0], inputs.size))
    E[inputs, np.arange(inputs.size)] = 1.0
    rig = modes.rigid_shapes
    if rig.size:
        E = E - mats.M @ (rig @ (rig.T @ E))
    full = splu((mats.K - sigma * mats.M).tocsc()).solve(E)[outputs]
    phi = modes.shapes
    lam = (2 * np.pi * modes.frequencies) ** 2
    kept = (phi[outputs] / (lam - sigma)) @ phi[inputs].T
    return full - kept


def _rigid_terms(
    mats: SystemMatrices,
    rig: np.ndarray,
    w: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> np.ndarray:
    """Rigid-body modes: φ φᵀ / (−ω² + i c_r ω), with c_r = α + φᵀ C φ (Rayleigh mass
    part and dashpots act on rigid motion; stiffness-proportional terms do not)."""
    c = np.zeros(rig.shape[1])
    if damping.rayleigh is not None:
        c += damping.rayleigh[0]
    if damping.discrete and mats.C.nnz:
        c += np.einsum("ij,ij->j", rig, mats.C @ rig)
    den = -(w**2)[:, None] + 1j * w[:, None] * c[None, :]
    return np.einsum("or,fr,ir->foi", rig[outputs], 1.0 / den, rig[inputs])


def frf_modal(
    model: FEModel,
    mats: SystemMatrices,
    modes: ModalResult,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
    residual: bool = True,
    coupled: bool = True,
    vectors: bool = False,
) -> FRFResult:
    """FRF by modal superposition of the computed modes (+ rigid-body modes, + residual).

    ``vectors``: the truncated modes as residual vectors (:func:`residual_vectors`) in
    the basis, instead of the residual flexibility ``residual``.

    Discrete dashpots enter as the whole reduced matrix C_r = Ψᵀ C Ψ over the kept modes
    Ψ (rigid and elastic; ``coupled``, the default): per frequency the small dense solve

        H = Ψ_o [diag(d_r(ω)) + iω C_r]⁻¹ Ψ_iᵀ,
        d_r = (1 + iη) ω_r² − ω² + 2 i ζ_r ω_r ω   (rigid: −ω² + iω α),

    with ζ_r the modal and Rayleigh ratios.  ``coupled=False`` keeps only the diagonal
    of C_r (the proportional approximation).  Without dashpots both are the same sum of
    single-mode terms.  Reference: Ewins (2000) §2.6; for the reduced non-proportional
    form, Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed. (2006), §14.
    """
    with stage("FRF", detail=f"modal, {np.size(frequencies)} frequencies"):
        inputs, outputs = np.atleast_1d(inputs), np.atleast_1d(outputs)
        w = 2.0 * np.pi * frequencies
        if vectors:
            H = response_basis(mats, modes, inputs, outputs, damping).receptance(w)
        elif coupled and damping.discrete and mats.C.nnz:
            H = _coupled_sum(mats, modes, w, inputs, outputs, damping)
        else:
            H = _diagonal_sum(mats, modes, w, inputs, outputs, damping)
        if residual and not vectors:
            H += residual_flexibility(mats, modes, inputs, outputs)[None]
    labels = (_labels(model, outputs), _labels(model, inputs))
    return FRFResult(frequencies, H, *labels, "modal")


def _diagonal_sum(
    mats: SystemMatrices,
    modes: ModalResult,
    w: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> np.ndarray:
    """Σ_r φ_or φ_ir / (ω_r² − ω² + i(2 ζ_r ω_r ω + η ω_r²)), dashpots as diag Φᵀ C Φ."""
    wr = 2.0 * np.pi * modes.frequencies
    phi = modes.shapes
    zeta = damping.ratios(wr)
    if damping.discrete and mats.C.nnz:
        cdiag = np.einsum("ij,ij->j", phi, mats.C @ phi)
        zeta = zeta + cdiag / (2.0 * wr)
    den = (
        wr[None, :] ** 2
        - w[:, None] ** 2
        + 1j
        * (2.0 * zeta[None, :] * wr[None, :] * w[:, None] + damping.loss_factor * wr[None, :] ** 2)
    )
    H = np.einsum("or,fr,ir->foi", phi[outputs], 1.0 / den, phi[inputs])
    if modes.rigid_shapes.size:
        H += _rigid_terms(mats, modes.rigid_shapes, w, inputs, outputs, damping)
    return H


def _reduced(
    mats: SystemMatrices, modes: ModalResult, damping: Damping
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The basis Ψ = [Φ₀, Φ] and its Z(s) = s² 1 + s Ĉ + diag(κ) (s = iω): κ = (1 + iη) ω_r²
    (rigid: 0), Ĉ = Ψᵀ C Ψ + diag(α, 2 ζ_r ω_r) (the dashpots, Rayleigh α and the modal
    and Rayleigh ratios)."""
    rig = modes.rigid_shapes.reshape(modes.shapes.shape[0], -1)
    psi = np.hstack([rig, modes.shapes])
    n0, wr = rig.shape[1], 2.0 * np.pi * modes.frequencies
    Cr = psi.T @ (mats.C @ psi)
    alpha = damping.rayleigh[0] if damping.rayleigh is not None else 0.0
    visc = np.concatenate([np.full(n0, alpha), 2.0 * damping.ratios(wr) * wr])
    kappa = np.concatenate([np.zeros(n0), (1.0 + 1j * damping.loss_factor) * wr**2])
    return psi, kappa, 0.5 * (Cr + Cr.T) + np.diag(visc)


def _coupled_sum(
    mats: SystemMatrices,
    modes: ModalResult,
    w: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> np.ndarray:
    """Ψ_o Z(iω)⁻¹ Ψ_iᵀ over rigid + elastic modes (:func:`_reduced`), 64 frequencies per
    batched dense solve."""
    psi, kappa, Ct = _reduced(mats, modes, damping)
    po, pi = psi[outputs], psi[inputs]
    H = np.empty((w.size, outputs.size, inputs.size), dtype=complex)
    idx = np.arange(psi.shape[1])
    for k in range(0, w.size, 64):
        ww = w[k : k + 64, None, None]
        Z = 1j * ww * Ct[None]
        Z[:, idx, idx] += kappa - ww[:, :, 0] ** 2
        q = np.linalg.solve(Z, np.broadcast_to(pi.T.astype(complex), (Z.shape[0], *pi.T.shape)))
        H[k : k + 64] = po @ q
    return H


@dataclass(frozen=True)
class ResponseBasis:
    """The modal basis of a response with residual vectors (:func:`response_basis`), at
    chosen inputs and outputs: ``receptance(w)`` through its poles, or by the solve per
    frequency where the poles are not to be trusted (``poles`` None)."""

    mats: SystemMatrices
    modes: ModalResult
    inputs: np.ndarray
    outputs: np.ndarray
    damping: Damping
    poles: PoleBasis | None

    def receptance(self, w: np.ndarray) -> np.ndarray:
        """H (f, n_out, n_in) at circular frequencies w > 0."""
        if self.poles is not None:
            return self.poles.receptance(w)
        args = (self.mats, self.modes, w, self.inputs, self.outputs, self.damping)
        if self.damping.discrete and self.mats.C.nnz:
            return _coupled_sum(*args)
        return _diagonal_sum(*args)


def response_basis(
    mats: SystemMatrices,
    modes: ModalResult,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> ResponseBasis:
    """The modes, their rigid modes and the residual vectors of the inputs and dashpots
    (:func:`residual_vectors`), coupled by the dashpots; with dashpots, the poles of the
    reduced system (:mod:`crankfe.core.dynamics.poles`), checked against the solve at
    half and all of the highest kept mode's frequency: where they differ by more than
    1e-8 (a near-defective companion matrix) the solve is used."""
    inputs, outputs = np.atleast_1d(inputs), np.atleast_1d(outputs)
    f_res, shapes = residual_vectors(mats, modes, inputs, damping.discrete)
    modes = replace(modes, frequencies=np.concatenate([modes.frequencies, f_res]),
                    shapes=np.hstack([modes.shapes, shapes]))  # fmt: skip
    basis = ResponseBasis(mats, modes, inputs, outputs, damping, None)
    if not (damping.discrete and mats.C.nnz):
        return basis
    psi, kappa, Ct = _reduced(mats, modes, damping)
    poles = pole_basis(psi[outputs], psi[inputs], kappa, Ct)
    top = 2.0 * np.pi * max(float(modes.frequencies.max(initial=1.0)), 1.0)
    probe = np.array([0.5 * top, top])
    exact = basis.receptance(probe)
    if np.abs(poles.receptance(probe) - exact).max() > 1e-8 * np.abs(exact).max():
        return basis
    return replace(basis, poles=poles)
