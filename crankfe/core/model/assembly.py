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
from crankfe.core.model.parts import Beams, PointMass, point_mass_matrix, skew, spring_vector

__all__ = [
    "RigidBodyMass",
    "SystemMatrices",
    "assemble",
    "beam_matrices",
    "decoupled_rigid_fields",
    "model_mass_properties",
    "node_dofs",
    "point_mass_matrix",
    "rigid_body_fields",
    "rigid_body_mass",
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


@dataclass(frozen=True)
class RigidBodyMass:
    """The rigid-body mass of a model whose point masses may act along some directions
    only (pistons along the cylinder axes, big ends radially: :class:`PointMass`
    ``directions``), where no single mass and CG describe it.

    matrix: M_rb = Rᵀ M R (6×6), R the rigid-body fields about the origin
    (:func:`rigid_body_fields`): [[diag(m_x, m_y, m_z), Sᵀ], [S, I_O]], column j of S
    the first moment Σ m_j (p × e_j) of the mass moving along j.  masses: (m_x, m_y,
    m_z) [kg].  centres: (3, 3) [m], row j the CG of the mass that moves along j.
    total: the mass [kg], each point mass once.
    """

    matrix: np.ndarray
    masses: np.ndarray
    centres: np.ndarray
    total: float

    @property
    def cg(self) -> np.ndarray:
        """(3,) [m] each coordinate from the mass moving along it: c_k = Σ m_k p_k / m_k."""
        return np.diag(self.centres).copy()

    @property
    def inertia(self) -> np.ndarray:
        """(3, 3) [kg m²] the rotational inertia with the momentum of translation removed,
        I_O − S diag(m)⁻¹ Sᵀ (a Schur complement): the inertia about the CG when every
        mass acts in all directions (S = m [c]×), and in general about the axes through
        which a rotation carries no momentum (:func:`decoupled_rigid_fields`)."""
        S = self.matrix[3:, :3]
        inertia = self.matrix[3:, 3:] - S @ np.linalg.solve(self.matrix[:3, :3], S.T)
        return 0.5 * (inertia + inertia.T)


def _directional(
    model: FEModel, parts: tuple[str, ...] | None
) -> list[tuple[PointMass, np.ndarray]]:
    """The point masses of ``parts`` that act along some directions only, with their
    CG positions."""
    return [(pm, model.nodes[pm.node] + pm.offset) for pm in model.point_masses
            if pm.directional and (parts is None or pm.part in parts)]  # fmt: skip


def rigid_body_mass(
    model: FEModel, parts: tuple[str, ...] | None = None, M: sp.csc_matrix | None = None
) -> RigidBodyMass:
    """:class:`RigidBodyMass` of the model's ``parts`` (None: all, block included) from
    its assembled mass matrix ``M`` (``assemble(model, parts).M``, if at hand).  The
    centres: the directional point masses at their positions p, the rest (every part
    that acts in all directions) from M_rb less theirs, as one rigid body."""
    M = assemble(model, parts).M if M is None else M
    P = rigid_body_fields(model, np.zeros(3))
    Mrb = P.T @ (M @ P)
    iso = Mrb.copy()
    moments, masses = np.zeros((3, 3)), np.zeros(3)
    for pm, pos in _directional(model, parts):
        A = rigid_body_vectors(model.nodes[pm.node][None], np.zeros(3))
        iso -= A.T @ pm.M()[0] @ A
        along = pm.along()
        masses += along
        moments += along[:, None] * pos[None]
    m_iso = float(iso[0, 0])
    c_iso = _centre(iso) if m_iso > 0.0 else np.zeros(3)
    mj = np.diag(Mrb)[:3]
    centres = (m_iso * c_iso[None] + moments) / np.where(mj > 0.0, mj, 1.0)[:, None]
    total = m_iso + sum(pm.mass for pm, _ in _directional(model, parts))
    return RigidBodyMass(Mrb, mj.copy(), centres, total)


def _centre(P: np.ndarray) -> np.ndarray:
    """The CG of a rigid-body mass matrix of a body acting in all directions: S = m [c]×."""
    S = P[3:, :3] / P[0, 0]
    return np.array([S[2, 1], S[0, 2], S[1, 0]])


def decoupled_rigid_fields(model: FEModel, M: sp.csc_matrix) -> np.ndarray:
    """(n_dof, 6) the three unit translations, then the three unit rotations less their
    momentum: R_r − R_t (R_tᵀ M R_t)⁻¹ R_tᵀ M R_r (M-orthogonal to the translations).
    A rotation about axis k then turns about the line through which it moves no mass on
    the whole: about the CG when every mass acts in all directions; with directional
    masses, about z through (x of the y-moving mass, y of the x-moving mass), and so on
    (the modal effective masses, ``ModalResult.effective_mass``)."""
    R = rigid_body_fields(model, np.zeros(3))
    MR = M @ R
    coupling = np.linalg.solve(R[:, :3].T @ MR[:, :3], R[:, :3].T @ MR[:, 3:])
    R[:, 3:] -= R[:, :3] @ coupling
    return R


def model_mass_properties(
    model: FEModel,
    parts: tuple[str, ...] | None = ("crankshaft",),
    M: sp.csc_matrix | None = None,
) -> MassProperties:
    """Mass properties of a model from its assembled mass matrix (rigid-body energy).

    With R the rigid-body fields about the origin, Rᵀ M R = [[m 1, −m [c]×], [m [c]×, I_O]]
    when every part acts in all directions (the crankshaft's own, the default).  With
    directional point masses among ``parts`` (reciprocating, rotating) the summary of
    :func:`rigid_body_mass`: the total mass, each CG coordinate from the mass moving along
    it, the decoupled inertia.  ``M``: that mass matrix (``assemble(model, parts).M``).
    """
    rb = rigid_body_mass(model, parts, M)
    return MassProperties(rb.total, rb.cg, rb.inertia)
