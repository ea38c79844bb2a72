"""Response PSD and RMS against independent references: Miles' equation, Parseval (a
synthesised random time signal), linearity in pressure, LC3 correlation bounds."""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.frf import Damping, dof_index, frf_modal
from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.geometry.geometry import Material
from crankfe.core.model.assembly import assemble
from crankfe.core.model.model import FEModel, NamedPoint, PointMass, Spring
from crankfe.studies.response import cumulative_rms, journal_response, rms, zero_crossing_rate

ROOT = Path(__file__).resolve().parent.parent
JOURNALS = ("J1", "J2", "J3", "J4", "J5")


def _oscillator(m: float, k: float) -> FEModel:
    """A rigid mass on springs: the y mode (k, m) is pure; the other five are 10× stiffer.

    Pairs of springs at ±a keep rotations and translations uncoupled (symmetric layout).
    """
    a, stiff = 0.1, 10.0 * k
    springs = []
    axes = np.eye(3)
    for i in range(3):
        j = (i + 1) % 3  # springs along axis i at offsets ±a along axis j restrain rotation
        for sgn in (1.0, -1.0):
            kk = (k if i == 1 else stiff) / 2
            springs.append(Spring(f"s{i}{sgn:+.0f}", 0, sgn * a * axes[j], -1, np.zeros(3),
                                  axes[i], kk))  # fmt: skip
    inertia = np.eye(3) * m * a**2
    return FEModel(
        material=Material(2e11, 0.3, 7850.0),
        nodes=np.zeros((1, 3)),
        beam_nodes=np.zeros((0, 2), dtype=int),
        beam_section=np.zeros(0, dtype=int),
        beam_orientation=np.zeros((0, 3)),
        sections=(),
        superelements=(),
        point_masses=(PointMass("m", 0, m, inertia, np.zeros(3)),),
        springs=tuple(springs),
        named_points=(NamedPoint("J1", 0, "journal"), NamedPoint("P1", 0, "pin")),
        planar=True,
        expected_rigid_modes=0,
    )


def test_single_mode_white_noise_matches_miles() -> None:
    """x_rms² = π f_n S₀ / (4 ζ k²) (Miles; one-sided S₀ in N²/Hz) for a y force."""
    m, k, zeta, s0 = 2.0, 8.0e5, 0.02, 3.0
    model = _oscillator(m, k)
    mats = assemble(model)
    modes = solve_modes(model, ModalSettings(n_modes=6), free=False)
    fn = math.sqrt(k / m) / (2 * math.pi)
    assert min(abs(modes.frequencies - fn)) < 1e-6 * fn
    spec = ld.RandomSpectrum(f_min=0.01, f_max=60 * fn, df=0.01, level=s0)
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, 1.0)
    force = ld.force_spectrum(lc, ld.LoadSet((lc,), spec), ld.CrankInfo(0.043, (0.0,), (0.0,)))
    damping = Damping(modal_ratio=zeta, discrete=False)
    r = journal_response(model, mats, modes, force, damping, ("J1",), ("displacement",))
    miles = math.sqrt(math.pi * fn * s0 / (4 * zeta * k**2))
    err = r.value("displacement", "J1", "y") / miles - 1
    print(f"Miles: {miles:.6g} m, crankfe {r.value('displacement', 'J1', 'y'):.6g} m, {err:+.2e}")
    assert abs(err) < 2e-3, err
    # Miles in acceleration: a_rms² = (2π f_n)⁴ x_rms² to the same order (narrow band)
    nu0 = float(r.zero_crossing[0, 0, 0])
    assert abs(nu0 / fn - 1) < 0.1


@cache
def _installed():
    """The bundled installed I4 with one brick through the web thickness (web element
    19 mm instead of t/3): the identities checked here hold for any mesh."""
    import dataclasses

    from crankfe.core.model.build import build_model
    from crankfe.io.case import load_case

    case = load_case(ROOT / "cases" / "i4_installed.yaml")
    mesh = dataclasses.replace(case.mesh, web_element_size=0.019)
    model = build_model(case.crankshaft, case.supports, mesh, case.points)
    mats = assemble(model)
    modes = solve_modes(model, ModalSettings(n_modes=None, f_max=4000.0), free=False)
    info = ld.CrankInfo(case.crankshaft.crank_radius,
                        tuple(t.angle for t in case.crankshaft.throws), (0.55,) * 4)  # fmt: skip
    return case, model, mats, modes, info


