"""FRF physics: closed-form SDOF, direct vs modal, direct vs a refined sparse solve,
reciprocity, residual flexibility.

References: the SDOF receptance H = 1/(k − ω²m + iωc) (viscous) and 1/(k(1 + iη) − ω²m)
(hysteretic), Ewins, *Modal Testing* (2000) §2.2; Maxwell–Betti reciprocity for the
symmetric K, C, M of a linear FE model.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics.frf import Damping, dof_index, frf_direct, frf_modal
from crankfe.core.dynamics.modal import ModalResult, ModalSettings, solve_modes
from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.massprops import MassProperties
from crankfe.core.model.assembly import assemble
from crankfe.core.model.build import build_model
from crankfe.core.model.model import FEModel, NamedPoint, PointMass, Spring
from crankfe.io.case import load_case

CASES = Path(__file__).resolve().parent.parent / "cases"
M, K, C = 2.5, 4.0e6, 40.0  # kg, N/m, N s/m: f_n = 201.3 Hz, ζ = c / (2√(km)) = 0.2 %


def sdof_model() -> FEModel:
    """One node: mass M, springs K to ground in x, y, z; dashpot C in y."""
    pm = PointMass("m", 0, M, np.diag([1e-3, 1e-3, 1e-3]), np.zeros(3))
    springs = tuple(
        Spring(f"k{d}", 0, np.zeros(3), -1, np.zeros(3), np.eye(3)[d], K, C if d == 1 else 0.0)
        for d in range(3)
    )
    return FEModel(Material(210e9, 0.3, 7850.0), np.zeros((1, 3)), np.zeros((0, 2), int),
                   np.zeros(0, int), np.zeros((0, 3)), (), (), (pm,), springs,
                   (NamedPoint("A", 0, "measurement"),), planar=True)  # fmt: skip


def sdof_modes() -> ModalResult:
    """The single y mode by hand: ω_n = √(K/M), φ = e_y/√M (mass-normalised)."""
    phi = np.zeros((6, 1))
    phi[1, 0] = 1.0 / np.sqrt(M)
    mp = MassProperties(M, np.zeros(3), np.eye(3))
    return ModalResult(np.array([np.sqrt(K / M) / (2 * np.pi)]), phi, ("in-plane",),
                       np.zeros((1, 4)), np.zeros((1, 6)), np.zeros(0), np.zeros((6, 0)), 0.0, mp,
                       False)  # fmt: skip


F = np.linspace(5.0, 1000.0, 400)
W = 2 * np.pi * F


def test_sdof_direct_viscous_and_hysteretic_match_closed_form() -> None:
    model = sdof_model()
    mats, i = assemble(model), np.array([1])
    h = frf_direct(model, mats, F, i, i, Damping()).receptance[:, 0, 0]
    np.testing.assert_allclose(h, 1.0 / (K - W**2 * M + 1j * W * C), rtol=1e-10)
    h = frf_direct(model, mats, F, i, i, Damping(loss_factor=0.03, discrete=False)).receptance
    np.testing.assert_allclose(h[:, 0, 0], 1.0 / (K * 1.03j + K - 1j * K - W**2 * M + 0j * W),
                               rtol=1e-10)  # fmt: skip


def test_direct_with_a_singular_mass_falls_back_to_lu() -> None:
    """Massless rotations held by springs (M singular: no modal basis) still give the
    closed-form SDOF receptance, by the sparse LU per frequency."""
    import scipy.sparse as sp

    from crankfe.core.model.assembly import SystemMatrices

    model = sdof_model()
    mats = assemble(model)
    rot = sp.diags([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).tocsc()
    M0 = (mats.M - rot @ mats.M @ rot).tocsc()  # rotary inertia removed
    singular = SystemMatrices((mats.K + 1e3 * rot).tocsc(), M0, mats.C)
    i = np.array([1])
    h = frf_direct(model, singular, F, i, i, Damping()).receptance[:, 0, 0]
    np.testing.assert_allclose(h, 1.0 / (K - W**2 * M + 1j * W * C), rtol=1e-10)


def test_sdof_modal_matches_closed_form_and_mass_line() -> None:
    model, modes = sdof_model(), sdof_modes()
    mats, i = assemble(model), np.array([1])
    zeta = 0.01
    r = frf_modal(model, mats, modes, F, i, i, Damping(modal_ratio=zeta, discrete=False), False)
    exact = 1.0 / (K - W**2 * M + 2j * zeta * np.sqrt(K * M) * W)
    np.testing.assert_allclose(r.receptance[:, 0, 0], exact, rtol=1e-10)
    # accelerance = −ω² H: above resonance it tends to the mass line 1/M (Ewins §2.3)
    np.testing.assert_allclose(r.accelerance[:, 0, 0], -(W**2) * exact, rtol=1e-12)
    far = frf_modal(model, mats, modes, np.array([2e5]), i, i, Damping(), False)
    assert abs(far.accelerance[0, 0, 0]) == pytest.approx(1.0 / M, rel=1e-5)
    # the dashpot as a modal term is exact for one DOF: ζ = C / (2 M ω_n)
    r = frf_modal(model, mats, modes, F, i, i, Damping(), False)
    np.testing.assert_allclose(r.receptance[:, 0, 0], 1 / (K - W**2 * M + 1j * W * C), rtol=1e-10)


@pytest.fixture(scope="module")
def reference():
    case = load_case(CASES / "i4_reference.yaml")
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    mats = assemble(model)
    modes = solve_modes(model, ModalSettings(None, 4000.0), free=True)
    return model, mats, modes


def _dofs(model: FEModel, names: list[str], dirs: str = "yz") -> np.ndarray:
    return np.array([dof_index(model, n, d) for n in names for d in dirs])


GRID = np.linspace(1.0, 2000.0, 667)
RAYLEIGH = Damping(rayleigh=(20.0, 2e-7))  # ζ ≈ 0.5 % … 0.9 % over the band
# free-free: α M would also damp the rigid-body modes in the direct method, which the
# modal method keeps undamped, so the free comparison uses the stiffness part only
BETA_ONLY = Damping(rayleigh=(0.0, 6e-7))


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    """95th percentile over frequencies of |a − b|/|b|, on the in-family FRFs (y←y, z←z)."""
    err = []
    for i in range(b.shape[2]):
        for o in range(b.shape[1]):
            if (o - i) % 2 == 0:  # outputs and inputs alternate y, z
                err.append(np.abs(a[:, o, i] - b[:, o, i]) / np.abs(b[:, o, i]))
    return float(np.percentile(np.concatenate(err), 95))


def test_modal_and_direct_agree_free_rayleigh(reference) -> None:
    model, mats, modes = reference
    inp, out = _dofs(model, ["nose"]), _dofs(model, ["nose", "J3", "P2", "flange"])
    d = frf_direct(model, mats, GRID, inp, out, BETA_ONLY).receptance
    m = frf_modal(model, mats, modes, GRID, inp, out, BETA_ONLY).receptance
    assert _rel(m, d) < 5e-3
    # residual flexibility of the modes above 4 kHz improves the agreement
    m0 = frf_modal(model, mats, modes, GRID, inp, out, BETA_ONLY, residual=False).receptance
    assert _rel(m, d) < 0.5 * _rel(m0, d)


@pytest.fixture(scope="module")
def installed():
    case = load_case(CASES / "i4_installed.yaml")
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    return model, assemble(model)


@pytest.fixture(scope="module")
def installed_modes(installed):
    model, _ = installed
    return solve_modes(model, ModalSettings(None, 4000.0), free=False)


def test_direct_equals_refined_sparse_solve(installed) -> None:
    """frf_direct (all undamped modes + Woodbury on the dashpot DOF) = the sparse LU of
    Z(ω) = K(1 + iη) + iω(C + αM + βK) − ω²M refined to its roundoff, at frequencies
    near the mount modes, the crank's first resonances and the band's top."""
    model, mats = installed
    assert mats.C.nnz > 0
    damping = Damping(loss_factor=0.01, rayleigh=(3.0, 1e-7))
    inp, out = _dofs(model, ["nose", "P2"], "yz"), _dofs(model, ["J1", "J3", "P4", "flange"])
    f = np.array([2.0, 18.0, 150.0, 210.0, 700.0, 1500.0, 2000.0])
    h = frf_direct(model, mats, f, inp, out, damping).receptance
    C = mats.C + 3.0 * mats.M + 1e-7 * mats.K
    for k, w in enumerate(2 * np.pi * f):
        ref = _refined(mats, w, C, inp, out, eta=0.01)
        assert np.abs(h[k] - ref).max() <= 1e-8 * np.abs(ref).max()


def _refined(mats, w: float, C, inp: np.ndarray, out: np.ndarray, eta: float = 0.0):
    """Z(ω)⁻¹ at the outputs by a sparse LU with three steps of iterative refinement."""
    from scipy.sparse.linalg import splu

    Z = (mats.K * (1.0 + 1j * eta) - w * w * mats.M + 1j * w * C).tocsc()
    rhs = np.zeros((Z.shape[0], inp.size), complex)
    rhs[inp, np.arange(inp.size)] = 1.0
    lu = splu(Z)
    x = lu.solve(rhs)
    for _ in range(3):
        x = x + lu.solve(rhs - Z @ x)
    return x[out]


def test_direct_at_undamped_resonances_with_dashpots_only(installed) -> None:
    """Dashpots the only damping, at the model's own undamped natural frequencies (and a
    hair beside them), where the spectral form's two Woodbury terms would cancel: the
    same response as the refined sparse solve."""
    from crankfe.core.dynamics.modal import ModalSettings, solve_modes

    model, mats = installed
    modes = solve_modes(model, ModalSettings(n_modes=4), free=False)
    f = np.concatenate([modes.frequencies, modes.frequencies * (1 + 1e-9)])
    inp, out = _dofs(model, ["nose"], "y"), _dofs(model, ["J2", "P3"])
    h = frf_direct(model, mats, f, inp, out, Damping()).receptance
    assert np.all(np.isfinite(h))
    for k, w in enumerate(2 * np.pi * f):
        ref = _refined(mats, w, mats.C, inp, out)
        assert np.abs(h[k] - ref).max() <= 1e-8 * np.abs(ref).max()


def test_reciprocity_direct_with_dashpots(installed) -> None:
    """H_ij = H_ji also for the installed case's non-proportional bearing dashpots."""
    model, mats = installed
    assert mats.C.nnz > 0
    dofs = _dofs(model, ["nose", "J2", "P3"], "yz")
    f = np.array([150.0, 700.0, 1500.0])
    h = frf_direct(model, mats, f, dofs, dofs, Damping(loss_factor=0.01)).receptance
    np.testing.assert_allclose(h, np.transpose(h, (0, 2, 1)), rtol=1e-8, atol=1e-12 * abs(h).max())


