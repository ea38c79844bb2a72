"""Short round segments of a journal or pin modelled in 3D between two sections.

Where a web's stub ends before the place where beam theory holds again (an end
journal, a journal or pin longer than the crank's shortest), the rest of that region
is a cylinder of Q2 bricks (the mesh of :func:`crankfe.core.web.stub_mesh`) between
two deformable sections (:mod:`crankfe.core.interface`), condensed onto them (Guyan:
its own modes lie far above the band).  With it every web of the same dimensions
keeps one stub length and so one condensation, and a rigid section is left only
where a beam continues (crankfe.core.placement).

Local frame = global axes; the cylinder runs along +x from section 0 to section 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse.linalg as spla

from .interface import interface_fields, n_extra
from .solid import assemble_bricks, hex27_matrices

__all__ = ["CylinderSpec", "condensed_cylinder"]


@dataclass(frozen=True)
class CylinderSpec:
    """A solid cylinder: radius, length, element size h, material, section degree p."""

    radius: float
    length: float
    element_size: float
    E: float
    nu: float
    rho: float
    interface_degree: int


def _dof_map(
    spec: CylinderSpec, X: np.ndarray, faces: tuple[np.ndarray, np.ndarray]
) -> tuple[list[np.ndarray], list[np.ndarray], int]:
    """Columns of the master DOF [rigid 0, rigid 1, shapes 0, shapes 1] and the rows
    (n, 3, k) of each face's tie; the remaining nodes are free."""
    p, ne = spec.interface_degree, n_extra(spec.interface_degree)
    cols = [
        np.concatenate([np.arange(6 * k, 6 * k + 6), 12 + np.arange(k * ne, (k + 1) * ne)])
        for k in range(2)
    ]
    fields = [interface_fields(X[f, 1:], spec.radius, p) for f in faces]
    return cols, fields, 12 + 2 * ne


@lru_cache(maxsize=32)
def condensed_cylinder(spec: CylinderSpec) -> tuple[np.ndarray, np.ndarray]:
    """(K, M) of the cylinder on its two sections, DOF (u₀, θ₀, u₁, θ₁, a₀, a₁).

    Guyan condensation u = [I; −K_ff⁻¹ K_fb] q_b; the mesh's mass is scaled to the exact
    volume and the remaining second-moment defect (~1e-6) added at section 0, so mass,
    CG and inertia are the cylinder's exactly.
    """
    from .web import stub_mesh

    X, conn, f0, f1 = stub_mesh(spec.radius, 0.0, 0.0, spec.length, spec.element_size)
    Ke, Me = hex27_matrices(X[conn], spec.E, spec.nu, spec.rho)
    Me *= np.pi * spec.radius**2 * spec.length / (Me[:, 0::3, 0::3].sum() / spec.rho)
    K, M = assemble_bricks(X, conn, Ke, Me)
    cols, fields, nm = _dof_map(spec, X, (f0, f1))
    tied = np.zeros(X.shape[0], dtype=bool)
    tied[f0] = tied[f1] = True
    free = np.flatnonzero(~tied)
    G = np.zeros((3 * X.shape[0], nm))
    for face, c, F in zip((f0, f1), cols, fields):
        G[np.ix_((3 * face[:, None] + np.arange(3)).ravel(), c)] = F.reshape(-1, c.size)
    fd = (3 * free[:, None] + np.arange(3)).ravel()
    bd = np.setdiff1d(np.arange(3 * X.shape[0]), fd)
    Kfb = K[fd][:, bd] @ G[bd]
    Xs = -spla.splu(K[fd][:, fd].tocsc()).solve(Kfb)
    T = G.copy()
    T[fd] = Xs
    Kc, Mc = T.T @ (K @ T), T.T @ (M @ T)
    Kc, Mc = 0.5 * (Kc + Kc.T), 0.5 * (Mc + Mc.T)
    Mc[3:6, 3:6] += _inertia_defect(spec, Mc)
    Kc.setflags(write=False)
    Mc.setflags(write=False)
    return Kc, Mc


def _inertia_defect(spec: CylinderSpec, Mc: np.ndarray) -> np.ndarray:
    """Exact minus condensed inertia tensor about section 0's centre."""
    from .massprops import _cylinder, inertia_defect

    exact = _cylinder(spec.rho, spec.radius, spec.length, np.array([0.5 * spec.length, 0, 0]))
    return inertia_defect(exact, Mc, np.array([[0.0, 0, 0], [spec.length, 0, 0]]))