def _lc_rms(lc: ld.LoadCase, quantity: str = "acceleration", planar: bool = True) -> np.ndarray:
    case, model, mats, modes, info = _installed() if planar else _cross_plane()
    spec = ld.RandomSpectrum(1.0, 2000.0, 1.0)
    force = ld.force_spectrum(lc, ld.LoadSet((lc,), spec), info)
    r = journal_response(model, mats, modes, force, case.damping, JOURNALS, (quantity,))
    return r.rms[0]


@cache
def _cross_plane():
    """The installed I4 with throws at 0/90/270/180°: y and z responses couple."""
    import dataclasses

    from crankfe.core.model.build import build_model

    case, *_ = _installed()
    crank = case.crankshaft
    angles = tuple(math.radians(a) for a in (0, 90, 270, 180))
    throws = tuple(dataclasses.replace(t, angle=a) for t, a in zip(crank.throws, angles))
    crank = dataclasses.replace(crank, throws=throws)
    mesh = dataclasses.replace(case.mesh, web_element_size=0.019)  # as _installed
    model = build_model(crank, case.supports, mesh, case.points)
    modes = solve_modes(model, ModalSettings(n_modes=None, f_max=4000.0), free=False)
    return case, model, assemble(model), modes, ld.CrankInfo(0.043, angles, (0.55,) * 4)


def test_parseval_synthesised_time_signal() -> None:
    """RMS from the PSD = RMS of a seeded Gaussian force record filtered through the FRF.

    White noise of variance S₀ f_s / 2 has the one-sided PSD S₀ up to f_s / 2; it is
    band-limited to 1…2000 Hz and filtered by the crank's accelerance P1:y → J2:y in the
    frequency domain.  Tolerance: 4 × the normalised random error of an RMS estimate,
    ε = 1 / (2 sqrt(B_e T)), B_e = (∫S df)² / ∫S² df (Bendat & Piersol, §8.2).
    """
    _case, model, mats, modes, _ = _installed()
    fs, n, s0 = 8192.0, 2**16, 1.0e4
    rng = np.random.default_rng(20240613)
    noise = rng.normal(0.0, math.sqrt(s0 * fs / 2), n)
    f = np.fft.rfftfreq(n, 1 / fs)
    band = (f >= 1.0) & (f <= 2000.0)
    inp = [dof_index(model, "P1", "uy")]
    out = [dof_index(model, "J2", "uy")]
    h = frf_modal(model, mats, modes, f[band], inp, out, Damping(loss_factor=0.02))
    spec = np.zeros(f.size, dtype=complex)
    spec[band] = np.fft.rfft(noise)[band] * h.accelerance[:, 0, 0]
    x = np.fft.irfft(spec, n)
    rms_time = float(np.sqrt(np.mean(x**2)))
    psd = s0 * np.abs(h.accelerance[:, 0, 0]) ** 2
    rms_psd = float(rms(f[band], psd))
    be = np.trapezoid(psd, f[band]) ** 2 / np.trapezoid(psd**2, f[band])
    eps = 1 / (2 * math.sqrt(be * n / fs))
    print(f"Parseval: time {rms_time:.6g}, PSD {rms_psd:.6g}, error "
          f"{rms_time / rms_psd - 1:+.4f}, statistical error {eps:.4f}")  # fmt: skip
    assert abs(rms_time / rms_psd - 1) < 4 * eps, (rms_time, rms_psd, eps)
    assert eps < 0.02  # the check is sharp enough to catch a factor 2 or √2
    assert 200 < float(zero_crossing_rate(f[band], psd)) < 2000


def test_rms_linear_in_gas_pressure() -> None:
    lc = ld.LoadCase("LC3", "both", 1, 0.086, 50e5)
    double = ld.LoadCase("LC3", "both", 1, 0.086, 100e5)
    np.testing.assert_allclose(_lc_rms(double), 2 * _lc_rms(lc), rtol=1e-10)
    bigger_bore = ld.LoadCase("LC3", "both", 1, 0.086 * math.sqrt(3), 50e5)
    np.testing.assert_allclose(_lc_rms(bigger_bore), 3 * _lc_rms(lc), rtol=1e-10)