def test_modal_and_direct_agree_installed_proportional(installed, installed_modes) -> None:
    """Installed case with the dashpots off and Rayleigh damping: both methods apply."""
    model, mats = installed
    modes = installed_modes
    damping = replace(RAYLEIGH, discrete=False)
    inp, out = _dofs(model, ["P1"], "y"), _dofs(model, ["J1", "J3", "P4"], "yz")
    d = frf_direct(model, mats, GRID[::3], inp, out, damping).receptance
    m = frf_modal(model, mats, modes, GRID[::3], inp, out, damping).receptance
    assert _rel(m, d) < 5e-3


def _skew_body() -> FEModel:
    """A rigid body (one node, 6 DOF) on nine springs, dashpots on one side only: the
    damping couples its modes (non-proportional), every mode elastic."""
    pm = PointMass("m", 0, 3.0, np.diag([0.02, 0.03, 0.04]), np.zeros(3))
    springs = []
    for d in range(3):
        for k, off in enumerate((0.1, -0.1, 0.05)):
            pos = np.roll(np.array([off, 0.0, 0.0]), d + 1)
            stiff, c = (1.0 + 0.3 * k + 0.2 * d) * 1e6, 300.0 if k == 0 else 0.0
            springs.append(Spring(f"s{d}{k}", 0, pos, -1, np.zeros(3), np.eye(3)[d], stiff, c))
    return FEModel(Material(210e9, 0.3, 7850.0), np.zeros((1, 3)), np.zeros((0, 2), int),
                   np.zeros(0, int), np.zeros((0, 3)), (), (), (pm,), tuple(springs),
                   (NamedPoint("A", 0, "measurement"),), planar=False,
                   expected_rigid_modes=0)  # fmt: skip


