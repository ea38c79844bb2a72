"""Shaped webs condensed by finite cells (crankfe.core.reduction.webshaped, issue #9).

References: the rectangular block's own condensation (an outline that is a rectangle
is the same solid), the exact mass properties of the shapes (tests/test_shapes.py
checks those against an independent integration), and the same part condensed by
another path (mirror halves against the whole part; a kept core against a fresh one).
Accuracy against solids is in validation/ (CalculiX, README table).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from test_reuse import _tight, assert_matches_direct, one_process, reuse_spy  # noqa: F401

from crankfe.core.geometry.massprops import rigid_body_vectors
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb, OutlineVertex, OutlineWeb
from crankfe.core.reduction import reuse, web

pytestmark = pytest.mark.usefixtures("one_process")  # one process; no core kept after

R, RJ, RP = 0.03, 0.02, 0.015
# a small web (h = t/2) so each condensation takes a fraction of a second
BASE = web.WebSpec(0.015, 0.045, -0.03, 0.05, R, RJ, RP, 0.008, 0.008, 0.0075,
                   210e9, 0.3, 7850.0, n_modes=4)  # fmt: skip
FAN = FanWeb(0.015, 0.034, 0.022, 0.027, FanCounterweight(0.055, math.radians(60), 0.011))


def _shaped(shape) -> web.WebSpec:
    return dataclasses.replace(BASE, shape=shape)


def _close(A: np.ndarray, B: np.ndarray, tol: float) -> bool:
    return float(np.abs(A - B).max()) <= tol * float(np.abs(B).max())


def test_rectangular_outline_is_the_block() -> None:
    """An outline tracing the block's rectangle condenses to the block's K and M (same
    grid, no cut cells; only the node order differs): the interface (Guyan) block to
    1e-10; the fixed-interface modes, Ritz vectors of Krylov spaces started from another
    numbering, to the solver's tolerance: Λ to 1e-4 (crankfe.core.reduction.craig_bampton), their
    mass coupling to the interface to 1e-5."""
    hw = 0.5 * BASE.width
    corners = [(BASE.s_min, -hw), (BASE.s_max, -hw), (BASE.s_max, hw), (BASE.s_min, hw)]
    outline = OutlineWeb(BASE.thickness, tuple(OutlineVertex(c) for c in corners))
    K0, M0 = web.condensed_web.__wrapped__(BASE)
    K1, M1 = web.condensed_web.__wrapped__(_shaped(outline))
    n = K0.shape[0] - BASE.n_modes
    assert _close(K1[:n, :n], K0[:n, :n], 1e-10) and _close(M1[:n, :n], M0[:n, :n], 1e-9)
    assert np.allclose(np.diag(K1)[n:], np.diag(K0)[n:], rtol=1e-4, atol=0)
    # the modes' mass coupling to the interface, free of the modes' signs and of their
    # mixing within the kept set: Σ_k m_k m_kᵀ (measured 4.5e-7 apart)
    G0, G1 = (M[n:, :n].T @ M[n:, :n] for M in (M0, M1))
    assert _close(G1, G0, 1e-5)


def _rigid_mass(spec: web.WebSpec, Mc: np.ndarray) -> np.ndarray:
    masters = np.array([[-spec.journal_stub, 0.0, 0.0],
                        [spec.thickness + spec.pin_stub, spec.crank_radius, 0.0],
                        web.tip_point(spec)])  # fmt: skip
    Rb = np.zeros((Mc.shape[0], 6))
    Rb[:18] = rigid_body_vectors(masters, np.zeros(3))
    return Rb.T @ Mc @ Rb


def test_fan_web_carries_its_exact_mass_properties() -> None:
    """The condensed fan web (cut cells, thinner counterweight) moves as a rigid body
    with the exact mass, first moments and inertia of its shape and stubs
    (crankfe.core.geometry.webregion, closed forms) to 1e-9: the cut-cell quadrature is exact
    for the mass integrand."""
    from crankfe.core.geometry.massprops import combine

    spec = _shaped(FAN)
    _, Mc = web.condensed_web.__wrapped__(spec)
    exact = combine(web._exact_parts(spec))
    P = _rigid_mass(spec, Mc)
    assert P[0, 0] == pytest.approx(exact.mass, rel=1e-9)
    S = P[3:, :3] / P[0, 0]  # = [c]× (crankfe.core.geometry.massprops.model_mass_properties)
    cg = np.array([S[2, 1], S[0, 2], S[1, 0]])
    assert np.allclose(cg, exact.cg, rtol=0.0, atol=1e-9 * spec.s_max)
    d = exact.cg
    i_o = exact.inertia + exact.mass * (d @ d * np.eye(3) - np.outer(d, d))
    assert _close(P[3:, 3:], i_o, 1e-9)


def test_cut_bricks_matrices_are_their_own_quadratures() -> None:
    """Each cut brick of a fan web: K = its cut-cell quadrature + ALPHA × its whole
    brick's 3 × 3 × 3 Gauss stiffness, and its scalar M the cut quadrature's, as
    integrated brick by brick with its own rule (``hex27_quadrature``, one brick a call),
    to 1e-12 of the brick's K.  ``cut_matrices`` integrates each distinct (shape, rule)
    once and the whole-brick stiffness once a shape (issue 22 §5): a brick given another
    shape's void term would move no physics test (ALPHA = 1e-6) but fails here."""
    from crankfe.core.elements.solid import hex27_quadrature
    from crankfe.core.reduction import webshaped

    spec = _shaped(FAN)
    mesh = web.web_mesh(spec)
    assert mesh.cut is not None
    X = mesh.X[mesh.conn[mesh.cut.cut]]
    K, M, of = webshaped.cut_matrices(X, mesh.cut, spec.E, spec.nu, spec.rho)
    x, w = np.polynomial.legendre.leggauss(3)
    gauss = np.stack(np.meshgrid(x, x, x, indexing="ij"), axis=-1).reshape(1, 27, 3)
    w_gauss = np.einsum("a,b,c->abc", w, w, w).reshape(1, 27)
    material = (spec.E, spec.nu, spec.rho)
    shapes = {np.round(b - b[0], 12).tobytes() for b in X}
    assert X.shape[0] > len(shapes) > 1  # bricks of a few shapes, more bricks than shapes
    for i in range(X.shape[0]):
        rule = (mesh.cut.points[i : i + 1], mesh.cut.weights[i : i + 1])
        K_cut, M_cut = hex27_quadrature(X[i : i + 1], *rule, *material)
        K_whole, _ = hex27_quadrature(X[i : i + 1], gauss, w_gauss, *material)
        K_ref = K_cut[0] + webshaped.ALPHA * K_whole[0]
        assert _close(K[of[i]], K_ref, 1e-12)
        assert _close(M[of[i]], M_cut[0], 1e-12)


