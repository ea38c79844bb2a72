"""Straight 3D Timoshenko beams against closed-form beam theory.

Every expected value is computed here from a textbook formula, never from crankfe:

* Euler–Bernoulli free-free and cantilever roots βL: R. D. Blevins, *Formulas for
  Natural Frequency and Mode Shape* (1979), table 8-1:  ω = (βL)² / L² · sqrt(EI/(ρA)).
* Timoshenko simply-supported beam: S. M. Han, H. Benaroya, T. Wei, "Dynamics of
  transversely vibrating beams using four engineering theories", J. Sound Vib. 225
  (1999) 935–988, §5 (simply supported Timoshenko beam, frequency equation quadratic
  in ω² for every wavenumber α = nπ/L), see :func:`timoshenko_ss`.
* Free-free rod in torsion and extension: f_n = n/(2L) · c, c = sqrt(GJ/(ρ Ip)) or
  sqrt(E/ρ) (Blevins table 8-16).
* Cantilever with an end load, Timoshenko beam: δ = P L³/(3EI) + P L/(k G A),
  θ = P L²/(2EI) (S. P. Timoshenko, J. M. Gere, *Mechanics of Materials*, §9 and
  shear deflection §10); axial P L/(EA), torsion T L/(GJ).

Tolerances: 0.5 % for dynamic checks (the brief's acceptance level; the measured
discretisation errors are orders of magnitude smaller, so the tolerance is there
to absorb the Euler–Bernoulli-vs-Timoshenko modelling gap of the slender beams,
estimated below); 1e-9 for the statics, for which the Friedman–Kosmatka element is
exact (the error is round-off in a dense solve).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg as sla

from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.sections import rect_section, round_section
from crankfe.core.model.assembly import assemble
from crankfe.core.model.dofmap import DofMap
from crankfe.core.model.model import FEModel, Section

STEEL = Material(210e9, 0.3, 7850.0)
ROUND = round_section("round_d50", 0.05, STEEL.nu)
RECT = rect_section("rect_40x20", 0.04, 0.02, STEEL.nu)  # b_y = 0.04, b_z = 0.02

# Euler–Bernoulli roots βL (Blevins table 8-1)
FREE_FREE_BL = (4.730041, 7.853205, 10.995608)
CANTILEVER_BL = (1.875104, 4.694091)

# energy_fractions columns of ModalResult
Y_BEND, Z_BEND, TORSION, AXIAL = range(4)


# ---------------------------------------------------------------------------- helpers
def beam_model(
    L: float,
    n: int,
    section: Section,
    axis=(1.0, 0.0, 0.0),
    ref=(0.0, 1.0, 0.0),
    origin=(0.0, 0.0, 0.0),
) -> FEModel:
    """n equal elements from ``origin`` along unit ``axis``; local y from ``ref``."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    nodes = np.asarray(origin, float) + np.outer(np.linspace(0.0, L, n + 1), axis)
    return FEModel(
        material=STEEL,
        nodes=nodes,
        beam_nodes=np.column_stack([np.arange(n), np.arange(1, n + 1)]),
        beam_section=np.zeros(n, dtype=int),
        beam_orientation=np.tile(np.asarray(ref, float), (n, 1)),
        sections=(section,),
        superelements=(),
        point_masses=(),
        springs=(),
        named_points=(),
        planar=False,
    )


def dense(model: FEModel):
    """Assembled K, M (sparse CSC)."""
    mats = assemble(model)
    return mats.K, mats.M


def reduced_frequencies(K, M, keep: np.ndarray) -> np.ndarray:
    """Frequencies [Hz] of the problem restricted to the DOF ``keep`` (dense eigh)."""
    Kr = K[keep][:, keep].toarray()
    Mr = M[keep][:, keep].toarray()
    lam = sla.eigh(Kr, Mr, eigvals_only=True)
    return np.sqrt(np.abs(lam)) / (2.0 * np.pi)


def dofs(n_nodes: int, components: tuple[int, ...], drop: tuple[tuple[int, int], ...] = ()):
    """Global DOF numbers of ``components`` at every node of a beam model of ``n_nodes``
    (displacement nodes only), minus (node, component) pairs — by the DOF map."""
    dm = DofMap.of(n_nodes, {})
    out = [dm.dof(i, c) for i in range(n_nodes) for c in components]
    removed = {dm.dof(i % n_nodes, c) for i, c in drop}
    return np.array([d for d in out if d not in removed])


