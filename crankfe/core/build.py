"""Geometry → finite-element model.

Journals, nose and flange are round Timoshenko beams on the crank axis, pins round
beams on their own axes; each web is a condensed 3D superelement joining the journal
end node to the pin end node (:mod:`crankfe.core.web`).  Parts meet face to face, so
no volume is counted twice and the model's mass properties equal the solid's.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from .geometry import (
    Crankshaft,
    GeometryError,
    axis_spans,
    journal_spans,
    pin_spans,
    unit_radial,
    validate,
    web_placements,
)
from .model import FEModel, NamedPoint, PointMass, Section, Spring, Superelement
from .sections import round_section
from .supports import MeasurementPoint, MeshControl, Supports
from .web import WebSpec, condensed_web, local_frame

__all__ = ["build_model", "default_measurement_points"]

_TOL = 1e-9


@dataclass
class _Builder:
    """Mutable accumulator used while building; the result is a frozen FEModel."""

    crank: Crankshaft
    nodes: list[np.ndarray] = field(default_factory=list)
    node_key: dict[tuple[int, int], int] = field(default_factory=dict)
    beams: list[tuple[int, int, int]] = field(default_factory=list)
    sections: list[Section] = field(default_factory=list)
    section_index: dict[float, int] = field(default_factory=dict)
    superelements: list[Superelement] = field(default_factory=list)
    point_masses: list[PointMass] = field(default_factory=list)
    springs: list[Spring] = field(default_factory=list)
    named: list[NamedPoint] = field(default_factory=list)

    def node(self, line: int, x: float, yz: np.ndarray) -> int:
        """Node on beam line ``line`` at axial x (merged within 1 nm)."""
        key = (line, round(x * 1e9))
        if key not in self.node_key:
            self.node_key[key] = len(self.nodes)
            self.nodes.append(np.array([x, yz[0], yz[1]]))
        return self.node_key[key]

    def section(self, diameter: float) -> int:
        if diameter not in self.section_index:
            name = f"round_d{diameter * 1e3:.4g}mm"
            self.section_index[diameter] = len(self.sections)
            self.sections.append(round_section(name, diameter, self.crank.material.nu))
        return self.section_index[diameter]


def _stations(x0: float, x1: float, required: list[float], h: float) -> np.ndarray:
    """Node x positions on [x0, x1]: the required points, intervals split to ≤ h."""
    pts = sorted({x0, x1, *[x for x in required if x0 < x < x1]})
    out = [pts[0]]
    for a, b in itertools.pairwise(pts):
        n = max(1, math.ceil((b - a) / h - 1e-9))
        out.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(out)


def _axis_segments(crank: Crankshaft) -> list[tuple[float, float, float]]:
    """(x0, x1, diameter) of the round parts on the crank axis, front to rear."""
    segs = []
    jsp = journal_spans(crank)
    if crank.nose is not None:
        segs.append((0.0, jsp[0][0], crank.nose.diameter))
    segs += [(a, b, j.diameter) for (a, b), j in zip(jsp, crank.journals)]
    if crank.flange is not None:
        segs.append((jsp[-1][1], jsp[-1][1] + crank.flange.length, crank.flange.diameter))
    return segs


def _add_line(
    b: _Builder,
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
    b.beams.extend((i, j, sec) for i, j in itertools.pairwise(ids))


def _pin_yz(crank: Crankshaft, i: int) -> np.ndarray:
    return crank.crank_radius * unit_radial(crank.throws[i].angle)[1:]


def _line_of(crank: Crankshaft, x: float) -> tuple[int, np.ndarray] | None:
    """Beam line containing axial x: axis line index k ≥ 0, or −(i+1) for pin i."""
    for k, (a, c) in enumerate(axis_spans(crank)):
        if a - _TOL <= x <= c + _TOL:
            return k, np.zeros(2)
    for i, (a, c) in enumerate(pin_spans(crank)):
        if a - _TOL <= x <= c + _TOL:
            return -(i + 1), _pin_yz(crank, i)
    return None


def default_measurement_points(crank: Crankshaft) -> tuple[MeasurementPoint, ...]:
    """About 30 points along the shaft, like the paper's impact test (§4).

    Nose front face and centre; 1/6, 1/2 and 5/6 of every journal and pin; flange
    centre and rear face.  Named M01, M02 … front to rear.
    """
    xs: list[float] = []
    jsp = journal_spans(crank)
    if crank.nose is not None:
        xs += [0.0, 0.5 * jsp[0][0]]
    parts = sorted(jsp + pin_spans(crank))
    for a, c in parts:
        xs += [a + (c - a) * f for f in (1 / 6, 1 / 2, 5 / 6)]
    if crank.flange is not None:
        xs += [jsp[-1][1] + 0.5 * crank.flange.length, jsp[-1][1] + crank.flange.length]
    return tuple(MeasurementPoint(f"M{k + 1:02d}", x) for k, x in enumerate(xs))


def _required_points(
    crank: Crankshaft, supports: Supports, points: tuple[MeasurementPoint, ...]
) -> dict[int, list[float]]:
    req: dict[int, list[float]] = {}

    def add(x: float, path: str) -> None:
        where = _line_of(crank, x)
        if where is None:
            raise GeometryError(path, f"x = {x:.6g} m lies inside a web, not on a beam line")
        req.setdefault(where[0], []).append(x)

    for k, (a, c) in enumerate(journal_spans(crank)):
        add(0.5 * (a + c), f"journals[{k}]")
        if supports.kind == "installed" and k < len(supports.bearings):
            n = supports.bearings[k].n_sets
            for s in range(n):
                add(a + (c - a) * (s + 0.5) / n, f"bearings[{k}]")
    for i, (a, c) in enumerate(pin_spans(crank)):
        add(0.5 * (a + c), f"throws[{i}].pin")
    for k, lm in enumerate(crank.lumped_masses):
        add(lm.x, f"lumped_masses[{k}].x")
    for k, p in enumerate(points):
        add(p.x, f"measurement_points[{k}].x")
    return req


def _add_beams(b: _Builder, req: dict[int, list[float]], h: float) -> None:
    crank = b.crank
    for x0, x1, d in _axis_segments(crank):
        line = _line_of(crank, 0.5 * (x0 + x1))[0]  # type: ignore[index]
        _add_line(b, line, x0, x1, d, np.zeros(2), req.get(line, []), h)
    for i, (a, c) in enumerate(pin_spans(crank)):
        _add_line(
            b,
            -(i + 1),
            a,
            c,
            crank.throws[i].pin.diameter,
            _pin_yz(crank, i),
            req.get(-(i + 1), []),
            h,
        )


def _web_size(mesh: MeshControl, crank: Crankshaft) -> float:
    if mesh.web_element_size is not None:
        return mesh.web_element_size
    t_min = min(min(t.front_web.thickness, t.rear_web.thickness) for t in crank.throws)
    return 0.5 * t_min


def _add_webs(b: _Builder, mesh: MeshControl) -> None:
    crank = b.crank
    m = crank.material
    h = _web_size(mesh, crank)
    for k, wp in enumerate(web_placements(crank)):
        spec = WebSpec(
            wp.web.thickness,
            wp.web.width,
            -wp.web.counterweight_extent,
            crank.crank_radius + wp.web.pin_extent,
            crank.crank_radius,
            wp.journal.radius,
            wp.pin.radius,
            h,
            m.E,
            m.nu,
            m.rho,
        )
        Kl, Ml = condensed_web(spec)
        Q = local_frame(wp.angle, 1.0 if wp.pin_face_x > wp.journal_face_x else -1.0)
        T = np.kron(np.eye(4), Q.T)  # local = T @ global
        line = _line_of(crank, wp.journal_face_x)[0]  # type: ignore[index]
        na = b.node(line, wp.journal_face_x, np.zeros(2))
        nb = b.node(-(wp.throw + 1), wp.pin_face_x, _pin_yz(crank, wp.throw))
        name = f"web{k + 1}"
        b.superelements.append(Superelement(name, (na, nb), T.T @ Kl @ T, T.T @ Ml @ T))
        cw = getattr(crank.throws[wp.throw], f"{wp.side}_counterweight")
        if cw is not None:
            _add_counterweight(b, name, na, wp, cw)


def _add_counterweight(b: _Builder, web: str, node: int, wp, cw) -> None:
    Q = local_frame(wp.angle, 1.0)
    x_mid = 0.5 * (wp.x0 + wp.x1)
    offset = np.array([x_mid, 0.0, 0.0]) - b.nodes[node] - cw.centroid_radius * Q[:, 1]
    inertia = Q @ np.asarray(cw.inertia, dtype=float) @ Q.T
    b.point_masses.append(PointMass(f"{web}_counterweight", node, cw.mass, inertia, offset))


def build_model(
    crank: Crankshaft,
    supports: Supports,
    mesh: MeshControl,
    points: tuple[MeasurementPoint, ...] | None = None,
) -> FEModel:
    """Build the FE model (validates the geometry first; raises GeometryError)."""
    validate(crank)
    if mesh.max_element_length <= 0.0:
        raise GeometryError("mesh.max_element_length", "must be a positive length")
    pts = default_measurement_points(crank) if points is None else points
    b = _Builder(crank)
    _add_beams(b, _required_points(crank, supports, pts), mesh.max_element_length)
    _add_webs(b, mesh)
    _add_masses(b)
    _add_named(b, pts)
    from .installation import add_supports

    add_supports(b, supports)
    nodes = np.array(b.nodes)
    beams = np.array(b.beams, dtype=int).reshape(-1, 3)
    return FEModel(
        material=crank.material,
        nodes=nodes,
        beam_nodes=beams[:, :2].copy(),
        beam_section=beams[:, 2].copy(),
        beam_orientation=np.tile([0.0, 1.0, 0.0], (beams.shape[0], 1)),
        sections=tuple(b.sections),
        superelements=tuple(b.superelements),
        point_masses=tuple(b.point_masses),
        springs=tuple(b.springs),
        named_points=tuple(b.named),
        planar=all(abs(math.sin(t.angle)) < 1e-9 for t in crank.throws),
    )


def _axis_node(b: _Builder, x: float) -> int:
    line, _yz = _line_of(b.crank, x)  # type: ignore[misc]
    return b.node_key[(line, round(x * 1e9))]


def _add_masses(b: _Builder) -> None:
    for lm in b.crank.lumped_masses:
        b.point_masses.append(
            PointMass(
                lm.name,
                _axis_node(b, lm.x),
                lm.mass,
                np.asarray(lm.inertia, dtype=float),
                np.zeros(3),
            )
        )
    for i, (a, c) in enumerate(pin_spans(b.crank)):
        m = b.crank.throws[i].reciprocating_mass
        if m > 0.0:
            b.point_masses.append(
                PointMass(
                    f"reciprocating{i + 1}",
                    _axis_node(b, 0.5 * (a + c)),
                    m,
                    np.zeros((3, 3)),
                    np.zeros(3),
                    (1,),
                    "reciprocating",
                )
            )


def _add_named(b: _Builder, pts: tuple[MeasurementPoint, ...]) -> None:
    crank = b.crank
    for k, (a, c) in enumerate(journal_spans(crank)):
        b.named.append(NamedPoint(f"J{k + 1}", _axis_node(b, 0.5 * (a + c)), "journal"))
    for i, (a, c) in enumerate(pin_spans(crank)):
        b.named.append(NamedPoint(f"P{i + 1}", _axis_node(b, 0.5 * (a + c)), "pin"))
    b.named.append(NamedPoint("nose", _axis_node(b, 0.0), "nose"))
    end = axis_spans(crank)[-1][1]
    b.named.append(NamedPoint("flange", _axis_node(b, end), "flange"))
    for p in pts:
        b.named.append(NamedPoint(p.name, _axis_node(b, p.x), "measurement"))
