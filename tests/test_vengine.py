"""V engines with shared pins (issue 10, item 6).  A V at bank angle 0 is the inline
engine with two cylinders per pin (their loads add, the reciprocating masses double);
the reciprocating mass of two pistons on axes e± = (cos α, ±sin α) is
m (e₊e₊ᵀ + e₋e₋ᵀ) (kinetic energy ½ m (e·u̇)² per piston); a V's firing order is checked
against throws and banks (TDC of cylinder c at θ ≡ γ_c − a_c); and the V's gas loads
with their reactions leave the free engine's rigid-body modes unloaded (Newton)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from _coarse_engine import coarse_engine
from test_gasloads import _rigid_vectors

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.frf import dof_index
from crankfe.core.model.build import _reciprocating_parts
from crankfe.core.model.parts import PointMass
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


def _translational_yz(bank: float | None, m: float, half: str = "") -> np.ndarray:
    """The (y, z) block of the summed translational mass of the pistons at one pin."""
    total = np.zeros((3, 3))
    for name, mass, directions, axis in _reciprocating_parts(bank, m, 0, half):
        pm = PointMass(name, 0, mass, np.zeros((3, 3)), np.zeros(3), directions,
                       "reciprocating", axis)  # fmt: skip
        total += pm.M()[0][:3, :3]
    assert np.all(total[0] == 0.0) and np.all(total[:, 0] == 0.0)  # no axial mass
    return total[1:, 1:]


@pytest.mark.parametrize("bank_deg", [0.0, 60.0, 90.0, 120.0])
def test_reciprocating_masses_of_a_v(bank_deg: float) -> None:
    """The pistons' kinetic energy ½ m (e·u̇)² on each bank axis e_± = (cos α, ±sin α):
    m (e₊e₊ᵀ + e₋e₋ᵀ) = diag(2m cos²α, 2m sin²α) in (y, z) (bank 0: 2m in y); inline m
    along y alone."""
    m, alpha = 0.55, math.radians(bank_deg) / 2
    e = [np.array([math.cos(alpha), s * math.sin(alpha)]) for s in (1.0, -1.0)]
    expected = m * sum(np.outer(v, v) for v in e)
    got = _translational_yz(math.radians(bank_deg), m)
    np.testing.assert_allclose(got, expected, atol=1e-15)
    np.testing.assert_allclose(_translational_yz(None, m), [[m, 0.0], [0.0, 0.0]], atol=0)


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


# --- split pins (issue 24, item 4) ------------------------------------------------------

V6 = Path(__file__).resolve().parent.parent / "cases" / "v6_60.yaml"


def _v6(tmp_path: Path, bank: str = "60 deg", split: str = "60 deg") -> Path:
    """cases/v6_60.yaml with another bank and split angle (its pressure file beside it)."""
    text = V6.read_text(encoding="utf-8")
    text = text.replace("bank_angle: 60 deg", f"bank_angle: {bank}")
    text = text.replace("split_angle: 60 deg", f"split_angle: {split}")
    (tmp_path / "i4_pressure_trace.csv").write_bytes(
        (V6.parent / "i4_pressure_trace.csv").read_bytes()
    )
    path = tmp_path / "v6.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_v6_60_mass_properties_by_hand() -> None:
    """cases/v6_60.yaml: mass, CG and polar inertia Ixx written out here part by part —
    nose, four journals, flange (π d² L/4 on the axis), six half-pins (48 × 11 mm at
    r = 43 mm), three flying-web bars (8 × 48 mm section, length √(c² + t²), chord
    c = 2 r sin 30° = 43 mm, centre at r cos 30°), six web blocks 19 × 80 × (43 + 30 + 50)
    mm, pulley and flywheel — equal the exact geometry and the assembled mass matrix of
    the model to 1e-9.  The half-pins and webs at 60° steps and the bars at 120° steps
    put the CG on the axis."""
    from crankfe.core.geometry.crankmass import geometry_mass_properties
    from crankfe.core.model.assembly import model_mass_properties
    from crankfe.core.model.build import build_model
    from crankfe.io.case import load_case

    rho, r = 7850.0, 0.043
    parts: list[tuple[float, float, float]] = []  # (mass, x_cg, Ixx about the crank axis)

    def cyl(d: float, x0: float, length: float, off: float = 0.0) -> None:
        m = rho * math.pi * d**2 / 4 * length
        parts.append((m, x0 + length / 2, m * (d**2 / 8 + off**2)))

    x = 0.0
    cyl(0.038, x, 0.050)
    x = 0.050
    for j, lj in enumerate((0.030, 0.024, 0.024, 0.030)):
        cyl(0.055, x, lj)
        x += lj
        if j == 3:
            break
        for face in (x, x + 0.019 + 0.030):  # the throw's two webs
            m = rho * 0.019 * 0.080 * 0.123
            ixx = m * (0.123**2 + 0.080**2) / 12 + m * 0.0115**2
            parts.append((m, face + 0.019 / 2, ixx))
        cyl(0.048, x + 0.019, 0.011, r)
        cyl(0.048, x + 0.019 + 0.019, 0.011, r)
        c, t, w = 2 * r * math.sin(math.radians(30)), 0.008, 0.048
        length = math.hypot(c, t)
        m = rho * t * w * length
        ixx = m / 12 * (c**2 + t**4 / length**2 + w**2) + m * (r * math.cos(math.radians(30))) ** 2
        parts.append((m, x + 0.019 + 0.011 + t / 2, ixx))
        x += 0.019 + 0.030 + 0.019
    cyl(0.085, x, 0.020)
    parts += [(1.2, 0.020, 3.5e-3), (7.0, x + 0.010, 0.09)]  # flywheel: 10 mm into the flange
    mass = sum(p[0] for p in parts)
    xcg = sum(p[0] * p[1] for p in parts) / mass
    ixx = sum(p[2] for p in parts)
    case = load_case(V6)
    exact = geometry_mass_properties(case.crankshaft)
    mesh = dataclasses.replace(case.mesh, web_modes=0)
    model = model_mass_properties(build_model(case.crankshaft, case.supports, mesh, case.points))
    for got in (exact, model):
        assert got.mass == pytest.approx(mass, rel=1e-9)
        assert got.cg[0] == pytest.approx(xcg, rel=1e-9)
        assert np.abs(got.cg[1:]).max() < 1e-12
        assert got.inertia[0, 0] == pytest.approx(ixx, rel=1e-9)
    assert mass == pytest.approx(21.6891, abs=1e-4)  # as `crankfe check` prints it


@pytest.mark.parametrize(("bank", "split"), [("60 deg", "60 deg"), ("90 deg", "30 deg")])
def test_split_pin_v6_fires_evenly_at_each_cylinders_tdc(tmp_path: Path, bank: str,
                                                         split: str) -> None:  # fmt: skip
    """The 60° V6 (split 60°) and the even-firing 90° V6 (split 30°) with no firing
    order: each cylinder fires at its TDC γ_c − a_c with a_c its half-pin's angle
    (throw ∓ split/2: odd cylinder −, even +), every 120°; a pair fires bank + split =
    120° apart.  Without the split (common pins) neither fires evenly."""
    from crankfe.io.case import load_case

    case = load_case(_v6(tmp_path, bank, split))
    c = case.crankshaft
    assert c.split_angle == pytest.approx(math.radians(float(split.split()[0])))
    info = crank_info(case)
    assert case.load_cases is not None
    phases = ld.firing_phases(case.load_cases.excitation, info.throw_angles, c.bank_angle,
                              c.split_angle)  # fmt: skip
    half = 0.5 * c.split_angle
    layout = ld.cylinder_layout(info.throw_angles, c.bank_angle)
    for cyl, ((pin, gamma), ph) in enumerate(zip(layout, phases)):
        a = info.throw_angles[pin - 1] + (half if cyl % 2 else -half)
        assert info.cylinder_pin(cyl)[1] == pytest.approx(a)
        miss = (ph - math.degrees(gamma - a)) % 360.0
        assert min(miss, 360.0 - miss) < 1e-9
    assert np.allclose(np.sort(phases) - phases.min(), 120.0 * np.arange(6))
    assert abs((phases[1] - phases[0]) % 360.0) in (pytest.approx(120.0), pytest.approx(240.0))
    common = ld.HarmonicExcitation(3000.0, (0.0, 360.0), (1.0, 1.0))
    common_phases = ld.firing_phases(common, info.throw_angles, c.bank_angle)
    assert not np.allclose(np.sort(common_phases) - common_phases.min(), 120.0 * np.arange(6))


def test_split_pin_gas_force_acts_on_its_half_pin_along_its_bank() -> None:
    """Cylinder 2 alone (even, bank at −30°) of the 60° V6, no side thrust (LC1, no conrod):
    its gas force loads P1b only, along (cos γ, sin γ): F_z/F_y = tan(−30°); cylinder 1's
    loads P1 along +30°.  The half-pins' named points sit at their own half-pin centres."""
    th, p = _trace()
    info = ld.CrankInfo(0.043, tuple(math.radians(a) for a in (0, 120, 240)), (0.55,) * 3,
                        (0.1, 0.2, 0.3), None, math.radians(60), math.radians(60),
                        (0.12, 0.22, 0.32))  # fmt: skip
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, max(p))
    for cyl, name, gamma in ((2, "P1b", -30.0), (1, "P1", 30.0)):
        exc = ld.HarmonicExcitation(3000.0, th, p, max_order=6.0, cylinders=(cyl,))
        f = ld.force_spectrum(lc, ld.LoadSet((lc,), exc), info)
        assert {i[0] for i in f.inputs} == {name}
        fy, fz = (f.amplitudes[:, f.inputs.index((name, d))] for d in ("uy", "uz"))
        np.testing.assert_allclose(fz, math.tan(math.radians(gamma)) * fy, rtol=1e-12,
                                   atol=1e-12 * np.abs(fy).max())  # fmt: skip
    assert info.cylinder_pin(1) == ("P1b", pytest.approx(math.radians(30.0)), 0.12)


