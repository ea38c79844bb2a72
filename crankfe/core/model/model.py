"""The finite-element model built from a :class:`~crankfe.core.geometry.geometry.Crankshaft`.

Plain arrays and frozen dataclasses.  A displacement node has 6 DOF in the order
(ux, uy, uz, θx, θy, θz) (paper Eq. 1), a generalised node its part's amplitudes; where
they are in the global vector only the DOF map says (:attr:`FEModel.dofmap`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.sections import Section
from crankfe.core.model.dofmap import COMPONENTS, DOF_PER_NODE, DofMap
from crankfe.core.model.parts import Beams, Damper, Part, PointMass, Spring, Superelement

__all__ = [
    "DOF_NAMES",
    "Damper",
    "FEModel",
    "NamedPoint",
    "PointMass",
    "Section",
    "Spring",
    "Superelement",
    "journal_point",
]

DOF_NAMES = COMPONENTS


def journal_point(k: int) -> str:
    """The named point of main journal k (0-based, front to rear): "J1", "J2", …; the
    journal a bearing names (:class:`~crankfe.core.model.parts.Spring`)."""
    return f"J{k + 1}"


@dataclass(frozen=True)
class NamedPoint:
    """A named node: kind is journal, pin, nose, flange, block or measurement."""

    name: str
    node: int
    kind: str


@dataclass(frozen=True)
class FEModel:
    """Nodes, beam elements, web superelements, point masses, springs, named points;
    all but the named points are its :attr:`parts`."""

    material: Material
    nodes: np.ndarray  # (n_nodes, 3) coordinates [m]
    beam_nodes: np.ndarray  # (n_beams, 2) int
    beam_section: np.ndarray  # (n_beams,) int index into sections
    beam_orientation: np.ndarray  # (n_beams, 3) unit vector defining local y
    sections: tuple[Section, ...]
    superelements: tuple[Superelement, ...]
    point_masses: tuple[PointMass, ...]
    springs: tuple[Spring, ...]
    named_points: tuple[NamedPoint, ...]
    planar: bool  # all throws in the x–y plane: in-plane / out-plane split is exact
    expected_rigid_modes: int = 6  # free: 6; installed: spin (+ axial without thrust)
    # nodes whose DOF are amplitudes (a web's Craig–Bampton modes, a section's shapes),
    # not displacements, and how many each has (empty: 6 each)
    generalised_nodes: tuple[int, ...] = ()
    generalised_sizes: tuple[int, ...] = ()
    # what labels call them, e.g. "web3 mode" (its DOF: "web3 mode 1" …)
    generalised_names: tuple[str, ...] = ()
    dampers: tuple[Damper, ...] = ()  # torsional dampers (their ring on a generalised node)

    @cached_property
    def dofmap(self) -> DofMap:
        """Where every node's DOF are (:mod:`crankfe.core.model.dofmap`), and what
        labels call the nodes: the first named point on one, a generalised node's name,
        else "node n"."""
        sizes = self.generalised_sizes or (DOF_PER_NODE,) * len(self.generalised_nodes)
        names = [f"node {n}" for n in range(self.n_nodes)]
        for n, name in zip(self.generalised_nodes, self.generalised_names):
            names[n] = name
        for p in reversed(self.named_points):  # the first named point on a node wins
            names[p.node] = p.name
        points = tuple((p.name, p.node) for p in self.named_points)
        generalised = dict(zip(self.generalised_nodes, sizes))
        return DofMap.of(self.n_nodes, generalised, tuple(names), points)

    @cached_property
    def parts(self) -> tuple[Part, ...]:
        """Every part behind one interface (:mod:`crankfe.core.model.parts`), in the order
        they are assembled: the beams (one batch), webs and segments, point masses (the
        block's too), springs (bearings, mounts, ties), torsional dampers."""
        beams: tuple[Part, ...] = ()
        if self.n_beams:
            s, idx = self.sections, self.beam_section
            props = {f: np.array([getattr(s[i], f) for i in idx])
                     for f in ("A", "Iy", "Iz", "J", "ky", "kz")}  # fmt: skip
            m = self.material
            ends = self.nodes[self.beam_nodes[:, 0]], self.nodes[self.beam_nodes[:, 1]]
            beams = (Beams(self.beam_nodes, *ends, self.beam_orientation, props, m.E, m.G, m.rho),)
        return (*beams, *self.superelements, *self.point_masses, *self.springs, *self.dampers)

    def physical_dof_mask(self) -> np.ndarray:
        """(n_dof,) True for displacement/rotation DOF, False for modal amplitudes."""
        return self.dofmap.physical()

    @property
    def n_nodes(self) -> int:
        return int(self.nodes.shape[0])

    @property
    def n_dof(self) -> int:
        return self.dofmap.n_dof

    @property
    def n_beams(self) -> int:
        return int(self.beam_nodes.shape[0])

    def point(self, name: str) -> NamedPoint:
        """The named point called ``name`` (KeyError if absent)."""
        for p in self.named_points:
            if p.name == name:
                return p
        raise KeyError(name)
