"""The crank train's masses in the model (issue 24, items 1, 5, 6): the con-rod big end's
rotating mass at every pin (radial), the pistons along the cylinder axes, what
``crankfe check`` lists of them, and the model's CG and effective masses when a point
mass acts along some directions only."""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np
import pytest

import crankfe
from crankfe.api.check import summarize
from crankfe.core.model.assembly import (
    decoupled_rigid_fields,
    model_mass_properties,
    rigid_body_fields,
    rigid_body_mass,
)
from crankfe.core.model.parts import PointMass

M_ROT = 0.4  # kg, inertia_forces.rotating_mass of cases/i4_runup, v8_crossplane, v6_60


@cache
def _study(name: str, rotating: float | None = None) -> crankfe.Study:
    """The bundled case, or the same with every throw's rotating mass set."""
    study = crankfe.Study.from_file(f"cases/{name}.yaml")
    if rotating is None:
        return study
    c = study.case
    throws = tuple(replace(t, rotating_mass=rotating) for t in c.crankshaft.throws)
    return crankfe.Study(replace(c, crankshaft=replace(c.crankshaft, throws=throws)))


def test_a_rotating_mass_is_radial_and_turns_with_the_crank() -> None:
    """A big end's point mass (directions y, z) has no axial mass and no rotary inertia,
    and its 6×6 matrix is invariant under any rotation about the shaft axis x
    (Q M Qᵀ = M, Q = diag(R_x, R_x)): an isotropic radial mass, as a mass turning with
    the pin must be in the stationary frame."""
    pm = PointMass("rotating1", 0, 0.4, np.zeros((3, 3)), np.zeros(3), (1, 2), "rotating")
    Mn = pm.M()[0]
    assert np.allclose(np.diag(Mn), [0.0, 0.4, 0.4, 0.0, 0.0, 0.0], rtol=0, atol=1e-15)
    for angle in np.radians([17.0, 90.0, 233.0]):
        c, s = np.cos(angle), np.sin(angle)
        Rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
        Q = np.kron(np.eye(2), Rx)
        assert np.allclose(Q @ Mn @ Q.T, Mn, rtol=0, atol=1e-15)


@pytest.mark.parametrize(("name", "cylinders"), [("i4_runup", 4), ("v8_crossplane", 8),
                                                 ("v6_60", 6)])  # fmt: skip
def test_the_rotating_masses_add_one_big_end_per_cylinder_in_y_and_z(
    name: str, cylinders: int
) -> None:
    """Mass sum: the model's rigid-body mass M_rb = Rᵀ M R gains exactly n_cyl · m_rot in
    y and z and nothing in x (inline one big end per pin, V two, split-pin V one per
    half-pin), and the y first moment about z gains m_rot Σ_c x_c, x_c the pin (or
    half-pin) centre of cylinder c (closed form: a point mass m at p adds m p × e_y)."""
    with_, without = _study(name), _study(name, 0.0)
    assert with_.case.crankshaft.throws[0].rotating_mass == M_ROT
    d = (rigid_body_mass(with_.model, None, with_.matrices.M).matrix
         - rigid_body_mass(without.model, None, without.matrices.M).matrix)  # fmt: skip
    assert d[0, 0] == pytest.approx(0.0, abs=1e-12)
    assert d[1, 1] == pytest.approx(cylinders * M_ROT, rel=1e-12)
    assert d[2, 2] == pytest.approx(cylinders * M_ROT, rel=1e-12)
    model = with_.layout
    pins = [p for p in model.named_points if p.kind == "pin"]
    per_pin = cylinders // len(pins)
    x_sum = sum(per_pin * float(model.nodes[p.node][0]) for p in pins)
    assert d[5, 1] == pytest.approx(M_ROT * x_sum, rel=1e-9)  # (p × e_y)_z = x


def test_the_rotating_mass_moves_the_frequencies() -> None:
    """cases/i4_runup.yaml: with its 0.4 kg big ends the 577.3 Hz mode of the bare pins
    falls to 565.1 Hz, the issue's independent rebuild (0.4 kg in y and z at each pin);
    with 0 kg the frequencies are those of a model without the part."""
    f = _study("i4_runup").modes().frequencies
    f0 = _study("i4_runup", 0.0).modes().frequencies
    near = lambda fs, x: float(fs[np.argmin(np.abs(fs - x))])  # noqa: E731
    assert near(f0, 577.3) == pytest.approx(577.3, abs=0.05)
    assert near(f, 565.1) == pytest.approx(565.1, abs=0.05)
    assert not any(p.body == "rotating" for p in _study("i4_runup", 0.0).layout.point_masses)