def test_split_pin_v6_gas_loads_leave_the_free_engine_unloaded() -> None:
    """The 60° V6 on zero mounts (a free engine), gas force along each bank at its own
    half-pin, side thrust, reactions on the block: ψᵀ f = 0 for the six rigid-body
    vectors at every line (Newton; the half-pins' angles and stations enter the moments),
    and not without the reactions."""
    from crankfe.core.model.build import build_model
    from crankfe.io.case import load_case

    case = load_case(V6)
    blk = case.supports.block
    zero = dict(kx=0.0, ky=0.0, kz=0.0, cx=0.0, cy=0.0, cz=0.0)
    blk = dataclasses.replace(blk, mounts=tuple(dataclasses.replace(m, **zero) for m in blk.mounts))
    supports = dataclasses.replace(case.supports, block=blk)
    mesh = dataclasses.replace(case.mesh, web_element_size=0.03, max_element_length=0.03,
                               web_modes=0)  # fmt: skip
    model = build_model(case.crankshaft, supports, mesh, case.points)
    psi = _rigid_vectors(model)
    th, p = _trace()
    exc = ld.HarmonicExcitation(3000.0, th, p, max_order=6.0)
    lc = ld.LoadCase("LC3", "both", 1, 0.086, max(p))
    loads = ld.LoadSet((lc,), exc, conrod_length=0.143)
    info = crank_info(dataclasses.replace(case, supports=supports))
    for internal in (True, False):
        force = ld.force_spectrum(lc, loads, info if internal else
                                  dataclasses.replace(info, block_cg=None))  # fmt: skip
        assert {"P1b", "P2b", "P3b"} <= {i[0] for i in force.inputs}
        f = np.zeros((force.orders.size, model.n_dof), dtype=complex)
        for k, (pt, d) in enumerate(force.inputs):
            f[:, dof_index(model, pt, d)] += force.amplitudes[:, k]
        ratio = np.abs(f @ psi).max() / np.abs(f).max()
        assert (ratio < 1e-12) if internal else (ratio > 1e-2)


