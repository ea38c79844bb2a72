"""Grids and finite cells of shaped webs (fan webs and outlines, issue #9).

A shaped web is meshed like a rectangular one, on a structured grid of Q2 bricks
(:mod:`crankfe.core.web`), but the grid covers the outline's bounding box and the
outline cuts it (:mod:`crankfe.core.cutcell`): bricks outside are dropped, bricks
inside are plain, cut bricks get the quadrature of their cut part, plus a fictitious
stiffness of :data:`ALPHA` times the whole brick's (the finite cell method's void
material; it keeps a node whose share of material is a sliver from being singular).

The grid passes through the pin and journal edges, the arm's sides and the bosses'
extremes, so most bricks are whole.  For a fan web the part of the grid outside the
journal boss on the counterweight side (s < 0) is the only part a counterweight
variant changes: the rest of the grid, and so its bricks, is the same for every
counterweight radius, half-angle ≤ 90° and (in-plane) shape (:func:`fan_cut`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from .cutcell import CellQuadrature, cut_cells
from .region import Region, _distance
from .solid import BoxGrid, hex27_quadrature
from .webregion import Layer, web_layers, web_tip
from .webshape import FanCounterweight, FanWeb, OutlineWeb

if TYPE_CHECKING:
    from .web import WebSpec

__all__ = ["ALPHA", "ShapedBricks", "fan_cut_key", "shaped_bricks", "shaped_grid", "symmetric"]

ALPHA = 1e-6  # fictitious stiffness of a cut brick's void, relative to the material's
_FAR = 2.0


def _uniform(a: float, b: float, step: float) -> np.ndarray:
    """Edges from a to b (a < b) at most ``step`` apart, b excluded."""
    n = max(1, math.ceil((b - a) / step - 1e-9))
    return np.linspace(a, b, n + 1)[:-1]


def symmetric(spec: WebSpec) -> bool:
    """Whether the web's outline is its own mirror image (τ → −τ)."""
    shape = spec.shape
    if not isinstance(shape, OutlineWeb):
        return True
    return _mirror_symmetric(web_layers(shape, spec.crank_radius)[0].region)


def _mirror_symmetric(region: Region) -> bool:
    tol = 1e-9 * region.extent
    pts = np.vstack([p.at(np.array([0.0, 0.25, 0.5, 0.75])) for p in region.pieces])
    mirrored = pts * [1.0, -1.0]
    return bool(np.all(np.min([_distance(p, mirrored)[0] for p in region.pieces], axis=0) <= tol))


def _thickness_edges(spec: WebSpec, layers: tuple[Layer, ...]) -> np.ndarray:
    from .web import _edges

    t = spec.thickness
    if len(layers) == 1:
        return np.linspace(0.0, t, max(3, math.ceil(t / spec.element_size - 1e-9)) + 1)
    return _edges(
        sorted({0.0, t, *(x for lay in layers for x in (lay.z0, lay.z1))}),
        min(spec.element_size, t / 3.0),
    )


def shaped_grid(spec: WebSpec) -> BoxGrid:
    """The grid of a shaped web: through the pin and journal edges and the shape's own
    break lines; uniform at FAR·h beyond the core (a fan's counterweight)."""
    from .web import _edges

    h, r, rj, rp = spec.element_size, spec.crank_radius, spec.journal_radius, spec.pin_radius
    shape = spec.shape
    layers = web_layers(shape, r)
    lo, hi = Region(tuple(p for lay in layers for p in lay.region.pieces)).bounds()
    tip = web_tip(shape, r)
    if isinstance(shape, FanWeb):
        rjb, rpb, hw = shape.journal_boss_radius, shape.pin_boss_radius, 0.5 * shape.arm_width
        core = _edges([-rjb, -rj, 0.0, rj, r - rp, r, r + rp, max(hi[0], tip)], h, (-rj, r + rp))
        s_edges = np.concatenate([_uniform(lo[0], -rjb, _FAR * h), core]) if lo[0] < -rjb else core
        half_core = _edges(sorted({0.0, rp, rj, hw, rpb, rjb}), h, (-1.0, max(rp, rj)))
        beyond = _uniform(half_core[-1], hi[1], _FAR * h)[1:] if hi[1] > half_core[-1] else []
        half = np.concatenate([half_core, beyond, [hi[1]] if len(beyond) else []])
        t_edges = np.concatenate([-half[:0:-1], half])
    else:
        breaks = [x for x in (-rj, 0.0, rj, r - rp, r, r + rp, tip) if lo[0] < x < hi[0]]
        s_edges = _edges(sorted({lo[0], hi[0], *breaks}), h, (-rj, r + rp))
        far = max(rp, rj)
        if symmetric(spec):
            half = _edges(sorted({0.0, rp, rj, hi[1]}), h, (-1.0, far))
            t_edges = np.concatenate([-half[:0:-1], half])
        else:
            tb = [x for x in (-rp, -rj, 0.0, rj, rp) if lo[1] < x < hi[1]]
            t_edges = _edges(sorted({lo[1], hi[1], *tb}), h, (-far, far))
    return BoxGrid(_thickness_edges(spec, layers), s_edges, t_edges)


