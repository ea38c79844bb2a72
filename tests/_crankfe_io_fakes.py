"""A tiny hand-made FE model and modal result, for I/O tests that need no solver."""

from __future__ import annotations

import numpy as np

from crankfe.core.dynamics.modal import ModalResult
from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.massprops import MassProperties
from crankfe.core.model.model import FEModel, NamedPoint, PointMass, Section, Spring, Superelement

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)


def fake_model() -> FEModel:
    """Three nodes on the x axis, two round beams, one superelement, one mass, one spring."""
    nodes = np.array([[0.0, 0.0, 0.0], [0.05, 0.0, 0.0], [0.10, 0.0, 0.0]])
    d = 0.055
    area = np.pi * d**2 / 4
    inertia = np.pi * d**4 / 64
    section = Section("journal", "round", (d,), area, inertia, inertia, 2 * inertia, 0.9, 0.9)
    se = Superelement("web 1", (1, 2), np.eye(12) * 1e6, np.eye(12) * 0.1, "web")
    pm = PointMass("pulley", 0, 1.2, np.diag([3.5e-3, 1.9e-3, 1.9e-3]), np.zeros(3))
    recip = PointMass("recip P1", 2, 0.55, np.zeros((3, 3)), np.zeros(3), directions=(1,))
    spring = Spring("B1 y", 1, np.zeros(3), -1, np.zeros(3), np.array([0.0, 1.0, 0.0]), 5e8, 2e3)
    named = (NamedPoint("J1", 1, "journal"), NamedPoint("nose", 0, "nose"))
    return FEModel(
        material=STEEL,
        nodes=nodes,
        beam_nodes=np.array([[0, 1], [1, 2]]),
        beam_section=np.array([0, 0]),
        beam_orientation=np.array([[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]),
        sections=(section,),
        superelements=(se,),
        point_masses=(pm, recip),
        springs=(spring,),
        named_points=named,
        planar=True,
    )


def fake_result(n_modes: int = 2) -> ModalResult:
    """An 'elastic' result on the fake model (values are arbitrary but well formed)."""
    rng = np.random.default_rng(1)
    energy = np.tile([0.7, 0.1, 0.15, 0.05, 0.0], (n_modes, 1))
    return ModalResult(
        frequencies=np.linspace(512.25, 1500.5, n_modes),
        shapes=rng.standard_normal((18, n_modes)),
        families=tuple("in-plane" if i % 2 == 0 else "out-plane" for i in range(n_modes)),
        energy_fractions=energy,
        effective_mass=np.abs(rng.standard_normal((n_modes, 6))),
        rigid_frequencies=np.zeros(6),
        rigid_shapes=rng.standard_normal((18, 6)),
        orthogonality_error=3.2e-13,
        mass_properties=MassProperties(
            mass=11.5, cg=np.array([0.2, 0.0, 0.0]), inertia=np.diag([0.1, 0.3, 0.3])
        ),
        free=True,
    )


# the smallest valid case file (an I4 with common dimensions, free-free)
MINIMAL = """\
material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}
crankshaft:
  crank_radius: 43 mm
  throw_angles: [0, 180, 180, 0]
  journals: {diameter: 55 mm, length: 24 mm}
  pins: {diameter: 48 mm, length: 26 mm}
  webs: {thickness: 19 mm, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}
"""
