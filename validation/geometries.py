"""Bare crankshafts used as the independent solid-FE reference.

Every geometry is steel, has no lumped masses, no added counterweights and no
reciprocating masses: the solid model (``solid_reference.py``) meshes exactly the
primitives described here.
"""

from __future__ import annotations

import math

from crankfe.core.geometry import Crankshaft, Cylinder, Material, Throw, Web, validate

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)


def _crank(
    r: float,
    journals: tuple[Cylinder, ...],
    pin: Cylinder,
    angles_deg: tuple[float, ...],
    webs: tuple[Web, Web] | Web,
    nose: Cylinder,
    flange: Cylinder,
) -> Crankshaft:
    """Assemble a crankshaft with identical throws (up to the angle)."""
    front, rear = webs if isinstance(webs, tuple) else (webs, webs)
    throws = tuple(Throw(math.radians(a), pin, front, rear) for a in angles_deg)
    crank = Crankshaft(STEEL, r, journals, throws, nose=nose, flange=flange)
    validate(crank)
    return crank


def _i4_reference() -> Crankshaft:
    journals = tuple(Cylinder(0.055, L) for L in (0.030, 0.024, 0.026, 0.024, 0.030))
    web = Web(thickness=0.019, width=0.080, pin_extent=0.030, counterweight_extent=0.050)
    return _crank(0.043, journals, Cylinder(0.048, 0.026), (0, 180, 180, 0), web,
                  Cylinder(0.038, 0.050), Cylinder(0.085, 0.020))


def _i3_inline() -> Crankshaft:
    journals = tuple(Cylinder(0.050, L) for L in (0.026, 0.022, 0.022, 0.026))
    web = Web(thickness=0.017, width=0.072, pin_extent=0.028, counterweight_extent=0.045)
    return _crank(0.040, journals, Cylinder(0.045, 0.024), (0, 120, 240), web,
                  Cylinder(0.034, 0.040), Cylinder(0.075, 0.018))


def _i4_diesel() -> Crankshaft:
    journals = tuple(Cylinder(0.065, 0.030) for _ in range(5))
    web = Web(thickness=0.024, width=0.095, pin_extent=0.034, counterweight_extent=0.058)
    return _crank(0.048, journals, Cylinder(0.056, 0.032), (0, 180, 180, 0), web,
                  Cylinder(0.045, 0.060), Cylinder(0.100, 0.024))


def _i2_twin() -> Crankshaft:
    journals = tuple(Cylinder(0.045, 0.020) for _ in range(3))
    web = Web(thickness=0.015, width=0.062, pin_extent=0.025, counterweight_extent=0.040)
    return _crank(0.035, journals, Cylinder(0.040, 0.022), (0, 180), web,
                  Cylinder(0.030, 0.035), Cylinder(0.065, 0.016))


def _i4_mixed_webs() -> Crankshaft:
    """i4_reference with a thick, wide front web and a thin, narrow rear web per throw."""
    journals = tuple(Cylinder(0.055, L) for L in (0.030, 0.024, 0.026, 0.024, 0.030))
    front = Web(thickness=0.023, width=0.088, pin_extent=0.032, counterweight_extent=0.056)
    rear = Web(thickness=0.016, width=0.070, pin_extent=0.028, counterweight_extent=0.040)
    return _crank(0.043, journals, Cylinder(0.048, 0.026), (0, 180, 180, 0), (front, rear),
                  Cylinder(0.038, 0.050), Cylinder(0.085, 0.020))


GEOMETRIES: dict[str, Crankshaft] = {
    "i4_reference": _i4_reference(),
    "i3_inline": _i3_inline(),
    "i4_diesel": _i4_diesel(),
    "i2_twin": _i2_twin(),
    "i4_mixed_webs": _i4_mixed_webs(),
}