def test_coupled_modal_damping_is_exact_with_all_modes() -> None:
    from scipy.linalg import eigh

    """With every mode kept, Ψ [diag(d) + iω Ψᵀ C Ψ]⁻¹ Ψᵀ is Z(ω)⁻¹ itself (Ψ square
    and M-orthonormal, from a dense eigh): the coupled modal FRF equals the direct one
    to roundoff, at and between the resonances; the diagonal of Ψᵀ C Ψ alone does not."""
    model = _skew_body()
    mats = assemble(model)
    lam, phi = eigh(mats.K.toarray(), mats.M.toarray())  # all six, M-orthonormal
    mp = MassProperties(3.0, np.zeros(3), np.eye(3))
    zero = np.zeros
    modes = ModalResult(np.sqrt(lam) / (2 * np.pi), phi, ("",) * 6, zero((6, 4)), zero((6, 6)),
                        zero(0), zero((6, 0)), 0.0, mp, False)  # fmt: skip
    f = np.concatenate([modes.frequencies, np.linspace(20.0, 200.0, 7)])
    dofs = np.arange(6)
    damping = Damping(loss_factor=0.01)
    d = frf_direct(model, mats, f, dofs, dofs, damping).receptance
    m = frf_modal(model, mats, modes, f, dofs, dofs, damping, residual=False).receptance
    diag = frf_modal(model, mats, modes, f, dofs, dofs, damping, False, coupled=False)
    assert np.abs(m - d).max() <= 1e-9 * np.abs(d).max()
    assert np.abs(diag.receptance - d).max() > 1e-3 * np.abs(d).max()


