"""Triquadratic (27-node Lagrange) isoparametric hexahedra, vectorised over elements.

Used only to build the small 3D elasticity model of each web (a structured block of
boxes plus mapped-disk cylinders) that is condensed onto its interface nodes
(:mod:`crankfe.core.reduction.web`).  Q2 Lagrange bricks with 3×3×3 Gauss quadrature are free
of shear locking in bending and integrate the mass of straight-sided bricks exactly.
Reference: K.-J. Bathe, *Finite Element Procedures*, 2nd ed. (2014), §5.3.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp

__all__ = [
    "BoxGrid",
    "assemble_bricks",
    "assemble_grid",
    "hex27_distinct",
    "hex27_matrices",
    "hex27_quadrature",
    "shape_face9",
    "structured_connectivity",
]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(3)


@dataclass(frozen=True)
class BoxGrid:
    """Structured grid: element edges along the three axes (sorted 1D arrays)."""

    e0: np.ndarray
    e1: np.ndarray
    e2: np.ndarray

    @property
    def node_axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Node coordinates per axis: element edges plus mid-points."""
        return _with_midpoints(self.e0), _with_midpoints(self.e1), _with_midpoints(self.e2)

    @property
    def shape(self) -> tuple[int, int, int]:
        return 2 * self.e0.size - 1, 2 * self.e1.size - 1, 2 * self.e2.size - 1

    def node_coordinates(self) -> np.ndarray:
        """(n_nodes, 3) coordinates, node index = (i0 * n1 + i1) * n2 + i2."""
        a0, a1, a2 = self.node_axes
        g = np.meshgrid(a0, a1, a2, indexing="ij")
        return np.stack([c.ravel() for c in g], axis=1)


def _with_midpoints(edges: np.ndarray) -> np.ndarray:
    out = np.empty(2 * edges.size - 1)
    out[0::2] = edges
    out[1::2] = 0.5 * (edges[:-1] + edges[1:])
    return out