@pytest.mark.parametrize("planar", [True, False], ids=["planar", "cross-plane"])
def test_lc3_correlated_vs_uncorrelated_bounds(planar: bool) -> None:
    """Uncorrelated: ψ² = ψ₁² + ψ₂² exactly; correlated: |ψ₁ − ψ₂| ≤ ψ ≤ ψ₁ + ψ₂; and
    the parallelogram law ψ(+)² + ψ(−)² = 2 ψ_unc² for lateral factors ±1.  For the planar
    I4 the in-plane (y) and out-plane (z) responses decouple, so correlation cannot matter;
    for a cross-plane crank it must."""
    p, d, q = 60e5, 0.086, "bearing_force"
    r1 = _lc_rms(ld.LoadCase("LC1", "vertical", 1, d, p), q, planar)
    r2 = _lc_rms(ld.LoadCase("LC2", "lateral", 1, d, p), q, planar)
    unc = _lc_rms(ld.LoadCase("LC3", "both", 1, d, p, correlated=False), q, planar)
    plus = _lc_rms(ld.LoadCase("LC3", "both", 1, d, p), q, planar)
    minus = _lc_rms(ld.LoadCase("LC3", "both", 1, d, p, -1.0), q, planar)
    for c in (0, 1):  # y, z
        np.testing.assert_allclose(unc[:, c] ** 2, r1[:, c] ** 2 + r2[:, c] ** 2, rtol=1e-9)
        assert np.all(plus[:, c] <= r1[:, c] + r2[:, c] + 1e-9 * plus[:, c])
        assert np.all(plus[:, c] >= np.abs(r1[:, c] - r2[:, c]) - 1e-9 * plus[:, c])
        np.testing.assert_allclose(plus[:, c] ** 2 + minus[:, c] ** 2, 2 * unc[:, c] ** 2,
                                   rtol=1e-9)  # fmt: skip
    effect = np.max(np.abs(plus[:, :2] / unc[:, :2] - 1))
    assert (effect < 1e-6) if planar else (effect > 1e-2), effect


def _trace(n: int = 720, order: float = 1.0, mean: float = 20e5, amp: float = 10e5):
    theta = np.arange(n) * 720.0 / n
    return tuple(theta), tuple(mean + amp * np.cos(2 * math.pi * order * theta / 360.0))


def test_harmonic_single_order_line_rms_and_rpm_exact() -> None:
    """A trace p = p̄ + A cos(o θ) gives one line at o·rpm/60 Hz (3000 rpm: exactly 50 Hz
    per order); its RMS equals |H(f)| F / √2 with F = π D² A / 4 from a direct FRF."""
    case, model, mats, _modes, info = _installed()
    angles, p = _trace(order=1.5)
    exc = ld.HarmonicExcitation(3000.0, angles, p, max_order=4, cylinders=(1,))
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, max(p))
    force = ld.force_spectrum(lc, ld.LoadSet((lc,), exc), info)
    assert exc.frequency == 50.0 and force.frequencies[2] == 75.0
    amps = np.abs(force.amplitudes[:, 0])
    big = ld.gas_force(0.086, 10e5)
    np.testing.assert_allclose(amps[2], big, rtol=1e-9)
    assert np.all(np.delete(amps, 2) < 1e-9 * big)
    r = journal_response(model, mats, None, force, case.damping, ("J2",), ("displacement",))
    from crankfe.core.dynamics.frf import frf_direct

    h = frf_direct(model, mats, np.array([75.0]), [dof_index(model, "P1", "uy")],
                   [dof_index(model, "J2", "uy")], case.damping)  # fmt: skip
    expect = abs(h.receptance[0, 0, 0]) * big / math.sqrt(2)
    assert abs(r.value("displacement", "J2", "y") / expect - 1) < 1e-9