def test_coupled_modal_against_direct_at_resonances_with_dashpots(installed, installed_modes):
    """Bundled installed I4, bearing and mount dashpots on, the case's loss factor: at
    every natural frequency below 2 kHz (mount modes 17–32 Hz, crank modes 451–1904 Hz)
    the modal FRF P1 → J1…J5 (modes to 4 kHz, coupled Ψᵀ C Ψ, residual) is within 0.5 %
    of the direct one (relative to the largest journal response of the input), where the
    diagonal of Ψᵀ C Ψ is off by more than 5 %; and the LC3 random acceleration RMS
    at every journal within 0.5 % (issue 10 measured 0.26 % at J3 for LC1)."""
    from crankfe.core.dynamics import loads as ld
    from crankfe.studies.pipeline import crank_info
    from crankfe.studies.response import journal_response

    model, mats = installed
    modes = installed_modes
    case = load_case(CASES / "i4_installed.yaml")
    f = modes.frequencies[modes.frequencies < 2000.0]
    inp, out = _dofs(model, ["P1"], "yz"), _dofs(model, ["J1", "J2", "J3", "J4", "J5"], "yz")
    d = frf_direct(model, mats, f, inp, out, case.damping).receptance
    scale = np.abs(d).max(axis=1)
    for coupled, lo, hi in ((True, 0.0, 5e-3), (False, 5e-2, np.inf)):
        m = frf_modal(model, mats, modes, f, inp, out, case.damping, coupled=coupled).receptance
        err = float((np.abs(m - d).max(axis=1) / scale).max())
        print(f"coupled={coupled}: max error at the resonances {err:.2%}")
        assert lo < err < hi
    loads = replace(case.load_cases, excitation=ld.RandomSpectrum(1.0, 2000.0, 8.0))
    force = ld.force_spectrum(loads.case("LC3"), loads, crank_info(case))
    journals = ("J1", "J2", "J3", "J4", "J5")
    rd = journal_response(model, mats, None, force, case.damping, journals, ("acceleration",))
    rm = journal_response(model, mats, modes, force, case.damping, journals, ("acceleration",))
    err = rm.rms[0, :, 2] / rd.rms[0, :, 2] - 1
    print("LC3 acceleration RMS, modal/direct − 1:", np.round(err * 100, 3), "%")
    assert np.abs(err).max() < 5e-3