def test_check_lists_the_crank_train_of_every_layout() -> None:
    """``check`` on cases/v8_crossplane.yaml: 8 pistons, 4.4 kg, each pin 1.1 kg held as
    0.55 kg along y and 0.55 kg along z (two 0.55 kg pistons on axes ±45°: 2 m cos²45°,
    2 m sin²45°), and 8 big ends, 0.8 kg radial at each pin; the 60° V6's half-pins one
    piston each (0.55 cos²30° = 0.4125 kg along y, 0.1375 kg along z)."""
    s = summarize(_study("v8_crossplane"))
    assert s.cylinders == 8
    assert sum(r.mass for r in s.reciprocating) == pytest.approx(4.4, rel=1e-12)
    assert [r.pin for r in s.reciprocating] == ["P1", "P2", "P3", "P4"]
    for r in s.reciprocating:
        assert r.along == pytest.approx((0.0, 0.55, 0.55), rel=1e-12)
    assert [(r.mass, r.along) for r in s.rotating] == [(0.8, (0.0, 0.8, 0.8))] * 4
    v6 = summarize(_study("v6_60"))
    assert v6.cylinders == 6 and len(v6.reciprocating) == 6
    assert v6.reciprocating[0].along == pytest.approx((0.0, 0.4125, 0.1375), rel=1e-12)
    assert sum(r.mass for r in v6.rotating) == pytest.approx(6 * M_ROT, rel=1e-12)


def test_check_prints_the_crank_train() -> None:
    """The printed lines of the V8 say 4.4 kg of 8 pistons along y and z, and 3.2 kg of
    8 big ends, radial."""
    from typer.testing import CliRunner

    from crankfe import cli

    out = CliRunner().invoke(cli.app, ["check", "cases/v8_crossplane.yaml"]).stdout
    assert ("reciprocating   4.4 kg  (1.1 kg at P1 P2 P3 P4, 0.55 kg along y + 0.55 kg "
            "along z; 8 pistons)") in out  # fmt: skip
    assert "rotating        3.2 kg  (0.8 kg at P1 P2 P3 P4, radial (y and z); 8 big ends)" in out


def _hand_centres(study: crankfe.Study) -> np.ndarray:
    """(3, 3) row j the CG of the mass that moves along j, by hand: the shaft (its own
    mass properties, every part isotropic), the block (mass and CG of the case) and each
    piston m at its pin, along y only (cases/i4_installed.yaml)."""
    model, block = study.model, study.case.supports.block
    assert block is not None
    shaft = model_mass_properties(model)
    m = shaft.mass + block.mass
    first = shaft.mass * shaft.cg + block.mass * np.asarray(block.cg)
    pins = [model.nodes[p.node] for p in model.named_points if p.kind == "pin"]
    piston = study.case.crankshaft.throws[0].reciprocating_mass
    rows = [first / m, (first + piston * sum(pins)) / (m + piston * len(pins)), first / m]
    return np.array(rows)


def test_the_model_cg_takes_each_coordinate_from_consistent_masses() -> None:
    """cases/i4_installed.yaml (pistons along y only): the model's CG x is that of the
    mass moving along x, 0.246049 m (the issue's true value; Σ m_y x / m_x gave
    0.253694 m), and every centre of :class:`RigidBodyMass` matches the hand sums."""
    study = _study("i4_installed")
    rb = rigid_body_mass(study.model, None, study.matrices.M)
    hand = _hand_centres(study)
    assert rb.cg[0] == pytest.approx(0.246049, abs=5e-7)
    assert np.allclose(rb.centres, hand, rtol=0, atol=1e-9)
    block = study.case.supports.block
    assert block is not None
    m = model_mass_properties(study.model).mass + block.mass  # what moves along x and z
    assert rb.masses == pytest.approx([m, m + 4 * 0.55, m], rel=1e-12)
    assert model_mass_properties(study.model, None, study.matrices.M).cg == pytest.approx(rb.cg)


def test_rotational_effective_masses_against_a_hand_computation() -> None:
    """Γ_k = Φᵀ M r_k with r_k the unit rotation about axis k through the line along
    which it moves no mass on the whole, built by hand (rigid_body_fields about a point
    from :func:`_hand_centres`): about x through (y of the z-moving mass, z of the
    y-moving), about y through (x of the z-moving, z of the x-moving), about z through
    (x of the y-moving, y of the x-moving).  The installed modes' rotational effective
    masses Γ_k² equal them, and the decoupled fields are M-orthogonal to translation."""
    study = _study("i4_installed")
    modes, model, M = study.modes(), study.model, study.matrices.M
    c = _hand_centres(study)
    about = {3: (0.0, c[2, 1], c[1, 2]), 4: (c[2, 0], 0.0, c[0, 2]), 5: (c[1, 0], c[0, 1], 0.0)}
    for k, point in about.items():
        r = rigid_body_fields(model, np.array(point))[:, k]
        gamma2 = (modes.shapes.T @ (M @ r)) ** 2
        col = modes.effective_mass[:, k]
        assert np.allclose(col, gamma2, rtol=0, atol=1e-10 * col.max())
    R = decoupled_rigid_fields(model, M)
    cross = R[:, :3].T @ (M @ R[:, 3:])
    assert np.abs(cross).max() < 1e-10 * np.abs(R[:, :3].T @ (M @ R[:, :3])).max()
