"""The flying webs of a split-pin V engine (:func:`crankfe.core.geometry.geometry.pin_pieces`).

Each throw's pin is two half-pins at a ∓ σ/2, each carrying one cylinder's conrod,
joined by a flying web of thickness t_f.  The flying web is modelled as one straight
Timoshenko beam from the centre of half-pin a's end face to the centre of half-pin b's
start face (:func:`crankfe.core.geometry.geometry.flying_web_ends`), rectangular section
t_f (local y, set by the crank axis) × width (local z), so its mass is the bar's
ρ t_f w L, L = |B − A|; the real web's rounded ends beyond the pin centres are left out.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from crankfe.core.geometry.geometry import flying_web_ends
from crankfe.core.geometry.sections import rect_section

if TYPE_CHECKING:
    from crankfe.core.model.builder import ModelBuilder

__all__ = ["add_flying_webs"]


def add_flying_webs(b: ModelBuilder) -> None:
    """One beam per flying web between the end nodes of its two half-pins."""
    fw = b.crank.flying_web
    if fw is None:
        return
    for throw, a, c in flying_web_ends(b.crank):
        na, nc = b.pin_node(throw, float(a[0])), b.pin_node(throw, float(c[0]))
        sec = rect_section(f"flying_web{throw + 1}", fw.thickness, fw.width, b.crank.material.nu)
        b.add_beam(na, nc, b.add_section(sec), orientation=(1.0, 0.0, 0.0))
