"""Mass, centre of gravity and inertia tensor: exact from the geometry, and of a model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["MassProperties"]


@dataclass(frozen=True)
class MassProperties:
    """mass [kg], cg (3,) [m], inertia (3, 3) [kg m²] about the CG in global axes."""

    mass: float
    cg: np.ndarray
    inertia: np.ndarray


def combine(parts: list[MassProperties]) -> MassProperties:
    """Parallel-axis sum: I = Σ [I_i + m_i (|d|² 1 − d dᵀ)], d = c_i − c."""
    m = sum(p.mass for p in parts)
    cg = sum(p.mass * p.cg for p in parts) / m
    inertia = np.zeros((3, 3))
    for p in parts:
        d = p.cg - cg
        inertia += p.inertia + p.mass * (d @ d * np.eye(3) - np.outer(d, d))
    return MassProperties(float(m), cg, inertia)


def _cylinder(rho: float, radius: float, length: float, centre: np.ndarray) -> MassProperties:
    """Solid cylinder along x: Ixx = m R²/2, Iyy = Izz = m (3R² + L²)/12."""
    m = rho * np.pi * radius**2 * length
    i_t = m * (3 * radius**2 + length**2) / 12.0
    return MassProperties(m, centre, np.diag([0.5 * m * radius**2, i_t, i_t]))


def _box(rho: float, dims: np.ndarray, centre: np.ndarray, Q: np.ndarray) -> MassProperties:
    """Block with edge lengths ``dims`` along the columns of Q: I = m (b² + c²)/12 …"""
    m = rho * float(np.prod(dims))
    a, b, c = dims**2
    local = m / 12.0 * np.diag([b + c, a + c, a + b])
    return MassProperties(m, centre, Q @ local @ Q.T)


def geometry_mass_properties(crank) -> MassProperties:
    """Exact mass properties of the solid crankshaft plus its rigid attachments
    (pulley, gear, flywheel, added counterweights); reciprocating masses excluded."""
    from .geometry import journal_spans, pin_spans, unit_radial, web_placements
    from .web import local_frame

    rho = crank.material.rho
    parts: list[MassProperties] = []
    jsp = journal_spans(crank)
    for (a, c), j in zip(jsp, crank.journals):
        parts.append(_cylinder(rho, j.radius, c - a, np.array([0.5 * (a + c), 0, 0])))
    if crank.nose is not None:
        parts.append(
            _cylinder(rho, crank.nose.radius, jsp[0][0], np.array([0.5 * jsp[0][0], 0, 0]))
        )
    if crank.flange is not None:
        x = jsp[-1][1] + 0.5 * crank.flange.length
        parts.append(_cylinder(rho, crank.flange.radius, crank.flange.length, np.array([x, 0, 0])))
    r = crank.crank_radius
    for (a, c), t in zip(pin_spans(crank), crank.throws):
        centre = np.array([0.5 * (a + c), 0, 0]) + r * unit_radial(t.angle)
        parts.append(_cylinder(rho, t.pin.radius, c - a, centre))
    for wp in web_placements(crank):
        parts.append(placed_web_mass_properties(wp, r, rho))
        Q = local_frame(wp.angle, 1.0)
        cw = getattr(crank.throws[wp.throw], f"{wp.side}_counterweight")
        if cw is not None:
            c_cw = np.array([0.5 * (wp.x0 + wp.x1), 0, 0]) - cw.centroid_radius * Q[:, 1]
            parts.append(MassProperties(cw.mass, c_cw, Q @ np.asarray(cw.inertia) @ Q.T))
    for lm in crank.lumped_masses:
        parts.append(MassProperties(lm.mass, np.array([lm.x, 0, 0]), np.asarray(lm.inertia)))
    return combine(parts)


def placed_web_mass_properties(wp, r: float, rho: float) -> MassProperties:
    """Exact mass properties of the web at placement ``wp`` in global axes, any shape
    (:func:`crankfe.core.webregion.web_local_mass_properties`): local (ξ, s, τ) maps to
    x = x_journal_face + sense ξ along the axis, s along e_r, τ along e_t = e_x × e_r."""
    from .geometry import unit_radial, unit_tangential
    from .webregion import web_local_mass_properties

    local = web_local_mass_properties(wp.web, r, rho)
    sense = 1.0 if wp.pin_face_x > wp.journal_face_x else -1.0
    A = np.column_stack([[sense, 0.0, 0.0], unit_radial(wp.angle), unit_tangential(wp.angle)])
    cg = np.array([wp.journal_face_x, 0.0, 0.0]) + A @ local.cg
    return MassProperties(local.mass, cg, A @ local.inertia @ A.T)


def model_mass_properties(
    model, parts: tuple[str, ...] | None = ("crankshaft",), M=None
) -> MassProperties:
    """Mass properties of a model from its assembled mass matrix (rigid-body energy).

    With R the rigid-body fields about the origin, Rᵀ M R = [[m 1, −m [c]×], [m [c]×, I_O]].
    ``M``: that mass matrix (``assemble(model, parts).M``) if at hand.
    """
    from .assembly import assemble, rigid_body_fields

    M = assemble(model, parts).M if M is None else M
    R = rigid_body_fields(model, np.zeros(3))
    P = R.T @ (M @ R)
    m = float(P[0, 0])
    S = P[3:, :3] / m  # = [c]×
    cg = np.array([S[2, 1], S[0, 2], S[1, 0]])
    inertia = P[3:, 3:] - m * (cg @ cg * np.eye(3) - np.outer(cg, cg))
    return MassProperties(m, cg, 0.5 * (inertia + inertia.T))


def inertia_defect(exact: MassProperties, Mc: np.ndarray, masters: np.ndarray) -> np.ndarray:
    """Exact minus condensed inertia tensor about the origin of a condensed part.

    exact: the part's exact mass properties; Mc: its condensed mass matrix, whose first
    6 len(masters) DOF are (u, θ) of the master points ``masters`` (k, 3) and whose other
    DOF do not move under a rigid motion.  Added to a master's rotary inertia it makes
    the part's rigid-body inertia exact (parallel axes: I_O = I_G + m (|d|² 1 − d dᵀ)).
    """
    from .assembly import rigid_body_vectors

    d = exact.cg
    i_exact = exact.inertia + exact.mass * (d @ d * np.eye(3) - np.outer(d, d))
    R = np.zeros((Mc.shape[0], 6))
    R[: 6 * masters.shape[0]] = rigid_body_vectors(masters, np.zeros(3))
    return i_exact - (R.T @ Mc @ R)[3:, 3:]
