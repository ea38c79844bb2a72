"""Regions, checks and exact mass properties of every web shape (issue #9).

A web is a stack of prismatic layers through its thickness ξ ∈ [0, t] (ξ from the
journal face), each a plane region in the throw's frame (s, τ) (:mod:`crankfe.core.
region`): one layer for a rectangle, a fan web whose counterweight is as thick as the
web, or an outline; three for a fan web with a thinner counterweight centred on the
mid-plane (web without counterweight, web with it, web without it).

Mass properties of a layer stack are exact: ∫ over a layer of ξ^i s^j τ^k is the
layer's ∫ ξ^i dξ times the region's closed-form area moment of s^j τ^k.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfe.core.geometry.massprops import MassProperties
from crankfe.core.geometry.region import (
    Arc,
    Line,
    Piece,
    Region,
    crossings,
    disk,
    rectangle,
    sector,
    union,
)
from crankfe.core.geometry.webshape import FanWeb, GeometryError, OutlineVertex, OutlineWeb, Web

__all__ = [
    "Layer",
    "check_web",
    "mirrored_outline",
    "outline_region",
    "web_bounds",
    "web_layers",
    "web_local_mass_properties",
    "web_tip",
]


@dataclass(frozen=True)
class Layer:
    """Axial slab ξ ∈ [z0, z1] of a web whose cross-section is ``region``."""

    z0: float
    z1: float
    region: Region


@lru_cache(maxsize=64)  # the union costs ~50 ms; webs are frozen, and equal webs share it
def fan_regions(web: FanWeb, r: float) -> tuple[Region, Region]:
    """(without counterweight, with it) of a fan web on a crank of radius r."""
    hw = 0.5 * web.arm_width
    plain = [
        rectangle(0.0, r, -hw, hw),
        disk((r, 0.0), web.pin_boss_radius),
        disk((0.0, 0.0), web.journal_boss_radius),
    ]
    cw = web.counterweight
    if cw is None:
        without = union(plain)
        return without, without
    return union(plain), union([*plain, sector(cw.radius, math.pi, cw.half_angle)])


def web_layers(web: Web | FanWeb | OutlineWeb, r: float) -> tuple[Layer, ...]:
    """The web's prismatic layers (module docstring), journal face first."""
    t = web.thickness
    if isinstance(web, Web):
        hw = 0.5 * web.width
        return (Layer(0.0, t, rectangle(-web.counterweight_extent, r + web.pin_extent, -hw, hw)),)
    if isinstance(web, OutlineWeb):
        return (Layer(0.0, t, outline_region(web.vertices)),)
    without, full = fan_regions(web, r)
    cw = web.counterweight
    tc = t if cw is None or cw.thickness is None else min(cw.thickness, t)
    if tc >= t * (1.0 - 1e-12):
        return (Layer(0.0, t, full),)
    a, b = 0.5 * (t - tc), 0.5 * (t + tc)
    return (Layer(0.0, a, without), Layer(a, b, full), Layer(b, t, without))


@lru_cache(maxsize=128)
def web_local_mass_properties(
    web: Web | FanWeb | OutlineWeb, r: float, rho: float
) -> MassProperties:
    """Exact mass, CG and inertia about the CG of a web in its local axes (ξ, s, τ); kept
    (read-only) by shape: an optimisation's design asks for every web's, base and new,
    some 16 times, the same few shapes (the region algebra ~2 ms each on a fan web)."""
    P = np.zeros((3, 3))  # ∫ x_i x_j dV
    S = np.zeros(3)
    V = 0.0
    for layer in web_layers(web, r):
        m = layer.region.moments()
        L = layer.z1 - layer.z0
        zc = 0.5 * (layer.z0 + layer.z1)
        z2 = (layer.z1**3 - layer.z0**3) / 3.0
        V += L * m.area
        S += L * np.array([zc * m.area, m.sx, m.sy])
        P += np.array(
            [
                [z2 * m.area, zc * L * m.sx, zc * L * m.sy],
                [zc * L * m.sx, L * m.ixx, L * m.ixy],
                [zc * L * m.sy, L * m.ixy, L * m.iyy],
            ]
        )
    cg = S / V
    second = rho * (P - V * np.outer(cg, cg))  # about the CG
    inertia = np.trace(second) * np.eye(3) - second
    cg.setflags(write=False)
    inertia.setflags(write=False)
    return MassProperties(rho * V, cg, inertia)


