"""Finite cells cut by a web's outline: which cells, and quadrature exact on the cut part.

A shaped web (fan, outline) is meshed on a structured grid of boxes, like a
rectangular one; the outline cuts some boxes (the finite cell method: J. Parvizian,
A. Düster, E. Rank, "Finite cell method", Comput. Mech. 41 (2007) 121–133).  Each cut
cell gets an in-plane quadrature with positive weights at points inside the region
that integrates every polynomial of degree ≤ 4 in each coordinate exactly over the
cut part (moment fitting: the moments ∫∫ P_a(ξ) P_b(η) over box ∩ Ω from
:func:`crankfe.core.geometry.region.clipped_moments`, the weights by non-negative least squares,
C. L. Lawson, R. J. Hanson, *Solving Least Squares Problems* (1974), ch. 23; positive
quadratures exist by Tchakaloff's theorem).  A Q2 brick's mass and stiffness integrands
are of degree ≤ 4 in each coordinate, so a cut brick's matrices, and the web's mass,
centre of gravity and inertia, are those of the exact shape.  Numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfe.core.geometry.region import Line, Region, crossings, piece_extremes, side, split_piece

__all__ = ["CellQuadrature", "cut_cells"]

DEGREE = 4  # per coordinate: Q2 mass and stiffness integrands
_LEGENDRE = [
    np.polynomial.legendre.Legendre.basis(k).convert(kind=np.polynomial.Polynomial).coef
    for k in range(DEGREE + 1)
]
_GAUSS = {n: np.polynomial.legendre.leggauss(n) for n in (6, 16)}


@dataclass(frozen=True)
class CellQuadrature:
    """In-plane cells of a grid against a region: state 0 empty, 1 full, 2 cut; for the
    cut cells (row-major index ``cut``), points (k, 2) in [−1, 1]² and weights (k,)
    (reference area 4 for a full cell), padded with zero weights to one k."""

    state: np.ndarray  # (n_s, n_t)
    cut: np.ndarray  # (n_cut,) flat indices
    points: np.ndarray  # (n_cut, k, 2)
    weights: np.ndarray  # (n_cut, k)


def _touching(region: Region, box: tuple[float, ...], tol: float) -> np.ndarray:
    """Indices of the region's boundary pieces whose bounding boxes meet the box."""
    x0, x1, y0, y1 = box
    lo, hi = region.piece_boxes
    return np.flatnonzero(
        (lo[:, 0] < x1 + tol)
        & (hi[:, 0] > x0 - tol)
        & (lo[:, 1] < y1 + tol)
        & (hi[:, 1] > y0 - tol)
    )


def _boundary_in_box(
    region: Region, box: tuple[float, ...], tol: float, touching: np.ndarray
) -> list:
    """Boundary pieces of box ∩ region, or [] when no boundary piece enters the box
    (``touching``: :func:`_touching`)."""
    x0, x1, y0, y1 = box
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    edges = [Line(corners[k], corners[(k + 1) % 4]) for k in range(4)]
    inner = []
    for p in (region.pieces[k] for k in touching):
        us = [u for e in edges for u, _ in crossings(p, e)]
        for part in split_piece(p, us):
            m = part.at(0.5)
            if x0 + tol < m[0] < x1 - tol and y0 + tol < m[1] < y1 - tol:
                inner.append(part)
    if not inner:
        return []
    for e in edges:
        us = [u for k in touching for u, _ in crossings(e, region.pieces[k])]
        for part in split_piece(e, us):
            if side(part.at(0.5), part.tangent(0.5), region, tol) in ("in", "same"):
                inner.append(part)
    return inner


def clipped_moments(pieces: list, box: tuple[float, ...]) -> np.ndarray:
    """(D+1, D+1) moments ∫∫ ξ^a η^b dξ dη over the part of a box bounded by ``pieces``,
    in the box's reference coordinates ξ, η ∈ [−1, 1] (Green: ∮ ξ^(a+1)/(a+1) η^b dη)."""
    x0, x1, y0, y1 = box
    cx, cy, hx, hy = 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (x1 - x0), 0.5 * (y1 - y0)
    a = np.arange(DEGREE + 1)
    out = np.zeros((DEGREE + 1, DEGREE + 1))
    for p in pieces:
        u, w = _GAUSS[6 if isinstance(p, Line) else 16]
        u = 0.5 * (u + 1.0)
        xy, t = p.at(u), p.tangent(u)
        xi, eta = (xy[:, 0] - cx) / hx, (xy[:, 1] - cy) / hy
        deta = t[:, 1] / hy * 0.5 * w
        F = xi[:, None] ** (a + 1) / (a + 1)  # (g, a)
        out += np.einsum("ga,gb,g->ab", F, eta[:, None] ** a, deta)
    return out


