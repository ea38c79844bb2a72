"""A condensed 3D part's brick mesh in global axes, as 20-node bricks with its ties
(what a bulk-data deck writes as CHEXA20 and MPC; :mod:`crankfe.io.nastran`).

The part's own mesh (:func:`crankfe.core.reduction.web.web_mesh`,
:func:`crankfe.core.reduction.web.stub_mesh`) is of 27-node bricks; a 20-node brick
keeps its corners and mid-edge nodes.  Every tie of the part (its sections following
the beam nodes plus the section shapes, the stubs tied to the web face, the observation
patch) is kept exactly as a linear constraint ``u_dependent = C @ independent``; a tie that
read a dropped face-centre node reads the serendipity interpolation of its face instead
(the 9-node interpolation of a serendipity field is that field, so this is exact).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import block_diag

from crankfe.core.elements.interface import n_extra
from crankfe.core.elements.ties import tie_matrix
from crankfe.core.model.parts import SolidPlacement, Superelement
from crankfe.core.reduction.segment import CylinderSpec, cylinder_ties
from crankfe.core.reduction.web import WebSpec, stub_mesh, web_mesh

__all__ = ["HEX20_OF_HEX27", "Masters", "SolidMesh", "solid_mesh"]

# local (a, b, c) ∈ {0, 1, 2}³ of a 27-node brick's node a·9 + b·3 + c, in CHEXA20 order:
# corners of face c = 0, of face c = 2, mid-edges of face c = 0, the edges c = 1, face c = 2
_CORNERS = [(0, 0), (2, 0), (2, 2), (0, 2)]
_MIDS = [(1, 0), (2, 1), (1, 2), (0, 1)]
_ORDER = (
    [(a, b, 0) for a, b in _CORNERS]
    + [(a, b, 2) for a, b in _CORNERS]
    + [(a, b, 0) for a, b in _MIDS]
    + [(a, b, 1) for a, b in _CORNERS]
    + [(a, b, 2) for a, b in _MIDS]
)
HEX20_OF_HEX27 = np.array([9 * a + 3 * b + c for a, b, c in _ORDER])


@dataclass(frozen=True)
class Masters:
    """What a part's master DOF columns are in the model: ``nodes`` (model node of
    each of the 6-DOF masters), ``shapes`` (per section: the model's generalised node
    of its shape amplitudes, −1 held at zero) and ``n_shape`` amplitudes per section."""

    nodes: tuple[int, ...]
    shapes: tuple[int, ...]
    n_shape: int


@dataclass(frozen=True)
class SolidMesh:
    """A part's bricks in global axes: ``X`` (n, 3) node coordinates, ``conn`` (n_el, 20)
    in CHEXA20 order, ``used`` the nodes the bricks or ties hold; ``dependent`` the tied
    nodes, whose 3 displacements (rows 3k … 3k+2 of ``C``, k their position) are
    ``C @ [master DOF (6 per master node, then each free section's shapes), the
    displacements of the free nodes]``; ``free`` the free nodes in column order."""

    name: str
    X: np.ndarray
    conn: np.ndarray
    dependent: np.ndarray
    free: np.ndarray
    C: sp.csr_matrix
    masters: Masters
    density_scale: np.ndarray  # (n_el,) 1, or a stub's exact-volume factor (27-node volume)


def _local_mesh(spec: object) -> tuple[np.ndarray, np.ndarray, sp.csc_matrix, np.ndarray, int]:
    """(X local, 27-node conn, G, free nodes, number of 6-DOF masters) of a part."""
    if isinstance(spec, WebSpec):
        if spec.shape is not None:
            raise ValueError("a fan or outline web has cut bricks: no standard solid element")
        m = web_mesh(spec)
        G, free = tie_matrix(m.X.shape[0], m.ties, m.slaves, m.n_master)
        return m.X, m.conn, G, free, 3
    if isinstance(spec, CylinderSpec):
        X, conn, f0, f1 = stub_mesh(spec.radius, 0.0, 0.0, spec.length, spec.element_size)
        nm = 12 + 2 * n_extra(spec.interface_degree)
        G, free = tie_matrix(X.shape[0], cylinder_ties(spec, X, (f0, f1)), [], nm)
        return X, conn, G, free, 2
    raise TypeError(f"no solid mesh for {type(spec).__name__}")


def _face_centres(conn27: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every face-centre node of the 27-node bricks (n,) and its face's 8 serendipity
    nodes (n, 8): 4 corners, 4 mid-sides (weights :data:`_CENTRE_WEIGHTS`)."""
    centres, rings = [], []
    for axis in range(3):
        others = [k for k in range(3) if k != axis]
        for side in (0, 2):

            def local(
                ab: tuple[int, int], axis: int = axis, side: int = side, others: list[int] = others
            ) -> int:
                ijk = [0, 0, 0]
                ijk[axis], ijk[others[0]], ijk[others[1]] = side, ab[0], ab[1]
                return 9 * ijk[0] + 3 * ijk[1] + ijk[2]

            centres.append(conn27[:, local((1, 1))])
            rings.append(conn27[:, [local(c) for c in _CORNERS + _MIDS]])
    c, first = np.unique(np.concatenate(centres), return_index=True)
    return c, np.concatenate(rings)[first]


_CENTRE_WEIGHTS = np.array([-0.25] * 4 + [0.5] * 4)  # serendipity quad at its centre


def _drop_centres(G: sp.csc_matrix, free: np.ndarray, conn27: np.ndarray, nm: int) -> tuple:
    """C = G E over (masters, kept free nodes): a free node that no 20-node brick holds
    is replaced by its face's serendipity interpolation, q = (I − W G)⁻¹ P q'."""
    kept_nodes = np.zeros(G.shape[0] // 3, dtype=bool)
    kept_nodes[conn27[:, HEX20_OF_HEX27].ravel()] = True
    col_of = np.full(kept_nodes.size, -1)
    col_of[free] = np.arange(free.size)
    centres, rings = _face_centres(conn27)
    dropped = free[~kept_nodes[free]]
    if not np.all(np.isin(dropped, centres) | ~_referenced(G, col_of[dropped], nm)):
        raise ValueError("solid mesh: a tie reads a dropped node that is no face centre")
    ring_of = dict(zip(centres.tolist(), rings))
    n_col = G.shape[1]
    swapped = dropped[np.isin(dropped, centres)]
    ring = np.array([ring_of[int(n)] for n in swapped]).reshape(-1, 8)
    k3 = np.arange(3)
    rows = (nm + 3 * col_of[swapped][:, None, None] + k3[None, :, None]).repeat(8, axis=2)
    cols = 3 * ring[:, None, :] + k3[None, :, None]
    vals = np.broadcast_to(_CENTRE_WEIGHTS, rows.shape)
    W = sp.csr_matrix((vals.ravel(), (rows.ravel(), cols.ravel())), shape=(n_col, G.shape[0]))
    WG = sp.csc_matrix(W @ G)
    kept_free = free[kept_nodes[free]]
    keep_cols = np.concatenate([np.arange(nm), (nm + 3 * col_of[kept_free][:, None]
                                                 + np.arange(3)).ravel()])  # fmt: skip
    P = sp.csc_matrix((np.ones(keep_cols.size), (keep_cols, np.arange(keep_cols.size))),
                      shape=(n_col, keep_cols.size))  # fmt: skip
    E = P
    for _ in range(8):  # W G is nilpotent (a tie chain is a few links long): E exact
        E, last = sp.csc_matrix(P + WG @ E), E
        if (E - last).count_nonzero() == 0:
            break
    else:
        raise ValueError("solid mesh: the ties form a cycle")
    return sp.csr_matrix(G @ E), kept_free, kept_nodes


def _referenced(G: sp.csc_matrix, cols: np.ndarray, nm: int) -> np.ndarray:
    """Whether any row but a node's own reads each free node's columns."""
    counts = np.diff(G.indptr)
    return np.array([counts[nm + 3 * c : nm + 3 * c + 3].max() > 1 for c in cols], dtype=bool)


def _hex20(X: np.ndarray, conn27: np.ndarray) -> np.ndarray:
    """(n_el, 20) CHEXA20 connectivity, each brick turned to a positive volume."""
    conn = conn27[:, HEX20_OF_HEX27]
    flipped = conn27[:, [9 * a + 3 * b + (2 - c) for a, b, c in _ORDER]]
    e = X[conn[:, [1, 3, 4]]] - X[conn[:, [0]]]
    negative = np.linalg.det(e) < 0.0
    conn[negative] = flipped[negative]
    return conn


def _column_map(placement: SolidPlacement, n_masters: int, n_free: int) -> sp.csr_matrix:
    """local columns = map @ global columns: the masters' (u, θ) turned to local axes,
    each free section's shapes by its L (a held one dropped), free nodes' u turned."""
    Q = placement.rotation
    blocks: list[np.ndarray] = [np.kron(np.eye(2 * n_masters), Q.T)]
    for node, L in zip(placement.section_shapes, placement.section_maps):
        blocks.append(L if node >= 0 else np.zeros((L.shape[0], 0)))
    head = sp.csr_matrix(block_diag(*blocks))
    return sp.csr_matrix(sp.block_diag([head, sp.kron(sp.identity(n_free), Q.T)]))


def solid_mesh(se: Superelement) -> SolidMesh:
    """The 20-node brick mesh of a condensed web or segment, in global axes, its ties
    as ``u_dependent = C @ columns`` (:class:`SolidMesh`)."""
    if se.placement is None:
        raise ValueError(f"{se.name}: no placement recorded")
    pl = se.placement
    X, conn27, G, free, n_masters = _local_mesh(pl.spec)
    nm = G.shape[1] - 3 * free.size
    C, kept_free, kept = _drop_centres(sp.csc_matrix(G), free, conn27, nm)
    Q = pl.rotation
    C = sp.csr_matrix(sp.kron(sp.identity(X.shape[0]), Q, format="csr") @ C) @ _column_map(
        pl, n_masters, kept_free.size
    )
    is_free = np.zeros(kept.size, dtype=bool)
    is_free[kept_free] = True
    dependent = np.flatnonzero(kept & ~is_free)
    rows = (3 * dependent[:, None] + np.arange(3)).ravel()
    Xg = pl.origin + X @ Q.T
    spec = pl.spec
    if not isinstance(spec, (WebSpec, CylinderSpec)):
        raise TypeError(f"{se.name}: no solid spec")
    ne = n_extra(spec.interface_degree)
    masters = Masters(se.nodes[:n_masters], pl.section_shapes, ne)
    conn = _hex20(Xg, conn27)
    return SolidMesh(se.name, Xg, conn, dependent, kept_free, sp.csr_matrix(C[rows]), masters,
                     np.ones(conn.shape[0]))  # fmt: skip
