"""Sparse assembly of K, M and C: "loop over local indices, vectorise over elements".

Beams: local Timoshenko matrices rotated by T = diag(R, R, R, R), Kg = Tᵀ K T.
Point masses with offset d (like NASTRAN CONM2): u_cg = u + θ × d = A q with
A = [I, −[d]×], M = Aᵀ m A + diag(0, J).  Springs: δ = g·q with
g = [e, d_a × e | −e, −d_b × e], K += k g gᵀ, C += c g gᵀ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from crankfe.core.elements.beam import local_matrices, rotation_matrices
from crankfe.core.geometry.massprops import MassProperties, rigid_body_vectors
from crankfe.core.model.model import FEModel

__all__ = [
    "SystemMatrices",
    "assemble",
    "model_mass_properties",
    "node_dofs",
    "rigid_body_fields",
    "skew",
]


@dataclass(frozen=True)
class SystemMatrices:
    """Global stiffness K, mass M and viscous damping C (CSC, n_dof × n_dof)."""

    K: sp.csc_matrix
    M: sp.csc_matrix
    C: sp.csc_matrix


def skew(d: np.ndarray) -> np.ndarray:
    """Cross-product matrix: skew(d) @ v = d × v."""
    return np.array([[0.0, -d[2], d[1]], [d[2], 0.0, -d[0]], [-d[1], d[0], 0.0]])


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
    s = model.sections
    idx = model.beam_section
    prop = {
        f: np.array([getattr(s[i], f) for i in idx]) for f in ("A", "Iy", "Iz", "J", "ky", "kz")
    }
    p1 = model.nodes[model.beam_nodes[:, 0]]
    p2 = model.nodes[model.beam_nodes[:, 1]]
    L = np.linalg.norm(p2 - p1, axis=1)
    m = model.material
    Kl, Ml = local_matrices(
        L, m.E, m.G, m.rho, prop["A"], prop["Iy"], prop["Iz"], prop["J"], prop["ky"], prop["kz"]
    )
    R = rotation_matrices(p1, p2, model.beam_orientation)
    T = np.zeros((L.size, 12, 12))
    for b in range(4):
        T[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = R
    Tt = np.transpose(T, (0, 2, 1))
    return Tt @ Kl @ T, Tt @ Ml @ T


def point_mass_matrix(
    mass: float, inertia: np.ndarray, offset: np.ndarray, directions: tuple[int, ...] | None
) -> np.ndarray:
    """6×6 mass matrix of a rigid mass at ``offset`` from its node."""
    A = np.hstack([np.eye(3), -skew(offset)])
    mask = np.zeros(3)
    mask[list(directions) if directions is not None else [0, 1, 2]] = 1.0
    Mn = A.T @ (mass * np.diag(mask)) @ A
    Mn[3:, 3:] += inertia
    return Mn


def spring_vector(
    direction: np.ndarray, offset_a: np.ndarray, offset_b: np.ndarray, grounded: bool
) -> np.ndarray:
    """g with δ = g·q for q = (q_a, q_b) (6 entries when grounded, else 12)."""
    ga = np.concatenate([direction, np.cross(offset_a, direction)])
    if grounded:
        return ga
    return np.concatenate([ga, -np.concatenate([direction, np.cross(offset_b, direction)])])


def assemble(model: FEModel, parts: tuple[str, ...] | None = None) -> SystemMatrices:
    """K, M and C of the model.  ``parts`` limits point masses to those parts
    (e.g. ("crankshaft",) for the shaft's own mass properties)."""
    n = model.n_dof
    k, m, c = _Triplets(), _Triplets(), _Triplets()
    dm = model.dofmap
    if model.n_beams:
        Kb, Mb = beam_matrices(model)
        d = node_dofs(model, model.beam_nodes)
        k.add(d, Kb)
        m.add(d, Mb)
    for se in model.superelements:
        d = dm.dofs(se.nodes)[None]  # its displacement nodes and its amplitudes
        k.add(d, se.K[None])
        m.add(d, se.M[None])
    for pm in model.point_masses:
        if parts is None or pm.part in parts:
            Mn = point_mass_matrix(pm.mass, pm.inertia, pm.offset, pm.directions)
            m.add(node_dofs(model, [[pm.node]]), Mn[None])
    for s in model.springs:
        grounded = s.node_b < 0
        g = spring_vector(s.direction, s.offset_a, s.offset_b, grounded)
        nodes = [s.node_a] if grounded else [s.node_a, s.node_b]
        d = node_dofs(model, [nodes])
        k.add(d, (s.k * np.outer(g, g))[None])
        c.add(d, (s.c * np.outer(g, g))[None])
    return SystemMatrices(k.matrix(n), m.matrix(n), c.matrix(n))


def rigid_body_fields(model: FEModel, about: np.ndarray) -> np.ndarray:
    """(n_dof, 6) the rigid-body fields of :func:`rigid_body_vectors` on the model's
    displacement nodes, zero on its amplitudes (a rigid motion does not deform a part)."""
    R = np.zeros((model.n_dof, 6))
    phys = np.flatnonzero(~model.dofmap.generalised)
    R[node_dofs(model, phys[:, None]).ravel()] = rigid_body_vectors(model.nodes[phys], about)
    return R


def model_mass_properties(
    model, parts: tuple[str, ...] | None = ("crankshaft",), M=None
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
