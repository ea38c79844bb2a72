"""The web superelement and the 27-node brick grid it is condensed from.

References: R. J. Guyan, "Reduction of stiffness and mass matrices", AIAA J. 3 (1965)
380 (rigid-body motions lie in the span of the static condensation basis, so the
condensed K has them as zero modes and the condensed M carries the exact rigid-body
mass); K.-J. Bathe, *Finite Element Procedures*, 2nd ed. (2014), §4.4.1 (patch test:
a complete polynomial field of the element's degree is reproduced exactly);
Euler–Bernoulli cantilever root βL = 1.875104 (R. D. Blevins, *Formulas for Natural
Frequency and Mode Shape*, table 8-1).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.sparse.linalg import eigsh

from crankfe.core.elements.solid import BoxGrid, assemble_grid
from crankfe.core.geometry.massprops import rigid_body_vectors
from crankfe.core.reduction.web import WebSpec, condensed_web

E, NU, RHO = 210e9, 0.3, 7850.0

# reference I4 web: t = 19 mm, w = 80 mm, pin_extent 30 mm, counterweight_extent 50 mm,
# r = 43 mm, journal d = 55 mm, pin d = 48 mm; coarse 3D mesh (h = t) to stay fast:
# the properties tested hold for every mesh.
WEB_DIMS = {
    "thickness": 0.019,
    "width": 0.080,
    "s_min": -0.050,
    "s_max": 0.043 + 0.030,
    "crank_radius": 0.043,
    "journal_radius": 0.0275,
    "pin_radius": 0.024,
}


SPEC_FIELDS = {f.name for f in dataclasses.fields(WebSpec)}
# Guyan (0) and, when the core supports it, Craig–Bampton with 6 fixed-interface modes
N_MODES = (0, 6) if "n_modes" in SPEC_FIELDS else (0,)


def web_spec(element_size: float = 0.019, n_modes: int = 0) -> WebSpec:
    """The reference web; journal/pin stub lengths (if this WebSpec has them) are
    half the radius, so the stubs stay short cylinders."""
    kw = dict(WEB_DIMS, element_size=element_size, E=E, nu=NU, rho=RHO)
    names = SPEC_FIELDS
    if "n_modes" in names:
        kw["n_modes"] = n_modes
    if "journal_stub" in names:
        kw["journal_stub"] = 0.5 * WEB_DIMS["journal_radius"]
    if "pin_stub" in names:
        kw["pin_stub"] = 0.5 * WEB_DIMS["pin_radius"]
    return WebSpec(**kw)


def interface_nodes(spec: WebSpec) -> np.ndarray:
    """Local coordinates of the three condensation nodes: A on the crank axis at the end
    of the journal side, B on the pin axis at the end of the pin side, W in the middle
    of the web's end face beyond the pin (ξ = t/2, s = s_max, τ = 0)."""
    lj = getattr(spec, "journal_stub", 0.0)
    lp = getattr(spec, "pin_stub", 0.0)
    return np.array([[-lj, 0.0, 0.0], [spec.thickness + lp, spec.crank_radius, 0.0],
                     [0.5 * spec.thickness, spec.s_max, 0.0]])  # fmt: skip


