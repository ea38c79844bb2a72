"""Short round segments of a journal or pin modelled in 3D between two sections.

Where a web's stub ends before the place where beam theory holds again (an end
journal, a journal or pin longer than the crank's shortest), the rest of that region
is a cylinder of Q2 bricks (the mesh of :func:`crankfe.core.reduction.web.stub_mesh`) between
two deformable sections (:mod:`crankfe.core.elements.interface`), condensed onto them (Guyan:
its own modes lie far above the band), on its two mirror-symmetry halves.  With it
every web of the same dimensions keeps one stub length and so one condensation, and a
rigid section is left only where a beam continues (crankfe.core.model.placement).

Local frame = global axes; the cylinder runs along +x from section 0 to section 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfe.core.elements.interface import RIGID_PARITY, extra_parity, interface_fields, n_extra
from crankfe.core.elements.solid import hex27_distinct
from crankfe.core.elements.ties import Tie, tie_matrix

__all__ = ["CylinderSpec", "condensed_cylinder", "cylinder_ties"]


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


def cylinder_ties(
    spec: CylinderSpec, X: np.ndarray, faces: tuple[np.ndarray, np.ndarray]
) -> list[Tie]:
    """The two end faces tied to their sections; master DOF columns
    [rigid 0, rigid 1, shapes 0, shapes 1]."""
    p, ne = spec.interface_degree, n_extra(spec.interface_degree)
    return [
        Tie(
            f,
            interface_fields(X[f, 1:], spec.radius, p),
            np.concatenate([np.arange(6 * k, 6 * k + 6), 12 + np.arange(k * ne, (k + 1) * ne)]),
        )
        for k, f in enumerate(faces)
    ]


def _parity(spec: CylinderSpec) -> np.ndarray:
    """Mirror parity (z → −z) of the master DOF, in column order."""
    psi = extra_parity(spec.interface_degree)
    return np.concatenate([RIGID_PARITY, RIGID_PARITY, psi, psi])


@lru_cache(maxsize=32)
def condensed_cylinder(spec: CylinderSpec) -> tuple[np.ndarray, np.ndarray]:
    """(K, M) of the cylinder on its two sections, DOF (u₀, θ₀, u₁, θ₁, a₀, a₁).

    Guyan condensation u = [I; −K_ff⁻¹ K_fb] q_b on the two mirror halves; the mesh's
    mass is scaled to the exact volume and the remaining second-moment defect (~1e-6)
    added at section 0, so mass, CG and inertia are the cylinder's exactly.
    """
    from crankfe.core.reduction.web import stub_mesh

    X, conn, f0, f1 = stub_mesh(spec.radius, 0.0, 0.0, spec.length, spec.element_size)
    K_u, M_u, inverse = hex27_distinct(X[conn], spec.E, spec.nu, spec.rho)
    M_u = np.ascontiguousarray(M_u[:, 0::3, 0::3])  # scalar: M = M_s ⊗ 1₃
    mesh_volume = M_u[inverse].sum() / spec.rho
    scale = np.full(conn.shape[0], np.pi * spec.radius**2 * spec.length / mesh_volume)
    nm = 12 + 2 * n_extra(spec.interface_degree)
    G, free = tie_matrix(X.shape[0], cylinder_ties(spec, X, (f0, f1)), [], nm)
    element = (K_u, M_u, inverse, scale)
    from crankfe.core.reduction.craig_bampton import (
        reduce_mirrored,  # here: `crankfe check` condenses nothing
    )

    Kc, Mc = reduce_mirrored(X, conn, element, (G, free, _parity(spec)), 0)
    Mc[3:6, 3:6] += _inertia_defect(spec, Mc)
    Kc.setflags(write=False)
    Mc.setflags(write=False)
    return Kc, Mc


def _inertia_defect(spec: CylinderSpec, Mc: np.ndarray) -> np.ndarray:
    """Exact minus condensed inertia tensor about section 0's centre."""
    from crankfe.core.geometry.massprops import cylinder_properties, inertia_defect

    exact = cylinder_properties(
        spec.rho, spec.radius, spec.length, np.array([0.5 * spec.length, 0, 0])
    )
    return inertia_defect(exact, Mc, np.array([[0.0, 0, 0], [spec.length, 0, 0]]))