def eb_frequency(beta_L: float, L: float, EI: float, rhoA: float) -> float:
    return beta_L**2 / L**2 * math.sqrt(EI / rhoA) / (2.0 * math.pi)


def timoshenko_ss(n: int, L: float, I: float, A: float, k: float) -> float:
    """Lower (flexural) root [Hz] of Han, Benaroya & Wei's simply supported Timoshenko
    frequency equation for mode n.  With w = W sin αx, ψ = Ψ cos αx, α = nπ/L in

        ρA ẅ = kGA (w'' − ψ'),   ρI ψ̈ = EI ψ'' + kGA (w' − ψ)

    the determinant gives  ρA ρI ω⁴ − (kGA ρI α² + ρA EI α² + ρA kGA) ω² + kGA EI α⁴ = 0.
    """
    E, G, rho = STEEL.E, STEEL.G, STEEL.rho
    alpha = n * math.pi / L
    a = rho * A * rho * I
    b = k * G * A * rho * I * alpha**2 + rho * A * E * I * alpha**2 + rho * A * k * G * A
    c = k * G * A * E * I * alpha**4
    w2 = 2.0 * c / (b + math.sqrt(b * b - 4.0 * a * c))  # stable form of the lower root
    return math.sqrt(w2) / (2.0 * math.pi)


def family_frequencies(result, component: int, threshold: float = 0.999) -> np.ndarray:
    """Frequencies of the modes whose kinetic energy is almost all in ``component``."""
    sel = result.energy_fractions[:, component] > threshold
    return result.frequencies[sel]


# plane name -> (global components (v, θ), I, k) for a beam along global x with local
# y = global y: x–y bending uses (uy, θz), Iz, ky; x–z bending uses (uz, θy), Iy, kz.
def plane_props(section: Section, plane: str):
    if plane == "xy":
        return (1, 5), section.Iz, section.ky
    return (2, 4), section.Iy, section.kz


def plane_depth(section: Section, plane: str) -> float:
    """Depth in the bending plane: d, or b_y (x–y plane) / b_z (x–z plane)."""
    return section.dims[0] if plane == "xy" or section.shape == "round" else section.dims[1]


def rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)) / np.abs(np.asarray(b))


# ------------------------------------------------------------------ free-free bending
@pytest.mark.parametrize("section", [ROUND, RECT], ids=["round", "rect"])
def test_free_free_bending_slender_matches_euler_bernoulli(section):
    """Free-free bending of a slender beam (L = 100 × the larger depth: 5.0 m round,
    4.0 m rectangle), 40 elements, both planes, first three modes, against
    Euler–Bernoulli βL = 4.730041, 7.853205, 10.995608 (Blevins table 8-1).

    Tolerance 0.5 %: at L/h = 100 the Timoshenko (shear + rotary inertia) lowering of
    the third mode is ≈ ½ (β₃ r)² (1 + E/kG) ≈ 0.2 % (Han et al. 1999), and the
    discretisation error of 40 cubic elements is < 1e-4.  For the rectangle the two
    planes differ by the depth ratio 2, which checks that Iy and Iz are not swapped.
    """
    L = 100.0 * max(section.dims)
    res = solve_modes(beam_model(L, 40, section), ModalSettings(n_modes=10), free=True)
    rhoA = STEEL.rho * section.A
    for comp, inertia in ((Y_BEND, section.Iz), (Z_BEND, section.Iy)):
        f_fe = family_frequencies(res, comp)[:3]
        f_eb = [eb_frequency(bl, L, STEEL.E * inertia, rhoA) for bl in FREE_FREE_BL]
        assert f_fe.size == 3
        assert np.all(rel(f_fe, f_eb) < 5e-3), (comp, f_fe, f_eb)


