"""Boundary conditions: free-free, or installed on main bearings in an engine block.

Bearings are linear springs and dashpots in y and z at each main journal (paper §2,
"three set of linear springs"), attached to ground or to the engine block, a rigid
body on linear mount springs to ground (paper Fig. 2).  SI units throughout.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Bearing", "EngineBlock", "MeasurementPoint", "MeshControl", "Mount", "Supports"]


@dataclass(frozen=True)
class Bearing:
    """Main bearing at one journal: total stiffness [N/m] and damping [N s/m] in y, z.

    n_sets: the totals are shared equally by this many spring sets spread evenly
    across the journal width (the paper uses three), so the bearing resists tilting.
    kx, cx: axial (thrust bearing) stiffness and damping, zero for a plain bearing.
    """

    ky: float
    kz: float
    cy: float = 0.0
    cz: float = 0.0
    n_sets: int = 3
    kx: float = 0.0
    cx: float = 0.0


@dataclass(frozen=True)
class Mount:
    """Engine mount: position [m] (global), stiffness [N/m] and damping [N s/m] in x, y, z."""

    position: tuple[float, float, float]
    kx: float
    ky: float
    kz: float
    cx: float = 0.0
    cy: float = 0.0
    cz: float = 0.0


@dataclass(frozen=True)
class EngineBlock:
    """Rigid engine block: mass [kg], CG [m], inertia about CG [kg m²], mounts to ground."""

    mass: float
    cg: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]
    mounts: tuple[Mount, ...]


@dataclass(frozen=True)
class Supports:
    """``kind`` is ``"free"`` (impact test on a sponge) or ``"installed"``.

    installed: one :class:`Bearing` per main journal; bearings go to ground when
    ``block`` is None, else to the rigid engine block.
    """

    kind: str = "free"
    bearings: tuple[Bearing, ...] = field(default_factory=tuple)
    block: EngineBlock | None = None


@dataclass(frozen=True)
class MeshControl:
    """max_element_length [m] of the beam elements; web_element_size [m] of the
    3D web models condensed onto their interface nodes (None: automatic);
    web_modes: fixed-interface modes kept per web (Craig–Bampton; 0 = Guyan);
    interface_degree: polynomial degree of the section fields where two webs' stubs
    meet inside a journal or pin (1 = rigid section; see crankfe.core.elements.interface)."""

    max_element_length: float = 0.01
    web_element_size: float | None = None
    web_modes: int = 6
    interface_degree: int = 3


@dataclass(frozen=True)
class MeasurementPoint:
    """A named point on the shaft's beam line at axial position x [m].

    On a journal, nose or flange the point is on the crank axis; on a crank pin it is
    on the pin axis.  Points inside a web are placed on the crank axis side node.
    """

    name: str
    x: float
