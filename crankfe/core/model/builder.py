"""The model builder: what :mod:`crankfe.core.model.build`, :mod:`crankfe.core.model.placement` and
:mod:`crankfe.core.model.installation` add parts through, and the frozen FE model it gives.

Nodes live on beam lines (the crank-axis lines k ≥ 0 between the webs, and the pin line
−(i+1) of throw i); a node on a line is keyed by its axial x to 1 nm, so parts meeting
at a station share it.  Everything is appended through methods; the collected parts are
read back as tuples (never as the lists themselves).
"""

from __future__ import annotations

import math

import numpy as np

from crankfe.core.geometry.geometry import (
    Crankshaft,
    PinPiece,
    axis_spans,
    pin_pieces,
    unit_radial,
)
from crankfe.core.geometry.sections import round_section
from crankfe.core.model.model import (
    Damper,
    FEModel,
    NamedPoint,
    PointMass,
    Section,
    Spring,
    Superelement,
)

__all__ = ["ModelBuilder", "line_at", "line_of", "line_yz", "pin_line", "pin_yz"]

_TOL = 1e-9
_HALF_B = 1_000_000  # the rear half-pin of a split pin: line −(i+1) − _HALF_B


def pin_yz(crank: Crankshaft, i: int) -> np.ndarray:
    """(y, z) of the axis of crank pin i: r (cos θ_i, sin θ_i)."""
    return crank.crank_radius * unit_radial(crank.throws[i].angle)[1:]


def pin_line(piece: PinPiece) -> int:
    """Beam line of a pin piece: −(i+1) for pin i (or its front half-pin), −(i+1) − 10⁶
    for the rear half-pin of a split pin."""
    return -(piece.throw + 1) - (_HALF_B if piece.half == "b" else 0)


def line_yz(crank: Crankshaft, line: int) -> np.ndarray:
    """(y, z) of a beam line: 0 on the crank axis, r (cos a, sin a) on a pin (piece)."""
    for p in pin_pieces(crank) if line < 0 else ():
        if pin_line(p) == line:
            return crank.crank_radius * unit_radial(p.angle)[1:]
    return np.zeros(2)


def line_of(crank: Crankshaft, x: float) -> tuple[int, np.ndarray] | None:
    """Beam line containing axial x: axis line index k ≥ 0, or a pin's (:func:`pin_line`)."""
    for k, (a, c) in enumerate(axis_spans(crank)):
        if a - _TOL <= x <= c + _TOL:
            return k, np.zeros(2)
    for p in pin_pieces(crank):
        if p.x0 - _TOL <= x <= p.x1 + _TOL:
            return pin_line(p), crank.crank_radius * unit_radial(p.angle)[1:]
    return None


def line_at(crank: Crankshaft, x: float) -> tuple[int, np.ndarray]:
    """:func:`line_of` for an x known to lie on a beam line (ValueError otherwise)."""
    where = line_of(crank, x)
    if where is None:
        raise ValueError(f"x = {x:.6g} m lies inside a web, not on a beam line")
    return where


