"""Gyroscopic effects (``runup.gyroscopic: true``): speed-dependent natural frequencies,
forward and backward whirl, critical speeds on them — against closed forms.

References: a rigid disk (polar inertia I_p, diametral I_d) on a massless shaft whose
tilt stiffness is k_θ, spinning at Ω: its tilt mode whirls forward at
ω_F = a + sqrt(a² + k_θ/I_d) and backward at ω_B = −a + sqrt(a² + k_θ/I_d), a = I_p Ω/(2 I_d),
the roots of ω² ∓ (I_p/I_d) Ω ω − k_θ/I_d = 0 (G. Genta, *Dynamics of Rotating Systems*,
2005, the Jeffcott rotor with a gyroscopic disk; M. I. Friswell et al., *Dynamics of
Rotating Machines*, 2010, rigid rotors); its
translation (the Jeffcott mode of a centred disk) does not depend on Ω.  A centred disk
on a simply supported massless Euler–Bernoulli shaft of length L: k = 48 EI/L³ in
translation, k_θ = 12 EI/L in tilt (Roark, *Formulas for Stress and Strain*, table 8.1).
A simply supported spinning Rayleigh beam (rotary inertia, no shear), mode n, κ = nπ/L:
(ρA + ρI κ²) ω² ∓ ρ I_p Ω κ² ω − EI κ⁴ = 0, I_p = 2I (Friswell et al., the spinning
Rayleigh beam; the disk's equation with I_d → ρI κ², I_p → ρ I_p κ², k_θ → EI κ⁴).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics.gyroscopic import (
    gyroscopic_matrix,
    whirl_campbell,
    whirl_critical_speeds,
    whirl_modes,
)
from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.sections import round_section
from crankfe.core.model.model import FEModel, PointMass, Spring

ROOT = Path(__file__).resolve().parent.parent
LIGHT = Material(210e9, 0.3, 1e-6)  # a massless shaft, to round-off
IP, ID, MASS = 0.08, 0.045, 12.0  # a flywheel-like disk


def _closed_form(k_theta: float, spin: float) -> tuple[float, float]:
    """(ω_B, ω_F) [rad/s] of the tilt mode at spin speed Ω [rad/s]."""
    a = IP * spin / (2 * ID)
    root = math.sqrt(a * a + k_theta / ID)
    return root - a, root + a


def _grounded(node: int, at: np.ndarray, k: float, directions: str) -> list[Spring]:
    """Grounded springs of stiffness k at ``node`` in the given directions."""
    axes = {"x": [1.0, 0, 0], "y": [0, 1.0, 0], "z": [0, 0, 1.0]}
    return [Spring(f"s{node}{d}", node, at, -1, np.zeros(3), np.array(axes[d]), k)
            for d in directions]  # fmt: skip


def _disk_on_springs(k_theta: float) -> FEModel:
    """The disk on one node, held by grounded springs: x-springs at (0, ±a, 0) and
    (0, 0, ±a) give θz and θy the tilt stiffness 2 k a² = k_θ each, y- and z-springs at
    (0, 0, ±a) and (0, ±a, 0) hold the translations and the spin."""
    a = 0.1
    k = k_theta / (2 * a * a)
    springs = []
    for off in ((0, a, 0), (0, -a, 0), (0, 0, a), (0, 0, -a)):
        springs += _grounded(0, np.array(off, float), k, "x")
    for off in ((0, 0, a), (0, 0, -a)):
        springs += _grounded(0, np.array(off, float), k, "y")
    for off in ((0, a, 0), (0, -a, 0)):
        springs += _grounded(0, np.array(off, float), k, "z")
    disk = PointMass("disk", 0, MASS, np.diag([IP, ID, ID]), np.zeros(3))
    return FEModel(LIGHT, np.zeros((1, 3)), np.zeros((0, 2), int), np.zeros(0, int),
                   np.zeros((0, 3)), (), (), (disk,), tuple(springs), (), planar=True,
                   expected_rigid_modes=0)  # fmt: skip


@pytest.mark.parametrize("rpm", [0.0, 3000.0, 12000.0, 40000.0])
def test_disk_tilt_whirls_forward_and_backward(rpm: float) -> None:
    """The disk's tilt pair splits as the closed form says (to 1e-9), the lower
    backward, the upper forward; its translations and spin do not move with speed."""
    k_theta = 2.0e5
    model = _disk_on_springs(k_theta)
    modes = solve_modes(model, ModalSettings(n_modes=None, f_max=1e6), free=False)
    spin = 2 * math.pi * rpm / 60
    f, whirl = whirl_modes(2 * math.pi * modes.frequencies, modes.shapes,
                           gyroscopic_matrix(model), spin, model)  # fmt: skip
    wb, wf = _closed_form(k_theta, spin)
    tilt = math.sqrt(k_theta / ID) / (2 * math.pi)
    fb, ff = wb / (2 * math.pi), wf / (2 * math.pi)
    ib = int(np.argmin(np.abs(f - fb)))
    gap = np.abs(f - ff)
    gap[ib] = np.inf  # two distinct modes, also when they coincide at rest
    jf = int(np.argmin(gap))
    assert f[ib] == pytest.approx(fb, rel=1e-9)
    assert f[jf] == pytest.approx(ff, rel=1e-9)
    if rpm > 0:
        assert whirl[ib] == -1 and whirl[jf] == 1
    others = np.delete(f, [ib, jf])
    fixed = np.delete(modes.frequencies, np.flatnonzero(np.isclose(modes.frequencies, tilt)))
    np.testing.assert_allclose(np.sort(others), np.sort(fixed), rtol=1e-9)


def _centred_disk(length: float, d: float, n_el: int) -> FEModel:
    """The disk at the middle of a massless Euler–Bernoulli shaft (shear stiffness made
    huge) on simple supports: y, z springs at both ends, x and the spin held at one."""
    sec = replace(round_section("shaft", d, LIGHT.nu), ky=1e9, kz=1e9)
    x = np.linspace(0, length, 2 * n_el + 1)
    nodes = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    beams = np.array([(i, i + 1) for i in range(2 * n_el)])
    big = 1e12
    springs = _grounded(0, np.zeros(3), big, "xyz") + _grounded(2 * n_el, np.zeros(3), big, "yz")
    for z in (0.1, -0.1):  # the spin held by a pair of y-springs off the axis
        springs += _grounded(0, np.array([0, 0, z]), big, "y")
    disk = PointMass("disk", n_el, MASS, np.diag([IP, ID, ID]), np.zeros(3))
    orient = np.tile([0, 1.0, 0], (len(beams), 1))
    return FEModel(LIGHT, nodes, beams, np.zeros(len(beams), int), orient, (sec,), (), (disk,),
                   tuple(springs), (), planar=True, expected_rigid_modes=0)  # fmt: skip


def test_centred_disk_on_a_massless_shaft() -> None:
    """Jeffcott with gyroscopics: the centred disk's translation at sqrt(48 EI/(m L³))
    at every speed, its tilt splitting into the backward and forward whirl of the
    closed form with k_θ = 12 EI/L (to 1e-5: the supports of 1e12 N/m against the
    shaft's 48 EI/L³ = 1.4e7 N/m, and its 1e-6 kg/m³ of mass); the
    Campbell diagram's crossing with engine order 1 on the forward curve lies where
    ω_F(Ω) = Ω, i.e. Ω² = k_θ/(I_d − I_p) when I_d > I_p — here I_p > I_d, so the
    forward tilt never meets order 1 and the backward one does at Ω² = k_θ/(I_d + I_p)."""
    L, d = 0.6, 0.05
    model = _centred_disk(L, d, 4)
    EI = LIGHT.E * math.pi * d**4 / 64
    modes = solve_modes(model, ModalSettings(n_modes=6), free=False)
    kt = 12 * EI / L
    trans = math.sqrt(48 * EI / L**3 / MASS) / (2 * math.pi)
    rpm = np.linspace(0.0, 60000.0, 121)
    c = whirl_campbell(model, modes.frequencies, modes.shapes, rpm)
    for n, f in zip(rpm, c.frequencies):
        wb, wf = _closed_form(kt, 2 * math.pi * n / 60)
        for target in (wb, wf):
            assert np.min(np.abs(f / (target / (2 * math.pi)) - 1)) < 1e-5
        assert np.sum(np.abs(f / trans - 1) < 1e-5) == 2  # both translations, unmoved
    crit = [x for x in whirl_critical_speeds(c, np.array([1.0])) if x.family != "no whirl"]
    back = [x for x in crit if x.family == "backward"]
    expect = 60 * math.sqrt(kt / (ID + IP)) / (2 * math.pi)
    assert any(abs(x.rpm / expect - 1) < 2e-3 for x in back), (expect, back)
    assert not any(x.family == "forward" and abs(x.frequency - trans) > 1 for x in crit)


def test_spinning_rayleigh_beam() -> None:
    """The lumped gyroscopic matrix of the beams (ρ I_p L per element, half to each
    node): the first bending pair of a simply supported steel shaft (d = 0.1 m,
    L = 0.5 m, 20 elements, shear made stiff) at 60 000 rpm splits into the closed-form
    backward and forward whirl, the split (48.2 Hz) within 1e-3 and each frequency
    within 1e-4; the torsion and axial modes neither move nor whirl."""
    steel = Material(210e9, 0.3, 7850.0)
    L, d, n = 0.5, 0.1, 20
    sec = replace(round_section("s", d, 0.3), ky=1e9, kz=1e9)
    x = np.linspace(0, L, n + 1)
    nodes = np.column_stack([x, 0 * x, 0 * x])
    beams = np.array([(i, i + 1) for i in range(n)])
    springs = _grounded(0, np.zeros(3), 1e13, "xyz") + _grounded(n, np.zeros(3), 1e13, "yz")
    for z in (0.1, -0.1):
        springs += _grounded(0, np.array([0, 0, z]), 1e13, "y")
    model = FEModel(steel, nodes, beams, np.zeros(n, int), np.tile([0, 1.0, 0], (n, 1)), (sec,),
                    (), (), tuple(springs), (), planar=True, expected_rigid_modes=0)  # fmt: skip
    modes = solve_modes(model, ModalSettings(n_modes=12), free=False)
    c = whirl_campbell(model, modes.frequencies, modes.shapes, np.array([0.0, 60000.0]))
    area, second = math.pi * d**2 / 4, math.pi * d**4 / 64
    k, spin = math.pi / L, 2 * math.pi * 1000.0
    a, b = steel.rho * (area + second * k * k), steel.rho * 2 * second * spin * k * k
    e = steel.E * second * k**4
    wb, wf = ((s * b + math.sqrt(b * b + 4 * a * e)) / (2 * a) / (2 * math.pi) for s in (-1, 1))
    f, w = c.frequencies[1], c.whirl[1]
    assert f[0] == pytest.approx(wb, rel=1e-4) and w[0] == -1
    assert f[1] == pytest.approx(wf, rel=1e-4) and w[1] == 1
    assert (f[1] - f[0]) == pytest.approx(wf - wb, rel=1e-3)
    unmoved = np.abs(c.frequencies[1] / c.frequencies[0] - 1) < 1e-9
    assert np.all(w[unmoved] == 0) and unmoved.sum() >= 2


def test_runup_with_gyroscopic_terms(tmp_path: Path) -> None:
    """``runup.gyroscopic: true`` on a short run-up of the bundled I4: at rest the
    speed-dependent frequencies are the modes' (to 1e-9); the flywheel's tilt splits the
    pair around 500 Hz into a backward mode that falls and a forward one that rises; every
    crossing lies on its curve (f = k n/60 within the run-up's range); the file holds it
    all and reads back the same; G's polar inertia is the spinning bodies' r^T M r."""
    from crankfe.api.study import Study, load_case

    case = load_case(ROOT / "cases" / "i4_runup.yaml")
    lc = case.load_cases
    assert lc is not None and lc.runup is not None
    short = replace(lc, runup=replace(lc.runup, start=3000.0, stop=6500.0, step=500.0,
                                      gyroscopic=True))  # fmt: skip
    result = Study(replace(case, load_cases=short)).runup()
    s = result.runup
    c = s.whirl
    assert c is not None and c.rpm[0] == 0.0 and c.rpm[-1] == 6500.0
    # G holds all that spins: its shares add up to r^T M r, more than the lumped masses'
    assert c.covered == pytest.approx(c.total, rel=1e-12) and c.covered > 0.09 + 3.5e-3 + 1.2e-4
    np.testing.assert_allclose(c.frequencies[0], s.natural_frequencies, rtol=1e-9)
    top = c.frequencies[-1]
    falls = (top < c.frequencies[0] * (1 - 1e-3)) & (c.whirl[-1] == -1)
    rises = (top > c.frequencies[0] * (1 + 1e-3)) & (c.whirl[-1] == 1)
    assert falls.any() and rises.any()
    for x in s.whirl_critical:
        assert 3000.0 <= x.rpm <= 6500.0
        assert x.frequency == pytest.approx(x.order * x.rpm / 60.0, rel=1e-12)
        f_j = np.interp(x.rpm, c.rpm, c.frequencies[:, x.mode - 1])
        assert f_j == pytest.approx(x.frequency, rel=1e-9)
    from crankfe.io.results_runup import read_runup

    back = read_runup(result.save(tmp_path / "gyro.h5"))
    assert back.whirl is not None and back.whirl_critical == s.whirl_critical
    np.testing.assert_array_equal(back.whirl.frequencies, c.frequencies)
