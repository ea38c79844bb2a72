"""Bare crankshafts used as the independent solid-FE reference.

Every geometry is steel, has no lumped masses, no added counterweights and no
reciprocating masses: the solid model (``solid_reference.py``) meshes exactly the
primitives described here.  ``i4_fan8`` and ``i4_fan4`` have fan webs
(:class:`crankfe.core.geometry.webshape.FanWeb`, issue 9): arm, pin and journal bosses and,
on some webs, a sector counterweight.
"""

from __future__ import annotations

import math

from crankfe.core.geometry.geometry import (
    Crankshaft,
    Cylinder,
    GeometryError,
    Material,
    Throw,
    Web,
    validate,
    web_placements,
)
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb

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


def _check_fan_webs(crank: Crankshaft) -> None:
    """Our own checks of the fan webs: positive sizes, bosses covering journal and pin
    faces, a convex (≤ 90° half-angle) counterweight no thicker than its web."""
    for wp in web_placements(crank):
        web = wp.web
        if not isinstance(web, FanWeb):
            continue
        path = ("throws", wp.throw, f"{wp.side}_web")
        for attr in ("thickness", "arm_width", "pin_boss_radius", "journal_boss_radius"):
            if not getattr(web, attr) > 0.0:
                raise GeometryError((*path, attr), "must be positive")
        if web.pin_boss_radius < wp.pin.radius:
            raise GeometryError((*path, "pin_boss_radius"), "smaller than the pin radius")
        if web.journal_boss_radius < wp.journal.radius:
            raise GeometryError((*path, "journal_boss_radius"), "smaller than the journal radius")
        cw = web.counterweight
        if cw is not None:
            cpath = (*path, "counterweight")
            if not cw.radius > web.journal_boss_radius:
                raise GeometryError((*cpath, "radius"), "not beyond the journal boss")
            if not 0.0 < cw.half_angle <= math.pi / 2:
                raise GeometryError((*cpath, "half_angle"), "must lie in (0, 90°]")
            if cw.thickness is not None and not 0.0 < cw.thickness <= web.thickness:
                raise GeometryError((*cpath, "thickness"), "must lie in (0, web thickness]")


def _validate_fan(crank: Crankshaft) -> Crankshaft:
    """crankfe's ``validate`` and our own checks of the fan webs."""
    validate(crank)
    _check_fan_webs(crank)
    return crank


def _i4_fan(webs: tuple[tuple[FanWeb, FanWeb], ...]) -> Crankshaft:
    """i4_reference's journals, pin, nose, flange, radius and angles; (front, rear) fan
    webs per throw."""
    journals = tuple(Cylinder(0.055, L) for L in (0.030, 0.024, 0.026, 0.024, 0.030))
    pin = Cylinder(0.048, 0.026)
    throws = tuple(
        Throw(math.radians(a), pin, front, rear)
        for a, (front, rear) in zip((0, 180, 180, 0), webs, strict=True)
    )
    return _validate_fan(
        Crankshaft(
            STEEL,
            0.043,
            journals,
            throws,
            nose=Cylinder(0.038, 0.050),
            flange=Cylinder(0.085, 0.020),
        )
    )


def _i4_fan8() -> Crankshaft:
    """All 8 webs fan webs with a 130° counterweight of the web's thickness."""
    web = FanWeb(
        thickness=0.019,
        arm_width=0.060,
        pin_boss_radius=0.033,
        journal_boss_radius=0.040,
        counterweight=FanCounterweight(radius=0.078, half_angle=math.radians(65)),
    )
    return _i4_fan(((web, web),) * 4)


def _i4_fan4() -> Crankshaft:
    """Counterweights (140°, 15 mm thick on a 19 mm web) on webs 1, 4, 5, 8 only
    (throw 0 front, throw 1 rear, throw 2 front, throw 3 rear); plain arms on 2, 3, 6, 7."""
    cw = FanWeb(
        0.019,
        0.060,
        0.033,
        0.040,
        FanCounterweight(radius=0.085, half_angle=math.radians(70), thickness=0.015),
    )
    arm = FanWeb(0.019, 0.060, 0.033, 0.040, counterweight=None)
    return _i4_fan(((cw, arm), (arm, cw), (cw, arm), (arm, cw)))


def _i4_reference() -> Crankshaft:
    journals = tuple(Cylinder(0.055, L) for L in (0.030, 0.024, 0.026, 0.024, 0.030))
    web = Web(thickness=0.019, width=0.080, pin_extent=0.030, counterweight_extent=0.050)
    return _crank(
        0.043,
        journals,
        Cylinder(0.048, 0.026),
        (0, 180, 180, 0),
        web,
        Cylinder(0.038, 0.050),
        Cylinder(0.085, 0.020),
    )


def _i3_inline() -> Crankshaft:
    journals = tuple(Cylinder(0.050, L) for L in (0.026, 0.022, 0.022, 0.026))
    web = Web(thickness=0.017, width=0.072, pin_extent=0.028, counterweight_extent=0.045)
    return _crank(
        0.040,
        journals,
        Cylinder(0.045, 0.024),
        (0, 120, 240),
        web,
        Cylinder(0.034, 0.040),
        Cylinder(0.075, 0.018),
    )


def _i4_diesel() -> Crankshaft:
    journals = tuple(Cylinder(0.065, 0.030) for _ in range(5))
    web = Web(thickness=0.024, width=0.095, pin_extent=0.034, counterweight_extent=0.058)
    return _crank(
        0.048,
        journals,
        Cylinder(0.056, 0.032),
        (0, 180, 180, 0),
        web,
        Cylinder(0.045, 0.060),
        Cylinder(0.100, 0.024),
    )


def _i2_twin() -> Crankshaft:
    journals = tuple(Cylinder(0.045, 0.020) for _ in range(3))
    web = Web(thickness=0.015, width=0.062, pin_extent=0.025, counterweight_extent=0.040)
    return _crank(
        0.035,
        journals,
        Cylinder(0.040, 0.022),
        (0, 180),
        web,
        Cylinder(0.030, 0.035),
        Cylinder(0.065, 0.016),
    )


def _i4_mixed_webs() -> Crankshaft:
    """i4_reference with a thick, wide front web and a thin, narrow rear web per throw."""
    journals = tuple(Cylinder(0.055, L) for L in (0.030, 0.024, 0.026, 0.024, 0.030))
    front = Web(thickness=0.023, width=0.088, pin_extent=0.032, counterweight_extent=0.056)
    rear = Web(thickness=0.016, width=0.070, pin_extent=0.028, counterweight_extent=0.040)
    return _crank(
        0.043,
        journals,
        Cylinder(0.048, 0.026),
        (0, 180, 180, 0),
        (front, rear),
        Cylinder(0.038, 0.050),
        Cylinder(0.085, 0.020),
    )


GEOMETRIES: dict[str, Crankshaft] = {
    "i4_reference": _i4_reference(),
    "i3_inline": _i3_inline(),
    "i4_diesel": _i4_diesel(),
    "i2_twin": _i2_twin(),
    "i4_mixed_webs": _i4_mixed_webs(),
    "i4_fan8": _i4_fan8(),
    "i4_fan4": _i4_fan4(),
}
