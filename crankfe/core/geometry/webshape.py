"""Crank web shapes beyond the rectangular block: fan webs and any outline (issue #9).

A passenger-car or diesel web is a round boss around the pin, an arm narrower than the
boss, a boss around the journal and, opposite the pin, a counterweight shaped as a
circular sector about the crank axis ("fan").  :class:`FanWeb` is that union;
:class:`OutlineWeb` any closed outline of straight edges and circular arcs.  Both are
prisms through the web's thickness, in the throw's frame: radial s (from the crank axis
towards the pin), tangential τ (e_x × e_r), so the pin centre is at (r, 0).

This module holds the definitions only (numpy-free), the rectangular :class:`Web` and
:class:`GeometryError` too; their regions, mass properties
and checks are in :mod:`crankfe.core.geometry.webregion`.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "CorePath",
    "FanCounterweight",
    "FanWeb",
    "GeometryError",
    "OutlineVertex",
    "OutlineWeb",
    "Web",
    "dotted",
]


CorePath = tuple[str | int, ...]


def dotted(path: CorePath) -> str:
    """``("throws", 1, "pin")`` → ``throws[1].pin``."""
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else ("." if out else "") + p
    return out


class GeometryError(ValueError):
    """Impossible geometry; ``path`` names the offending part as a key path into the core
    objects, e.g. ``("throws", 1, "pin", "length")`` (``str()``: ``throws[1].pin.length: …``)."""

    def __init__(self, path: CorePath, message: str) -> None:
        super().__init__(f"{dotted(path)}: {message}")
        self.path = tuple(path)
        self.message = message


@dataclass(frozen=True)
class Web:
    """Rectangular crank arm (web), a block in the throw's local frame.

    thickness: axial extent [m]; width: extent in the tangential direction [m];
    pin_extent: radial extent beyond the pin centre, away from the axis [m];
    counterweight_extent: radial extent beyond the journal axis, on the side
    opposite the pin (the counterweight) [m].  The block spans the radial
    coordinate ``s`` from ``-counterweight_extent`` to ``r + pin_extent``.
    """

    thickness: float
    width: float
    pin_extent: float
    counterweight_extent: float


@dataclass(frozen=True)
class FanCounterweight:
    """Circular sector about the crank axis, centred on the direction opposite the pin.

    radius [m] from the crank axis; half_angle [rad], half the sector's angle;
    thickness [m] axial, centred on the web's mid-plane (None: the web's).
    """

    radius: float
    half_angle: float
    thickness: float | None = None


@dataclass(frozen=True)
class FanWeb:
    """Web as the union, ``thickness`` thick, of an arm, two bosses and a counterweight.

    arm: the rectangle from the crank axis (s = 0) to the pin centre (s = r),
    ``arm_width`` wide, centred on the throw line; pin boss: a disk of
    ``pin_boss_radius`` about the pin centre; journal boss: a disk of
    ``journal_boss_radius`` about the crank axis; counterweight: a
    :class:`FanCounterweight`, or None for an arm without one.
    """

    thickness: float
    arm_width: float
    pin_boss_radius: float
    journal_boss_radius: float
    counterweight: FanCounterweight | None = None


@dataclass(frozen=True)
class OutlineVertex:
    """A corner of an outline and the edge from it to the next corner.

    point: (s, τ) [m] in the throw's frame.  The edge is straight unless ``through``
    (a point the circular arc passes through) or ``radius`` (the shorter arc of that
    radius; > 0 turns left, i.e. counter-clockwise, < 0 right) is given.
    """

    point: tuple[float, float]
    through: tuple[float, float] | None = None
    radius: float | None = None


@dataclass(frozen=True)
class OutlineWeb:
    """Web as a prism, ``thickness`` thick, over a closed outline in the throw's plane.

    vertices: the outline's corners in order (either sense); the last edge returns to
    the first corner.  Checked: not self-intersecting, covering the journal and pin
    sections (:func:`crankfe.core.geometry.webregion.check_web`).
    """

    thickness: float
    vertices: tuple[OutlineVertex, ...]