def _legendre_moments(mono: np.ndarray) -> np.ndarray:
    C = np.zeros((DEGREE + 1, DEGREE + 1))
    for k, c in enumerate(_LEGENDRE):
        C[k, : c.size] = c
    return C @ mono @ C.T


def _basis(points: np.ndarray) -> np.ndarray:
    """(25, k) products P_a(ξ) P_b(η) at points (k, 2)."""
    P = [np.polynomial.legendre.legvander(points[:, i], DEGREE) for i in (0, 1)]
    return np.einsum("ka,kb->abk", P[0], P[1]).reshape(-1, points.shape[0])


def nnls(A: np.ndarray, b: np.ndarray, tol: float = 1e-14) -> np.ndarray:
    """min |A x − b| subject to x ≥ 0 (Lawson–Hanson active set)."""
    n = A.shape[1]
    passive = np.zeros(n, dtype=bool)
    x = np.zeros(n)
    scale = tol * max(float(np.abs(A).max()) * float(np.abs(b).max()), 1e-300)
    goal = 1e-14 * max(float(np.abs(b).max()), 1e-300)
    for _ in range(3 * n):
        r = b - A @ x
        if np.abs(r).max() <= goal:  # exact to round-off: more points only churn
            break
        w = A.T @ r
        w[passive] = -np.inf
        if passive.all() or w.max() <= scale:
            break
        passive[int(np.argmax(w))] = True
        while True:
            z = np.zeros(n)
            Ap = A[:, passive]
            try:  # normal equations: a few columns, well conditioned (Legendre basis)
                z[passive] = np.linalg.solve(Ap.T @ Ap, Ap.T @ b)
            except np.linalg.LinAlgError:
                z[passive] = np.linalg.lstsq(Ap, b, rcond=None)[0]
            if np.all(z[passive] > 0.0):
                x = z
                break
            neg = passive & (z <= 0.0)
            alpha = np.min(x[neg] / (x[neg] - z[neg]))
            x = x + alpha * (z - x)
            passive &= x > 1e-15 * max(float(x.max()), 1e-300)
            x[~passive] = 0.0
    return x


@lru_cache(maxsize=8)
def _candidates(n_sub: int) -> np.ndarray:
    """Gauss points (3 × 3) of n_sub × n_sub sub-cells of [−1, 1]²."""
    g, _ = np.polynomial.legendre.leggauss(3)
    c = (-1.0 + (2.0 * np.arange(n_sub) + 1.0) / n_sub)[:, None] + g[None, :] / n_sub
    u = c.ravel()
    U, V = np.meshgrid(u, u, indexing="ij")
    return np.column_stack([U.ravel(), V.ravel()])


def _fit(
    region: Region, box: tuple[float, ...], pieces: list, target: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Positive in-plane quadrature of box ∩ region matching ``target`` (Legendre), its
    points chosen among Gauss points of sub-cells of the cut part's bounding box."""
    x0, x1, y0, y1 = box
    c, h = (
        np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)]),
        np.array([0.5 * (x1 - x0), 0.5 * (y1 - y0)]),
    )
    ext = np.vstack([piece_extremes(p) for p in pieces])
    lo = np.clip((ext.min(axis=0) - c) / h, -1.0, 1.0)
    hi = np.clip((ext.max(axis=0) - c) / h, -1.0, 1.0)
    b = target.ravel()
    best: tuple[np.ndarray, np.ndarray, float] | None = None
    for n_sub in (4, 8, 16):
        ref = 0.5 * (lo + hi) + 0.5 * (hi - lo) * _candidates(n_sub)
        ref = ref[region.contains(c + h * ref)]
        if ref.shape[0] == 0:
            continue
        A = _basis(ref)
        w = nnls(A, b)
        keep = w > 0.0
        w[keep] = np.linalg.lstsq(A[:, keep], b, rcond=None)[0]  # polish the passive set
        if np.any(w[keep] <= 0.0):
            w = nnls(A, b)
        residual = float(np.abs(A @ w - b).max())
        if best is None or residual < best[2]:
            best = (ref[w > 0.0], w[w > 0.0], residual)
        if residual <= 1e-10 * 4.0:  # 1e-10 of a whole cell: exact for our purposes
            break
    if best is None:  # a sliver with no candidate inside: its centre, its area
        return np.zeros((1, 2)), np.array([b[0]])
    return best[0], best[1]


