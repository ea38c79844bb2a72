"""Modal analysis: families, degenerate pairs, effective mass, rigid-body checks.

References: the in-plane/out-plane split follows from mirror symmetry about the x–y
plane (a planar crank's K and M commute with the reflection z → −z, so every mode is
symmetric or antisymmetric; paper §5.1).  Effective-mass completeness: for
mass-normalised modes Σ_r (φ_rᵀ M r_d)² = r_dᵀ M r_d for any rigid-body field r_d
(NASTRAN Dynamic Analysis User's Guide, "modal effective mass").
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics.modal import MIRROR_CLASS, AnalysisError, ModalSettings, solve_modes
from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web
from crankfe.core.geometry.sections import round_section
from crankfe.core.model.assembly import assemble
from crankfe.core.model.build import build_model
from crankfe.core.model.model import FEModel
from crankfe.core.model.supports import Bearing, MeshControl, Supports

STEEL = Material(210e9, 0.3, 7850.0)
WEB = Web(0.015, 0.062, 0.025, 0.040)
PIN = Cylinder(0.040, 0.022)
JOURNAL = Cylinder(0.045, 0.020)


def i2(angles=(0.0, 180.0)) -> Crankshaft:
    throws = tuple(Throw(math.radians(a), PIN, WEB, WEB) for a in angles)
    return Crankshaft(
        STEEL,
        0.035,
        (JOURNAL,) * (len(throws) + 1),
        throws,
        Cylinder(0.030, 0.035),
        Cylinder(0.065, 0.016),
    )


def shaft(n: int = 20, length: float = 0.5, parts: int = 1) -> FEModel:
    """Straight round shaft(s) along x, ``parts`` disconnected copies."""
    nodes, beams = [], []
    for p in range(parts):
        base = len(nodes)
        nodes += [[x, 0.1 * p, 0.0] for x in np.linspace(0.0, length, n + 1)]
        beams += [[base + i, base + i + 1] for i in range(n)]
    beams = np.array(beams)
    return FEModel(
        STEEL,
        np.array(nodes, float),
        beams,
        np.zeros(len(beams), int),
        np.tile([0.0, 1.0, 0.0], (len(beams), 1)),
        (round_section("d40", 0.04, STEEL.nu),),
        (),
        (),
        (),
        (),
        planar=True,
    )


def test_degenerate_pairs_of_a_round_shaft_are_pure_y_and_pure_z() -> None:
    """A round shaft's bending modes come in equal-frequency pairs; after orientation
    each mode is pure y- or pure z-bending (energy fraction 1 to 1e-8)."""
    res = solve_modes(shaft(), ModalSettings(n_modes=6), free=True)
    bending = [k for k in range(6) if res.energy_fractions[k, 2] < 0.5]
    assert len(bending) >= 4
    for k in bending:
        fy, fz = res.energy_fractions[k, :2]
        assert max(fy, fz) == pytest.approx(1.0, abs=1e-8)
    f = res.frequencies
    assert f[1] == pytest.approx(f[0], rel=1e-8)


def test_planar_crank_modes_are_exactly_in_or_out_of_plane() -> None:
    """Planar I2: K and M commute with the mirror z → −z to roundoff, and in-plane
    modes have no uz, θx, θy, out-plane modes no ux, uy, θz.

    The modes' purity is limited by roundoff in the shift-invert solve, amplified by
    close in-/out-plane pairs (here 1718 and 1744 Hz: ~1e-8 measured, varying with the
    order of floating-point operations), so it is held to 1e-6; a symmetry defect in
    the model shows up at 1e-3 and more, and in the matrix check at any size."""
    from crankfe.core.model.assembly import assemble

    model = build_model(i2(), Supports(), MeshControl(0.01, web_element_size=0.015))
    phys = model.physical_dof_mask()
    sign = np.tile([1.0, 1.0, -1.0, -1.0, -1.0, 1.0], int(phys.sum()) // 6)
    mats = assemble(model)
    for A in (mats.K, mats.M):
        Ap = A.toarray()[np.ix_(phys, phys)]
        assert np.abs(Ap - sign[:, None] * Ap * sign[None, :]).max() < 1e-13 * np.abs(Ap).max()
    res = solve_modes(model, ModalSettings(n_modes=8), free=True)
    for k, fam in enumerate(res.families):
        v = res.shapes[phys, k].reshape(-1, 6)  # the displacement nodes, 6 DOF each
        scale = np.abs(v).max()
        cols = (2, 3, 4) if MIRROR_CLASS[fam] == "in-plane" else (0, 1, 5)
        assert np.abs(v[:, cols]).max() < 1e-6 * scale, (k, fam)
    assert {MIRROR_CLASS[f] for f in res.families} == {"in-plane", "out-plane"}


def test_non_planar_crank_is_not_forced_into_families() -> None:
    """I2 at 0/90°: no mirror plane, so some mode mixes the two planes."""
    model = build_model(i2((0.0, 90.0)), Supports(), MeshControl(0.01, web_element_size=0.015))
    res = solve_modes(model, ModalSettings(n_modes=8), free=True)
    assert "mixed" in res.families


def test_effective_mass_is_complete_on_grounded_bearings() -> None:
    """All modes of a shaft on radial bearings: Σ effective mass in y and z equals the
    shaft mass (the spin and axial rigid modes take x and θx)."""
    crank = i2()
    bearings = (Bearing(1e8, 1e8, n_sets=3),) * 3
    model = build_model(crank, Supports("installed", bearings), MeshControl(0.02, 0.015))
    n = model.n_dof - model.expected_rigid_modes - 2
    res = solve_modes(model, ModalSettings(n_modes=n), free=False)
    total = res.mass_properties.mass
    assert res.effective_mass[:, 1].sum() == pytest.approx(total, rel=1e-6)
    assert res.effective_mass[:, 2].sum() == pytest.approx(total, rel=1e-6)
    assert res.rigid_frequencies.size == 2


def test_modes_are_mass_orthonormal() -> None:
    """Φᵀ M Φ = I and Φᵀ K Φ = diag(ω²) for the returned modes."""
    model = build_model(i2(), Supports(), MeshControl(0.01, web_element_size=0.015))
    res = solve_modes(model, ModalSettings(n_modes=8), free=True)
    mats = assemble(model)
    phi = res.shapes
    assert res.orthogonality_error < 1e-10
    kk = phi.T @ (mats.K @ phi)
    w2 = (2 * np.pi * res.frequencies) ** 2
    assert np.allclose(kk, np.diag(w2), rtol=1e-8, atol=1e-8 * w2.max())


def test_disconnected_model_fails_clearly() -> None:
    """Two unconnected shafts have 12 rigid-body modes: the free-free run must stop
    and say why (ARPACK may resolve only part of a 12-fold zero cluster, so the
    message is checked for the diagnosis, not the count)."""
    with pytest.raises(AnalysisError, match="expected 6: the model is not connected"):
        solve_modes(shaft(parts=2), ModalSettings(n_modes=4), free=True)


def test_rigid_modes_are_deflated_not_found_below_a_threshold() -> None:
    """The six rigid-body shapes of a free-free model are known (translations and
    rotations) and deflated exactly, so no frequency threshold decides what is rigid:
    with rigid_tol = 1e-6 Hz (far below the round-off frequencies, ~1e-4 Hz, an
    iterative solver gives the zero modes) the result is the same as with 1 Hz.  Before,
    modes were sorted by |f| < rigid_tol and this stopped with "0 rigid-body modes"."""
    model = shaft()
    tight = solve_modes(model, ModalSettings(n_modes=6, rigid_tol=1e-6), free=True)
    loose = solve_modes(model, ModalSettings(n_modes=6, rigid_tol=1.0), free=True)
    assert tight.rigid_shapes.shape[1] == 6
    np.testing.assert_allclose(tight.frequencies, loose.frequencies, rtol=1e-12)
    M = assemble(model).M
    gram = tight.rigid_shapes.T @ (M @ tight.rigid_shapes)
    np.testing.assert_allclose(gram, np.eye(6), atol=1e-12)  # M-orthonormal rigid basis
    assert np.abs(tight.shapes.T @ (M @ tight.rigid_shapes)).max() < 1e-8  # deflated


def test_f_max_returns_every_mode_below_the_limit() -> None:
    """f_max: all elastic modes below the limit, none above (compared with n_modes)."""
    model = shaft()
    many = solve_modes(model, ModalSettings(n_modes=30), free=True)
    limit = 0.5 * (many.frequencies[9] + many.frequencies[10])
    res = solve_modes(model, ModalSettings(n_modes=None, f_max=limit), free=True)
    assert res.n_modes == 10
    assert np.allclose(res.frequencies, many.frequencies[:10], rtol=1e-9)


def test_block_suspension_modes_show_as_block_energy() -> None:
    """Consistency check of the block share: the bundled block (45 kg) on its four 2e5 N/m
    mounts has rigid-body suspension frequencies of order √(4k/m)/2π ≈ 13 Hz (the shaft
    rides along on its stiff bearings), so the first six modes lie below 100 Hz with most
    kinetic energy in the block, and the shaft's elastic modes (> 400 Hz) carry little."""
    from crankfe.io.case import load_case

    case = load_case(Path(__file__).resolve().parents[1] / "cases" / "i4_installed.yaml")
    mesh = dataclasses.replace(case.mesh, web_element_size=0.019)  # one brick through t
    model = build_model(case.crankshaft, case.supports, mesh, case.points)
    res = solve_modes(model, ModalSettings(n_modes=9), free=False)
    assert np.allclose(res.energy_fractions.sum(axis=1), 1.0)
    low = res.frequencies < 100.0
    assert low.sum() == 6
    assert np.all(res.energy_fractions[low, 4] > 0.5)
    assert np.all(res.energy_fractions[~low, 4] < 0.1)
    # the shaft's own mass properties: the block and the reciprocating masses left out
    from crankfe.core.model.assembly import model_mass_properties

    own = model_mass_properties(model)
    assert res.mass_properties.mass == pytest.approx(own.mass, rel=1e-12)
    np.testing.assert_allclose(res.mass_properties.inertia, own.inertia, rtol=1e-10, atol=1e-12)


def test_default_measurement_set_has_a_point_on_every_web() -> None:
    """The default set: the axis points plus every web's observation node W, named
    M01 … in order of x; W lies in the middle of the web's end face beyond the pin
    (x = web mid-plane, radius r + pin_extent along the throw)."""
    crank = i2()
    model = build_model(crank, Supports(), MeshControl(0.01, web_element_size=0.015))
    meas = [p for p in model.named_points if p.kind == "measurement"]
    webs = [p for p in model.named_points if p.kind == "web"]
    assert len(webs) == 4 and len({p.node for p in meas}) == len(meas)
    assert {p.node for p in webs} <= {p.node for p in meas}
    xs = [model.nodes[p.node][0] for p in meas]
    assert xs == sorted(xs) and [p.name for p in meas][:2] == ["M01", "M02"]
    from crankfe.core.geometry.geometry import web_placements

    for w, wp in zip(webs, web_placements(crank), strict=True):
        expect_r = crank.crank_radius + wp.web.pin_extent
        y, z = model.nodes[w.node][1:]
        assert model.nodes[w.node][0] == pytest.approx(0.5 * (wp.x0 + wp.x1), abs=1e-12)
        assert np.hypot(y, z) == pytest.approx(expect_r, abs=1e-12)