def exact_parts(spec: WebSpec) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(mass, centroid, inertia about centroid) of the block (and stub cylinders)."""
    t, w = spec.thickness, spec.width
    hs = spec.s_max - spec.s_min
    m = RHO * t * w * hs
    parts = [
        (
            m,
            np.array([0.5 * t, 0.5 * (spec.s_min + spec.s_max), 0.0]),
            m / 12.0 * np.diag([hs**2 + w**2, t**2 + w**2, t**2 + hs**2]),
        )
    ]
    for length, radius, x0, s in (
        (getattr(spec, "journal_stub", 0.0), spec.journal_radius, 0.0, 0.0),
        (getattr(spec, "pin_stub", 0.0), spec.pin_radius, t, spec.crank_radius),
    ):
        if length > 0.0:
            mc = RHO * math.pi * radius**2 * length
            xc = x0 - 0.5 * length if x0 == 0.0 else x0 + 0.5 * length
            it = mc * (3 * radius**2 + length**2) / 12.0
            parts.append((mc, np.array([xc, s, 0.0]), np.diag([0.5 * mc * radius**2, it, it])))
    return parts


@pytest.fixture(scope="module", params=N_MODES, ids=lambda n: f"modes{n}")
def web(request):
    spec = web_spec(n_modes=request.param)
    K, M = condensed_web(spec)
    assert K.shape == M.shape == (18 + request.param, 18 + request.param)
    return spec, np.asarray(K), np.asarray(M)


def web_rigid_fields(spec: WebSpec, n: int) -> np.ndarray:
    """(n, 6) rigid-body fields of the three interface nodes; modal amplitudes stay 0."""
    R = np.zeros((n, 6))
    R[:18] = rigid_body_vectors(interface_nodes(spec), np.zeros(3))
    return R


# ------------------------------------------------------------------ condensed web
def test_condensed_web_has_six_rigid_body_modes(web):
    """The condensed K (18×18 Guyan, or 24×24 Craig–Bampton with 6 fixed-interface
    modes whose amplitudes stay 0 in a rigid motion) annihilates the six rigid-body
    fields of its two nodes
    (‖K R‖ ≤ 1e-9 ‖K‖ ‖R‖; round-off of the sparse LU of the condensation) and
    K φ = λ M φ has exactly six eigenvalues below (1 Hz)², the seventh above 1 kHz
    (a 19 mm steel block held at two patches is very stiff): no mechanism, no rigid
    motion resisted."""
    spec, K, M = web
    R = web_rigid_fields(spec, K.shape[0])
    assert np.abs(K @ R).max() <= 1e-9 * np.abs(K).max() * np.abs(R).max()
    assert np.abs(K - K.T).max() <= 1e-12 * np.abs(K).max()
    lam = sla.eigh(K, M, eigvals_only=True)
    f = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    assert np.all(np.abs(f[:6]) < 1.0), f
    assert f[6] > 1000.0, f


def test_condensed_web_carries_exact_rigid_body_mass(web):
    """Rᵀ M R about the local origin = [[m 1, −m [c]×], [m [c]×, I_O]] with the exact
    block (and stubs): m = ρ t w (s_max − s_min) (+ ρ π r² L per stub), first moments
    m c and inertia I_O by the parallel-axis theorem, all computed here.  Mass and
    first moments to 1e-9 relative (rigid motions are in the condensation basis,
    3×3×3 Gauss integrates the Q2 mass exactly, stubs' density rescaled to the exact
    cylinder volume, disks symmetric); inertia see below."""
    spec, _K, M = web
    R = web_rigid_fields(spec, M.shape[0])
    P = R.T @ M @ R
    parts = exact_parts(spec)
    m = sum(p[0] for p in parts)
    first = sum(p[0] * p[1] for p in parts)
    inertia = sum(p[2] + p[0] * (p[1] @ p[1] * np.eye(3) - np.outer(p[1], p[1])) for p in parts)
    assert np.abs(M - M.T).max() <= 1e-12 * np.abs(M).max()
    assert P[0, 0] == pytest.approx(m, rel=1e-9)
    assert np.abs(P[:3, :3] - m * np.eye(3)).max() <= 1e-9 * m
    # translation–rotation coupling: m [c]× (rows rotations, columns translations)
    Sc = P[3:, :3]
    first_fe = np.array([Sc[2, 1], Sc[0, 2], Sc[1, 0]])
    assert np.abs(first_fe - first).max() <= 1e-9 * m * spec.s_max
    assert np.abs(Sc + Sc.T).max() <= 1e-9 * m * spec.s_max
    # inertia: exact too (the mapped-disk stubs' second-moment defect is added back)
    assert np.abs(P[3:, 3:] - inertia).max() <= 1e-9 * np.abs(inertia).max()


def test_condensed_web_is_cached():
    """condensed_web is memoised on the (hashable) spec: a second call returns the very
    same read-only arrays, so front and rear webs, and rebuilds, condense once."""
    spec = web_spec()
    a = condensed_web(spec)
    b = condensed_web(web_spec())
    assert a[0] is b[0] and a[1] is b[1]
    assert not a[0].flags.writeable


def test_material_scaling_equals_a_condensation_in_that_material():
    """crankfe.core.reduction.matscale: a web condensed in steel and scaled to aluminium (E 70 GPa,
    ρ 2700 kg/m³, ν kept) equals the web condensed in aluminium directly, K and M to
    1e-10 of their largest entry: an independent check of the scaling law K_bb ∝ E,
    M_bb ∝ ρ, Λ ∝ E/ρ, M_qb ∝ √ρ (Craig & Bampton 1968, with Φᵀ M Φ = I); and so does a
    cylinder segment (Guyan).  (A whole model in another E scales its frequencies by √E:
    tests/test_correlate.py.)"""
    from crankfe.core.reduction.matscale import at_reference, scaled

    alu = dataclasses.replace(web_spec(n_modes=6), E=70e9, rho=2700.0)
    direct = condensed_web.__wrapped__(alu)
    ref = condensed_web(at_reference(alu))
    K, M = scaled(*ref, alu.n_modes, alu.E, alu.rho)
    for a, b in ((K, direct[0]), (M, direct[1])):
        assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max()
    # a cylinder segment (Guyan, no modes) the same way
    from crankfe.core.reduction.segment import CylinderSpec, condensed_cylinder

    seg = CylinderSpec(0.0275, 0.0125, 0.0063, 70e9, NU, 2700.0, 3)
    direct = condensed_cylinder.__wrapped__(seg)
    K, M = scaled(*condensed_cylinder(at_reference(seg)), 0, seg.E, seg.rho)
    for a, b in ((K, direct[0]), (M, direct[1])):
        assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max()


# ---------------------------------------------------------------------- brick grid
def grid_rigid_fields(X: np.ndarray) -> np.ndarray:
    """(3 n, 6) translations and infinitesimal rotations u = θ × x of the grid nodes."""
    n = X.shape[0]
    R = np.zeros((n, 3, 6))
    R[:, :, :3] = np.eye(3)
    for a in range(3):
        R[:, :, 3 + a] = np.cross(np.eye(3)[a], X)
    return R.reshape(3 * n, 6)


IRREGULAR = BoxGrid(
    np.array([0.0, 0.013, 0.021, 0.04, 0.05]),
    np.array([-0.02, -0.004, 0.011, 0.03]),
    np.array([0.0, 0.007, 0.025]),
)


def test_brick_grid_rigid_motions_and_mass():
    """On an irregular grid (non-uniform spacings): K R = 0 for the six rigid fields
    (‖K R‖ ≤ 1e-10 ‖K‖ ‖R‖), K and M symmetric, and Rᵀ M R gives the exact mass
    ρ V, centroid and box inertia (3×3×3 Gauss is exact for the Q2 mass)."""
    K, M = assemble_grid(IRREGULAR, E, NU, RHO)
    X = IRREGULAR.node_coordinates()
    R = grid_rigid_fields(X)
    assert np.abs(K @ R).max() <= 1e-10 * abs(K).max() * np.abs(R).max()
    assert abs(K - K.T).max() <= 1e-13 * abs(K).max()
    assert abs(M - M.T).max() <= 1e-13 * abs(M).max()
    lo = np.array([e[0] for e in (IRREGULAR.e0, IRREGULAR.e1, IRREGULAR.e2)])
    hi = np.array([e[-1] for e in (IRREGULAR.e0, IRREGULAR.e1, IRREGULAR.e2)])
    d = hi - lo
    m = RHO * np.prod(d)
    c = 0.5 * (lo + hi)
    P = R.T @ (M @ R)
    assert P[0, 0] == pytest.approx(m, rel=1e-12)
    Sc = P[3:, :3]
    assert np.array([Sc[2, 1], Sc[0, 2], Sc[1, 0]]) == pytest.approx(m * c, rel=1e-12)
    Ic = m / 12.0 * np.diag([d[1] ** 2 + d[2] ** 2, d[0] ** 2 + d[2] ** 2, d[0] ** 2 + d[1] ** 2])
    I_O = Ic + m * (c @ c * np.eye(3) - np.outer(c, c))
    assert np.abs(P[3:, 3:] - I_O).max() <= 1e-12 * np.abs(I_O).max()


def test_brick_grid_patch_uniaxial_stretch():
    """Patch test (Bathe §4.4.1): impose the exact uniaxial-stress field
    u = ε (x, −ν y, −ν z), σ_xx = E ε, on the irregular grid.  f = K u must be zero at
    every node off the two x faces (interior and traction-free lateral faces), and on
    the x faces equal the consistent load of the uniform traction ∓E ε: per face
    element a × b, E ε a b (1/6, 4/6, 1/6) ⊗ (1/6, 4/6, 1/6) at its 3 × 3 nodes.  So
    the total reaction is E A ε.  1e-10 relative (round-off)."""
    eps = 1e-3
    K, _M = assemble_grid(IRREGULAR, E, NU, RHO)
    X = IRREGULAR.node_coordinates()
    u = (eps * X * np.array([1.0, -NU, -NU])).ravel()
    f = (K @ u).reshape(-1, 3)
    sigma = E * eps
    a1, a2 = IRREGULAR.node_axes[1], IRREGULAR.node_axes[2]
    load = np.zeros((a1.size, a2.size))  # consistent load on an x face, per unit stress
    simpson = np.array([1.0, 4.0, 1.0]) / 6.0
    for i in range(IRREGULAR.e1.size - 1):
        for j in range(IRREGULAR.e2.size - 1):
            ab = np.diff(IRREGULAR.e1)[i] * np.diff(IRREGULAR.e2)[j]
            load[2 * i : 2 * i + 3, 2 * j : 2 * j + 3] += ab * np.outer(simpson, simpson)
    x0, x1 = IRREGULAR.e0[0], IRREGULAR.e0[-1]
    area = (a1[-1] - a1[0]) * (a2[-1] - a2[0])
    scale = sigma * area
    expected = np.zeros_like(f)
    on0 = np.isclose(X[:, 0], x0)
    on1 = np.isclose(X[:, 0], x1)
    expected[on0, 0] = -sigma * load.ravel()
    expected[on1, 0] = sigma * load.ravel()
    assert np.abs(f - expected).max() <= 1e-10 * scale
    assert f[on1, 0].sum() == pytest.approx(sigma * area, rel=1e-10)
    assert f[on0, 0].sum() == pytest.approx(-sigma * area, rel=1e-10)


def test_brick_cantilever_bending_matches_euler_bernoulli():
    """A 0.2 × 0.02 × 0.02 m steel block of 20 × 2 × 2 Q2 bricks clamped at x = 0
    (all DOF of the nodes on that face deleted): the first two (degenerate, square
    section) bending frequencies against Euler–Bernoulli βL = 1.875104 within 1 %.
    At L/h = 10 the Timoshenko lowering (≈ −0.3 %) and the clamp's restraint of the
    Poisson contraction (stiffening, a few 0.1 %) are the expected 3D deviations;
    measured −0.18 %.  The pair must be degenerate to 1e-6 (square section)."""
    L, h = 0.2, 0.02
    grid = BoxGrid(np.linspace(0.0, L, 21), np.linspace(-h / 2, h / 2, 3), np.linspace(0, h, 3))
    K, M = assemble_grid(grid, E, NU, RHO)
    X = grid.node_coordinates()
    keep = np.flatnonzero(np.repeat(X[:, 0] > 1e-12, 3))
    K, M = K[keep][:, keep].tocsc(), M[keep][:, keep].tocsc()
    lam = np.sort(eigsh(K, k=3, M=M, sigma=0.0, which="LM")[0])
    f = np.sqrt(lam) / (2 * np.pi)
    f_eb = 1.875104**2 / (2 * math.pi * L**2) * math.sqrt(E * h**4 / 12 / (RHO * h * h))
    assert np.all(np.abs(f[:2] / f_eb - 1.0) < 1e-2), (f, f_eb)
    assert abs(f[1] - f[0]) <= 1e-6 * f[0]
    assert f[2] > 1.5 * f[0]  # the next modes (second bending pair) are far above
