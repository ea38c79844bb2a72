"""Geometry → finite-element model.

Journals, nose and flange are round Timoshenko beams on the crank axis, pins round
beams on their own axes, as far as beam theory holds.  Around each web the journal
and pin are 3D: the web with its stubs is a condensed superelement on the centre
nodes of its journal and pin sections and an observation node W on its end face
(:mod:`crankfe.core.reduction.web`), and short cylinder segments fill the rest of each 3D reach
(:mod:`crankfe.core.reduction.segment`); neighbouring 3D parts share deformable sections
(:mod:`crankfe.core.model.placement`, :mod:`crankfe.core.elements.interface`).  Parts meet face to
face, so no volume is counted twice and the model's mass properties equal the solid's.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from crankfe.core.geometry.geometry import (
    CorePath,
    Crankshaft,
    GeometryError,
    axis_spans,
    journal_spans,
    pin_pieces,
    validate,
    web_placements,
)
from crankfe.core.model.builder import ModelBuilder, line_at, line_of, line_yz, pin_line
from crankfe.core.model.model import Damper, FEModel, NamedPoint, PointMass, journal_point
from crankfe.core.model.placement import add_solid_parts, journal_of, layout_only, solid_lengths
from crankfe.core.model.splitpin import add_flying_webs
from crankfe.core.model.supports import MeasurementPoint, MeshControl, Supports

__all__ = ["build_model", "default_measurement_points"]

_TOL = 1e-9


def _stations(x0: float, x1: float, required: list[float], h: float) -> np.ndarray:
    """Node x positions on [x0, x1]: the required points, intervals split to ≤ h."""
    pts = [x0]
    for x in sorted(x for x in required if x0 + _TOL < x < x1 - _TOL):
        if x - pts[-1] > _TOL:
            pts.append(x)
    pts.append(x1)
    out = [pts[0]]
    for a, b in itertools.pairwise(pts):
        n = max(1, math.ceil((b - a) / h - 1e-9))
        out.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(out)


def _beam_intervals(crank: Crankshaft) -> list[tuple[int, float, float, float]]:
    """(line, x0, x1, diameter) of the beam parts: what the 3D regions leave over.

    A zero-length interval (x0 == x1) still gives its node, where two 3D parts meet.
    """
    stubs = solid_lengths(crank)
    wps = web_placements(crank)
    cut: dict[tuple[str, int, str], float] = {}
    for wp, (lj, lp) in zip(wps, stubs):
        k = journal_of(wp)
        cut[("J", k, "rear" if wp.side == "front" else "front")] = lj
        cut[("P", wp.throw, wp.side)] = lp
    out = []
    jsp = journal_spans(crank)
    for k, ((a, c), j) in enumerate(zip(jsp, crank.journals)):
        lo = a + cut.get(("J", k, "front"), 0.0)
        hi = c - cut.get(("J", k, "rear"), 0.0)
        line = line_at(crank, 0.5 * (a + c))[0]
        if k == 0 and crank.nose is not None:
            out.append((line, 0.0, a, crank.nose.diameter))
        out.append((line, lo, hi, j.diameter))
        if k == len(jsp) - 1 and crank.flange is not None:
            out.append((line, c, c + crank.flange.length, crank.flange.diameter))
    for pc in pin_pieces(crank):  # a split pin's halves end at its flying web
        lo = pc.x0 + (cut[("P", pc.throw, "front")] if pc.half != "b" else 0.0)
        hi = pc.x1 - (cut[("P", pc.throw, "rear")] if pc.half != "a" else 0.0)
        out.append((pin_line(pc), lo, hi, crank.throws[pc.throw].pin.diameter))
    return out


def _add_line(
    b: ModelBuilder,
    line: int,
    x0: float,
    x1: float,
    d: float,
    yz: np.ndarray,
    required: list[float],
    h: float,
) -> None:
    xs = _stations(x0, x1, required, h)
    sec = b.section(d)
    ids = [b.node(line, x, yz) for x in xs]
    for i, j in itertools.pairwise(ids):
        b.add_beam(i, j, sec)


def default_measurement_points(crank: Crankshaft) -> tuple[MeasurementPoint, ...]:
    """The axis part of the default measurement set (like the paper's test, §4).

    Nose front face and centre, every main journal and crank pin centre, the beam
    parts of the end journals, flange centre and rear face.  :func:`build_model` adds
    every web's end-face point W and names the whole set M01 … front to rear (about 30
    points for an I4).
    """
    xs: list[float] = [x for _, a, c, _ in _beam_intervals(crank) for x in (a, 0.5 * (a + c), c)]
    xs = sorted({round(x, 9) for x in xs if line_of(crank, x) is not None})
    return tuple(MeasurementPoint(f"M{k + 1:02d}", x) for k, x in enumerate(xs))


def _required_points(
    crank: Crankshaft, points: tuple[MeasurementPoint, ...]
) -> dict[int, list[float]]:
    """Axial positions that need a node of their own: centres, masses, points."""
    req: dict[int, list[float]] = {}

    def add(x: float, path: CorePath) -> None:
        where = line_of(crank, x)
        if where is None:
            raise GeometryError(path, f"x = {x:.6g} m lies inside a web, not on a beam line")
        req.setdefault(where[0], []).append(x)

    for k, (a, c) in enumerate(journal_spans(crank)):
        add(0.5 * (a + c), ("journals", k))
    for pc in pin_pieces(crank):
        add(pc.centre, ("throws", pc.throw, "pin"))
    for k, lm in enumerate(crank.lumped_masses):
        add(lm.x, ("lumped_masses", k, "x"))
    for k, p in enumerate(points):
        add(p.x, ("measurement_points", k, "x"))
    if crank.damper is not None:
        add(crank.damper.x, ("damper", "x"))
    return req


def _add_beams(b: ModelBuilder, req: dict[int, list[float]], h: float) -> None:
    crank = b.crank
    for line, x0, x1, d in _beam_intervals(crank):
        yz = line_yz(crank, line)
        if x1 - x0 <= _TOL:
            b.node(line, x0, yz)
            continue
        _add_line(b, line, x0, x1, d, yz, req.get(line, []), h)


def build_model(
    crank: Crankshaft,
    supports: Supports,
    mesh: MeshControl,
    points: tuple[MeasurementPoint, ...] | None = None,
    *,
    condense: bool = True,
) -> FEModel:
    """Build the FE model (validates the geometry first; raises GeometryError).

    ``condense=False`` builds the layout only, in milliseconds: the same nodes, beams,
    sections, superelements (names, nodes, sizes), point masses, springs and named
    points, but no web or segment is condensed and every superelement's K and M are
    NaN, so the model can be counted and inspected (``crankfe check``), not solved.
    """
    validate(crank)
    if mesh.max_element_length <= 0.0:
        raise GeometryError(("mesh", "max_element_length"), "must be a positive length")
    pts = default_measurement_points(crank) if points is None else points
    b = ModelBuilder(crank)
    _add_beams(b, _required_points(crank, pts), mesh.max_element_length)
    add_solid_parts(b, mesh, None if condense else layout_only)
    add_flying_webs(b)
    _add_masses(b)
    _add_damper(b)
    _add_named(b, pts, points is None)
    from crankfe.core.model.installation import add_supports

    add_supports(b, supports)
    free_ring = crank.damper is not None and crank.damper.stiffness == 0.0  # its own spin
    return b.model(_expected_rigid_modes(supports) + free_ring)


def _expected_rigid_modes(supports: Supports) -> int:
    """Free-free: 6.  Installed on radial bearings: the spin about x stays free, and
    the axial slide too unless some bearing has a thrust stiffness kx.  (A viscous
    damper's ring adds its own free spin.)"""
    if supports.kind == "free":
        return 6
    return 1 if any(brg.kx > 0.0 for brg in supports.bearings) else 2


def _axis_node(b: ModelBuilder, x: float) -> int:
    return b.anchor(x)[0]


def _add_masses(b: ModelBuilder) -> None:
    for lm in b.crank.lumped_masses:
        node, off = b.anchor(lm.x)
        b.add_point_mass(
            PointMass(lm.name, node, lm.mass, np.asarray(lm.inertia, dtype=float), off)
        )
    for pc in pin_pieces(b.crank):
        throw = b.crank.throws[pc.throw]
        node, off = b.anchor(pc.centre)
        m = throw.reciprocating_mass
        if m > 0.0:
            for name, mass, d, axis in _reciprocating_parts(b.crank.bank_angle, m, pc.throw,
                                                            pc.half):  # fmt: skip
                b.add_point_mass(PointMass(name, node, mass, np.zeros((3, 3)), off, d,
                                           "reciprocating", axis))  # fmt: skip
        if throw.rotating_mass > 0.0:  # the big ends on this pin: radial, y and z
            n_rods = 1 if b.crank.bank_angle is None or pc.half else 2
            b.add_point_mass(PointMass(f"rotating{pc.throw + 1}{pc.half}", node,
                                       n_rods * throw.rotating_mass, np.zeros((3, 3)), off,
                                       (1, 2), "rotating"))  # fmt: skip


def _add_damper(b: ModelBuilder) -> None:
    """The torsional damper (:class:`~crankfe.core.model.parts.Damper`): its hub the axis
    node at x, its ring's angle a generalised node of one DOF ("damper ring 1")."""
    d = b.crank.damper
    if d is None:
        return
    hub, _ = b.anchor(d.x)  # a required point: the node is at x
    ring = b.add_generalised(b.position(hub), 1, "damper ring")
    b.add_damper(Damper("damper", hub, ring, d.ring_inertia, d.stiffness, d.damping,
                        d.ring_mass))  # fmt: skip


def _reciprocating_parts(
    bank: float | None, m: float, i: int, half: str = ""
) -> list[tuple[str, float, tuple[int, ...] | None, tuple[float, float, float] | None]]:
    """(name, mass, global directions, axis) of the reciprocating masses at pin i.

    Inline: m along y.  V: a piston m on each bank axis e_± = (cos α, ±sin α), α = bank/2;
    its kinetic energy ½ m (e·u̇)² summed over both gives m (e₊e₊ᵀ + e₋e₋ᵀ) =
    diag(2m cos²α, 2m sin²α) in (y, z): two directional masses.  On a half-pin (``half``
    "a" or "b" of a split pin, cylinders 2t − 1 and 2t on the banks +α and −α) its one
    piston moves its own node: m e eᵀ along that bank's axis, cross terms ±m cos α sin α
    kept (each half-pin has its own node; they cancel only over the pair's rigid motion).
    """
    if bank is None:
        return [(f"reciprocating{i + 1}", m, (1,), None)]
    alpha = 0.5 * bank
    if half:
        sign = 1.0 if half == "a" else -1.0
        axis = (0.0, float(np.cos(alpha)), float(sign * np.sin(alpha)))
        return [(f"reciprocating{i + 1}{half}", m, None, axis)]
    parts = [(f"reciprocating{i + 1}_y", 2 * m * np.cos(alpha) ** 2, (1,), None),
             (f"reciprocating{i + 1}_z", 2 * m * np.sin(alpha) ** 2, (2,), None)]  # fmt: skip
    return [p for p in parts if p[1] > 1e-12 * m]


def _add_named(b: ModelBuilder, pts: tuple[MeasurementPoint, ...], default: bool) -> None:
    crank = b.crank
    for k, (a, c) in enumerate(journal_spans(crank)):
        b.add_named(NamedPoint(journal_point(k), _axis_node(b, 0.5 * (a + c)), "journal"))
    for pc in pin_pieces(crank):  # a split pin: P t on half-pin a, P tb on half-pin b
        name = f"P{pc.throw + 1}" + ("b" if pc.half == "b" else "")
        b.add_named(NamedPoint(name, _axis_node(b, pc.centre), "pin"))
    b.add_named(NamedPoint("nose", _axis_node(b, 0.0), "nose"))
    end = axis_spans(crank)[-1][1]
    b.add_named(NamedPoint("flange", _axis_node(b, end), "flange"))
    for name, node in b.web_points:
        b.add_named(NamedPoint(name, node, "web"))
    if not default:
        for p in pts:
            b.add_named(NamedPoint(p.name, _axis_node(b, p.x), "measurement"))
        return
    # the default set: the axis points and every web's end-face point, front to rear
    where = [(p.x, _axis_node(b, p.x)) for p in pts]
    where += [(float(b.position(node)[0]), node) for _, node in b.web_points]
    for k, (_, node) in enumerate(sorted(where)):
        b.add_named(NamedPoint(f"M{k + 1:02d}", node, "measurement"))
