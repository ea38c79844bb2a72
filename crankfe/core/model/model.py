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

__all__ = [
    "DOF_NAMES",
    "FEModel",
    "NamedPoint",
    "PointMass",
    "Section",
    "Spring",
    "Superelement",
]

DOF_NAMES = COMPONENTS


@dataclass(frozen=True)
class Superelement:
    """Stiffness and mass condensed onto a few nodes (a web), global axes.

    nodes: node indices (displacement nodes, then the generalised nodes of its section
    shapes and modes); K, M: matrices over the DOF of those nodes in the map's order
    (``FEModel.dofmap.dofs(nodes)``: 6 a displacement node, its amplitudes a generalised one).
    """

    name: str
    nodes: tuple[int, ...]
    K: np.ndarray
    M: np.ndarray


@dataclass(frozen=True)
class PointMass:
    """Rigid mass attached to ``node`` with its CG at ``node + offset`` (like CONM2).

    inertia: 3×3 tensor about the CG [kg m²], global axes.  ``directions`` limits the
    translational mass to some global directions (e.g. (1,) for a reciprocating mass
    acting along y only); None means all three.  part: "crankshaft" (counted in the
    shaft's mass properties), "reciprocating" or "block".
    """

    name: str
    node: int
    mass: float
    inertia: np.ndarray
    offset: np.ndarray
    directions: tuple[int, ...] | None = None
    part: str = "crankshaft"


@dataclass(frozen=True)
class Spring:
    """Linear spring + dashpot along unit ``direction`` between two points.

    Point a is ``node_a + offset_a`` (rigidly carried by node_a's 6 DOF), point b is
    ``node_b + offset_b``, or ground when node_b is -1.  Force = k δ + c δ̇ with
    δ = (u_a - u_b)·direction.  ``role``: "bearing" (a main bearing of journal
    ``journal``, 1-based: its force is that bearing's force; point a is on that journal,
    point b on the block or ground), "mount" (engine block on its mounts) or "other";
    the name is only a label.
    """

    name: str
    node_a: int
    offset_a: np.ndarray
    node_b: int
    offset_b: np.ndarray
    direction: np.ndarray
    k: float
    c: float = 0.0
    role: str = "other"
    journal: int = 0


@dataclass(frozen=True)
class NamedPoint:
    """A named node: kind is journal, pin, nose, flange, block or measurement."""

    name: str
    node: int
    kind: str


@dataclass(frozen=True)
class FEModel:
    """Nodes, beam elements, web superelements, point masses, springs, named points."""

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
