"""Invariants of the assembled system that hold for any correct FE model.

* K and M symmetric (both derive from quadratic energy forms).
* M positive definite (kinetic energy > 0 for any motion).
* A free body has exactly 6 zero-energy modes, spanned by the rigid-body fields:
  K R = 0 and the 7th eigenvalue is far from 0.
* Frame indifference: rotating and translating the whole model leaves the
  frequencies unchanged.
* Mass properties of the model (from Rᵀ M R) equal those of the exact solid, and the
  total mass equals ρ Σ volumes computed by hand here.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import scipy.linalg as sla

from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.geometry.crankmass import geometry_mass_properties
from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web
from crankfe.core.geometry.massprops import rigid_body_vectors
from crankfe.core.geometry.sections import rect_section, round_section
from crankfe.core.model.assembly import assemble, model_mass_properties
from crankfe.core.model.build import build_model
from crankfe.core.model.model import FEModel, Section
from crankfe.core.model.supports import MeshControl, Supports

STEEL = Material(210e9, 0.3, 7850.0)
RECT = rect_section("rect_40x20", 0.04, 0.02, STEEL.nu)
ROUND = round_section("round_d50", 0.05, STEEL.nu)

# reference I4 of the brief
WEB = Web(0.019, 0.080, 0.030, 0.050)
PIN = Cylinder(0.048, 0.026)
JOURNALS = tuple(Cylinder(0.055, length) for length in (0.030, 0.024, 0.026, 0.024, 0.030))
NOSE = Cylinder(0.038, 0.050)
FLANGE = Cylinder(0.085, 0.020)
R_CRANK = 0.043


def crank(angles_deg: tuple[float, ...]) -> Crankshaft:
    throws = tuple(Throw(math.radians(a), PIN, WEB, WEB) for a in angles_deg)
    return Crankshaft(STEEL, R_CRANK, JOURNALS[: len(throws) + 1], throws, NOSE, FLANGE)


I4 = crank((0.0, 180.0, 180.0, 0.0))
I3 = crank((0.0, 120.0, 240.0))


@functools.lru_cache(maxsize=4)
def crank_model(angles_deg: tuple[float, ...]) -> FEModel:
    """10 mm beams and one brick through the web thickness (19 mm; the default is t/3):
    the invariants checked here hold for any mesh.  Webs are condensed once per process
    (lru_cache in condensed_web: all webs here share one spec)."""
    return build_model(crank(angles_deg), Supports(), MeshControl(0.01, web_element_size=0.019))


def beam_model(nodes: np.ndarray, ref: np.ndarray, sections: tuple[Section, ...]) -> FEModel:
    """A polyline of beams through ``nodes``; element i uses section i % len(sections)."""
    n = nodes.shape[0] - 1
    return FEModel(
        material=STEEL,
        nodes=nodes,
        beam_nodes=np.column_stack([np.arange(n), np.arange(1, n + 1)]),
        beam_section=np.arange(n) % len(sections),
        beam_orientation=np.tile(ref, (n, 1)),
        sections=sections,
        superelements=(),
        point_masses=(),
        springs=(),
        named_points=(),
        planar=False,
    )


def bent_frame() -> FEModel:
    """A non-straight, non-planar polyline of 8 beams with mixed sections, so that all
    DOF couple (a straight beam would hide errors in the rotation matrices)."""
    rng = np.random.default_rng(7)
    nodes = np.cumsum(rng.uniform(0.05, 0.15, (9, 3)) * [1.0, 0.5, 0.3], axis=0)
    return beam_model(nodes, np.array([0.2, 0.3, 1.0]), (RECT, ROUND))


def straight_rect(n: int = 12, L: float = 0.8) -> FEModel:
    nodes = np.outer(np.linspace(0.0, L, n + 1), [1.0, 0.0, 0.0])
    return beam_model(nodes, np.array([0.0, 1.0, 0.0]), (RECT,))


def physical_rigid_fields(model: FEModel, about: np.ndarray) -> np.ndarray:
    """Rigid-body fields of the model; zero on generalised (modal-amplitude) DOF, e.g.
    the Craig–Bampton web modes, which do not move in a rigid motion."""
    R = np.zeros((model.n_dof, 6))
    phys = np.flatnonzero(~model.dofmap.generalised)
    R[model.dofmap.node_dofs(phys[:, None]).ravel()] = rigid_body_vectors(model.nodes[phys], about)
    return R


def relative_asymmetry(A) -> float:
    A = A.tocsr()
    return abs(A - A.T).max() / abs(A).max()


# ----------------------------------------------------------------------- symmetry
@pytest.mark.parametrize("which", ["frame", "I4"])
def test_K_and_M_symmetric(which):
    """K = Kᵀ and M = Mᵀ to round-off (1e-13 of the largest entry): both are Hessians
    of energies.  Checked on a bent 3D frame and on the full reference I4 (beams +
    condensed web superelements)."""
    model = bent_frame() if which == "frame" else crank_model((0.0, 180.0, 180.0, 0.0))
    mats = assemble(model)
    assert relative_asymmetry(mats.K) <= 1e-13
    assert relative_asymmetry(mats.M) <= 1e-13


@pytest.mark.parametrize("which", ["frame", "I4"])
def test_M_positive_definite(which):
    """Smallest eigenvalue of the dense M is positive, and well above round-off
    (> 1e-9 × the largest; eigh is accurate to ≈ 1e-16 × the largest)."""
    model = bent_frame() if which == "frame" else crank_model((0.0, 180.0, 180.0, 0.0))
    lam = sla.eigh(assemble(model).M.toarray(), eigvals_only=True)
    assert lam[0] > 1e-9 * lam[-1], (lam[0], lam[-1])


# ---------------------------------------------------------------- rigid-body modes
@pytest.mark.parametrize("which", ["frame", "straight", "I4"])
def test_exactly_six_zero_energy_modes(which):
    """A free body: the six rigid-body fields (translations, rotations about an
    arbitrary point) store no strain energy, ‖K R‖ ≤ 1e-10 ‖K‖ ‖R‖, and K φ = λ M φ
    (dense, generalized) has exactly 6 eigenvalues below (1 Hz)², the 7th above
    (10 Hz)²: no mechanism, no spurious constraint."""
    if which == "frame":
        model = bent_frame()
    elif which == "straight":
        model = straight_rect()
    else:
        model = crank_model((0.0, 180.0, 180.0, 0.0))
    mats = assemble(model)
    R = physical_rigid_fields(model, np.array([0.11, -0.07, 0.05]))
    KR = mats.K @ R
    assert np.abs(KR).max() <= 1e-10 * abs(mats.K).max() * np.abs(R).max()
    lam = sla.eigh(mats.K.toarray(), mats.M.toarray(), eigvals_only=True)
    f = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    assert np.all(np.abs(f[:6]) < 1.0), f[:7]
    assert f[6] > 10.0, f[:7]


# ----------------------------------------------------------------- frame invariance
def random_rotation(seed: int) -> np.ndarray:
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


@pytest.mark.parametrize("which", ["straight", "frame"])
@pytest.mark.parametrize("seed", [1, 2])
def test_frequencies_invariant_under_rigid_rotation(which, seed):
    """Rotate every node and every orientation vector by a random proper rotation Q
    and translate by a random vector: the 12 lowest elastic free-free frequencies are
    unchanged to 1e-8 relative (objectivity of the element; the rectangular section
    makes the orientation matter, the two planes differ by a factor 2)."""
    base = straight_rect() if which == "straight" else bent_frame()
    Q = random_rotation(seed)
    shift = np.random.default_rng(seed + 100).normal(size=3)
    rotated = FEModel(
        material=base.material,
        nodes=base.nodes @ Q.T + shift,
        beam_nodes=base.beam_nodes,
        beam_section=base.beam_section,
        beam_orientation=base.beam_orientation @ Q.T,
        sections=base.sections,
        superelements=(),
        point_masses=(),
        springs=(),
        named_points=(),
        planar=False,
    )
    settings = ModalSettings(n_modes=12)
    f0 = solve_modes(base, settings, free=True).frequencies
    f1 = solve_modes(rotated, settings, free=True).frequencies
    assert f0.size == 12
    assert np.max(np.abs(f1 - f0) / f0) < 1e-8, (f0, f1)
    # the rotation was not trivial: the model really moved
    assert np.abs(rotated.nodes - base.nodes).max() > 0.1


# ------------------------------------------------------------------ mass properties
@pytest.mark.parametrize(
    "angles", [(0.0, 180.0, 180.0, 0.0), (0.0, 120.0, 240.0)], ids=["I4", "I3"]
)
def test_model_mass_properties_equal_exact_solid(angles):
    """Mass and CG from the assembled M (beams' consistent mass + condensed webs)
    equal the exact solid's (cylinders and blocks, parallel-axis theorem): consistent
    beam mass and the Q2 brick mass integrate rigid motions exactly and rigid motions
    lie in the span of the condensation basis.  1e-9 relative: mass vs mass, CG vs the
    shaft length.  Inertia to 1e-6 of the largest entry (strict 1e-9: next test)."""
    c = crank(angles)
    mp = model_mass_properties(crank_model(angles))
    ex = geometry_mass_properties(c)
    length = NOSE.length + sum(j.length for j in c.journals) + FLANGE.length
    length += len(c.throws) * (2 * WEB.thickness + PIN.length)
    assert mp.mass == pytest.approx(ex.mass, rel=1e-9)
    assert np.abs(mp.cg - ex.cg).max() <= 1e-9 * length
    # the CG is where symmetry says: identical throws at 0/180/180/0 or 0/120/240 have
    # radial first moments summing to zero, so the CG is on the crank axis
    assert np.abs(ex.cg[1:]).max() <= 1e-12 * length
    assert np.abs(mp.cg[1:]).max() <= 1e-9 * length
    # inertia: see the strict test below; here the level the round-stub meshes reach
    # (measured 2e-7 I4, 3e-7 I3 at the default web mesh, session 2)
    assert np.abs(mp.inertia - ex.inertia).max() <= 1e-6 * np.abs(ex.inertia).max()


@pytest.mark.parametrize(
    "angles", [(0.0, 180.0, 180.0, 0.0), (0.0, 120.0, 240.0)], ids=["I4", "I3"]
)
def test_model_inertia_equals_exact_solid_strict(angles):
    """Inertia tensor about the CG from the assembled M equals the exact solid's to
    1e-9 of the largest entry (the brief's requirement; exact for the beams, the
    rectangular web blocks and the Guyan / Craig–Bampton basis; the mapped-disk stubs'
    second-moment defect is added back at the web's journal node)."""
    mp = model_mass_properties(crank_model(angles))
    ex = geometry_mass_properties(crank(angles))
    assert np.abs(mp.inertia - ex.inertia).max() <= 1e-9 * np.abs(ex.inertia).max()


def test_reference_I4_mass_by_hand():
    """Total mass of the reference I4 = ρ Σ volumes, written out here: nose, five
    journals, four pins, flange (π d² L / 4) and eight web blocks t·w·(r + pin_extent
    + counterweight_extent).  Model (assembled M) and exact geometry both within
    1e-9 relative."""
    rho = 7850.0
    cyl = (
        math.pi
        / 4.0
        * (
            0.038**2 * 0.050
            + 0.055**2 * (0.030 + 0.024 + 0.026 + 0.024 + 0.030)
            + 4 * 0.048**2 * 0.026
            + 0.085**2 * 0.020
        )
    )
    webs = 8 * 0.019 * 0.080 * (0.043 + 0.030 + 0.050)
    m_hand = rho * (cyl + webs)
    assert m_hand == pytest.approx(17.0536, abs=1e-4)  # 5.3125 kg cylinders + 11.7411 kg webs
    assert model_mass_properties(crank_model((0.0, 180.0, 180.0, 0.0))).mass == pytest.approx(
        m_hand, rel=1e-9
    )
    assert geometry_mass_properties(I4).mass == pytest.approx(m_hand, rel=1e-9)
