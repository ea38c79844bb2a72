"""Counterweight variants of a crankshaft (paper §5.4, Fig. 9) and their unbalance.

A :class:`Change` adds a counterweight piece (mass m at centroid radius ρ) to some webs
and/or changes a web's counterweight extent, thickness or width; a :class:`Variant` is a
named list of changes; a :class:`SweepPlan` what :mod:`crankfe.studies.sweep` ranks.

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

from .geometry import AddedCounterweight, Crankshaft, GeometryError
from .massprops import geometry_mass_properties

__all__ = ["Change", "SweepPlan", "Unbalance", "Variant", "apply_changes", "unbalance"]


@dataclass(frozen=True)
class Change:
    """Additive change on webs (1-based; empty = all): a counterweight piece and web deltas."""

    webs: tuple[int, ...] = ()
    mass: float = 0.0
    centroid_radius: float = 0.0
    counterweight_extent: float = 0.0
    thickness: float = 0.0
    width: float = 0.0

    @property
    def changes_webs(self) -> bool:
        return any((self.counterweight_extent, self.thickness, self.width))


@dataclass(frozen=True)
class Variant:
    """A named variant: the base case with ``changes`` applied in order."""

    name: str
    changes: tuple[Change, ...] = ()
    description: str = ""
    context: str = ""  # fingerprint of the base case and of what is ranked

    @property
    def key(self) -> str:
        """Fingerprint of the definition: the changes and the plan context (base case
        text, target, load case, quantity, component, limits).  A finished result is
        reused only if it matches, so editing any of these recomputes the variant."""
        import hashlib

        return hashlib.sha256(f"{self.context}|{self.changes!r}".encode()).hexdigest()[:24]


@dataclass(frozen=True)
class Unbalance:
    """static [kg m] and couple [kg m²] unbalance of the shaft about its axis."""

    static: float
    couple: float


def unbalance(crank: Crankshaft) -> Unbalance:
    """U_s = m |r_cg,yz|, U_c = sqrt(I_xy² + I_xz²) about the CG (see the module doc)."""
    mp = geometry_mass_properties(crank)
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
            web = getattr(t, f"{side}_web")
            web = dataclasses.replace(web, thickness=web.thickness + ch.thickness,
                                      width=web.width + ch.width,
                                      counterweight_extent=web.counterweight_extent
                                      + ch.counterweight_extent)  # fmt: skip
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
