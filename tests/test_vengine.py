"""V engines with shared pins (issue 10, item 6).  A V at bank angle 0 is the inline
engine with two cylinders per pin (their loads add, the reciprocating masses double);
the reciprocating mass of two pistons on axes e± = (cos α, ±sin α) is
m (e₊e₊ᵀ + e₋e₋ᵀ) (kinetic energy ½ m (e·u̇)² per piston); a V's firing order is checked
against throws and banks (TDC of cylinder c at θ ≡ γ_c − a_c); and the V's gas loads
with their reactions leave the free engine's rigid-body modes unloaded (Newton)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from _coarse_engine import coarse_engine
from test_gasloads import _rigid_vectors

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.frf import dof_index
from crankfe.core.model.build import _reciprocating_parts
from crankfe.studies.pipeline import crank_info

THROWS = tuple(math.radians(a) for a in (0.0, 180.0, 180.0, 0.0))
INLINE = (0.0, 180.0, 540.0, 360.0)  # the I4's 1-3-4-2, φ ≡ −a (mod 360)


def _trace() -> tuple[tuple[float, ...], tuple[float, ...]]:
    th = np.arange(0.0, 720.0, 2.0)
    return tuple(th), tuple(1e5 + 60e5 * np.exp(-(((th - 370.0) / 30.0) ** 2)))


def _spectrum(bank: float | None, phases: tuple[float, ...]) -> ld.ForceSpectrum:
    """LC3, gas + inertia forces, block reactions, conrod side thrust."""
    th, p = _trace()
    inertia = ld.InertiaForces(0.143, rotating_mass=0.4)
    exc = ld.HarmonicExcitation(3000.0, th, p, max_order=6.0, phases=phases, inertia=inertia)
    lc = ld.LoadCase("LC3", "both", 1, 0.086, max(p))
    info = ld.CrankInfo(0.043, THROWS, (0.55,) * 4, (0.05, 0.15, 0.25, 0.35), (0.2, 0.1, 0.0),
                        bank)  # fmt: skip
    return ld.force_spectrum(lc, ld.LoadSet((lc,), exc, conrod_length=0.143), info)


def test_bank_angle_zero_is_the_inline_engine_with_two_cylinders_per_pin() -> None:
    """Cylinders 2t − 1 and 2t of a 0° V on pin t fire at φ_t and φ_t + 360°: every
    line on every input (pins and block) is the sum of two inline engines' lines."""
    v_phases = tuple(p for ph in INLINE for p in (ph, ph + 360.0))
    v = _spectrum(0.0, v_phases)
    a = _spectrum(None, INLINE)
    b = _spectrum(None, tuple(ph + 360.0 for ph in INLINE))
    assert set(v.inputs) == set(a.inputs) == set(b.inputs)
    for k, inp in enumerate(v.inputs):
        both = a.amplitudes[:, a.inputs.index(inp)] + b.amplitudes[:, b.inputs.index(inp)]
        np.testing.assert_allclose(v.amplitudes[:, k], both, rtol=1e-12,
                                   atol=1e-9 * np.abs(v.amplitudes).max())  # fmt: skip


@pytest.mark.parametrize("bank_deg", [0.0, 60.0, 90.0, 120.0])
def test_reciprocating_masses_of_a_v(bank_deg: float) -> None:
    """m (e₊e₊ᵀ + e₋e₋ᵀ) is diagonal in (y, z): 2m cos²α, 2m sin²α (bank 0: 2m in y)."""
    m, alpha = 0.55, math.radians(bank_deg) / 2
    e = [np.array([math.cos(alpha), s * math.sin(alpha)]) for s in (1.0, -1.0)]
    expected = m * sum(np.outer(v, v) for v in e)
    got = np.zeros((2, 2))
    for _, mass, d in _reciprocating_parts(math.radians(bank_deg), m, 0):
        got[d - 1, d - 1] += mass
    np.testing.assert_allclose(got, expected, atol=1e-15)
    assert _reciprocating_parts(None, m, 0) == [("reciprocating1", m, 1)]


def test_v8_firing_order_is_checked_against_throws_and_banks() -> None:
    """Cross-plane V8 (throws 0/90/270/180°, 90° banks): 1-8-4-3-6-5-7-2 fires every
    cylinder at its own TDC (γ − a mod 360); swapping two cylinders does not."""
    th, p = _trace()
    throws = tuple(math.radians(a) for a in (0.0, 90.0, 270.0, 180.0))
    good = ld.HarmonicExcitation(3000.0, th, p, firing_order=(1, 8, 4, 3, 6, 5, 7, 2))
    phases = ld.firing_phases(good, throws, math.pi / 2)
    for (pin, gamma), ph in zip(ld.cylinder_layout(throws, math.pi / 2), phases):
        miss = (ph - math.degrees(gamma - throws[pin - 1])) % 360.0
        assert min(miss, 360.0 - miss) < 1e-9
    assert np.allclose(np.sort(phases % 720.0) - phases.min(), 90.0 * np.arange(8))
    bad = dataclasses.replace(good, firing_order=(1, 2, 4, 3, 6, 5, 7, 8))
    with pytest.raises(ld.LoadError, match="does not fit the throws"):
        ld.firing_phases(bad, throws, math.pi / 2)


def test_v_gas_loads_leave_the_free_engine_unloaded() -> None:
    """90° V on the free engine (zero mounts): ψᵀ f = 0 for the six rigid-body vectors at
    every line (gas force along each bank's axis, side thrust, reactions); the check
    fails without the reactions."""
    case, model, _ = coarse_engine()
    psi = _rigid_vectors(model)
    th, p = _trace()
    exc = ld.HarmonicExcitation(3000.0, th, p, max_order=6.0)  # the derived firing order
    lc = ld.LoadCase("LC3", "both", 1, 0.086, max(p))
    loads = ld.LoadSet((lc,), exc, conrod_length=0.143)
    info = dataclasses.replace(crank_info(case), bank_angle=math.pi / 2)
    for internal in (True, False):
        force = ld.force_spectrum(lc, loads, info if internal else
                                  dataclasses.replace(info, block_cg=None))  # fmt: skip
        f = np.zeros((force.orders.size, model.n_dof), dtype=complex)
        for k, (pt, d) in enumerate(force.inputs):
            f[:, dof_index(model, pt, d)] += force.amplitudes[:, k]
        ratio = np.abs(f @ psi).max() / np.abs(f).max()
        assert (ratio < 1e-12) if internal else (ratio > 1e-2)


@pytest.mark.parametrize(
    ("section", "message"),
    [("engine: {layout: V}\n", "bank_angle"), ("engine: {bank_angle: 90 deg}\n", "layout: V"),
     ("engine: {layout: W, bank_angle: 90 deg}\n", "engine.layout")],
)  # fmt: skip
def test_bad_engine_section_is_one_error(tmp_path, section: str, message: str) -> None:
    """A V without its bank angle, a bank angle inline, an unknown layout: CaseErrors
    naming the engine section."""
    from pathlib import Path

    from crankfe.io.case import CaseError, load_case

    ref = Path(__file__).resolve().parent.parent / "cases" / "i4_reference.yaml"
    path = tmp_path / "c.yaml"
    path.write_text(ref.read_text(encoding="utf-8") + "\n" + section, encoding="utf-8")
    with pytest.raises(CaseError, match=message) as err:
        load_case(path)
    assert "engine" in str(err.value) and "\n" not in str(err.value)