@dataclass(frozen=True)
class ShapedBricks:
    """Bricks of the grid to keep, and the cut ones with their quadrature: brick index,
    points (n, g, 3) in [−1, 1]³, weights (n, g)."""

    keep: np.ndarray
    cut: np.ndarray
    points: np.ndarray
    weights: np.ndarray


def _cells(region: Region, grid: BoxGrid, mirrored: bool) -> CellQuadrature:
    """In-plane cells of one layer; for a mirror-symmetric shape only the τ ≥ 0 half is
    clipped and fitted, the other half is its mirror image."""
    if not mirrored:
        return cut_cells(region, grid.e1, grid.e2)
    m2 = grid.e2.size - 1
    q = cut_cells(region, grid.e1, grid.e2[m2 // 2 :])
    state = np.concatenate([q.state[:, ::-1], q.state], axis=1)
    i, j = np.divmod(q.cut, m2 - m2 // 2)
    cut = np.concatenate([i * m2 + m2 // 2 + j, i * m2 + (m2 // 2 - 1 - j)])
    pts = np.concatenate([q.points, q.points * [1.0, -1.0]])
    return CellQuadrature(state, cut, pts, np.concatenate([q.weights, q.weights]))


def shaped_bricks(spec: WebSpec, grid: BoxGrid) -> ShapedBricks:
    """Which bricks of the grid hold material, and the quadrature of the cut ones (the
    in-plane fit of their layer × 3 Gauss points through the brick's thickness)."""
    layers = web_layers(spec.shape, spec.crank_radius)
    m0, m1, m2 = (e.size - 1 for e in (grid.e0, grid.e1, grid.e2))
    mid = 0.5 * (grid.e0[:-1] + grid.e0[1:])
    of_layer = [next(k for k, lay in enumerate(layers) if lay.z0 <= z <= lay.z1) for z in mid]
    mirrored = symmetric(spec)
    by_region: dict[int, CellQuadrature] = {}  # layers of one region (a fan's outer two)
    for k in sorted(set(of_layer)):
        region = layers[k].region
        if id(region) not in by_region:
            by_region[id(region)] = _cells(region, grid, mirrored)
    cells = {k: by_region[id(layers[k].region)] for k in set(of_layer)}
    gx, gw = np.polynomial.legendre.leggauss(3)
    keep = np.zeros(m0 * m1 * m2, dtype=bool)
    cut, pts, wts = [], [], []
    for i0, k in enumerate(of_layer):
        q = cells[k]
        base = i0 * m1 * m2
        keep[base : base + m1 * m2] = q.state.ravel() > 0
        n, g = q.weights.shape
        P = np.empty((n, 3, g, 3))
        P[..., 0] = gx[None, :, None]
        P[..., 1:] = q.points[:, None, :, :]
        cut.append(base + q.cut)
        pts.append(P.reshape(n, 3 * g, 3))
        wts.append((gw[None, :, None] * q.weights[:, None, :]).reshape(n, 3 * g))
    g = max(p.shape[1] for p in pts)
    pts = [np.pad(p, ((0, 0), (0, g - p.shape[1]), (0, 0))) for p in pts]
    wts = [np.pad(w, ((0, 0), (0, g - w.shape[1]))) for w in wts]
    return ShapedBricks(keep, np.concatenate(cut), np.concatenate(pts), np.concatenate(wts))


def cut_matrices(
    X: np.ndarray, bricks: ShapedBricks, E: float, nu: float, rho: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distinct (K, scalar M) of the cut bricks with nodes X (n, 27, 3), and the matrix
    of each: their quadrature, plus :data:`ALPHA` times the whole brick's stiffness
    (3 × 3 × 3 Gauss).  Bricks of the same shape and quadrature (a cell's bricks of
    equal thickness) are integrated once."""
    rel = (X - X[:, :1, :]).reshape(X.shape[0], -1)
    key = np.column_stack([rel, bricks.points.reshape(X.shape[0], -1), bricks.weights])
    key = np.round(key / max(float(np.abs(key).max()), 1e-300), 12)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    Xu = X[first]
    K, M = hex27_quadrature(Xu, bricks.points[first], bricks.weights[first], E, nu, rho)
    x, w = np.polynomial.legendre.leggauss(3)
    full = np.stack(np.meshgrid(x, x, x, indexing="ij"), axis=-1).reshape(1, 27, 3)
    wf = np.einsum("a,b,c->abc", w, w, w).reshape(1, 27)
    n = Xu.shape[0]
    K_full, _ = hex27_quadrature(Xu, np.repeat(full, n, 0), np.repeat(wf, n, 0), E, nu, rho)
    return K + ALPHA * K_full, M, inverse.ravel()


def fan_cut_key(spec: WebSpec) -> object:
    """What the part of a fan web outside its counterweight zone depends on: the spec with
    the counterweight reduced to its thickness (a half-angle over 90° reaches past
    s = 0, so then the whole counterweight counts)."""
    shape = spec.shape
    assert isinstance(shape, FanWeb)
    cw = shape.counterweight
    if cw is not None and cw.half_angle <= 0.5 * math.pi:
        shape = replace(shape, counterweight=FanCounterweight(0.0, 0.0, cw.thickness))
    return ("web", replace(spec, shape=shape, s_min=0.0, width=0.0))
