"""Exact mass properties of a whole crankshaft from its geometry (every web, any shape)."""

from __future__ import annotations

import numpy as np

from crankfe.core.geometry.geometry import (
    Crankshaft,
    WebPlacement,
    journal_spans,
    local_frame,
    pin_spans,
    unit_radial,
    unit_tangential,
    web_placements,
)
from crankfe.core.geometry.massprops import MassProperties, combine, cylinder_properties
from crankfe.core.geometry.webregion import web_local_mass_properties

__all__ = ["geometry_mass_properties", "placed_web_mass_properties"]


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
    for (a, c), t in zip(pin_spans(crank), crank.throws):
        centre = np.array([0.5 * (a + c), 0, 0]) + r * unit_radial(t.angle)
        parts.append(cylinder_properties(rho, t.pin.radius, c - a, centre))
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
