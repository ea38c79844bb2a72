"""Counterweight variants of a crankshaft (paper §5.4, Fig. 9) and their unbalance.

A :class:`Change` adds a counterweight piece (mass m at centroid radius ρ) to some webs
and/or changes a web's counterweight extent, thickness or width, or a fan web's
counterweight (:class:`SectorChange`: radius, half-angle, thickness set or changed, the
sector added or removed); a :class:`Variant` is a named list of changes; a
:class:`SweepPlan` what :mod:`crankfe.studies.sweep` ranks.

Unbalance of the rigid shaft turning about x (ISO 21940-2 terms): static unbalance
U_s = m |r_cg,yz| [kg m]; couple unbalance U_c = sqrt(I_xy² + I_xz²) [kg m²] with I the
inertia tensor about the CG.  Numpy only; no I/O.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from crankfe.core.geometry.crankmass import geometry_mass_properties
from crankfe.core.geometry.geometry import (
    AddedCounterweight,
    AnyWeb,
    CorePath,
    Crankshaft,
    GeometryError,
    Web,
)
from crankfe.core.geometry.massprops import MassProperties
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb
from crankfe.core.model.changes import Change, SectorChange, Variant
from crankfe.core.requirements import Requirement

__all__ = [
    "Change", "SectorChange", "SweepPlan", "Unbalance", "Variant", "apply_changes",
    "unbalance", "unbalance_of",
]  # fmt: skip


@dataclass(frozen=True)
class Unbalance:
    """static [kg m] and couple [kg m²] unbalance of the shaft about its axis."""

    static: float
    couple: float


def unbalance(crank: Crankshaft) -> Unbalance:
    """U_s = m |r_cg,yz|, U_c = sqrt(I_xy² + I_xz²) about the CG (see the module doc)."""
    return unbalance_of(geometry_mass_properties(crank))


def unbalance_of(mp: MassProperties) -> Unbalance:
    """The unbalance of a body of mass properties ``mp`` turning about x."""
    return Unbalance(mp.mass * math.hypot(mp.cg[1], mp.cg[2]),
                     math.hypot(mp.inertia[0, 1], mp.inertia[0, 2]))  # fmt: skip


def _add_piece(cw: AddedCounterweight | None, m: float, rho: float) -> AddedCounterweight | None:
    """Combine a point piece (m at radius ρ) with a counterweight: total mass, mass-weighted
    centroid radius, inertia by the parallel-axis rule along the radial axis."""
    m1, r1 = (cw.mass, cw.centroid_radius) if cw else (0.0, 0.0)
    total = m1 + m
    if abs(total) < 1e-12:
        return None
    r = (m1 * r1 + m * rho) / total
    inertia = np.array(cw.inertia if cw else np.zeros((3, 3)), dtype=float)
    shift = m1 * (r1 - r) ** 2 + m * (rho - r) ** 2
    inertia[0, 0] += shift  # axial and tangential axes are perpendicular to the radial offset
    inertia[2, 2] += shift
    return AddedCounterweight(total, r, tuple(tuple(row) for row in inertia.tolist()))


def _sector(web: FanWeb, c: SectorChange, path: CorePath) -> FanCounterweight | None:
    """The fan web's counterweight after ``c``."""
    if c.remove:
        return None
    cw = web.counterweight
    radius = c.radius if c.radius is not None else (cw.radius if cw else None)
    half = c.half_angle if c.half_angle is not None else (cw.half_angle if cw else None)
    if radius is None or half is None:
        raise GeometryError((*path, "counterweight"), "has no counterweight: give its radius "
                            "and half_angle to add one")  # fmt: skip
    thickness = c.thickness if c.thickness is not None else (cw.thickness if cw else None)
    if c.thickness_change:
        thickness = (web.thickness if thickness is None else thickness) + c.thickness_change
    return FanCounterweight(radius + c.radius_change, half + c.half_angle_change, thickness)


def _changed_web(web: AnyWeb, ch: Change, path: CorePath) -> AnyWeb:
    """A web with the deltas and counterweight change of ``ch``; a change that does not
    apply to the web's shape is a :class:`GeometryError` at the change's key."""
    if isinstance(web, Web):
        if ch.counterweight is not None:
            raise GeometryError((*path, "counterweight"), "not a fan web (a rectangle): only "
                                "a fan web has a counterweight radius, half-angle and "
                                "thickness")  # fmt: skip
        return dataclasses.replace(web, thickness=web.thickness + ch.thickness,
                                   width=web.width + ch.width,
                                   counterweight_extent=web.counterweight_extent
                                   + ch.counterweight_extent)  # fmt: skip
    for name in ("width", "counterweight_extent"):
        if getattr(ch, name):
            kind = "a fan" if isinstance(web, FanWeb) else "an outline"
            raise GeometryError((*path, name), f"not a rectangular web ({kind} web): {name} "
                                "applies to rectangular webs only")  # fmt: skip
    if isinstance(web, FanWeb) and ch.counterweight is not None:
        web = dataclasses.replace(web, counterweight=_sector(web, ch.counterweight, path))
    elif ch.counterweight is not None:
        raise GeometryError((*path, "counterweight"), "not a fan web (an outline): only a "
                            "fan web has a counterweight radius, half-angle and "
                            "thickness")  # fmt: skip
    return dataclasses.replace(web, thickness=web.thickness + ch.thickness)


def apply_changes(crank: Crankshaft, changes: tuple[Change, ...]) -> Crankshaft:
    """The crankshaft with ``changes`` applied (web numbering 1…2n front to rear)."""
    throws = list(crank.throws)
    n_webs = 2 * len(throws)
    for ch in changes:
        for w in ch.webs or range(1, n_webs + 1):
            if not 1 <= w <= n_webs:
                raise GeometryError(("webs", w), f"there is no web {w}: the crank has {n_webs}")
            i, side = (w - 1) // 2, "front" if w % 2 else "rear"
            t = throws[i]
            web = _changed_web(getattr(t, f"{side}_web"), ch, ("throws", i, f"{side}_web"))
            cw = getattr(t, f"{side}_counterweight")
            if ch.mass:
                cw = _add_piece(cw, ch.mass, ch.centroid_radius)
            throws[i] = dataclasses.replace(t, **{f"{side}_web": web, f"{side}_counterweight": cw})
    return dataclasses.replace(crank, throws=tuple(throws))


@dataclass(frozen=True)
class SweepPlan:
    """What to sweep: the base case file, where and what to rank, the variants.

    ``case``: the base case as read (crankshaft, supports, mesh, points, damping,
    load_cases), carried to the workers with the plan (read by :mod:`crankfe.io.sweep_plan`).
    """

    name: str
    path: Path
    base_case: Path
    target: str
    load_case: str
    quantity: str | None
    component: str
    max_static: float | None
    max_couple: float | None
    variants: tuple[Variant, ...]
    case: Any = field(default=None, compare=False, repr=False)  # the loaded base case
    requirements: tuple[Requirement, ...] = ()  # judged on each variant (issue 21)