@pytest.mark.parametrize("bank_deg", [60.0, 90.0])
def test_half_pin_pistons_move_along_their_own_bank_axis(bank_deg: float) -> None:
    """A half-pin carries its one piston, m e eᵀ on its own node: half a the odd
    cylinder's bank e = (cos α, +sin α), half b the even one's (cos α, −sin α), cross
    terms ±m cos α sin α kept (motion across the bank axis carries no piston mass:
    e⊥ᵀ M e⊥ = 0); the two halves sum to the common pin's m (e₊e₊ᵀ + e₋e₋ᵀ)."""
    m, bank = 0.55, math.radians(bank_deg)
    alpha = bank / 2
    halves = {}
    for half, sign in (("a", 1.0), ("b", -1.0)):
        e = np.array([math.cos(alpha), sign * math.sin(alpha)])
        got = _translational_yz(bank, m, half)
        np.testing.assert_allclose(got, m * np.outer(e, e), atol=1e-15)
        across = np.array([-e[1], e[0]])
        assert abs(across @ got @ across) < 1e-15
        halves[half] = got
    np.testing.assert_allclose(halves["a"] + halves["b"], _translational_yz(bank, m), atol=1e-15)


@pytest.mark.parametrize(
    ("engine", "message"),
    [("layout: inline, split_angle: 30 deg", "split_angle is for layout: V"),
     ("layout: V, bank_angle: 90 deg, split_angle: 30 deg", "flying_web"),
     ("layout: V, bank_angle: 90 deg, split_angle: 0 deg, flying_web: {thickness: 8 mm}",
      "not 0"),
     ("layout: V, bank_angle: 90 deg, rotation: anticlockwise", "engine.rotation")],
)  # fmt: skip
def test_bad_split_pin_engine_is_one_error(tmp_path: Path, engine: str, message: str) -> None:
    """A split on an inline engine, a split without its flying web, a zero split, an
    unknown sense of rotation: one-line CaseErrors naming the engine section."""
    from crankfe.io.case import CaseError, load_case

    ref = Path(__file__).resolve().parent.parent / "cases" / "i4_reference.yaml"
    path = tmp_path / "c.yaml"
    path.write_text(ref.read_text(encoding="utf-8") + f"\nengine: {{{engine}}}\n", encoding="utf-8")
    with pytest.raises(CaseError, match=message) as err:
        load_case(path)
    assert "engine" in str(err.value) and "\n" not in str(err.value)
