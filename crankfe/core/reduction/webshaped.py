"""Grids and finite cells of shaped webs (fan webs and outlines, issue #9).

A shaped web is meshed like a rectangular one, on a structured grid of Q2 bricks
(:mod:`crankfe.core.reduction.web`), but the grid covers the outline's bounding box and the
outline cuts it (:mod:`crankfe.core.elements.cutcell`): bricks outside are dropped, bricks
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
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from crankfe.core.elements.cutcell import CellQuadrature, cut_cells, padded_rules
from crankfe.core.elements.solid import BoxGrid, graded_edges, hex27_distinct, hex27_quadrature
from crankfe.core.geometry.region import Region, boundary_distance
from crankfe.core.geometry.webregion import Layer, web_bounds, web_layers, web_tip
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb, OutlineWeb

if TYPE_CHECKING:
    from crankfe.core.reduction.web import WebSpec

__all__ = ["ALPHA", "ShapedBricks", "fan_cut_key", "shaped_bricks", "shaped_grid", "symmetric"]

ALPHA = 1e-6  # fictitious stiffness of a cut brick's void, relative to the material's
_FAR = 3.0  # element size factor in a fan's counterweight zone: the I4 fan cranks move by ≤ 0.004 %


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
    return bool(
        np.all(np.min([boundary_distance(p, mirrored)[0] for p in region.pieces], axis=0) <= tol)
    )


def _thickness_edges(spec: WebSpec) -> np.ndarray:
    """Uniform through the thickness, as a block's: a thinner counterweight's faces are
    resolved by the cut bricks' quadrature, not by grid lines."""
    t = spec.thickness
    return np.linspace(0.0, t, max(3, math.ceil(t / spec.element_size - 1e-9)) + 1)


def _shape(spec: WebSpec) -> FanWeb | OutlineWeb:
    """The web's shape (a block web, ``shape`` None, has no shaped grid)."""
    if spec.shape is None:
        raise ValueError("a block web (WebSpec.shape None) is not a shaped web")
    return spec.shape


def shaped_grid(spec: WebSpec) -> BoxGrid:
    """The grid of a shaped web: through the pin and journal edges and the shape's own
    break lines; uniform at FAR·h beyond the core (a fan's counterweight)."""
    h, r, rj, rp = spec.element_size, spec.crank_radius, spec.journal_radius, spec.pin_radius
    shape = _shape(spec)
    lo, hi = web_bounds(shape, r)
    tip = web_tip(shape, r)
    if isinstance(shape, FanWeb):
        rjb, rpb, hw = shape.journal_boss_radius, shape.pin_boss_radius, 0.5 * shape.arm_width
        core = graded_edges(
            [-rjb, -rj, 0.0, rj, r - rp, r, r + rp, max(hi[0], tip)], h, (-rj, r + rp)
        )
        s_edges = np.concatenate([_uniform(lo[0], -rjb, _FAR * h), core]) if lo[0] < -rjb else core
        half_core = graded_edges(sorted({0.0, rp, rj, max(hw, rpb, rjb)}), h, (-1.0, max(rp, rj)))
        if hi[1] > half_core[-1] * (1.0 + 1e-12):  # the counterweight reaches wider
            beyond = _uniform(half_core[-1], hi[1], _FAR * h)[1:]
            half = np.concatenate([half_core, beyond, [hi[1]]])
        else:
            half = half_core
        t_edges = np.concatenate([-half[:0:-1], half])
    else:
        breaks = [x for x in (-rj, 0.0, rj, r - rp, r, r + rp, tip) if lo[0] < x < hi[0]]
        s_edges = graded_edges(sorted({lo[0], hi[0], *breaks}), h, (-rj, r + rp))
        far = max(rp, rj)
        if symmetric(spec):
            half = graded_edges(sorted({0.0, rp, rj, hi[1]}), h, (-1.0, far))
            t_edges = np.concatenate([-half[:0:-1], half])
        else:
            tb = [x for x in (-rp, -rj, 0.0, rj, rp) if lo[1] < x < hi[1]]
            t_edges = graded_edges(sorted({lo[1], hi[1], *tb}), h, (-far, far))
    return BoxGrid(_thickness_edges(spec), s_edges, t_edges)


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
    clipped and fitted, the other half is its mirror image.  Only the cells over the
    region's bounding box are looked at (the rest are empty), and that result is kept:
    a fan web's layers without its counterweight are the same in every counterweight
    variant, and in the plain arms of the same crank."""
    lo, hi = region.bounds()
    tol = 1e-9 * region.extent
    i0 = max(int(np.searchsorted(grid.e1, lo[0] + tol, side="right")) - 1, 0)
    i1 = min(int(np.searchsorted(grid.e1, hi[0] - tol, side="left")), grid.e1.size - 1)
    j0 = max(int(np.searchsorted(grid.e2, lo[1] + tol, side="right")) - 1, 0)
    j1 = min(int(np.searchsorted(grid.e2, hi[1] - tol, side="left")), grid.e2.size - 1)
    if mirrored:  # keep the sub-grid symmetric
        j0 = min(j0, grid.e2.size - 1 - j1)
        j1 = grid.e2.size - 1 - j0
    sub = BoxGrid(grid.e0, grid.e1[i0 : i1 + 1], grid.e2[j0 : j1 + 1])
    q = _sub_cells(region, tuple(sub.e1), tuple(sub.e2), mirrored)
    _check_area(q, region, sub)
    m1, m2 = grid.e1.size - 1, grid.e2.size - 1
    state = np.zeros((m1, m2), dtype=q.state.dtype)
    state[i0:i1, j0:j1] = q.state
    a, b = np.divmod(q.cut, j1 - j0)
    return CellQuadrature(state, (a + i0) * m2 + b + j0, q.points, q.weights)


@lru_cache(maxsize=16)
def _sub_cells(
    region: Region, e1: tuple[float, ...], e2: tuple[float, ...], mirrored: bool
) -> CellQuadrature:
    grid = BoxGrid(np.zeros(2), np.array(e1), np.array(e2))
    return _half_or_whole(region, grid, mirrored)


def _check_area(q: CellQuadrature, region: Region, grid: BoxGrid) -> None:
    """The cells' material adds up to the region's area (the grid covers the shape)."""
    area = np.outer(np.diff(grid.e1), np.diff(grid.e2))
    total = area[q.state == 1].sum() + (q.weights.sum(axis=1) / 4.0 * area.flat[q.cut]).sum()
    exact = region.moments().area
    if abs(total - exact) > 1e-8 * exact:
        raise AssertionError(f"web grid misses part of the shape: {total:.9g} of {exact:.9g} m²")


def _half_or_whole(region: Region, grid: BoxGrid, mirrored: bool) -> CellQuadrature:
    if not mirrored:
        return cut_cells(region, grid.e1, grid.e2)
    m2 = grid.e2.size - 1
    q = cut_cells(region, grid.e1, grid.e2[m2 // 2 :])
    state = np.concatenate([q.state[:, ::-1], q.state], axis=1)
    i, j = np.divmod(q.cut, m2 - m2 // 2)
    cut = np.concatenate([i * m2 + m2 // 2 + j, i * m2 + (m2 // 2 - 1 - j)])
    pts = np.concatenate([q.points, q.points * [1.0, -1.0]])
    return CellQuadrature(state, cut, pts, np.concatenate([q.weights, q.weights]))


def _row_segments(
    z0: float, z1: float, layers: tuple[Layer, ...]
) -> list[tuple[float, float, int]]:
    """The layers a brick row [z0, z1] of the grid crosses: (ζ_a, ζ_b, layer) with ζ the
    row's reference coordinate in [−1, 1]."""
    out = []
    for k, lay in enumerate(layers):
        a, b = max(z0, lay.z0), min(z1, lay.z1)
        if b - a > 1e-12 * (z1 - z0):
            out.append((2.0 * (a - z0) / (z1 - z0) - 1.0, 2.0 * (b - z0) / (z1 - z0) - 1.0, k))
    return out


