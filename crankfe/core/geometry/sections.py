"""Cross-section properties of round and rectangular beams.

References
----------
G. R. Cowper, "The shear coefficient in Timoshenko's beam theory", J. Appl. Mech. 33
(1966) 335–340: k = 6(1+ν)/(7+6ν) for a solid circle, 10(1+ν)/(12+11ν) for a rectangle.
S. P. Timoshenko, J. N. Goodier, *Theory of Elasticity*, 3rd ed., §109: Saint-Venant
torsion constant of a rectangle as a rapidly converging series.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["rect_section", "rect_torsion_constant", "round_section"]


@dataclass(frozen=True)
class Section:
    """Beam cross-section properties in the element's local (x, y, z) axes.

    A [m²]; Iy, Iz [m⁴] second moments about local y and z; J [m⁴] torsion
    constant; ky, kz shear coefficients (Cowper) for shear along local y and z.
    shape: "round" (dims = (d,)) or "rect" (dims = (b_y, b_z)).
    """

    name: str
    shape: str
    dims: tuple[float, ...]
    A: float
    Iy: float
    Iz: float
    J: float
    ky: float
    kz: float


def round_section(name: str, diameter: float, nu: float) -> Section:
    """Solid circle: A = πd²/4, I = πd⁴/64, J = πd⁴/32, Cowper k = 6(1+ν)/(7+6ν)."""
    A = math.pi * diameter**2 / 4.0
    inertia = math.pi * diameter**4 / 64.0
    k = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
    return Section(name, "round", (diameter,), A, inertia, inertia, 2.0 * inertia, k, k)


def rect_torsion_constant(a: float, b: float, terms: int = 25) -> float:
    """Saint-Venant J of an a × b rectangle (Timoshenko & Goodier eq. 166).

    J = (a b³ / 3) [1 − (192 b)/(π⁵ a) Σ_{n odd} tanh(nπa/2b)/n⁵] with a ≥ b.
    """
    a, b = max(a, b), min(a, b)
    series = sum(math.tanh(n * math.pi * a / (2.0 * b)) / n**5 for n in range(1, 2 * terms, 2))
    return a * b**3 / 3.0 * (1.0 - 192.0 * b / (math.pi**5 * a) * series)


def rect_section(name: str, b_y: float, b_z: float, nu: float) -> Section:
    """Rectangle b_y (along local y) × b_z (along local z); Cowper k = 10(1+ν)/(12+11ν)."""
    A = b_y * b_z
    Iy = b_y * b_z**3 / 12.0  # about local y: depth along z
    Iz = b_z * b_y**3 / 12.0  # about local z: depth along y
    k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    return Section(name, "rect", (b_y, b_z), A, Iy, Iz, rect_torsion_constant(b_y, b_z), k, k)
