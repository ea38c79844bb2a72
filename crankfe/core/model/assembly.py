"""Sparse assembly of K, M and C: "loop over local indices, vectorise over elements".

Every part of the model (:mod:`crankfe.core.model.parts`: beams, webs, segments, point
masses, the block, bearings, mounts, ties) gives its element matrices and the DOF they
act on; they are summed into K, M, C (COO triplets, duplicates added by the CSC
conversion).  Nothing here knows a part's kind.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from crankfe.core.geometry.massprops import MassProperties, rigid_body_vectors
from crankfe.core.model.model import FEModel
from crankfe.core.model.parts import Beams, point_mass_matrix, skew, spring_vector

__all__ = [
    "SystemMatrices",
    "assemble",
    "beam_matrices",
    "model_mass_properties",
    "node_dofs",
    "point_mass_matrix",
    "rigid_body_fields",
    "skew",
    "spring_vector",
]


@dataclass(frozen=True)
class SystemMatrices:
    """Global stiffness K, mass M and viscous damping C (CSC, n_dof × n_dof)."""

    K: sp.csc_matrix
    M: sp.csc_matrix
    C: sp.csc_matrix


class _Triplets:
    def __init__(self) -> None:
        self.rows: list[np.ndarray] = []
        self.cols: list[np.ndarray] = []
        self.vals: list[np.ndarray] = []

    def add(self, dofs: np.ndarray, blocks: np.ndarray) -> None:
        """dofs (n, k), blocks (n, k, k)."""
        k = dofs.shape[1]
        self.rows.append(np.repeat(dofs, k, axis=1).ravel())
        self.cols.append(np.tile(dofs, (1, k)).ravel())
        self.vals.append(blocks.ravel())

    def matrix(self, n: int) -> sp.csc_matrix:
        if not self.vals:
            return sp.csc_matrix((n, n))
        data = (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols)))
        return sp.coo_matrix(data, shape=(n, n)).tocsc()


def node_dofs(model: FEModel, nodes: np.ndarray) -> np.ndarray:
    """(n, 6 k) global DOF numbers of groups (n, k) of displacement nodes."""
    return model.dofmap.node_dofs(np.atleast_2d(nodes))


def beam_matrices(model: FEModel) -> tuple[np.ndarray, np.ndarray]:
    """(n_beams, 12, 12) global-axis stiffness and mass of every beam element."""
    beams = next(p for p in model.parts if isinstance(p, Beams))
    return beams.K(), beams.M()


def assemble(model: FEModel, parts: tuple[str, ...] | None = None) -> SystemMatrices:
    """K, M and C of the model: the sum over its parts of their element matrices on
    their DOF (:mod:`crankfe.core.model.parts`).  ``parts`` limits the parts with mass
    to those bodies (e.g. ("crankshaft",) for the shaft's own mass properties: no
    reciprocating masses, no block); massless parts (springs) are always in."""
    k, m, c = _Triplets(), _Triplets(), _Triplets()
    dm = model.dofmap
    for part in model.parts:
        if parts is not None and part.body is not None and part.body not in parts:
            continue
        d = part.dofs(dm)
        for triplets, blocks in ((k, part.K()), (m, part.M()), (c, part.C())):
            if blocks is not None:
                triplets.add(d, blocks)
    n = model.n_dof
    return SystemMatrices(k.matrix(n), m.matrix(n), c.matrix(n))


def rigid_body_fields(model: FEModel, about: np.ndarray) -> np.ndarray:
    """(n_dof, 6) the rigid-body fields of :func:`rigid_body_vectors` on the model's
    displacement nodes, zero on its amplitudes (a rigid motion does not deform a part)
    but a damper ring's angle, which turns with its hub's θx."""
    R = np.zeros((model.n_dof, 6))
    phys = np.flatnonzero(~model.dofmap.generalised)
    R[node_dofs(model, phys[:, None]).ravel()] = rigid_body_vectors(model.nodes[phys], about)
    for d in model.dampers:
        R[d.ring_dof(model.dofmap)] = R[model.dofmap.dof(d.hub, 3)]
    return R


def model_mass_properties(
    model: FEModel,
    parts: tuple[str, ...] | None = ("crankshaft",),
    M: sp.csc_matrix | None = None,
) -> MassProperties:
    """Mass properties of a model from its assembled mass matrix (rigid-body energy).

    With R the rigid-body fields about the origin, Rᵀ M R = [[m 1, −m [c]×], [m [c]×, I_O]].
    ``M``: that mass matrix (``assemble(model, parts).M``) if at hand.
    """
    M = assemble(model, parts).M if M is None else M
    R = rigid_body_fields(model, np.zeros(3))
    P = R.T @ (M @ R)
    m = float(P[0, 0])
    S = P[3:, :3] / m  # = [c]×
    cg = np.array([S[2, 1], S[0, 2], S[1, 0]])
    inertia = P[3:, 3:] - m * (cg @ cg * np.eye(3) - np.outer(cg, cg))
    return MassProperties(m, cg, 0.5 * (inertia + inertia.T))
