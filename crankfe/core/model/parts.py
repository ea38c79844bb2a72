"""The parts of a model, behind one interface (as petrobras/ross's elements have ``K()``,
``M()``, ``C()`` and a DOF mapping, and scikit-fem's assembly reads only the DOF an
element declares).

A :class:`Part` has a ``kind``, the ``body`` its mass belongs to, the global DOF it acts
on (``dofs(dofmap)``, (n_el, k): a part may be a batch of like elements) and its element
matrices ``K()``, ``M()``, ``C()`` ((n_el, k, k) in global axes, None where it has none).
Assembly adds them; nothing else about a part is read there.

Kinds: ``beam`` (Timoshenko elements, :mod:`crankfe.core.elements.beam`: Kg = Tᵀ K T with
T = diag(R, R, R, R)); ``web`` and ``segment`` (condensed 3D parts, :class:`Superelement`);
``point mass`` and ``block`` (a rigid mass at offset d, like NASTRAN CONM2: u_cg = u + θ × d
= A q, A = [I, −[d]×], M = Aᵀ m A + diag(0, J)); ``bearing`` (one spring set of the main
bearing of a named journal), ``mount`` (the block on a mount) and ``tie`` (any other
spring): δ = g·q with g = [e, d_a × e | −e, −d_b × e], K = k g gᵀ, C = c g gᵀ;
``damper`` (a torsional damper: a ring on its own angle DOF, coupled to a hub node's θx).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal, Protocol, get_args

import numpy as np

from crankfe.core.elements.beam import local_matrices, rotation_matrices
from crankfe.core.model.dofmap import DofMap

__all__ = [
    "PART_KINDS",
    "SPRING_ROLES",
    "Beams",
    "Damper",
    "Part",
    "PartKind",
    "PointMass",
    "SolidPlacement",
    "Spring",
    "SpringRole",
    "Superelement",
    "point_mass_matrix",
    "skew",
    "spring_vector",
]

PartKind = Literal[
    "beam", "web", "segment", "point mass", "block", "bearing", "mount", "tie", "damper"
]
PART_KINDS: tuple[PartKind, ...] = get_args(PartKind)
SpringRole = Literal["bearing", "mount", "tie"]
SPRING_ROLES: tuple[SpringRole, ...] = get_args(SpringRole)


class Part(Protocol):
    """What assembly, mass properties and the result file read of a part."""

    @property
    def name(self) -> str: ...

    @property
    def kind(self) -> PartKind: ...

    @property
    def body(self) -> str | None:
        """The body its mass belongs to ("crankshaft", "reciprocating", "block"); None
        for a massless part (a spring), which every assembly includes."""
        ...

    def dofs(self, dofmap: DofMap) -> np.ndarray:
        """(n_el, k) the global DOF each element acts on, from the DOF map."""
        ...

    def K(self) -> np.ndarray | None: ...

    def M(self) -> np.ndarray | None: ...

    def C(self) -> np.ndarray | None: ...


def skew(d: np.ndarray) -> np.ndarray:
    """Cross-product matrix: skew(d) @ v = d × v."""
    return np.array([[0.0, -d[2], d[1]], [d[2], 0.0, -d[0]], [-d[1], d[0], 0.0]])


def translational_mass(
    mass: float, directions: tuple[int, ...] | None, axis: tuple[float, float, float] | None
) -> np.ndarray:
    """3×3 translational mass: m 1, m along some global ``directions`` only, or m e eᵀ
    for a mass that moves along the unit vector ``axis`` e only (kinetic energy
    ½ m (e·u̇)²: a piston on its cylinder axis)."""
    if axis is not None:
        e = np.asarray(axis, dtype=float)
        return mass * np.outer(e, e)
    mask = np.zeros(3)
    mask[list(directions) if directions is not None else [0, 1, 2]] = 1.0
    return mass * np.diag(mask)


def point_mass_matrix(
    mass: float,
    inertia: np.ndarray,
    offset: np.ndarray,
    directions: tuple[int, ...] | None,
    axis: tuple[float, float, float] | None = None,
) -> np.ndarray:
    """6×6 mass matrix of a rigid mass at ``offset`` from its node
    (:func:`translational_mass` for ``directions`` and ``axis``)."""
    A = np.hstack([np.eye(3), -skew(offset)])
    Mn = A.T @ translational_mass(mass, directions, axis) @ A
    Mn[3:, 3:] += inertia
    return Mn


def spring_vector(
    direction: np.ndarray, offset_a: np.ndarray, offset_b: np.ndarray, grounded: bool
) -> np.ndarray:
    """g with δ = g·q for q = (q_a, q_b) (6 entries when grounded, else 12)."""
    ga = np.concatenate([direction, np.cross(offset_a, direction)])
    if grounded:
        return ga
    return np.concatenate([ga, -np.concatenate([direction, np.cross(offset_b, direction)])])


@dataclass(frozen=True)
class Beams:
    """Every beam element of a model, as one batch: ``nodes`` (n, 2), end points p1, p2
    (n, 3), ``orientation`` (n, 3) the local y reference, section properties (n,) each
    and the material's E, G, ρ."""

    nodes: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    orientation: np.ndarray
    section: dict[str, np.ndarray]  # A, Iy, Iz, J, ky, kz
    E: float
    G: float
    rho: float
    name: str = "beams"
    kind: PartKind = "beam"
    body: str | None = "crankshaft"

    @cached_property
    def _matrices(self) -> tuple[np.ndarray, np.ndarray]:
        s, L = self.section, np.linalg.norm(self.p2 - self.p1, axis=1)
        Kl, Ml = local_matrices(L, self.E, self.G, self.rho, s["A"], s["Iy"], s["Iz"], s["J"],
                                s["ky"], s["kz"])  # fmt: skip
        R = rotation_matrices(self.p1, self.p2, self.orientation)
        T = np.zeros((L.size, 12, 12))
        for b in range(4):
            T[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = R
        Tt = np.transpose(T, (0, 2, 1))
        return Tt @ Kl @ T, Tt @ Ml @ T

    def dofs(self, dofmap: DofMap) -> np.ndarray:
        return dofmap.node_dofs(self.nodes)

    def K(self) -> np.ndarray:
        return self._matrices[0]

    def M(self) -> np.ndarray:
        return self._matrices[1]

    def C(self) -> None:
        return None


@dataclass(frozen=True)
class SolidPlacement:
    """Where a condensed part's 3D mesh sits (what a deck writer needs to write it as
    solids): its spec (a WebSpec or CylinderSpec, :mod:`crankfe.core.reduction`), global
    = origin + rotation @ local, and per section (in the spec's section order) the
    generalised node carrying its shapes (−1: held at zero, a rigid section) and L, the
    map from those global shape amplitudes to the part's local ones."""

    spec: object
    rotation: np.ndarray
    origin: np.ndarray
    section_shapes: tuple[int, ...]
    section_maps: tuple[np.ndarray, ...]


@dataclass(frozen=True)
class Superelement:
    """Stiffness and mass condensed onto a few nodes, global axes: a ``web`` or a
    journal/pin ``segment`` (:mod:`crankfe.core.model.placement`).

    nodes: node indices (displacement nodes, then the generalised nodes of its section
    shapes and modes); Ke, Me: matrices over the DOF of those nodes in the map's order
    (``dofmap.dofs(nodes)``: 6 a displacement node, its amplitudes a generalised one).
    """

    name: str
    nodes: tuple[int, ...]
    Ke: np.ndarray
    Me: np.ndarray
    kind: Literal["web", "segment"]
    body: str | None = "crankshaft"
    placement: SolidPlacement | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if self.kind not in ("web", "segment"):
            raise ValueError(f"a superelement is a web or a segment, not {self.kind!r}")

    def dofs(self, dofmap: DofMap) -> np.ndarray:
        return dofmap.dofs(self.nodes)[None]

    def K(self) -> np.ndarray:
        return self.Ke[None]

    def M(self) -> np.ndarray:
        return self.Me[None]

    def C(self) -> None:
        return None


@dataclass(frozen=True)
class PointMass:
    """Rigid mass attached to ``node`` with its CG at ``node + offset`` (like CONM2).

    inertia: 3×3 tensor about the CG [kg m²], global axes.  ``directions`` limits the
    translational mass to some global directions (e.g. (1,) for a reciprocating mass
    acting along y only); None means all three.  ``axis`` (a unit vector, with
    ``directions`` None) instead lets it move along that one line only: m e eᵀ (a
    piston on a split-pin V's half-pin, whose bank axis is neither y nor z).  part: the
    body it belongs to, "crankshaft" (counted in the shaft's mass properties),
    "reciprocating" (pistons, along the cylinder axes), "rotating" (con-rod big ends,
    radial: directions (1, 2)) or "block" (the engine block: kind "block").
    """

    name: str
    node: int
    mass: float
    inertia: np.ndarray
    offset: np.ndarray
    directions: tuple[int, ...] | None = None
    part: str = "crankshaft"
    axis: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if self.axis is not None and (
            self.directions is not None or abs(float(np.linalg.norm(self.axis)) - 1.0) > 1e-12
        ):
            raise ValueError(
                f"point mass {self.name}: an axis is a unit vector, without directions"
            )

    @property
    def directional(self) -> bool:
        """Whether the mass moves along some directions or one axis only."""
        return self.directions is not None or self.axis is not None

    def along(self) -> np.ndarray:
        """(3,) [kg] the mass that moves along x, y, z: the diagonal of its
        :func:`translational_mass`."""
        return np.diag(translational_mass(self.mass, self.directions, self.axis)).copy()

    @property
    def kind(self) -> PartKind:
        return "block" if self.part == "block" else "point mass"

    @property
    def body(self) -> str:
        return self.part

    def dofs(self, dofmap: DofMap) -> np.ndarray:
        return dofmap.node_dofs(np.array([[self.node]]))

    def K(self) -> None:
        return None

    def M(self) -> np.ndarray:
        return point_mass_matrix(self.mass, self.inertia, self.offset, self.directions,
                                 self.axis)[None]  # fmt: skip

    def C(self) -> None:
        return None


@dataclass(frozen=True)
class Spring:
    """Linear spring + dashpot along unit ``direction`` between two points.

    Point a is ``node_a + offset_a`` (rigidly carried by node_a's 6 DOF), point b is
    ``node_b + offset_b``, or ground when node_b is -1.  Force = k δ + c δ̇ with
    δ = (u_a - u_b)·direction.  ``role`` is its kind: "bearing" (a spring set of the main
    bearing of the journal whose named point is ``journal``: point a on that journal,
    point b on the block or ground), "mount" (the engine block on a mount) or "tie"; the
    name is only a label.
    """

    name: str
    node_a: int
    offset_a: np.ndarray
    node_b: int
    offset_b: np.ndarray
    direction: np.ndarray
    k: float
    c: float = 0.0
    role: SpringRole = "tie"
    journal: str = ""
    body: str | None = None

    def __post_init__(self) -> None:
        if self.role not in SPRING_ROLES:
            raise ValueError(f"spring role {self.role!r} is not one of {SPRING_ROLES}")
        if (self.role == "bearing") != bool(self.journal):
            raise ValueError(f"{self.name}: a bearing spring, and only one, names its journal")

    @property
    def kind(self) -> PartKind:
        return self.role

    @property
    def grounded(self) -> bool:
        return self.node_b < 0

    @cached_property
    def g(self) -> np.ndarray:
        """δ = g·q over :meth:`dofs` (:func:`spring_vector`)."""
        return spring_vector(self.direction, self.offset_a, self.offset_b, self.grounded)

    def dofs(self, dofmap: DofMap) -> np.ndarray:
        nodes = [self.node_a] if self.grounded else [self.node_a, self.node_b]
        return dofmap.node_dofs(np.array([nodes]))

    def K(self) -> np.ndarray:
        return (self.k * np.outer(self.g, self.g))[None]

    def M(self) -> None:
        return None

    def C(self) -> np.ndarray:
        return (self.c * np.outer(self.g, self.g))[None]


@dataclass(frozen=True)
class Damper:
    """A torsional vibration damper on the crank axis: a ring of polar inertia J [kg m²]
    whose angle ψ (the one amplitude of generalised node ``ring``) is coupled to the
    hub node's θx by a torsional spring k [N m/rad] and a dashpot c [N m s/rad]: a tuned
    rubber damper; k = 0 is a viscous (Houdaille) damper, the ring on its silicone film
    only.  The ring's mass m and its diametral inertia J/2 (a thin ring) ride with the
    hub, which carries it radially.  Over q = (hub ux … θz, ψ):

        T = ½ m |u̇|² + ½ (J/2)(θ̇y² + θ̇z²) + ½ J ψ̇²,
        V = ½ k (θx − ψ)²,   D = ½ c (θ̇x − ψ̇)²,

    so K = k g gᵀ, C = c g gᵀ with g = (0, 0, 0, 1, 0, 0, −1).  A rigid spin turns the
    ring with the hub (``rigid_body_fields``): g·r = 0, no strain, no dissipation.
    Reference: J. P. Den Hartog, *Mechanical Vibrations*, 4th ed. (1956), ch. 3 (the
    damped vibration absorber, tuned, and the untuned viscous damper).
    """

    name: str
    hub: int
    ring: int
    inertia: float
    k: float
    c: float
    mass: float = 0.0
    kind: PartKind = "damper"
    body: str | None = "crankshaft"

    @property
    def viscous(self) -> bool:
        """No spring: the ring's angle is free (an extra rigid-body mode)."""
        return self.k == 0.0

    def ring_dof(self, dofmap: DofMap) -> int:
        """The global DOF of the ring's angle ψ."""
        return dofmap.dof(self.ring, 0)

    def dofs(self, dofmap: DofMap) -> np.ndarray:
        hub = dofmap.node_dofs(np.array([[self.hub]]))
        return np.hstack([hub, [[self.ring_dof(dofmap)]]])

    @property
    def _g(self) -> np.ndarray:
        g = np.zeros(7)
        g[3], g[6] = 1.0, -1.0
        return g

    def K(self) -> np.ndarray:
        return (self.k * np.outer(self._g, self._g))[None]

    def M(self) -> np.ndarray:
        J = self.inertia
        return np.diag([self.mass] * 3 + [0.0, 0.5 * J, 0.5 * J, J])[None]

    def C(self) -> np.ndarray:
        return (self.c * np.outer(self._g, self._g))[None]