def web_bounds(web: Web | FanWeb | OutlineWeb, r: float) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) corners (s, τ) of the box around all of a web's layers."""
    return Region(tuple(p for lay in web_layers(web, r) for p in lay.region.pieces)).bounds()


def web_tip(web: Web | FanWeb | OutlineWeb, r: float) -> float:
    """s of the web's end beyond the pin on the throw line (τ = 0): where the
    observation node W sits."""
    if isinstance(web, Web):
        return r + web.pin_extent
    if isinstance(web, FanWeb):
        return r + web.pin_boss_radius
    region = outline_region(web.vertices)
    far = Line((r, 0.0), (r + 10.0 * region.extent, 0.0))
    hits = [far.at(u)[0] for p in region.pieces for u, _ in crossings(far, p)]
    return float(max(hits)) if hits else r


# ---------------------------------------------------------------- outlines


def mirrored_outline(web: OutlineWeb) -> OutlineWeb:
    """The outline mirrored τ → −τ (a rear web's local frame): corners, through points
    and the turning sense of radius arcs."""

    def flip(p: tuple[float, float]) -> tuple[float, float]:
        return (p[0], -p[1])

    vs = tuple(
        OutlineVertex(
            flip(v.point),
            None if v.through is None else flip(v.through),
            None if v.radius is None else -v.radius,
        )
        for v in web.vertices
    )
    return OutlineWeb(web.thickness, vs)


def _edge(a: np.ndarray, b: np.ndarray, v: OutlineVertex, k: int) -> Piece:
    """The edge from vertex a to b (vertex k): a line, an arc through a point, or an arc
    of a radius."""
    if v.through is not None:
        if v.radius is not None:
            raise GeometryError(
                ("vertices", k), "give an arc's 'through' point or its radius, not both"
            )
        return _arc_through(a, np.asarray(v.through, float), b, k)
    if v.radius is None:
        return Line(tuple(a), tuple(b))
    return _arc_radius(a, b, float(v.radius), k)


def _arc_through(a: np.ndarray, q: np.ndarray, b: np.ndarray, k: int) -> Arc:
    d = 2.0 * (a[0] * (q[1] - b[1]) + q[0] * (b[1] - a[1]) + b[0] * (a[1] - q[1]))
    scale = max(np.ptp(np.array([a, q, b]), axis=0).max(), 1e-300)
    if abs(d) < 1e-9 * scale**2:
        raise GeometryError(("vertices", k, "through"), "the arc's three points are collinear")
    sq = [p @ p for p in (a, q, b)]
    c = (
        np.array(
            [
                sq[0] * (q[1] - b[1]) + sq[1] * (b[1] - a[1]) + sq[2] * (a[1] - q[1]),
                sq[0] * (b[0] - q[0]) + sq[1] * (a[0] - b[0]) + sq[2] * (q[0] - a[0]),
            ]
        )
        / d
    )
    ang = [math.atan2(*(p - c)[::-1]) for p in (a, q, b)]
    ccw = (ang[2] - ang[0]) % (2 * math.pi)
    via = (ang[1] - ang[0]) % (2 * math.pi)
    sweep = ccw if via < ccw else ccw - 2 * math.pi
    return Arc(tuple(c), float(np.linalg.norm(a - c)), ang[0], sweep)


def _arc_radius(a: np.ndarray, b: np.ndarray, radius: float, k: int) -> Arc:
    chord = b - a
    L = float(np.linalg.norm(chord))
    if 2.0 * abs(radius) * (1.0 + 1e-12) < L:
        raise GeometryError(
            ("vertices", k, "radius"),
            f"{abs(radius):.6g} m is less than half the chord {L:.6g} m to the next vertex",
        )
    left = np.array([-chord[1], chord[0]]) / L
    h = math.sqrt(max(radius * radius - 0.25 * L * L, 0.0))
    c = 0.5 * (a + b) + math.copysign(h, radius) * left
    sweep = math.copysign(2.0 * math.asin(min(1.0, 0.5 * L / abs(radius))), radius)
    start = math.atan2(a[1] - c[1], a[0] - c[0])
    return Arc(tuple(c), abs(radius), start, sweep)


