"""Ties of a 3D part's mesh: nodes that follow master DOF or other nodes.

A section tie makes a face's nodes follow a section's interface fields
(:mod:`crankfe.core.elements.interface`) of master DOF; a slave tie makes a node follow the
biquadratic interpolation of 9 nodes of another face (a non-conforming mesh tie, the
finer side slaved).  :func:`tie_matrix` turns them into u = G [q_master, u_free].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = ["Tie", "tie_matrix"]


@dataclass(frozen=True)
class Tie:
    """Nodes whose displacements are fields(n, 3, k) @ (master DOF at columns cols)."""

    nodes: np.ndarray
    fields: np.ndarray
    cols: np.ndarray


def tie_matrix(
    n_nodes: int,
    ties: list[Tie],
    slaves: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
    n_master: int,
) -> tuple[sp.csc_matrix, np.ndarray]:
    """G with u_full = G [q_master, u_free] (section and patch ties, stub-to-block
    ties), and the free nodes in the order of their columns.  A tied stub node follows
    its block face nodes, whether those are free or on a tied patch."""
    kind = np.zeros(n_nodes, dtype=int)  # 0 free, 1 slave, 2 master-tied
    for nodes, _, _ in slaves:
        kind[nodes] = 1
    for tie in ties:
        kind[tie.nodes] = 2
    free = np.flatnonzero(kind == 0)
    nm = n_master
    rows, cols, vals = [], [], []
    for tie in ties:
        k = tie.cols.size
        r = (3 * tie.nodes[:, None, None] + np.arange(3)[None, :, None]).repeat(k, axis=2)
        rows.append(r.ravel())
        cols.append(np.broadcast_to(tie.cols, r.shape).ravel())
        vals.append(tie.fields.ravel())
    fd = (3 * free[:, None] + np.arange(3)).ravel()
    rows.append(fd)
    cols.append(nm + np.arange(fd.size))
    vals.append(np.ones(fd.size))
    shape = (3 * n_nodes, nm + 3 * free.size)
    data = (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols)))
    G = sp.coo_matrix(data, shape=shape).tocsr()
    if not slaves:
        return G.tocsc(), free
    srows, scols, svals = [], [], []
    for nodes, masters, w in slaves:
        if np.any(kind[masters] == 1):
            raise ValueError("web mesh: a tied stub node depends on another tied node")
        for k in range(3):
            srows.append(np.repeat(3 * nodes + k, 9))
            scols.append((3 * masters + k).ravel())
            svals.append(w.ravel())
    S = sp.coo_matrix((np.concatenate(svals), (np.concatenate(srows), np.concatenate(scols))),
                      shape=(3 * n_nodes, 3 * n_nodes)).tocsr()  # fmt: skip
    return (G + S @ G).tocsc(), free
