"""Inertia forces from the exact slider-crank kinematics (issue 24, item 2).

References: the piston position x(θ) = r cos θ + l √(1 − λ² sin² θ) (Heywood, *Internal
Combustion Engine Fundamentals*, 1988, eq. 2.4) and the binomial series of its
acceleration harmonics, −x''/r = cos θ + A₂ cos 2θ + A₄ cos 4θ + A₆ cos 6θ + …,
A₂ = λ + λ³/4 + 15λ⁵/128 + 35λ⁷/512, A₄ = −(λ³/4 + 3λ⁵/16 + 35λ⁷/256),
A₆ = 9λ⁵/128 + 45λ⁷/512, A₈ = −5λ⁷/256 + O(λ⁹) (the series tabulated to λ⁵ in C. F.
Taylor, *The Internal-Combustion Engine in Theory and Practice*, vol. 2, ch. 8; to λ in
Den Hartog, *Mechanical Vibrations*, §5.3).  Independent of the FFT: scipy's adaptive
quadrature of the Fourier integral, and a finite-difference second derivative of x(θ).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.inertia import acceleration_orders, piston_acceleration

LAM = 0.043 / 0.143  # cases/i4_runup.yaml: r = 43 mm, l = 143 mm, λ = 0.3007


def _series(lam: float) -> dict[int, float]:
    """A_k to λ⁷ (module docstring)."""
    return {
        1: 1.0,
        2: lam + lam**3 / 4 + 15 * lam**5 / 128 + 35 * lam**7 / 512,
        4: -(lam**3 / 4 + 3 * lam**5 / 16 + 35 * lam**7 / 256),
        6: 9 * lam**5 / 128 + 45 * lam**7 / 512,
        8: -5 * lam**7 / 256,
    }


@pytest.mark.parametrize("lam", [0.02, 0.05, 0.1, 0.2, LAM])
def test_orders_match_the_binomial_series_to_lambda_7(lam: float) -> None:
    """The FFT coefficients equal the series through λ⁷; what is left is O(λ⁹): below
    0.15 λ⁹ on every order (measured at most 0.103 λ⁹ at λ ≤ 0.2, on A₄), so a wrong λ⁷
    coefficient (≥ 1/512 λ⁷) or a missing order fails.  Odd orders above 1 vanish (x
    depends on sin² θ)."""
    a = acceleration_orders(lam, 9)
    for k, value in _series(lam).items():
        assert abs(a[k] - value) <= 0.15 * lam**9 + 1e-15, (k, a[k], value)
    assert np.abs(a[[0, 3, 5, 7, 9]]).max() < 1e-15


@pytest.mark.filterwarnings("ignore:The occurrence of roundoff error")  # quad at 1e-14
def test_orders_match_an_independent_quadrature() -> None:
    """A_k = (1/π) ∫₀^{2π} (−x''/r) cos kθ dθ by adaptive quadrature (scipy.integrate.quad)
    agrees with the FFT to 1e-13 at the i4_runup's λ, orders 1 … 12."""
    from scipy.integrate import quad

    a = acceleration_orders(LAM, 12)
    for k in range(1, 13):
        ref = quad(lambda t, k=k: piston_acceleration(LAM, t) * math.cos(k * t), 0.0,
                   2 * math.pi, limit=400, epsabs=1e-14)[0] / math.pi  # fmt: skip
        assert abs(a[k] - ref) < 1e-13, (k, a[k], ref)


def test_closed_form_acceleration_is_the_second_derivative_of_the_position() -> None:
    """−x''(θ)/r of the module equals a central second difference of x(θ) = r cos θ +
    l √(1 − λ² sin² θ) (step 2e-4 rad: truncation ~1e-8, round-off ~1e-7)."""
    r, ell = 0.043, 0.143
    th = np.linspace(0.0, 2 * math.pi, 97)
    h = 2e-4

    def x(t: np.ndarray) -> np.ndarray:
        return r * np.cos(t) + ell * np.sqrt(1 - (r / ell) ** 2 * np.sin(t) ** 2)

    fd = -(x(th + h) - 2 * x(th) + x(th - h)) / h**2 / r
    np.testing.assert_allclose(piston_acceleration(r / ell, th), fd, atol=5e-7)


def test_the_issues_numbers() -> None:
    """Issue 24: at λ = 0.3007 the coefficients are 1, 0.3078 and −0.0073 (order 4).
    Computed: 1, 0.307801, −0.007291; A₂ is 2.36 % above λ (the issue's "2.3 %" is that
    figure truncated)."""
    a = acceleration_orders(LAM, 4)
    assert round(LAM, 4) == 0.3007
    assert a[1] == pytest.approx(1.0, abs=1e-15)
    assert round(a[2], 4) == 0.3078 and round(a[4], 4) == -0.0073
    assert 100 * (a[2] / LAM - 1) == pytest.approx(2.36, abs=0.005)


def test_spectrum_has_every_even_inertia_order(tmp_path: Path) -> None:
    """Zero gas pressure, an I4 (1-3-4-2): every even order's line along y at each pin is
    m_r r ω² A_k (the four cylinders in phase for even orders), orders 4, 6, 8 too, not
    only 1 and 2 (to the series' O(λ⁹)); odd orders above 1 and half orders carry nothing."""
    th = tuple(np.arange(0.0, 720.0, 2.0))
    exc = ld.HarmonicExcitation(3000.0, th, tuple(np.full(len(th), 1e5)), max_order=8.0,
                                inertia=ld.InertiaForces(0.143))  # fmt: skip
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, 0.0)
    throws = tuple(math.radians(a) for a in (0.0, 180.0, 180.0, 0.0))
    f = ld.force_spectrum(lc, ld.LoadSet((lc,), exc), ld.CrankInfo(0.043, throws, (0.55,) * 4))
    w2 = (2 * math.pi * 50.0) ** 2
    expect = _series(LAM)
    for k, o in enumerate(f.orders):
        col = [f.inputs.index((f"P{c}", "uy")) for c in range(1, 5)]
        line = f.amplitudes[k, col]
        if o in (2.0, 4.0, 6.0, 8.0):
            scale = 0.55 * 0.043 * w2  # the series' O(λ⁹) remainder as in the test above
            np.testing.assert_allclose(line.real, scale * expect[int(o)], rtol=0,
                                       atol=scale * 0.15 * LAM**9)  # fmt: skip
            assert np.abs(line.imag).max() < 1e-9 * np.abs(line).max()
        elif o != 1.0:
            assert np.abs(line).max() < 1e-9