def test_whole_part_equals_mirror_halves(monkeypatch) -> None:
    """The path for webs without mirror symmetry (solved whole), applied to a symmetric
    fan web, gives the mirror halves' K, M to 1e-9 (same Craig–Bampton reduction) and
    their fixed-interface eigenvalues to the Krylov solver's 1e-4."""
    from crankfe.core.reduction import webshaped

    spec = _shaped(FAN)
    K0, M0 = web.condensed_web.__wrapped__(spec)
    monkeypatch.setattr(webshaped, "symmetric", lambda s: False)
    K1, M1 = web.condensed_web.__wrapped__(spec)
    n = K0.shape[0] - spec.n_modes  # the interface block; modes may differ in sign
    assert _close(K1[:n, :n], K0[:n, :n], 1e-9) and _close(M1[:n, :n], M0[:n, :n], 1e-9)
    assert np.allclose(np.diag(K1)[n:], np.diag(K0)[n:], rtol=1e-4)


@pytest.mark.usefixtures("one_process")
@pytest.mark.parametrize("h", [0.0075, 0.015], ids=["h=t/2", "h=t"])
def test_fan_counterweight_variants_reuse_the_core(monkeypatch, h: float) -> None:
    """A variant of a fan web's counterweight radius and half-angle (≤ 90°) reuses the
    core kept from the base fan web in both halves.  At h = t/2 the core's boundary
    (masters and separator) has more than 500 DOF: it is kept factored and the variant
    equals a direct condensation to 1e-12; at h = t (446) it is kept reduced and the
    variant matches a tightly converged direct one (Guyan blocks to 1e-10, modes to 1e-6:
    tests/test_reuse.py).  At h = t the counterweight's grid meets the core's with
    hanging nodes tied to counterweight nodes: the bricks holding them belong to what
    changes (they once stayed in the kept core, off by 5e-4)."""
    used = reuse_spy(monkeypatch)
    cw = FAN.counterweight
    changed = dataclasses.replace(cw, radius=0.06, half_angle=1.4)
    variant = dataclasses.replace(FAN, counterweight=changed)

    def spec(shape) -> web.WebSpec:
        return dataclasses.replace(BASE, shape=shape, element_size=h)

    coupled = h == 0.015
    K_ref, M_ref = (_tight(monkeypatch, spec(variant)) if coupled
                    else web.condensed_web.__wrapped__(spec(variant)))  # fmt: skip
    reuse.keep_cores(2)
    web.condensed_web.__wrapped__(spec(FAN))
    assert all(isinstance(k, reuse.KeptReduced) == coupled for k in reuse._KEPT.values())
    K, M = web.condensed_web.__wrapped__(spec(variant))
    assert used == [False, False, True, True]
    if coupled:
        assert_matches_direct(K, M, K_ref, M_ref, BASE.n_modes)
    else:
        assert _close(K, K_ref, 1e-12) and _close(M, M_ref, 1e-12)


def test_model_of_shaped_webs_has_the_exact_mass_properties() -> None:
    """A one-throw crank at 30° with an asymmetric outline as its front web and the
    same outline as its rear web: the assembled model's mass,
    CG and inertia (rigid-body energy of M) equal the exact solid's
    (geometry_mass_properties: journals, pin, closed-form web shapes) to 1e-9.  A rear
    web's local τ is −e_t, so this fails unless its outline is mirrored into it."""
    from crankfe.core.geometry.crankmass import geometry_mass_properties
    from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw
    from crankfe.core.model.assembly import model_mass_properties
    from crankfe.core.model.build import build_model
    from crankfe.core.model.supports import MeshControl, Supports

    skew = OutlineWeb(0.015, (
        OutlineVertex((-0.03, -0.025)), OutlineVertex((0.052, -0.02)),
        OutlineVertex((0.052, 0.03), radius=0.05), OutlineVertex((-0.01, 0.04)),
        OutlineVertex((-0.03, 0.02), through=(-0.035, 0.0))))  # fmt: skip
    for front, rear in ((skew, skew),):
        throw = Throw(math.radians(30.0), Cylinder(2 * RP, 0.02), front, rear)
        crank = Crankshaft(Material(210e9, 0.3, 7850.0), R, (Cylinder(2 * RJ, 0.02),) * 2, (throw,))
        model = build_model(crank, Supports(), MeshControl(0.01, web_element_size=0.0075))
        mp, ex = model_mass_properties(model), geometry_mass_properties(crank)
        assert mp.mass == pytest.approx(ex.mass, rel=1e-9)
        assert np.abs(mp.cg - ex.cg).max() <= 1e-9 * 0.1
        assert np.abs(mp.inertia - ex.inertia).max() <= 1e-9 * np.abs(ex.inertia).max()