@pytest.mark.parametrize(
    ("section", "L", "plane"),
    [
        (ROUND, 1.0, "xy"),
        (ROUND, 1.0, "xz"),
        (RECT, 0.8, "xy"),
        (RECT, 0.8, "xz"),
        (ROUND, 0.2, "xy"),  # thick: L/d = 4
        (RECT, 0.16, "xy"),  # thick: L/h = 4 in the stiff plane
        (RECT, 0.08, "xz"),  # thick: L/h = 4 in the weak plane
    ],
    ids=[
        "round-xy",
        "round-xz",
        "rect-xy",
        "rect-xz",
        "thick-round",
        "thick-rect-xy",
        "thick-rect-xz",
    ],
)
def test_simply_supported_matches_timoshenko(section, L, plane):
    """Simply supported bending (v = 0 at both end nodes, rotations free, i.e. M = 0)
    of the 40-element beam, modes 1–3, against the exact Timoshenko frequency
    equation of Han, Benaroya & Wei (1999), including thick beams with L/h = 4 where
    shear and rotary inertia lower the frequencies by 10–40 % relative to
    Euler–Bernoulli (so a missing shear or rotary-inertia term cannot pass).

    The element uses the same kinematics as the theory (Cowper k, rotary inertia ρI),
    so only the discretisation error remains; tolerance 0.5 %.
    """
    n = 40
    K, M = dense(beam_model(L, n, section))
    comps, inertia, k = plane_props(section, plane)
    keep = dofs(n + 1, comps, drop=((0, comps[0]), (n, comps[0])))
    f_fe = reduced_frequencies(K, M, keep)[:3]
    f_ex = [timoshenko_ss(m, L, inertia, section.A, k) for m in (1, 2, 3)]
    assert np.all(rel(f_fe, f_ex) < 5e-3), (f_fe, f_ex)
    if L / plane_depth(section, plane) <= 4.0:  # thick: really far from Euler–Bernoulli
        f_eb = [
            eb_frequency(m * math.pi, L, STEEL.E * inertia, STEEL.rho * section.A)
            for m in (1, 2, 3)
        ]
        assert np.all(rel(f_fe, f_eb) > 0.05)


# ----------------------------------------------------------------------- cantilever
@pytest.mark.parametrize("section", [ROUND, RECT], ids=["round", "rect"])
@pytest.mark.parametrize("plane", ["xy", "xz"])
def test_cantilever_bending_matches_euler_bernoulli(section, plane):
    """Clamped-free slender beam (L = 100 × larger depth, 40 elements; clamp = delete
    the 6 DOF of node 0), first two bending modes in each plane against
    Euler–Bernoulli βL = 1.875104, 4.694091 (Blevins table 8-1); 0.5 % (Timoshenko
    correction of mode 2 at L/h = 100 is ≈ 0.03 %)."""
    L, n = 100.0 * max(section.dims), 40
    K, M = dense(beam_model(L, n, section))
    comps, inertia, _k = plane_props(section, plane)
    keep = dofs(n + 1, comps, drop=((0, comps[0]), (0, comps[1])))
    f_fe = reduced_frequencies(K, M, keep)[:2]
    f_eb = [eb_frequency(bl, L, STEEL.E * inertia, STEEL.rho * section.A) for bl in CANTILEVER_BL]
    assert np.all(rel(f_fe, f_eb) < 5e-3), (f_fe, f_eb)


# ------------------------------------------------------------ torsion and extension
@pytest.mark.parametrize(("section", "L"), [(ROUND, 1.0), (RECT, 0.8)], ids=["round", "rect"])
def test_free_free_torsion_and_axial(section, L):
    """Free-free rod modes n = 1, 2, 3 from the full 3D free-free solve (modes picked
    by kinetic energy > 99.9 % in θx resp. ux): torsion f_n = n/(2L) sqrt(GJ/(ρ Ip))
    with Ip = Iy + Iz (round: J = Ip), extension f_n = n/(2L) sqrt(E/ρ) (Blevins
    table 8-16).  100 linear elements: the consistent-mass error (nπh/L)²/24 ≤ 4e-4;
    tolerance 0.5 %."""
    n = 100
    res = solve_modes(beam_model(L, n, section), ModalSettings(n_modes=60), free=True)
    ip = section.Iy + section.Iz
    if section.shape == "round":
        assert abs(section.J - ip) <= 1e-12 * ip
    c_t = math.sqrt(STEEL.G * section.J / (STEEL.rho * ip))
    c_a = math.sqrt(STEEL.E / STEEL.rho)
    for comp, c in ((TORSION, c_t), (AXIAL, c_a)):
        f_fe = family_frequencies(res, comp)[:3]
        f_ex = [m / (2.0 * L) * c for m in (1, 2, 3)]
        assert f_fe.size == 3, (comp, f_fe)
        assert np.all(rel(f_fe, f_ex) < 5e-3), (comp, f_fe, f_ex)


# ---------------------------------------------------------------------- convergence
def ss_first_mode_errors(section: Section, L: float, ns) -> np.ndarray:
    """Relative error of the first simply supported x–y bending frequency vs the exact
    Timoshenko value, for each element count in ``ns``."""
    comps, inertia, k = plane_props(section, "xy")
    f_ex = timoshenko_ss(1, L, inertia, section.A, k)
    err = []
    for n in ns:
        K, M = dense(beam_model(L, int(n), section))
        keep = dofs(n + 1, comps, drop=((0, comps[0]), (n, comps[0])))
        err.append(abs(reduced_frequencies(K, M, keep)[0] - f_ex) / f_ex)
    return np.array(err)