_G3 = np.polynomial.legendre.leggauss(3)
_WHOLE = (
    np.stack(np.meshgrid(_G3[0], _G3[0], indexing="ij"), axis=-1).reshape(9, 2),
    np.outer(_G3[1], _G3[1]).ravel(),
)  # 3 × 3 Gauss: exact for degree 5 per coordinate over a whole cell


def _brick_rule(
    segments: list[tuple[float, float, int]],
    cells: list[CellQuadrature],
    where: list[np.ndarray],
    c: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature (points (g, 3), weights) of brick cell ``c`` of a row: for each layer
    segment [ζ_a, ζ_b] the layer's in-plane rule (whole cell, or fitted cut part) × 3
    Gauss points on the segment."""
    pts, wts = [], []
    for (a, b, _), q, pos in zip(segments, cells, where):
        state = q.state.flat[c]
        if state == 0:
            continue
        if state == 1:
            p2, w2 = _WHOLE
        else:
            k = pos[c]
            p2, w2 = q.points[k], q.weights[k]
        z = a + 0.5 * (b - a) * (_G3[0] + 1.0)
        wz = 0.5 * (b - a) * _G3[1]
        P = np.empty((3, p2.shape[0], 3))
        P[..., 0] = z[:, None]
        P[..., 1:] = p2[None]
        pts.append(P.reshape(-1, 3))
        wts.append((wz[:, None] * w2[None]).ravel())
    return np.concatenate(pts), np.concatenate(wts)


def shaped_bricks(spec: WebSpec, grid: BoxGrid) -> ShapedBricks:
    """Which bricks of the grid hold material, and the quadrature of the cut ones.

    A brick is whole if its cell is inside the outline in every layer it crosses, and
    cut otherwise: its rule is each crossed layer's in-plane rule × 3 Gauss points on
    that layer's part of the brick (a thinner counterweight's faces need no grid line:
    the rule is exact for the brick's polynomials through its thickness too)."""
    layers = web_layers(_shape(spec), spec.crank_radius)
    m0, m1, m2 = (e.size - 1 for e in (grid.e0, grid.e1, grid.e2))
    mirrored = symmetric(spec)
    by_region: dict[int, CellQuadrature] = {}  # layers of one region (a fan's outer two)
    for lay in layers:
        if id(lay.region) not in by_region:
            by_region[id(lay.region)] = _cells(lay.region, grid, mirrored)
    keep = np.zeros(m0 * m1 * m2, dtype=bool)
    cut, pts, wts = [], [], []
    for i0 in range(m0):
        segments = _row_segments(grid.e0[i0], grid.e0[i0 + 1], layers)
        cells = [by_region[id(layers[k].region)] for _, _, k in segments]
        where = []
        for q in cells:
            pos = np.full(m1 * m2, -1)
            pos[q.cut] = np.arange(q.cut.size)
            where.append(pos)
        states = np.stack([q.state.ravel() for q in cells])
        kept = states.max(axis=0) > 0
        keep[i0 * m1 * m2 : (i0 + 1) * m1 * m2] = kept
        for c in np.flatnonzero(kept & ~np.all(states == 1, axis=0)):
            p, w = _brick_rule(segments, cells, where, int(c))
            cut.append(i0 * m1 * m2 + int(c))
            pts.append(p)
            wts.append(w)
    return ShapedBricks(keep, np.array(cut, dtype=np.int64), *padded_rules(pts, wts, 3))


def cut_matrices(
    X: np.ndarray, bricks: ShapedBricks, E: float, nu: float, rho: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distinct (K, scalar M) of the cut bricks with nodes X (n, 27, 3), and the matrix
    of each: their quadrature, plus :data:`ALPHA` times the whole brick's stiffness
    (3 × 3 × 3 Gauss).  Bricks of the same shape and quadrature (a cell's bricks of
    equal thickness) are integrated once.  Nothing is kept between calls: a variant
    coupled to a kept core asks only for its changed bricks, whose edge moves with the
    design (a memo of them served 4 % of a fan design's, for ~30 MB a process)."""
    rel = (X - X[:, :1, :]).reshape(X.shape[0], -1)
    key = np.column_stack([rel, bricks.points.reshape(X.shape[0], -1), bricks.weights])
    key = np.round(key / max(float(np.abs(key).max()), 1e-300), 12)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    K, M = _integrated(X[first], bricks, first, (E, nu, rho))
    return K, M, inverse.ravel()


_BATCH = 32  # cut bricks integrated at once (the quadrature's temporaries: ~0.5 MB a brick)


def _integrated(
    X: np.ndarray, bricks: ShapedBricks, which: np.ndarray, material: tuple[float, float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """(K + ALPHA K_whole, scalar M) of cut bricks X (n, 27, 3), rule ``which``, in
    batches of ``_BATCH`` (peak memory).  K_whole (3 × 3 × 3 Gauss) depends on the
    brick's shape alone, which a grid repeats (a fan design's ~200 cut bricks have ~10
    shapes): each shape is integrated once (:func:`hex27_distinct`; it was a quadrature
    per brick, ~30 ms of a fan design's ~0.75 s of CPU)."""
    n = X.shape[0]
    K_whole, _, shape = hex27_distinct(X, *material)
    K, M = np.empty((n, 81, 81)), np.empty((n, 27, 27))
    for a in range(0, n, _BATCH):
        b = slice(a, min(a + _BATCH, n))
        K[b], M[b] = _by_rule_size(X[b], bricks.points[which[b]], bricks.weights[which[b]],
                                   material)  # fmt: skip
        K[b] += ALPHA * K_whole[shape[b]]
    return K, M


def _by_rule_size(
    X: np.ndarray, points: np.ndarray, weights: np.ndarray, material: tuple[float, float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """hex27_quadrature on groups of bricks with rules of similar length (the padding of
    a short rule to the longest costs as much as real points)."""
    n_pts = np.count_nonzero(weights, axis=1)
    K = np.empty((X.shape[0], 81, 81))
    M = np.empty((X.shape[0], 27, 27))
    for g in np.unique(-(-n_pts // 27) * 27):  # rule lengths rounded up to 27
        group = np.flatnonzero(-(-n_pts // 27) * 27 == g)
        order = np.argsort(-weights[group], axis=1, kind="stable")[:, :g]  # nonzero first
        P = np.take_along_axis(points[group], order[:, :, None], axis=1)
        W = np.take_along_axis(weights[group], order, axis=1)
        K[group], M[group] = hex27_quadrature(X[group], P, W, *material)
    return K, M


def fan_cut_key(spec: WebSpec) -> object:
    """What the part of a fan web outside its counterweight zone depends on: the spec
    without its counterweight (a half-angle over 90° reaches past s = 0, so then the
    whole counterweight counts)."""
    shape = spec.shape
    assert isinstance(shape, FanWeb)
    cw = shape.counterweight
    if cw is not None and cw.half_angle <= 0.5 * math.pi:
        shape = replace(shape, counterweight=FanCounterweight(0.0, 0.0))
    return ("web", replace(spec, shape=shape, s_min=0.0, width=0.0))