def _shape_1d(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Quadratic Lagrange shape functions on [-1, 1] (nodes -1, 0, 1) and derivatives."""
    N = np.stack([0.5 * x * (x - 1.0), 1.0 - x * x, 0.5 * x * (x + 1.0)], axis=-1)
    dN = np.stack([x - 0.5, -2.0 * x, x + 0.5], axis=-1)
    return N, dN


def assemble_bricks(
    X: np.ndarray, conn: np.ndarray, Ke: np.ndarray, Me: np.ndarray
) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """Global K and M (3 DOF per node) from element matrices (n_el, 81, 81), COO → CSC."""
    dofs = (3 * conn[:, :, None] + np.arange(3)).reshape(-1, 81)
    rows = np.repeat(dofs, 81, axis=1).ravel()
    cols = np.tile(dofs, (1, 81)).ravel()
    n = 3 * X.shape[0]
    K = sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(n, n)).tocsc()
    M = sp.coo_matrix((Me.ravel(), (rows, cols)), shape=(n, n)).tocsc()
    return K, M


def assemble_grid(
    grid: BoxGrid, E: float, nu: float, rho: float
) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """Global stiffness and mass of a whole structured grid of bricks."""
    X = grid.node_coordinates()
    conn = structured_connectivity(grid.shape)
    Ke, Me = hex27_matrices(X[conn], E, nu, rho)
    return assemble_bricks(X, conn, Ke, Me)


@lru_cache(maxsize=1)
def _gauss_shapes() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Weights (27,), shape functions N (27 g, 27 n), derivatives dN (27 g, 27 n, 3)."""
    N1, dN1 = _shape_1d(_GAUSS_X)
    w = np.einsum("a,b,c->abc", _GAUSS_W, _GAUSS_W, _GAUSS_W).ravel()
    N = np.einsum("ai,bj,ck->abcijk", N1, N1, N1).reshape(27, 27)
    dN = np.stack(
        [
            np.einsum("ai,bj,ck->abcijk", dN1, N1, N1).reshape(27, 27),
            np.einsum("ai,bj,ck->abcijk", N1, dN1, N1).reshape(27, 27),
            np.einsum("ai,bj,ck->abcijk", N1, N1, dN1).reshape(27, 27),
        ],
        axis=-1,
    )
    return w, N, dN


def hex27_matrices(X: np.ndarray, E: float, nu: float, rho: float) -> tuple[np.ndarray, np.ndarray]:
    """(n, 81, 81) stiffness and mass of isoparametric 27-node bricks with nodes X (n, 27, 3)."""
    K, M, inverse = hex27_distinct(X, E, nu, rho)
    return K[inverse], M[inverse]


def hex27_distinct(
    X: np.ndarray, E: float, nu: float, rho: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stiffness and mass of each distinct brick shape, and the shape of each brick.

    An element's matrices depend only on its node positions relative to its first
    node, and structured grids repeat a few shapes (a web at t/3: 163 of 1278), so
    each distinct shape (to 1e-12 of the largest extent) is integrated once:
    brick e has the matrices K[inverse[e]], M[inverse[e]].
    """
    rel = (X - X[:, :1, :]).reshape(X.shape[0], -1)
    key = np.round(rel / max(float(np.abs(rel).max()), 1e-300), 12)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    K, M = _hex27_integrated(X[first], E, nu, rho)
    return K, M, inverse.ravel()


def _hex27_integrated(
    X: np.ndarray, E: float, nu: float, rho: float
) -> tuple[np.ndarray, np.ndarray]:
    """Gauss integration (3×3×3) of the stiffness and mass of each brick X (n, 27, 3).

    K_{ni,mj} = Σ_g w_g |J| [λ G_ni G_mj + μ G_nj G_mi + μ δ_ij G_nk G_mk],
    G = ∂N/∂x = (∂N/∂ξ) J⁻¹;  M_{ni,mj} = ρ δ_ij Σ_g w_g |J| N_n N_m.
    """
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    w, N, dN = _gauss_shapes()
    J = np.einsum("eni,gnk->egik", X, dN)
    det = np.linalg.det(J)
    if np.any(det <= 0.0):
        raise ValueError("inverted or degenerate brick element in a web mesh")
    G = np.einsum("gnk,egki->egni", dN, np.linalg.inv(J))
    wd = w[None, :] * det
    n = X.shape[0]
    A = G * np.sqrt(wd)[:, :, None, None]  # (e, g, n, 3)
    Af = A.reshape(n, 27, 81)
    B = np.matmul(Af.transpose(0, 2, 1), Af)  # Σ_g A_ni A_mj  → (e, (n,i), (m,j))
    B5 = B.reshape(n, 27, 3, 27, 3)
    K = lam * B5 + mu * B5.transpose(0, 1, 4, 3, 2)
    At = A.transpose(0, 2, 1, 3).reshape(n, 27, 81)
    lap = np.matmul(At, At.transpose(0, 2, 1))  # Σ_g,k A_nk A_mk
    for i in range(3):
        K[:, :, i, :, i] += mu * lap
    Ms = rho * np.einsum("eg,gn,gm->enm", wd, N, N, optimize=True)
    M = np.zeros_like(K)
    for i in range(3):
        M[:, :, i, :, i] = Ms
    n = X.shape[0]
    return K.reshape(n, 81, 81), M.reshape(n, 81, 81)


def hex27_quadrature(
    X: np.ndarray, ref: np.ndarray, w: np.ndarray, E: float, nu: float, rho: float
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (n, 81, 81) and scalar mass (n, 27, 27) of bricks X (n, 27, 3) by a
    quadrature of their own: points ``ref`` (n, g, 3) in [−1, 1]³, weights w (n, g)
    (zero weights pad); the formulas of :func:`_hex27_integrated`."""
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    N1, dN1 = zip(*(_shape_1d(ref[..., k]) for k in range(3)))  # each (n, g, 3)

    def outer(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        return (a[..., :, None, None] * b[..., None, :, None] * c[..., None, None, :]).reshape(
            *w.shape, 27
        )

    N = outer(*N1)
    dN = np.stack([outer(dN1[0], N1[1], N1[2]), outer(N1[0], dN1[1], N1[2]),
                   outer(N1[0], N1[1], dN1[2])], axis=-1)  # fmt: skip
    J = np.matmul(dN.transpose(0, 1, 3, 2), X[:, None]).swapaxes(-1, -2)  # J_ik = Σ X_ni dN_nk
    det = np.linalg.det(J)
    if np.any(det <= 0.0):
        raise ValueError("inverted or degenerate brick element in a web mesh")
    G = np.matmul(dN, np.linalg.inv(J))
    wd = w * det
    n, g = w.shape
    A = G * np.sqrt(wd)[:, :, None, None]
    Af = A.reshape(n, g, 81)
    B5 = np.matmul(Af.transpose(0, 2, 1), Af).reshape(n, 27, 3, 27, 3)
    K = lam * B5 + mu * B5.transpose(0, 1, 4, 3, 2)
    At = A.transpose(0, 2, 1, 3).reshape(n, 27, 3 * g)
    lap = np.matmul(At, At.transpose(0, 2, 1))
    for i in range(3):
        K[:, :, i, :, i] += mu * lap
    Ms = rho * np.matmul((N * wd[..., None]).transpose(0, 2, 1), N)
    return K.reshape(n, 81, 81), Ms


def structured_connectivity(shape: tuple[int, int, int]) -> np.ndarray:
    """(n_el, 27) node indices of the Q2 bricks of a structured node block.

    ``shape`` = node counts (2 m_k + 1) per axis; node index (i0 n1 + i1) n2 + i2.
    """
    _n0, n1, n2 = shape
    m = [(n - 1) // 2 for n in shape]
    i0, i1, i2 = np.meshgrid(*[np.arange(k) for k in m], indexing="ij")
    base = np.stack([2 * i0.ravel(), 2 * i1.ravel(), 2 * i2.ravel()], axis=1)
    loc = np.array([(a, b, c) for a in range(3) for b in range(3) for c in range(3)])
    idx = base[:, None, :] + loc[None, :, :]
    return (idx[..., 0] * n1 + idx[..., 1]) * n2 + idx[..., 2]


def shape_face9(xi: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """(n, 9) biquadratic Lagrange weights on [-1, 1]², node order (a outer, b inner)."""
    Na, _ = _shape_1d(xi)
    Nb, _ = _shape_1d(eta)
    return np.einsum("pa,pb->pab", Na, Nb).reshape(-1, 9)


def graded_edges(
    breaks: list[float], h: float, far: tuple[float, float] | None = None
) -> np.ndarray:
    """Element edges through sorted break points, each interval split to ≤ h (≤ FAR·h
    for an interval outside ``far`` = (lo, hi), away from the journal and pin).

    Break points closer than h/4 to a kept one are merged, to avoid slivers.
    """
    pts = sorted(breaks)
    kept = [pts[0]]
    for p in pts[1:]:
        if p - kept[-1] > 0.25 * h:
            kept.append(p)
    kept[-1] = pts[-1]
    out = [kept[0]]
    for a, b in itertools.pairwise(kept):
        outside = far is not None and (b <= far[0] + 1e-12 or a >= far[1] - 1e-12)
        step = FAR_FACTOR * h if outside else h
        n = max(1, int(np.ceil((b - a) / step - 1e-9)))
        out.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(out)


FAR_FACTOR = 2.0  # element size factor away from the journal and pin: every validation mode
# moves by +0 … +0.045 % against the uniform mesh, for 15 % fewer nodes on the I4 web
