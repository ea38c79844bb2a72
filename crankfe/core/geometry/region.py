"""Plane regions bounded by straight edges and circular arcs: moments, points, unions.

A :class:`Region` is the set of its oriented boundary pieces (interior on the left),
in any order, possibly several loops.  Everything is computed piece by piece:

* **moments** (area, first and second moments) in closed form: the polygon of the
  pieces' chords (Green's theorem) plus, for each arc, the circular segment between
  the arc and its chord, added for a counter-clockwise arc and subtracted for a
  clockwise one (sector minus triangle; W. C. Young, R. G. Budynas, *Roark's Formulas
  for Stress and Strain*, 7th ed., Table A.1, case 20);
* **point membership** from the winding number of the chord polygon plus the same
  circular segments;
* **unions** of primitives (disks, rectangles, sectors): every boundary piece split
  where it meets another primitive, the parts outside all others kept;
* **clipped moments** ∫∫_{box ∩ Ω} ξ^a η^b (for cut finite cells,
  :mod:`crankfe.core.elements.cutcell`) by Green's theorem ∬ f = ∮ F dη, F = ∫ f dξ, with
  Gauss–Legendre quadrature along each piece (exact on edges, round-off on arcs).

Coordinates are (s, τ) of a web's plane, written (x, y) here.  Numpy only.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["Arc", "Line", "Moments", "Region", "disk", "rectangle", "sector", "union"]

_TOL = 1e-12  # relative to the region's extent


@dataclass(frozen=True)
class Line:
    """Straight edge from ``a`` to ``b``."""

    a: tuple[float, float]
    b: tuple[float, float]

    def at(self, u: float | np.ndarray) -> np.ndarray:
        a, b = np.asarray(self.a), np.asarray(self.b)
        return a + np.multiply.outer(u, b - a)

    def tangent(self, u: float | np.ndarray) -> np.ndarray:
        d = np.asarray(self.b) - np.asarray(self.a)
        return np.broadcast_to(d, (*np.shape(u), 2))

    def part(self, u0: float, u1: float) -> Line:
        p = self.at(np.array([u0, u1]))
        return Line(tuple(p[0]), tuple(p[1]))

    def reversed(self) -> Line:
        return Line(self.b, self.a)


@dataclass(frozen=True)
class Arc:
    """Circular arc about ``centre``: angle ``start`` + u · ``sweep``, u ∈ [0, 1]
    (sweep > 0 counter-clockwise)."""

    centre: tuple[float, float]
    radius: float
    start: float
    sweep: float

    def at(self, u: float | np.ndarray) -> np.ndarray:
        t = (
            self.start + np.multiply.outer(u, self.sweep)
            if np.ndim(u)
            else self.start + u * self.sweep
        )
        return np.asarray(self.centre) + self.radius * np.stack([np.cos(t), np.sin(t)], axis=-1)

    def tangent(self, u: float | np.ndarray) -> np.ndarray:
        t = self.start + np.asarray(u) * self.sweep
        return self.radius * self.sweep * np.stack([-np.sin(t), np.cos(t)], axis=-1)

    def part(self, u0: float, u1: float) -> Arc:
        return Arc(self.centre, self.radius, self.start + u0 * self.sweep, (u1 - u0) * self.sweep)

    def reversed(self) -> Arc:
        return Arc(self.centre, self.radius, self.start + self.sweep, -self.sweep)


Piece = Line | Arc


@dataclass(frozen=True)
class Moments:
    """∫ 1, ∫ x, ∫ y, ∫ x², ∫ y², ∫ x y over a region (about the origin)."""

    area: float
    sx: float
    sy: float
    ixx: float
    iyy: float
    ixy: float

    def __add__(self, other: Moments) -> Moments:
        return Moments(*(a + b for a, b in zip(self.as_tuple(), other.as_tuple())))

    def scaled(self, k: float) -> Moments:
        return Moments(*(k * a for a in self.as_tuple()))

    def as_tuple(self) -> tuple[float, ...]:
        return (self.area, self.sx, self.sy, self.ixx, self.iyy, self.ixy)


def _quarter_arcs(
    centre: tuple[float, float], radius: float, start: float, sweep: float
) -> list[Arc]:
    """An arc as pieces of at most a quarter turn each (so every chord is short)."""
    n = max(1, math.ceil(abs(sweep) / (0.5 * math.pi) - 1e-12))
    return [Arc(centre, radius, start + k * sweep / n, sweep / n) for k in range(n)]


@dataclass(frozen=True)
class Region:
    """A plane region as its oriented boundary pieces (interior on the left)."""

    pieces: tuple[Piece, ...]

    @property
    def extent(self) -> float:
        lo, hi = self.bounds()
        return float(np.max(hi - lo))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) corners of the bounding box."""
        pts = np.vstack([piece_extremes(p) for p in self.pieces])
        return pts.min(axis=0), pts.max(axis=0)

    def moments(self) -> Moments:
        """Area moments in closed form (module docstring)."""
        total = Moments(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        for p in self.pieces:
            a, b = p.at(0.0), p.at(1.0)
            total = total + _chord_moments(a, b)
            if isinstance(p, Arc):
                total = total + _segment_moments(p)
        return total

    @cached_property
    def piece_boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounding boxes (n, 2) lower and upper corners of each piece."""
        ext = [piece_extremes(p) for p in self.pieces]
        return np.array([e.min(axis=0) for e in ext]), np.array([e.max(axis=0) for e in ext])

    @cached_property
    def _arrays(self) -> tuple[np.ndarray, ...]:
        """Chords (n, 2, 2); arcs' centres (m, 2), radii, bisectors (m, 2), cos φ, sign;
        lines' start points and directions (l, 2) (for the vectorised tests)."""
        chords = np.array([[p.at(0.0), p.at(1.0)] for p in self.pieces]).reshape(-1, 2, 2)
        arcs = [p for p in self.pieces if isinstance(p, Arc)]
        tm = np.array([a.start + 0.5 * a.sweep for a in arcs])
        centres = np.array([a.centre for a in arcs]).reshape(-1, 2)
        radii = np.array([a.radius for a in arcs])
        bis = np.column_stack([np.cos(tm), np.sin(tm)]) if arcs else np.zeros((0, 2))
        half_cos = np.cos(0.5 * np.abs([a.sweep for a in arcs]))
        sign = np.sign([a.sweep for a in arcs])
        return chords, centres, radii, bis, half_cos, sign

    def winding(self, pts: np.ndarray) -> np.ndarray:
        """Winding number of the boundary about each point (n, 2) (1 inside, 0 outside):
        the chord polygon's, plus ±1 inside each arc's circular segment."""
        pts = np.atleast_2d(pts)
        chords, centres, radii, bis, half_cos, sign = self._arrays
        a, b = chords[:, 0][None], chords[:, 1][None]  # (1, n, 2)
        x, y = pts[:, 0][:, None], pts[:, 1][:, None]
        up = (a[..., 1] <= y) & (b[..., 1] > y)
        down = (b[..., 1] <= y) & (a[..., 1] > y)
        cross = (b[..., 0] - a[..., 0]) * (y - a[..., 1]) - (x - a[..., 0]) * (
            b[..., 1] - a[..., 1]
        )
        w = np.sum(up & (cross > 0), axis=1) - np.sum(down & (cross < 0), axis=1)
        if radii.size:
            d = pts[:, None, :] - centres[None]
            inside = (np.einsum("pmi,pmi->pm", d, d) < radii**2) & (
                np.einsum("pmi,mi->pm", d, bis) > radii * half_cos
            )
            w = w + inside @ sign
        return np.rint(w)

    def contains(self, pts: np.ndarray) -> np.ndarray:
        return self.winding(pts) > 0.5

    def distance(self, pts: np.ndarray) -> np.ndarray:
        """Distance from each point (n, 2) to the boundary."""
        pts = np.atleast_2d(pts)
        return np.min([boundary_distance(p, pts)[0] for p in self.pieces], axis=0)


def piece_extremes(p: Piece) -> np.ndarray:
    if isinstance(p, Line):
        return np.array([p.a, p.b])
    u = np.linspace(0.0, 1.0, 9)  # ends and enough points; exact extremes below
    k = np.arange(-8, 9) * 0.5 * math.pi
    inside = (k - p.start) / p.sweep
    u = np.concatenate([u, inside[(inside > 0.0) & (inside < 1.0)]])
    return p.at(u)


def _chord_moments(a: np.ndarray, b: np.ndarray) -> Moments:
    """Green's-theorem contribution of the directed edge a → b (polygon formulas)."""
    (x0, y0), (x1, y1) = a, b
    c = x0 * y1 - x1 * y0
    return Moments(
        c / 2.0,
        (x0 + x1) * c / 6.0,
        (y0 + y1) * c / 6.0,
        (x0 * x0 + x0 * x1 + x1 * x1) * c / 12.0,
        (y0 * y0 + y0 * y1 + y1 * y1) * c / 12.0,
        (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c / 24.0,
    )


def _segment_moments(arc: Arc) -> Moments:
    """Signed moments of the circular segment between an arc and its chord.

    Local frame at the centre, u along the arc's bisector: the segment is u > R cos φ
    within the circle, φ = |sweep|/2; sector minus triangle (a = R cos φ, b = R sin φ):
    A = R² (φ − sin φ cos φ), S_u = 2/3 R³ sin³φ, I_uu = R⁴/4 (φ + sin φ cos φ) − a³b/2,
    I_vv = R⁴/4 (φ − sin φ cos φ) − a b³/6."""
    R, phi = arc.radius, 0.5 * abs(arc.sweep)
    sn, cs = math.sin(phi), math.cos(phi)
    a, b = R * cs, R * sn
    A = R * R * (phi - sn * cs)
    su = 2.0 / 3.0 * R**3 * sn**3
    iuu = R**4 / 4.0 * (phi + sn * cs) - a**3 * b / 2.0
    ivv = R**4 / 4.0 * (phi - sn * cs) - a * b**3 / 6.0
    tm = arc.start + 0.5 * arc.sweep
    eu = np.array([math.cos(tm), math.sin(tm)])
    ev = np.array([-eu[1], eu[0]])
    cx, cy = arc.centre
    m = Moments(
        A,
        cx * A + su * eu[0],
        cy * A + su * eu[1],
        cx * cx * A + 2.0 * cx * su * eu[0] + iuu * eu[0] ** 2 + ivv * ev[0] ** 2,
        cy * cy * A + 2.0 * cy * su * eu[1] + iuu * eu[1] ** 2 + ivv * ev[1] ** 2,
        cx * cy * A + su * (cx * eu[1] + cy * eu[0]) + iuu * eu[0] * eu[1] + ivv * ev[0] * ev[1],
    )
    return m.scaled(math.copysign(1.0, arc.sweep))


def _edge_winding(a: np.ndarray, b: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Signed crossings of the ray from each point towards +x by the edge a → b
    (half-open in y, so a vertex shared by two edges counts once)."""
    y = pts[:, 1]
    up = (a[1] <= y) & (b[1] > y)
    down = (b[1] <= y) & (a[1] > y)
    cross = (b[0] - a[0]) * (y - a[1]) - (pts[:, 0] - a[0]) * (b[1] - a[1])
    return np.where(up & (cross > 0), 1.0, 0.0) - np.where(down & (cross < 0), 1.0, 0.0)


def _in_segment(arc: Arc, pts: np.ndarray) -> np.ndarray:
    """1 for points inside the circular segment of a (≤ half-turn) arc, else 0."""
    c = np.asarray(arc.centre)
    tm = arc.start + 0.5 * arc.sweep
    eu = np.array([math.cos(tm), math.sin(tm)])
    d = pts - c
    inside = (np.einsum("ij,ij->i", d, d) < arc.radius**2) & (
        d @ eu > arc.radius * math.cos(0.5 * abs(arc.sweep))
    )
    return inside.astype(float)


def boundary_distance(p: Piece, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(distance, parameter u of the nearest point) from points (n, 2) to a piece."""
    if isinstance(p, Line):
        a, d = np.asarray(p.a), np.asarray(p.b) - np.asarray(p.a)
        u = np.clip(((pts - a) @ d) / max(d @ d, 1e-300), 0.0, 1.0)
        return np.linalg.norm(pts - (a + u[:, None] * d), axis=1), u
    rel = pts - np.asarray(p.centre)
    ang = np.arctan2(rel[:, 1], rel[:, 0])
    u = np.mod((ang - p.start) * math.copysign(1.0, p.sweep), 2.0 * math.pi) / abs(p.sweep)
    on = u <= 1.0
    ends = p.at(np.array([0.0, 1.0]))
    d_end = np.linalg.norm(pts[:, None, :] - ends[None], axis=2)
    d_arc = np.abs(np.linalg.norm(rel, axis=1) - p.radius)
    uu = np.where(on, u, np.where(d_end[:, 0] <= d_end[:, 1], 0.0, 1.0))
    return np.where(on, d_arc, d_end.min(axis=1)), uu


# ---------------------------------------------------------------- intersections


def crossings(p: Piece, q: Piece) -> list[tuple[float, float]]:
    """Parameters (u_p, u_q) in [0, 1]² where pieces p and q meet (not overlaps)."""
    if isinstance(p, Line):
        return _line_line(p, q) if isinstance(q, Line) else _line_circle(p, q)
    if isinstance(q, Line):
        return [(b, a) for a, b in crossings(q, p)]
    return _arc_arc(p, q)


def _in_unit(u: float, eps: float = 1e-10) -> bool:
    return -eps <= u <= 1.0 + eps


def _line_line(p: Line, q: Line) -> list[tuple[float, float]]:
    a, d = np.asarray(p.a), np.asarray(p.b) - np.asarray(p.a)
    c, e = np.asarray(q.a), np.asarray(q.b) - np.asarray(q.a)
    den = d[0] * e[1] - d[1] * e[0]
    if abs(den) <= 1e-14 * np.linalg.norm(d) * np.linalg.norm(e):
        return []  # parallel (collinear overlaps are handled by the side tests)
    w = c - a
    u = (w[0] * e[1] - w[1] * e[0]) / den
    v = (w[0] * d[1] - w[1] * d[0]) / den
    return [(float(u), float(v))] if _in_unit(u) and _in_unit(v) else []


def _arc_param(arc: Arc, pt: np.ndarray) -> float:
    rel = pt - np.asarray(arc.centre)
    ang = math.atan2(rel[1], rel[0])
    u = ((ang - arc.start) * math.copysign(1.0, arc.sweep)) % (2.0 * math.pi) / abs(arc.sweep)
    if u > 1.0 and (2.0 * math.pi / abs(arc.sweep) - u) < 1e-10:
        u -= 2.0 * math.pi / abs(arc.sweep)  # just before the start
    return float(u)


def _line_circle(p: Line, q: Arc) -> list[tuple[float, float]]:
    a, d = np.asarray(p.a), np.asarray(p.b) - np.asarray(p.a)
    f = a - np.asarray(q.centre)
    A, B, C = d @ d, 2.0 * f @ d, f @ f - q.radius**2
    disc = B * B - 4.0 * A * C
    if disc < -1e-14 * B * B:
        return []
    root = math.sqrt(max(disc, 0.0))
    out = []
    for u in {(-B - root) / (2.0 * A), (-B + root) / (2.0 * A)}:
        v = _arc_param(q, a + u * d)
        if _in_unit(u) and _in_unit(v):
            out.append((float(u), v))
    return out


def _arc_arc(p: Arc, q: Arc) -> list[tuple[float, float]]:
    c0, c1 = np.asarray(p.centre), np.asarray(q.centre)
    d = float(np.linalg.norm(c1 - c0))
    r0, r1 = p.radius, q.radius
    if d < 1e-12 * max(r0, r1) or d > r0 + r1 or d < abs(r0 - r1):
        return []  # concentric (overlaps: side tests), apart, or nested
    a = (d * d + r0 * r0 - r1 * r1) / (2.0 * d)
    h = math.sqrt(max(r0 * r0 - a * a, 0.0))
    e = (c1 - c0) / d
    base = c0 + a * e
    out = []
    for s in {1.0, -1.0} if h > 0.0 else {1.0}:
        pt = base + s * h * np.array([-e[1], e[0]])
        u, v = _arc_param(p, pt), _arc_param(q, pt)
        if _in_unit(u) and _in_unit(v):
            out.append((u, v))
    return out


# ---------------------------------------------------------------- primitives, union


def disk(centre: tuple[float, float], radius: float) -> Region:
    return Region(tuple(_quarter_arcs(centre, radius, 0.0, 2.0 * math.pi)))


def rectangle(x0: float, x1: float, y0: float, y1: float) -> Region:
    c = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return Region(tuple(Line(c[k], c[(k + 1) % 4]) for k in range(4)))


def sector(radius: float, direction: float, half_angle: float) -> Region:
    """Circular sector about the origin: angles within ``half_angle`` of ``direction``."""
    t0 = direction - half_angle
    arcs = _quarter_arcs((0.0, 0.0), radius, t0, 2.0 * half_angle)
    first, last = arcs[0].at(0.0), arcs[-1].at(1.0)
    return Region((Line((0.0, 0.0), tuple(first)), *arcs, Line(tuple(last), (0.0, 0.0))))


def split_piece(p: Piece, us: list[float]) -> list[Piece]:
    """A piece cut at parameters ``us`` (ends and near-duplicates dropped)."""
    cuts = sorted(u for u in us if 1e-9 < u < 1.0 - 1e-9)
    edges = [0.0]
    for u in cuts:
        if u - edges[-1] > 1e-9:
            edges.append(u)
    edges.append(1.0)
    return [p.part(a, b) for a, b in itertools.pairwise(edges)]


def side(point: np.ndarray, tangent: np.ndarray, region: Region, tol: float) -> str:
    """Where a boundary piece's midpoint lies with respect to another region: "in",
    "out", or on its boundary running the "same" or the "opposite" way."""
    lo, hi = region.piece_boxes
    near = np.flatnonzero(np.all((point >= lo - tol) & (point <= hi + tol), axis=1))
    for k in near:
        q = region.pieces[k]
        dist, u = boundary_distance(q, point[None, :])
        if dist[0] <= tol:
            t = q.tangent(u[0])
            return "same" if float(np.dot(t, tangent)) > 0.0 else "opposite"
    return "in" if bool(region.contains(point[None, :])[0]) else "out"


def union(regions: list[Region]) -> Region:
    """Union of regions (each a closed boundary, counter-clockwise): every boundary
    piece split where it meets another region; a part is kept if it lies outside
    every other region, or on another's boundary the same way and the other comes
    later (so a shared edge is kept once; edges shared the opposite way vanish)."""
    tol = _TOL * max(r.extent for r in regions)
    kept: list[Piece] = []
    for i, ri in enumerate(regions):
        for p in ri.pieces:
            us = [
                u
                for j, rj in enumerate(regions)
                if j != i
                for q in rj.pieces
                for u, _ in crossings(p, q)
            ]
            for part in split_piece(p, us):
                mid, tan = part.at(0.5), part.tangent(0.5)
                where = [(j, side(mid, tan, rj, tol)) for j, rj in enumerate(regions) if j != i]
                if all(s == "out" or (s == "same" and j > i) for j, s in where):
                    kept.append(part)
    return Region(tuple(kept))
