"""Torsional vibration: mode families from the kinetic-energy split, the torsional damper
part, and the run-up's angular vibration — against closed forms.

References:
* two inertias on a shaft of torsional stiffness k = G I_p / L, free-free:
  ω² = k (J1 + J2)/(J1 J2); three (J1 –k1– J2 –k2– J3): the roots λ = ω² of
  J1 J2 J3 λ² − (k1 J3 (J1 + J2) + k2 J1 (J2 + J3)) λ + k1 k2 (J1 + J2 + J3) = 0
  (W. Ker Wilson, *Practical Solution of Torsional Vibration Problems*, vol. 1, ch. 2;
  Den Hartog, *Mechanical Vibrations*, 4th ed., 1956, ch. 5);
* the damped vibration absorber (Den Hartog, ch. 3): tuned to f = 1/(1 + μ) every response
  curve |θ1/θst| passes through two fixed points of height sqrt(1 + 2/μ) at
  g² = (1 ± sqrt(μ/(2 + μ)))/(1 + μ), whatever the damping; the untuned viscous
  (Houdaille) damper (ibid.): every curve passes through 1 + 2/μ at ω² = 2 k1/(2 J1 + J2).
  μ = J_ring/J1, g = ω/ω_n, ω_n² = k1/J1.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics.frf import Damping, frf_direct, frf_modal
from crankfe.core.dynamics.modal import (
    DOMINANT_SHARE,
    ModalSettings,
    classify,
    directions,
    energy_fractions,
    solve_modes,
)
from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.sections import round_section
from crankfe.core.model.assembly import assemble
from crankfe.core.model.model import FEModel, PointMass, Spring
from crankfe.core.model.parts import Damper

ROOT = Path(__file__).resolve().parent.parent
LIGHT = Material(210e9, 0.3, 1e-3)  # a shaft of (almost) no inertia of its own
NO_DAMPING = Damping(modal_ratio=0.0, loss_factor=0.0, discrete=True)


def _disk(node: int, J: float, m: float = 1.0) -> PointMass:
    """A disk on the axis: polar inertia J, diametral J/2, mass m."""
    return PointMass(f"disk{node}", node, m, np.diag([J, J / 2, J / 2]), np.zeros(3))


def _model(nodes: list[list[float]], beams: list[tuple[int, int]], masses: list[PointMass],
           springs: tuple[Spring, ...] = (), dampers: tuple[Damper, ...] = (),
           rigid: int = 6, d: float = 0.03) -> FEModel:  # fmt: skip
    """Nodes, round beams of diameter d (LIGHT), disks, springs; a damper's ring on the
    node after the displacement nodes (a generalised node of one DOF)."""
    n_disp = len(nodes)
    rings = [(n_disp + k, 1) for k in range(len(dampers))]
    allnodes = np.array(nodes + [nodes[dm.hub] for dm in dampers], dtype=float)
    b = np.array(beams, dtype=int).reshape(-1, 2)
    return FEModel(LIGHT, allnodes, b, np.zeros(len(b), int), np.tile([0.0, 1.0, 0.0], (len(b), 1)),
                   (round_section("d", d, LIGHT.nu),), (), tuple(masses), springs, (),
                   planar=True, expected_rigid_modes=rigid,
                   generalised_nodes=tuple(n for n, _ in rings),
                   generalised_sizes=tuple(s for _, s in rings),
                   generalised_names=("damper ring",) * len(rings), dampers=dampers)  # fmt: skip


def _shaft_k(length: float, d: float = 0.03) -> float:
    """G I_p / L of the round beam."""
    return LIGHT.G * math.pi * d**4 / 32.0 / length


def test_two_inertias_on_a_shaft() -> None:
    """Free-free J1 –k– J2: the torsion mode at ω² = k (J1 + J2)/(J1 J2) (its family
    "torsion", ≈ 100 % θx energy), to 1e-6 (the shaft's own inertia, ρ = 1e-3 kg/m³)."""
    J1, J2, L = 0.02, 0.005, 0.3
    model = _model([[0, 0, 0], [L, 0, 0]], [(0, 1)], [_disk(0, J1), _disk(1, J2)])
    res = solve_modes(model, ModalSettings(n_modes=None, f_max=1e5), free=True)
    k = _shaft_k(L)
    f = math.sqrt(k * (J1 + J2) / (J1 * J2)) / (2 * math.pi)
    i = int(np.argmin(np.abs(res.frequencies - f)))
    assert res.frequencies[i] == pytest.approx(f, rel=1e-6)
    assert res.families[i] == "torsion"
    assert res.energy_fractions[i, 2] == pytest.approx(1.0, abs=1e-9)


def test_three_inertias_with_a_tuned_damper_ring() -> None:
    """J1 –shaft k1– J2 (hub) –rubber k2– J3 (the damper's ring), free-free: the two
    torsion modes are the roots of the three-inertia frequency equation (module doc),
    to 1e-6; the ring turns with the hub in the rigid spin (6 rigid modes, none more)."""
    J1, J2, J3, L, k2 = 0.02, 0.005, 0.002, 0.3, 1e4
    ring = Damper("damper", 1, 2, J3, k2, 0.0)
    model = _model([[0, 0, 0], [L, 0, 0]], [(0, 1)], [_disk(0, J1), _disk(1, J2)],
                   dampers=(ring,))  # fmt: skip
    res = solve_modes(model, ModalSettings(n_modes=None, f_max=1e5), free=True)
    k1 = _shaft_k(L)
    lam = np.roots([J1 * J2 * J3, -(k1 * J3 * (J1 + J2) + k2 * J1 * (J2 + J3)),
                    k1 * k2 * (J1 + J2 + J3)])  # fmt: skip
    for f in np.sqrt(np.sort(lam.real)) / (2 * math.pi):
        i = int(np.argmin(np.abs(res.frequencies - f)))
        assert res.frequencies[i] == pytest.approx(f, rel=1e-6)
        assert res.families[i] == "torsion"
    assert res.rigid_frequencies.size == 6


def _absorber(J1: float, k1: float, ring: Damper) -> FEModel:
    """The main inertia J1 on one node held by grounded springs (k each, at offsets ±a):
    x-springs at (0, ±a, 0) and (0, 0, ±a), y-springs at (0, 0, ±a), z-springs at
    (0, ±a, 0), so θx sees 2 k a² + 2 k a² = 4 k a² = k1 and is coupled to nothing else;
    the damper's ring on it."""
    a = 0.05
    k = k1 / (4 * a * a)
    ex, ey, ez = np.eye(3)
    at: dict[str, list[tuple[float, float, float]]] = {
        "x": [(0, a, 0), (0, -a, 0), (0, 0, a), (0, 0, -a)],
        "y": [(0, 0, a), (0, 0, -a)],
        "z": [(0, a, 0), (0, -a, 0)],
    }
    axes = {"x": ex, "y": ey, "z": ez}
    springs = tuple(Spring(f"k{d}{i}", 0, np.array(p, float), -1, np.zeros(3), axes[d], k)
                    for d, pts in at.items() for i, p in enumerate(pts))  # fmt: skip
    return _model([[0, 0, 0]], [], [_disk(0, J1)], springs, (ring,), rigid=int(ring.viscous))


def _theta_over_static(model: FEModel, k1: float, w: np.ndarray) -> tuple[np.ndarray, ...]:
    """|θx/θ_st| at the main inertia for a torque there (θ_st = T/k1): direct, modal."""
    mats = assemble(model)
    dof = np.array([model.dofmap.dof(0, 3)])
    f = w / (2 * math.pi)
    modes = solve_modes(model, ModalSettings(n_modes=None, f_max=1e6), free=False, mats=mats)
    direct = frf_direct(model, mats, f, dof, dof, NO_DAMPING).receptance[:, 0, 0]
    modal = frf_modal(model, mats, modes, f, dof, dof, NO_DAMPING).receptance[:, 0, 0]
    return k1 * np.abs(direct), k1 * np.abs(modal)


@pytest.mark.parametrize("zeta", [0.05, 0.3])
def test_tuned_damper_fixed_points(zeta: float) -> None:
    """Den Hartog's fixed points: a rubber damper of μ = 0.1 tuned to f = 1/(1 + μ)
    gives |θ/θ_st| = sqrt(1 + 2/μ) at both fixed-point frequencies for any damping,
    direct and modal FRF alike (to 1e-9)."""
    J1, k1, mu = 0.01, 1e4, 0.1
    wn = math.sqrt(k1 / J1)
    Jr = mu * J1
    wa = wn / (1 + mu)
    ring = Damper("damper", 0, 1, Jr, Jr * wa**2, 2 * zeta * Jr * wn)
    g2 = np.array([1 - math.sqrt(mu / (2 + mu)), 1 + math.sqrt(mu / (2 + mu))]) / (1 + mu)
    for h in _theta_over_static(_absorber(J1, k1, ring), k1, wn * np.sqrt(g2)):
        np.testing.assert_allclose(h, math.sqrt(1 + 2 / mu), rtol=1e-9)


@pytest.mark.parametrize("c", [0.5, 5.0])
def test_viscous_damper_fixed_point(c: float) -> None:
    """The untuned viscous (Houdaille) damper of μ = 0.25: its ring free but for the
    viscous film (one more rigid mode), |θ/θ_st| = 1 + 2/μ at ω² = 2 k1/(2 J1 + J_ring)
    for any damping c, direct and modal FRF alike (to 1e-9)."""
    J1, k1, mu = 0.01, 1e4, 0.25
    ring = Damper("damper", 0, 1, mu * J1, 0.0, c)
    w = np.array([math.sqrt(2 * k1 / (2 * J1 + mu * J1))])
    for h in _theta_over_static(_absorber(J1, k1, ring), k1, w):
        np.testing.assert_allclose(h, 1 + 2 / mu, rtol=1e-9)


def test_energy_fractions_are_a_positive_split() -> None:
    """On the bundled I4 the fractions lie in [0, 1] and sum to 1, each the group's
    φ_gᵀ M_gg φ_g (its DOF alone) over their sum — recomputed here from dense
    principal submatrices; the 524 Hz mode (61 % θx) is "torsion", and no mode with
    less than 60 % in θx or ux is torsion or axial."""
    from crankfe.api.study import Study

    study = Study.from_file(ROOT / "cases" / "i4_reference.yaml")
    res, M = study.modes(), study.matrices.M.toarray()
    e = res.energy_fractions
    assert e.min() >= 0.0 and e.max() <= 1.0
    np.testing.assert_allclose(e.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    comp = directions(study.model)
    groups = [(1, 5), (2, 4), (3,), (0,)]
    hand = np.stack([[phi[m] @ M[np.ix_(m, m)] @ phi[m] for m in
                      (np.isin(comp, g) for g in groups)] for phi in res.shapes.T])  # fmt: skip
    np.testing.assert_allclose(e[:, :4], hand / hand.sum(axis=1, keepdims=True), atol=1e-12)
    i = int(np.argmin(np.abs(res.frequencies - 523.9)))
    assert res.families[i] == "torsion" and 0.6 < e[i, 2] < 0.62
    for fam, row in zip(res.families, e):
        assert (fam == "torsion") == (row[2] >= DOMINANT_SHARE)
        assert (fam == "axial") == (row[3] >= DOMINANT_SHARE and row[2] < DOMINANT_SHARE)


def test_family_rules() -> None:
    """The thresholds of :func:`classify` on made-up fractions: 60 % θx or ux decides,
    then the in-plane share (≥ 90 %, ≤ 10 %), else mixed."""
    rows = np.array([[0.3, 0, 0.7, 0, 0], [0.35, 0, 0, 0.65, 0], [0.5, 0.0, 0.1, 0.4, 0],
                     [0, 0.6, 0.4, 0, 0], [0.4, 0.4, 0.1, 0.1, 0],
                     [0.59, 0, 0.41, 0, 0]])  # fmt: skip
    f_in = np.array([0.3, 1.0, 1.0, 0.0, 0.5, 0.95])
    assert classify(rows, f_in) == ("torsion", "axial", "in-plane", "out-plane", "mixed",
                                    "in-plane")  # fmt: skip


def test_energy_fractions_ignore_cross_coupling() -> None:
    """A mass matrix with strong coupling between two groups (a point mass off the
    axis): φ ∘ (M φ) per DOF would give a negative share, the principal-submatrix split
    does not (each share ≥ 0, by positive semi-definiteness of M_gg)."""
    pm = PointMass("m", 0, 5.0, np.diag([1e-3, 1e-3, 1e-3]), np.array([0.0, 0.0, 0.2]))
    model = _model([[0, 0, 0]], [], [pm])
    M = assemble(model).M
    phi = np.array([[0.0, 1.0, 0.0, 2.0, 0.0, 0.0]]).T  # uy with a θx that opposes it
    naive = (phi * (M @ phi))[:, 0]
    assert naive[3] < 0  # the θx "share" of this motion is negative
    e = energy_fractions(phi, M, directions(model))
    assert e.min() >= 0 and e.sum() == pytest.approx(1.0)


def test_runup_angular_vibration_and_the_damper(tmp_path: Path) -> None:
    """A short run-up of the bundled I4 around its 577 Hz mode (orders 5.5–6.5), with
    and without the bundled damper (cases/i4_runup_damper.yaml): the angular vibration
    is written (deg, units "deg") and read back; twist = pulley − flywheel holds
    order by order for a correlated load case up to the triangle inequality; the
    damper lowers the twist's largest order-6 amplitude by more than half."""
    from crankfe.api.study import Study, load_case

    peaks = []
    for name in ("i4_runup", "i4_runup_damper"):
        case = load_case(ROOT / "cases" / f"{name}.yaml")
        lc = case.load_cases
        assert lc is not None and lc.runup is not None
        short = replace(lc, runup=replace(lc.runup, start=5000.0, stop=6500.0, step=125.0))
        result = Study(replace(case, load_cases=short)).runup()
        a = result.runup.angular
        assert a is not None and a.channels == ("pulley", "flywheel", "twist")
        amp = a.order_amplitude
        assert np.all(amp[..., 2] <= amp[..., 0] + amp[..., 1] + 1e-15)
        six = int(np.flatnonzero(result.runup.orders == 6.0)[0])
        peaks.append(float(amp[:, six, 2].max()))
        path = result.save(tmp_path / f"{name}.h5")
        import h5py

        with h5py.File(path) as f:
            assert f["runup/angular/rms"].attrs["units"] == "deg"
            np.testing.assert_allclose(np.radians(f["runup/angular/rms"][()]), a.rms)
            assert ("dampers" in f["model"]) == (name == "i4_runup_damper")
            if name == "i4_runup_damper":  # the case's damper, in SI with its units
                assert f["model/dampers/k"][0] == 3.0e4
                assert f["model/dampers/k"].attrs["units"] == "N m/rad"
    assert peaks[1] < 0.5 * peaks[0], peaks
