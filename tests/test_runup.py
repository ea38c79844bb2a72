"""Run-up (issue 10, item 5) against closed forms: a single-mode oscillator driven by one
pressure order and by the inertia forces ∝ ω², the order cut's resonance at the Campbell
crossing rpm_c = 60 f_n / k (Den Hartog, *Mechanical Vibrations*, §5.9; the hysteretic
receptance 1/(k(1 + iη) − ω² m) peaks exactly at ω_n, Ewins §2.2); and the run-up at one
speed equal to ``crankfe firing``'s harmonic response there."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from _coarse_engine import coarse_engine
from test_response_physics import _oscillator

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.campbell import critical_speeds
from crankfe.core.dynamics.frf import Damping
from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.model.assembly import assemble
from crankfe.studies import runup as ru
from crankfe.studies.pipeline import crank_info
from crankfe.studies.response import journal_observation, journal_response

M, K, ETA, BORE = 2.0, 8.0e5, 0.02, 0.086


def _sdof_runup(exc: ld.HarmonicExcitation, gas: float, rpm: np.ndarray) -> np.ndarray:
    """Displacement mean squares (n_rpm, n_orders) at J1:y of the oscillator."""
    model = _oscillator(M, K)
    mats = assemble(model)
    modes = solve_modes(model, ModalSettings(n_modes=6), free=False)
    lc = ld.LoadCase("LCv", "vertical", 1, BORE, gas)
    loads = ld.LoadSet((lc,), exc)
    obs = [journal_observation(model, "displacement", ("J1",))]
    crank = ld.CrankInfo(0.043, (0.0,), (0.3,))
    orders, ms = ru._mean_squares(model, mats, modes, Damping(loss_factor=ETA), (lc,), loads,
                                  crank, rpm, obs, obs[0].dofs)  # fmt: skip
    return orders, ms[0][:, 0].reshape(rpm.size, orders.size)


def test_one_pressure_order_matches_the_oscillator_closed_form() -> None:
    """p = p̄ + p₁ cos(3θ/2) (order 1.5 only): X = (π D²/4) p₁ / (k(1 + iη) − ω² m) at
    ω = 2π · 1.5 · rpm/60, and its order cut peaks at the crossing 60 f_n / 1.5."""
    th = np.arange(0.0, 720.0, 2.0)
    p = 10e5 + 30e5 * np.cos(np.radians(1.5 * th))
    exc = ld.HarmonicExcitation(3000.0, tuple(th), tuple(p), max_order=3.0, cylinders=(1,),
                                phases=(0.0,))  # fmt: skip
    fn = math.sqrt(K / M) / (2 * math.pi)
    rpm = np.linspace(0.5, 1.5, 401) * 60 * fn / 1.5
    orders, ms = _sdof_runup(exc, max(p), rpm)
    w = 2 * np.pi * 1.5 * rpm / 60
    x = math.pi * BORE**2 / 4 * 30e5 / np.abs(K * (1 + 1j * ETA) - w**2 * M)
    k = list(orders).index(1.5)
    np.testing.assert_allclose(np.sqrt(2 * ms[:, k]), x, rtol=1e-9)
    others = np.delete(ms, k, axis=1)
    assert others.max() < 1e-20 * ms[:, k].max()
    crit = critical_speeds(np.array([fn]), ("y",), orders, (rpm[0], rpm[-1]))
    mine = [c for c in crit if c.order == 1.5]
    assert len(mine) == 1 and abs(mine[0].rpm / (60 * fn / 1.5) - 1) < 1e-12
    step = rpm[1] - rpm[0]
    assert abs(rpm[int(np.argmax(ms[:, k]))] - mine[0].rpm) <= step / 2 + 1e-9


def test_inertia_forces_grow_as_omega_squared() -> None:
    """Zero gas pressure: order 1 is (m_r + m_o) r ω² and order 2 m_r r ω² A₂ along y, so
    X_1 = (m_r + m_o) r ω² |H(ω)|, X_2 = m_r r A₂ ω² |H(2ω)| at every speed; A₂ the exact
    slider-crank coefficient, here its binomial series λ + λ³/4 + 15λ⁵/128 + 35λ⁷/512
    (remainder ~1e-6 relative at λ = 0.3; tests/test_inertia_orders.py)."""
    th = np.arange(0.0, 720.0, 2.0)
    inertia = ld.InertiaForces(conrod_length=0.143, rotating_mass=0.4)
    exc = ld.HarmonicExcitation(3000.0, tuple(th), tuple(np.ones_like(th)), max_order=2.0,
                                cylinders=(1,), phases=(0.0,), inertia=inertia)  # fmt: skip
    rpm = np.array([600.0, 1500.0, 2700.0, 4100.0])
    orders, ms = _sdof_runup(exc, 0.0, rpm)
    w = 2 * np.pi * rpm / 60
    r, lam = 0.043, 0.043 / 0.143
    x1 = (0.3 + 0.4) * r * w**2 / np.abs(K * (1 + 1j * ETA) - w**2 * M)
    a2 = lam + lam**3 / 4 + 15 * lam**5 / 128 + 35 * lam**7 / 512
    x2 = 0.3 * r * a2 * w**2 / np.abs(K * (1 + 1j * ETA) - (2 * w) ** 2 * M)
    np.testing.assert_allclose(np.sqrt(2 * ms[:, list(orders).index(1.0)]), x1, rtol=1e-9)
    np.testing.assert_allclose(np.sqrt(2 * ms[:, list(orders).index(2.0)]), x2, rtol=1e-5)


def test_runup_at_one_speed_equals_the_firing_response() -> None:
    """Bundled installed I4 (coarse webs, bearings to ground), LC3 with gas reactions,
    side thrust from the conrod and inertia forces: the run-up's RMS at 3000 rpm, every
    quantity and journal, is the firing study's harmonic response at 3000 rpm."""
    case, model, mats = coarse_engine(block=False)
    th = np.arange(0.0, 720.0, 4.0)
    p = 1e5 + 60e5 * np.exp(-(((th - 370.0) / 30.0) ** 2))
    inertia = ld.InertiaForces(conrod_length=0.143, rotating_mass=0.4)
    exc = ld.HarmonicExcitation(3000.0, tuple(th), tuple(p), max_order=6.0, inertia=inertia)
    loads = dataclasses.replace(case.load_cases, excitation=exc,
                                runup=ld.Runup(2000.0, 4000.0, 500.0, "LC3"))  # fmt: skip
    case = dataclasses.replace(case, load_cases=loads, damping=Damping(loss_factor=0.02))
    modes = ru.runup_modes(model, loads, case.free)
    study = ru.run_runup(case, model, mats, modes)
    force = ld.force_spectrum(loads.case("LC3"), loads, crank_info(case))
    firing = journal_response(model, mats, modes, force, case.damping, study.journals,
                              study.quantities)  # fmt: skip
    at = list(study.rpm).index(3000.0)
    np.testing.assert_allclose(study.rms[:, at], firing.rms, rtol=1e-9)
    assert study.excitation.startswith("pressure trace at every speed")
