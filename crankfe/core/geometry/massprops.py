"""Mass, centre of gravity and inertia tensor: exact from the geometry, and of a model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "MassProperties",
    "box_properties",
    "combine",
    "cylinder_properties",
    "inertia_defect",
    "rigid_body_vectors",
]


@dataclass(frozen=True)
class MassProperties:
    """mass [kg], cg (3,) [m], inertia (3, 3) [kg m²] about the CG in global axes."""

    mass: float
    cg: np.ndarray
    inertia: np.ndarray


def combine(parts: list[MassProperties]) -> MassProperties:
    """Parallel-axis sum: I = Σ [I_i + m_i (|d|² 1 − d dᵀ)], d = c_i − c."""
    m = sum(p.mass for p in parts)
    moment = np.zeros(3)
    for p in parts:
        moment = moment + p.mass * p.cg
    cg = moment / m
    inertia = np.zeros((3, 3))
    for p in parts:
        d = p.cg - cg
        inertia += p.inertia + p.mass * (d @ d * np.eye(3) - np.outer(d, d))
    return MassProperties(float(m), cg, inertia)


def cylinder_properties(
    rho: float, radius: float, length: float, centre: np.ndarray
) -> MassProperties:
    """Solid cylinder along x: Ixx = m R²/2, Iyy = Izz = m (3R² + L²)/12."""
    m = rho * np.pi * radius**2 * length
    i_t = m * (3 * radius**2 + length**2) / 12.0
    return MassProperties(m, centre, np.diag([0.5 * m * radius**2, i_t, i_t]))


def box_properties(
    rho: float, dims: np.ndarray, centre: np.ndarray, Q: np.ndarray
) -> MassProperties:
    """Block with edge lengths ``dims`` along the columns of Q: I = m (b² + c²)/12 …"""
    m = rho * float(np.prod(dims))
    a, b, c = dims**2
    local = m / 12.0 * np.diag([b + c, a + c, a + b])
    return MassProperties(m, centre, Q @ local @ Q.T)


def inertia_defect(exact: MassProperties, Mc: np.ndarray, masters: np.ndarray) -> np.ndarray:
    """Exact minus condensed inertia tensor about the origin of a condensed part.

    exact: the part's exact mass properties; Mc: its condensed mass matrix, whose first
    6 len(masters) DOF are (u, θ) of the master points ``masters`` (k, 3) and whose other
    DOF do not move under a rigid motion.  Added to a master's rotary inertia it makes
    the part's rigid-body inertia exact (parallel axes: I_O = I_G + m (|d|² 1 − d dᵀ)).
    """
    d = exact.cg
    i_exact = exact.inertia + exact.mass * (d @ d * np.eye(3) - np.outer(d, d))
    R = np.zeros((Mc.shape[0], 6))
    R[: 6 * masters.shape[0]] = rigid_body_vectors(masters, np.zeros(3))
    return i_exact - (R.T @ Mc @ R)[3:, 3:]


def rigid_body_vectors(nodes: np.ndarray, about: np.ndarray) -> np.ndarray:
    """(6 n, 6) rigid-body displacement fields: unit translations x, y, z, then unit
    rotations about axes x, y, z through ``about`` (u = θ × (p − about))."""
    n = nodes.shape[0]
    R = np.zeros((n, 6, 6))
    R[:, :3, :3] = np.eye(3)
    d = nodes - about
    for a in range(3):
        e = np.eye(3)[a]
        R[:, :3, 3 + a] = np.cross(e, d)
        R[:, 3 + a, 3 + a] = 1.0
    return R.reshape(6 * n, 6)