def test_bending_convergence_rate_slender():
    """First simply supported bending frequency of a slender round beam (d = 0.05,
    L = 5, L/d = 100) with 2, 4, 8, 16 elements against the exact Timoshenko value
    (Han et al. 1999): the error must fall monotonically and the least-squares order p
    in err ∝ hᵖ must exceed 3.  Cubic consistent-mass bending elements converge as h⁴
    in frequency (Strang & Fix, *An Analysis of the Finite Element Method*, §6.3:
    eigenvalue error ∝ h^{2(k+1−m)} with degree k = 3, energy order m = 2); at
    L/d = 100 the element behaves like an Euler–Bernoulli one (measured p ≈ 3.86)."""
    ns = np.array([2, 4, 8, 16])
    err = ss_first_mode_errors(ROUND, 5.0, ns)
    assert np.all(np.diff(err) < 0), err
    assert err[-1] > 1e-12  # the rate is measured well above round-off
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert order > 3.0, (order, err)


def test_bending_convergence_thick_beam_to_timoshenko():
    """Thick round beam (L/d = 4), 8 … 64 elements: the error against the exact
    Timoshenko frequency falls monotonically, at order ≥ 1.8, i.e. the element converges
    to Timoshenko theory (not to Euler–Bernoulli, 17 % away: a wrong shear or
    rotary-inertia term would make the error level off).  The asymptotic order is 2,
    not 4: the interdependent interpolation has a constant shear strain per element
    (γ = −EI ψ''/kGA with ψ quadratic), so the shear energy converges as h²."""
    ns = np.array([8, 16, 32, 64])
    err = ss_first_mode_errors(ROUND, 0.2, ns)
    assert np.all(np.diff(err) < 0), err
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert order > 1.8, (order, err)
    assert err[-1] < 2e-5  # measured 9.7e-6 at 64 elements


# -------------------------------------------------------------- element matrices
@pytest.mark.parametrize("phi", [0.0, 1.0, 170.0])
def test_bending_matrices_equal_integrated_interdependent_interpolation(phi):
    """The 4×4 bending stiffness and mass equal ∫ EI ψ'² + kGA γ² and ∫ ρA w² + ρI ψ²
    integrated here (6-point Gauss, exact for these polynomials) over the
    interdependent interpolation of Friedman & Kosmatka (1993): w cubic, ψ = w' − γ
    with γ = −EI ψ''/(kGA) (homogeneous Timoshenko equilibrium), fitted to (w, ψ) at
    both nodes; derived here independently of crankfe.  Φ = 12EI/(kGA L²) from 0
    (Euler–Bernoulli) to 170.  Tolerance 1e-12 relative (round-off)."""
    from crankfe.core.elements.beam import bending_mass, bending_stiffness

    L, EI, rhoA, rhoI = 0.037, 2.1e3, 1.7, 0.013
    g = 0.5 * phi * L**2  # 6 EI / kGA:  γ = −g a3 for w = a0 + a1 x + a2 x² + a3 x³
    rows = []
    for x in (0.0, L):
        rows += [[1.0, x, x**2, x**3], [0.0, 1.0, 2 * x, 3 * x**2 + g]]
    C = np.linalg.inv(np.array(rows))  # column j: coefficients of unit DOF j
    xg, wg = np.polynomial.legendre.leggauss(6)
    x, w = 0.5 * L * (xg + 1.0), 0.5 * L * wg
    zero, one = np.zeros_like(x), np.ones_like(x)
    Nw = np.vander(x, 4, increasing=True) @ C
    Npsi = np.column_stack([zero, one, 2 * x, 3 * x**2 + g]) @ C
    dNpsi = np.column_stack([zero, zero, 2 * one, 6 * x]) @ C
    a3 = C[3]
    # kGA L γ² = kGA g² L a3² = 3 EI Φ L³ a3²  (finite as Φ → 0)
    K = EI * (dNpsi.T * w) @ dNpsi + 3.0 * EI * phi * L**3 * np.outer(a3, a3)
    M = rhoA * (Nw.T * w) @ Nw + rhoI * (Npsi.T * w) @ Npsi
    Kc = bending_stiffness(np.array([EI]), np.array([L]), np.array([phi]))[0]
    Mc = bending_mass(np.array([rhoA]), np.array([rhoI]), np.array([L]), np.array([phi]))[0]
    assert np.max(np.abs(Kc - K)) <= 1e-12 * np.max(np.abs(K))
    assert np.max(np.abs(Mc - M)) <= 1e-12 * np.max(np.abs(M))