def test_gas_lines_of_an_i4_add_up_at_order_two() -> None:
    """I4 firing 1-3-4-2 at 180° intervals: the gas-force lines of all four cylinders are
    in phase at engine orders 2, 4 … and alternate (1, −1, −1, 1 for cylinders 1…4) at
    order 1.  Reference: the shift theorem of Fourier series — p(θ − φ) has the order-o
    coefficient c_o e^{−i o φ}; with φ = 0, 540, 180, 360° for cylinders 1…4, e^{−2iφ} = 1
    and e^{−iφ} = (1, −1, −1, 1)."""
    _case, _model, _mats, _modes, info = _installed()
    theta = np.arange(720) * 1.0
    p = 20e5 + 10e5 * np.cos(np.radians(theta)) + 5e5 * np.cos(2 * np.radians(theta))
    exc = ld.HarmonicExcitation(3000.0, tuple(theta), tuple(p), max_order=2)
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, float(p.max()))
    force = ld.force_spectrum(lc, ld.LoadSet((lc,), exc), info)
    cols = [force.inputs.index((f"P{c}", "uy")) for c in (1, 2, 3, 4)]
    k1 = int(np.argmin(np.abs(force.orders - 1.0)))
    k2 = int(np.argmin(np.abs(force.orders - 2.0)))
    f1 = force.amplitudes[k1, cols]
    f2 = force.amplitudes[k2, cols]
    np.testing.assert_allclose(f2, f2[0], rtol=1e-9)
    np.testing.assert_allclose(f1, f1[0] * np.array([1, -1, -1, 1]), rtol=1e-9)
    assert abs(f2[0]) > 0 and abs(f1[0]) > 0


def test_firing_phases_match_throws_and_reject_wrong_order() -> None:
    angles, p = _trace()
    throws = tuple(math.radians(a) for a in (0, 180, 180, 0))
    exc = ld.HarmonicExcitation(2000.0, angles, p)
    np.testing.assert_allclose(ld.firing_phases(exc, throws), [0, 540, 180, 360])
    bad = ld.HarmonicExcitation(2000.0, angles, p, firing_order=(1, 2, 3, 4))
    with pytest.raises(ld.LoadError, match="does not fit the throws"):
        ld.firing_phases(bad, throws)


def test_gas_force_and_describing_function_level() -> None:
    """F = π D² P / 4 by hand: D = 86 mm, P = 60 bar → 34 852.83 N; flat level keeps the
    mean square of a sinusoid of amplitude F, F²/2."""
    assert abs(ld.gas_force(0.086, 60e5) - math.pi * 0.086**2 * 60e5 / 4) < 1e-9
    assert abs(ld.gas_force(0.086, 60e5) - 34852.83) < 0.01
    spec = ld.RandomSpectrum(10.0, 1010.0, 0.5)
    s = spec.psd(1000.0)
    assert abs(np.trapezoid(s, spec.frequencies()) - 0.5e6) < 1e-6
    tab = ld.RandomSpectrum(10.0, 1010.0, 0.5, table=((10.0, 1.0), (100.0, 10.0), (1010.0, 0.1)))
    assert abs(np.trapezoid(tab.psd(1000.0), tab.frequencies()) - 0.5e6) < 1e-6


def test_cumulative_rms_is_the_running_integral() -> None:
    """sqrt(∫_{f0}^{f} S df) in closed form for a PSD linear in f on an uneven grid (the
    trapezoidal rule is exact there): S = a + b f gives a (f − f0) + b (f² − f0²)/2; the
    last value is :func:`rms`; a trailing axis (journals) is integrated column by column."""
    f = np.sort(np.random.default_rng(3).uniform(1.0, 2000.0, 300))
    a, b = np.array([2.0, 0.5]), np.array([1e-3, 4e-3])
    S = a + b * f[:, None]
    exact = np.sqrt(a * (f[:, None] - f[0]) + 0.5 * b * (f[:, None] ** 2 - f[0] ** 2))
    got = cumulative_rms(f, S)
    assert got.shape == S.shape and np.all(got[0] == 0.0)
    assert np.allclose(got, exact, rtol=1e-12, atol=0)
    assert np.allclose(got[-1], rms(f, S), rtol=1e-14, atol=0)