def cut_cells(region: Region, s_edges: np.ndarray, t_edges: np.ndarray) -> CellQuadrature:
    """State of every in-plane cell of the grid (s_edges × t_edges) and the quadrature
    of the cut ones.  Cells whose centre lies farther from the boundary than their
    half-diagonal are whole; the others are clipped exactly (:func:`_clipped_cell`)."""
    S, T = np.meshgrid(
        0.5 * (s_edges[:-1] + s_edges[1:]), 0.5 * (t_edges[:-1] + t_edges[1:]), indexing="ij"
    )
    centres = np.column_stack([S.ravel(), T.ravel()])
    ds, dt = np.meshgrid(np.diff(s_edges), np.diff(t_edges), indexing="ij")
    half_diag = 0.5 * np.hypot(ds, dt).ravel()
    inside = region.contains(centres)
    state = np.where(inside, 1, 0)
    near = np.flatnonzero(region.distance(centres) < half_diag * (1.0 + 1e-9))
    cut, pts, wts = [], [], []
    n_t = t_edges.size - 1
    for k in near:
        i, j = divmod(int(k), n_t)
        box = (float(s_edges[i]), float(s_edges[i + 1]), float(t_edges[j]), float(t_edges[j + 1]))
        tol = 1e-11 * (box[1] - box[0] + box[3] - box[2])  # the cell's own: not the region's
        touching = _touching(region, box, tol)
        key = (box, tuple(region.pieces[m] for m in touching), bool(inside[k]))
        cell = _CELLS.pop(key, _UNSEEN)
        if cell is _UNSEEN:
            cell = _clipped_cell(region, box, tol, touching)
        _CELLS[key] = cell  # the most recently used last
        if len(_CELLS) > _CELLS_KEPT:
            _CELLS.pop(next(iter(_CELLS)))
        if cell is None:
            continue
        state[k] = cell[0]
        if cell[0] == 2:
            cut.append(k)
            pts.append(cell[1])
            wts.append(cell[2])
    return _packed(state.reshape(S.shape), cut, pts, wts)


_Cell = tuple[int, np.ndarray, np.ndarray] | None
#: clipped cells by their box, the boundary pieces whose boxes meet it and whether its
#: centre is inside: within the box the region's winding number changes only across
#: those pieces, and the centre fixes its value, so that is what the clipping depends
#: on (results bit-identical to clipping afresh: tests/test_shapes.py).  A counterweight
#: variant's cells away from its counterweight's edge are its base's (~40 % of a fan
#: web's near cells)
_CELLS: dict[tuple[object, ...], _Cell] = {}
_CELLS_KEPT = 4096  # ~3 MB
_UNSEEN = (-1, np.zeros((0, 2)), np.zeros(0))


def _clipped_cell(
    region: Region, box: tuple[float, ...], tol: float, touching: np.ndarray
) -> _Cell:
    """(state, points, weights) of a cell the boundary may cross: None if no boundary
    piece enters it (its centre says), 0 or 1 if the clipped part is empty or whole."""
    pieces = _boundary_in_box(region, box, tol, touching)
    if not pieces:
        return None
    mono = clipped_moments(pieces, box)
    if mono[0, 0] <= 1e-9 * 4.0:
        return 0, _NONE2, _NONE1
    if mono[0, 0] >= 4.0 * (1.0 - 1e-12):
        return 1, _NONE2, _NONE1
    p, w = _fit(region, box, pieces, _legendre_moments(mono))
    p.setflags(write=False)
    w.setflags(write=False)
    return 2, p, w


_NONE2, _NONE1 = np.zeros((0, 2)), np.zeros(0)


def _packed(state: np.ndarray, cut: list, pts: list, wts: list) -> CellQuadrature:
    return CellQuadrature(state, np.array(cut, dtype=np.int64), *padded_rules(pts, wts, 2))


def padded_rules(pts: list, wts: list, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature rules of different lengths as arrays (n, k, dim), (n, k), zero-padded."""
    k = max((w.size for w in wts), default=1)
    P = np.zeros((len(wts), k, dim))
    W = np.zeros((len(wts), k))
    for n, (p, w) in enumerate(zip(pts, wts)):
        P[n, : w.size], W[n, : w.size] = p, w
    return P, W
