"""Exact mass properties of a whole crankshaft from its geometry (every web, any shape)."""

from __future__ import annotations

import numpy as np

from crankfe.core.geometry.geometry import (
    Crankshaft,
    WebPlacement,
    flying_web_ends,
    journal_spans,
    local_frame,
    pin_pieces,
    unit_radial,
    unit_tangential,
    web_placements,
)
from crankfe.core.geometry.massprops import MassProperties, combine, cylinder_properties
from crankfe.core.geometry.webregion import web_local_mass_properties

__all__ = ["flying_web_properties", "geometry_mass_properties", "placed_web_mass_properties"]


def geometry_mass_properties(crank: Crankshaft) -> MassProperties:
    """Exact mass properties of the solid crankshaft plus its rigid attachments
    (pulley, gear, flywheel, added counterweights); reciprocating masses excluded."""
    rho = crank.material.rho
    parts: list[MassProperties] = []
    jsp = journal_spans(crank)
    for (a, c), j in zip(jsp, crank.journals):
        parts.append(cylinder_properties(rho, j.radius, c - a, np.array([0.5 * (a + c), 0, 0])))
    if crank.nose is not None:
        parts.append(
            cylinder_properties(
                rho, crank.nose.radius, jsp[0][0], np.array([0.5 * jsp[0][0], 0, 0])
            )
        )
    if crank.flange is not None:
        x = jsp[-1][1] + 0.5 * crank.flange.length
        parts.append(
            cylinder_properties(rho, crank.flange.radius, crank.flange.length, np.array([x, 0, 0]))
        )
    r = crank.crank_radius
    for p in pin_pieces(crank):
        centre = np.array([p.centre, 0, 0]) + r * unit_radial(p.angle)
        radius = crank.throws[p.throw].pin.radius
        parts.append(cylinder_properties(rho, radius, p.x1 - p.x0, centre))
    parts += flying_web_properties(crank)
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


def placed_web_mass_properties(wp: WebPlacement, r: float, rho: float) -> MassProperties:
    """Exact mass properties of the web at placement ``wp`` in global axes, any shape
    (:func:`crankfe.core.geometry.webregion.web_local_mass_properties`): local (ξ, s, τ) maps to
    x = x_journal_face + sense ξ along the axis, s along e_r, τ along e_t = e_x × e_r."""
    local = web_local_mass_properties(wp.web, r, rho)
    sense = 1.0 if wp.pin_face_x > wp.journal_face_x else -1.0
    A = np.column_stack([[sense, 0.0, 0.0], unit_radial(wp.angle), unit_tangential(wp.angle)])
    cg = np.array([wp.journal_face_x, 0.0, 0.0]) + A @ local.cg
    return MassProperties(local.mass, cg, A @ local.inertia @ A.T)


def flying_web_properties(crank: Crankshaft) -> list[MassProperties]:
    """Mass properties of every flying web as modelled: a prism from A to B
    (:func:`crankfe.core.geometry.geometry.flying_web_ends`) of section t_f × w, mass
    m = ρ t_f w L, inertia about its CG m/12 diag(t_f² + w², L² + w², L² + t_f²) in its
    axes (along AB; t_f across it in the plane of the crank axis; w the third)."""
    fw = crank.flying_web
    if fw is None:
        return []
    out = []
    for _, a, b in flying_web_ends(crank):
        ex = (b - a) / np.linalg.norm(b - a)
        ey = np.array([1.0, 0.0, 0.0]) - ex[0] * ex
        ey /= np.linalg.norm(ey)
        R = np.column_stack([ex, ey, np.cross(ex, ey)])
        L, t, w = float(np.linalg.norm(b - a)), fw.thickness, fw.width
        m = crank.material.rho * t * w * L
        local = m / 12.0 * np.diag([t**2 + w**2, L**2 + w**2, L**2 + t**2])
        out.append(MassProperties(m, 0.5 * (a + b), R @ local @ R.T))
    return out