# --------------------------------------------------------------------------- statics
@pytest.mark.parametrize("n", [1, 3])
@pytest.mark.parametrize(("section", "L"), [(ROUND, 1.0), (RECT, 0.8), (RECT, 0.1)])
def test_cantilever_static_tip_load_is_exact(section, L, n):
    """Tip loads on a cantilever (node 0 clamped): Py gives δ = P L³/(3EIz) + P L/(ky G A)
    and θz = P L²/(2EIz); Pz gives δ = P L³/(3EIy) + P L/(kz G A), θy = −P L²/(2EIy)
    (θy = −dw/dx); an axial force P L/(EA); a torque T L/(GJ).  The Friedman–Kosmatka
    element is exact for nodal loads, even with one element, and L = 0.1 on the
    rectangle makes shear ≈ 1/3 of the deflection so a wrong Φ cannot hide;
    tolerance 1e-9 relative (round-off)."""
    E, G, P = STEEL.E, STEEL.G, 1000.0
    model = beam_model(L, n, section)
    K = assemble(model).K.toarray()
    free = np.arange(model.dofmap.dof(1, 0), K.shape[0])  # node 0 clamped
    tip = np.array([model.dofmap.dof(n, c) for c in range(6)])  # the tip node's ux … rz
    A, Iy, Iz = section.A, section.Iy, section.Iz
    cases = [
        (
            1,
            {1: P * L**3 / (3 * E * Iz) + P * L / (section.ky * G * A), 5: P * L**2 / (2 * E * Iz)},
        ),
        (
            2,
            {
                2: P * L**3 / (3 * E * Iy) + P * L / (section.kz * G * A),
                4: -P * L**2 / (2 * E * Iy),
            },
        ),
        (0, {0: P * L / (E * A)}),
        (3, {3: P * L / (G * section.J)}),
    ]
    for load, expected in cases:
        f = np.zeros(K.shape[0])
        f[tip[load]] = P
        u = np.zeros(K.shape[0])
        u[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
        for comp, value in expected.items():
            assert u[tip[comp]] == pytest.approx(value, rel=1e-9), (load, comp)
        others = [c for c in range(6) if c not in expected]
        assert np.max(np.abs(u[tip[others]])) <= 1e-9 * max(map(abs, expected.values()))


# --------------------------------------------------------------------- oblique axis
def test_oblique_rectangular_beam_free_free():
    """A slender rectangular beam (0.04 × 0.02, L = 4.0, 40 elements) on the oblique
    axis (1, 2, 2)/3 with local y from ref = (1, −1, 0.3): its first 7 elastic
    free-free frequencies equal the sorted union of the Euler–Bernoulli values of the
    two planes (Blevins table 8-1; βL = 14.137165 = 4.5π for the fourth root), within
    0.5 % (Timoshenko lowering ≤ 0.2 %, see the slender test).  The first mode bends
    about the weak local y axis, so it must move along local z only:
    |u · ey| and |u · ex| ≤ 1e-6 |u| (exact decoupling up to eigen-solver round-off).
    """
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    ref = np.array([1.0, -1.0, 0.3])
    L = 4.0
    model = beam_model(L, 40, RECT, axis=axis, ref=ref, origin=(0.3, -0.2, 0.1))
    res = solve_modes(model, ModalSettings(n_modes=7), free=True)
    rhoA = STEEL.rho * RECT.A
    roots = (*FREE_FREE_BL, 14.137165)
    f_eb = sorted(
        eb_frequency(bl, L, STEEL.E * inertia, rhoA)
        for inertia in (RECT.Iy, RECT.Iz)
        for bl in roots
    )[:7]
    assert np.all(rel(res.frequencies, f_eb) < 5e-3), (res.frequencies, f_eb)
    ey = ref - (ref @ axis) * axis
    ey /= np.linalg.norm(ey)
    u = res.shapes[:, 0].reshape(-1, 6)[:, :3]
    assert np.linalg.norm(u @ ey) <= 1e-6 * np.linalg.norm(u)
    assert np.linalg.norm(u @ axis) <= 1e-6 * np.linalg.norm(u)