class ModelBuilder:
    """Collects nodes, beams, sections and parts of one crankshaft's model."""

    def __init__(self, crank: Crankshaft) -> None:
        self.crank = crank
        self._nodes: list[np.ndarray] = []
        self._node_key: dict[tuple[int, int], int] = {}
        self._beams: list[tuple[int, int, int]] = []
        self._orientation: list[tuple[float, float, float]] = []
        self._sections: list[Section] = []
        self._section_index: dict[float, int] = {}
        self._superelements: list[Superelement] = []
        self._point_masses: list[PointMass] = []
        self._springs: list[Spring] = []
        self._dampers: list[Damper] = []
        self._named: list[NamedPoint] = []
        self._generalised: list[int] = []
        self._generalised_sizes: list[int] = []
        self._generalised_names: list[str] = []
        self._web_points: list[tuple[str, int]] = []

    # --- nodes -----------------------------------------------------------------------
    def node(self, line: int, x: float, yz: np.ndarray) -> int:
        """Node on beam line ``line`` at axial x (merged within 1 nm)."""
        key = (line, round(x * 1e9))
        if key not in self._node_key:
            self._node_key[key] = self.add_node(np.array([x, yz[0], yz[1]]))
        return self._node_key[key]

    def axis_node(self, x: float) -> int:
        """Node on the crank-axis line through axial x."""
        return self.node(line_at(self.crank, x)[0], x, np.zeros(2))

    def pin_node(self, throw: int, x: float) -> int:
        """Node on the axis of crank pin ``throw`` (its half-pin nearest x) at axial x."""
        pieces = [p for p in pin_pieces(self.crank) if p.throw == throw]
        p = min(pieces, key=lambda p: max(p.x0 - x, x - p.x1, 0.0))
        return self.node(pin_line(p), x, self.crank.crank_radius * unit_radial(p.angle)[1:])

    def add_node(self, xyz: np.ndarray) -> int:
        """A new node (on no beam line) at ``xyz``; its index."""
        self._nodes.append(np.array(xyz, dtype=float))
        return len(self._nodes) - 1

    def add_generalised(self, at: np.ndarray, size: int, name: str) -> int:
        """A new generalised node of ``size`` amplitudes (a part's modes or a section's
        shapes, not displacements), drawn at ``at``; ``name``: what labels call it
        ("web3 mode": its DOF are "web3 mode 1" …)."""
        n = self.add_node(at)
        self._generalised.append(n)
        self._generalised_sizes.append(int(size))
        self._generalised_names.append(name)
        return n

    def position(self, node: int) -> np.ndarray:
        """Coordinates [m] of ``node`` (a copy)."""
        return self._nodes[node].copy()

    def anchor(self, x: float) -> tuple[int, np.ndarray]:
        """The node at axial x on its beam line, or else the nearest node on that line
        with the rigid offset from it to the point (for springs and masses)."""
        line, yz = line_at(self.crank, x)
        key = (line, round(x * 1e9))
        if key in self._node_key:
            return self._node_key[key], np.zeros(3)
        cands = [(abs(k[1] * 1e-9 - x), n) for k, n in self._node_key.items() if k[0] == line]
        n = min(cands)[1]
        return n, np.array([x, yz[0], yz[1]]) - self._nodes[n]

    # --- parts -----------------------------------------------------------------------
    def section(self, diameter: float) -> int:
        """Index of the round section of ``diameter`` (added at first use)."""
        if diameter not in self._section_index:
            name = f"round_d{diameter * 1e3:.4g}mm"
            self._section_index[diameter] = len(self._sections)
            self._sections.append(round_section(name, diameter, self.crank.material.nu))
        return self._section_index[diameter]

    def add_section(self, section: Section) -> int:
        """Index of a new beam section of any shape (e.g. a flying web's rectangle)."""
        self._sections.append(section)
        return len(self._sections) - 1

    def add_beam(
        self,
        node_1: int,
        node_2: int,
        section: int,
        orientation: tuple[float, float, float] = (0.0, 1.0, 0.0),
    ) -> None:
        """A Timoshenko beam element from ``node_1`` to ``node_2``; ``orientation``: the
        vector that sets its local y (default global y, for beams along the axis)."""
        self._beams.append((node_1, node_2, section))
        self._orientation.append(orientation)

    def add_superelement(self, se: Superelement) -> None:
        self._superelements.append(se)

    def add_point_mass(self, pm: PointMass) -> None:
        self._point_masses.append(pm)

    def add_spring(self, spring: Spring) -> None:
        self._springs.append(spring)

    def add_damper(self, damper: Damper) -> None:
        self._dampers.append(damper)

    def add_named(self, point: NamedPoint) -> None:
        self._named.append(point)

    def add_web_point(self, name: str, node: int) -> None:
        """The end-face point W of a web (named at the end, after the axis points)."""
        self._web_points.append((name, node))

    @property
    def beams(self) -> tuple[tuple[int, int, int], ...]:
        """(node 1, node 2, section) of every beam so far."""
        return tuple(self._beams)

    @property
    def web_points(self) -> tuple[tuple[str, int], ...]:
        return tuple(self._web_points)

    def model(self, expected_rigid_modes: int) -> FEModel:
        """The frozen FE model of everything added."""
        beams = np.array(self._beams, dtype=int).reshape(-1, 3)
        return FEModel(
            material=self.crank.material,
            nodes=np.array(self._nodes),
            beam_nodes=beams[:, :2].copy(),
            beam_section=beams[:, 2].copy(),
            beam_orientation=np.array(self._orientation, dtype=float).reshape(-1, 3),
            sections=tuple(self._sections),
            superelements=tuple(self._superelements),
            point_masses=tuple(self._point_masses),
            springs=tuple(self._springs),
            named_points=tuple(self._named),
            planar=all(abs(math.sin(p.angle)) < 1e-9 for p in pin_pieces(self.crank)),
            expected_rigid_modes=expected_rigid_modes,
            generalised_nodes=tuple(self._generalised),
            generalised_sizes=tuple(self._generalised_sizes),
            generalised_names=tuple(self._generalised_names),
            dampers=tuple(self._dampers),
        )