def outline_edges(vertices: tuple[OutlineVertex, ...]) -> list[Piece]:
    """The outline's edges in the order given (a repeated first vertex is dropped)."""
    pts = [np.asarray(v.point, float) for v in vertices]
    if (
        len(pts) > 1
        and np.allclose(pts[0], pts[-1], rtol=0.0, atol=1e-12)
        and (vertices[-1].through is None and vertices[-1].radius is None)
    ):
        pts, vertices = pts[:-1], vertices[:-1]
    if len(pts) < 2 or (
        len(pts) == 2 and all(v.through is None and v.radius is None for v in vertices)
    ):
        raise GeometryError(("vertices",), "an outline needs at least three corners (or arcs)")
    edges = []
    for k, v in enumerate(vertices):
        a, b = pts[k], pts[(k + 1) % len(pts)]
        if np.linalg.norm(b - a) <= 1e-12:
            raise GeometryError(("vertices", k), "two consecutive corners coincide")
        edges.append(_edge(a, b, v, k))
    return edges


def _self_intersection(edges: list[Piece]) -> tuple[int, int] | None:
    n = len(edges)
    for i in range(n):
        for j in range(i + 1, n):
            for u, v in crossings(edges[i], edges[j]):
                at_joint = (j == i + 1 and u > 1 - 1e-9 and v < 1e-9) or (
                    i == 0 and j == n - 1 and u < 1e-9 and v > 1 - 1e-9
                )
                if not at_joint:
                    return i, j
    return None


def outline_region(vertices: tuple[OutlineVertex, ...]) -> Region:
    """The region inside an outline, boundary counter-clockwise, arcs in quarter turns."""
    edges = outline_edges(vertices)
    pieces: list[Piece] = []
    for e in edges:
        pieces += [e] if isinstance(e, Line) else _quarters(e)
    region = Region(tuple(pieces))
    if region.moments().area < 0.0:
        region = Region(tuple(p.reversed() for p in reversed(pieces)))
    return region


def _quarters(arc: Arc) -> list[Arc]:
    n = max(1, math.ceil(abs(arc.sweep) / (0.5 * math.pi) - 1e-12))
    return [arc.part(k / n, (k + 1) / n) for k in range(n)]


# ---------------------------------------------------------------- checks


def _covers(region: Region, centre: tuple[float, float], radius: float) -> bool:
    c = np.array([centre])
    return bool(region.contains(c)[0]) and float(region.distance(c)[0]) >= radius * (1 - 1e-9)


def check_web(web: FanWeb | OutlineWeb, r: float, journal_radius: float, pin_radius: float) -> None:
    """Raise :class:`GeometryError` (path relative to the web) for an impossible shape."""
    if isinstance(web, FanWeb):
        _check_fan(web, r, journal_radius, pin_radius)
        return
    edges = outline_edges(web.vertices)
    crossing = _self_intersection(edges)
    if crossing is not None:
        i, j = crossing
        raise GeometryError(("vertices",), f"the outline crosses itself (edges {i} and {j})")
    region = outline_region(web.vertices)
    for name, c, rad in (("journal", (0.0, 0.0), journal_radius), ("pin", (r, 0.0), pin_radius)):
        if not _covers(region, c, rad):
            raise GeometryError(
                ("vertices",),
                f"the outline does not cover the {name} section "
                f"(radius {rad:.6g} m about s = {c[0]:.6g} m, τ = 0)",
            )


def _check_fan(web: FanWeb, r: float, journal_radius: float, pin_radius: float) -> None:
    if web.pin_boss_radius < pin_radius:
        raise GeometryError(
            ("pin_boss_radius",),
            f"{web.pin_boss_radius:.6g} m is smaller than the pin radius {pin_radius:.6g} m",
        )
    if web.journal_boss_radius < journal_radius:
        raise GeometryError(
            ("journal_boss_radius",),
            f"{web.journal_boss_radius:.6g} m is "
            f"smaller than the journal radius {journal_radius:.6g} m",
        )
    if web.arm_width < 2.0 * pin_radius:
        raise GeometryError(
            ("arm_width",),
            f"{web.arm_width:.6g} m is narrower than the pin (diameter {2 * pin_radius:.6g} m)",
        )
    cw = web.counterweight
    if cw is None:
        return
    if cw.radius <= web.journal_boss_radius:
        raise GeometryError(
            ("counterweight", "radius"),
            f"{cw.radius:.6g} m does not reach "
            f"past the journal boss ({web.journal_boss_radius:.6g} m)",
        )
    if not 0.0 < cw.half_angle < math.pi:
        raise GeometryError(
            ("counterweight", "half_angle"),
            f"must lie between 0 and 180°, got {math.degrees(cw.half_angle):.6g}°",
        )
    if cw.thickness is not None and not 0.0 < cw.thickness <= web.thickness:
        raise GeometryError(
            ("counterweight", "thickness"),
            f"{cw.thickness:.6g} m must be positive and at most the web's {web.thickness:.6g} m",
        )
