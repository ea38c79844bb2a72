"""Crankshaft geometry: the solid the engineer describes, in SI units.

This module is part of the numerical core: numpy only, no YAML, no I/O.

Coordinates (issue #2, paper Fig. 1): ``x`` along the crank axis from the front
(pulley) end, ``y`` the direction of throw 1 at its top dead centre (cylinder axis,
"vertical"), ``z`` lateral.  A throw at angle ``a`` has its pin centre at
``(r cos a, r sin a)`` in the ``(y, z)`` plane.

Axial layout, front to rear::

    nose | J1 | web | P1 | web | J2 | web | P2 | web | J3 ... | J(n+1) | flange

Every part is a plain solid that touches its neighbours face to face: journals and
pins end at web faces, so no volume is counted twice.  The journal and pin end
faces must lie wholly inside the web face they join (checked by :func:`validate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from crankfe.core.geometry.webshape import CorePath, FanWeb, GeometryError, OutlineWeb, Web

__all__ = [
    "AddedCounterweight",
    "AnyWeb",
    "Crankshaft",
    "Cylinder",
    "FlyingWeb",
    "GeometryError",
    "LumpedMass",
    "Material",
    "NoseDamper",
    "PinPiece",
    "Throw",
    "Web",
    "WebPlacement",
    "axis_spans",
    "flying_web_ends",
    "is_split",
    "journal_spans",
    "pin_pieces",
    "pin_spans",
    "shaft_length",
    "unit_radial",
    "unit_tangential",
    "validate",
    "web_placements",
]


@dataclass(frozen=True)
class Material:
    """Linear elastic isotropic material: Young's modulus E [Pa], Poisson ν [-], ρ [kg/m³]."""

    E: float
    nu: float
    rho: float

    @property
    def G(self) -> float:
        """Shear modulus G = E / (2 (1 + ν)) [Pa]."""
        return self.E / (2.0 * (1.0 + self.nu))


@dataclass(frozen=True)
class Cylinder:
    """Solid round segment: diameter [m], axial length [m]."""

    diameter: float
    length: float

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter


AnyWeb = Web | FanWeb | OutlineWeb  # a rectangular block, a fan web or any outline


@dataclass(frozen=True)
class AddedCounterweight:
    """Counterweight as an added rigid mass on a web (like NASTRAN CONM2).

    mass [kg]; centroid_radius [m] from the crank axis on the side opposite the pin,
    at the web mid-plane; inertia [kg m²] about the centroid in the web's local
    axes (axial, radial, tangential), as a 3×3 tensor.
    """

    mass: float
    centroid_radius: float
    inertia: tuple[tuple[float, float, float], ...] = ((0.0, 0.0, 0.0),) * 3


@dataclass(frozen=True)
class Throw:
    """One crank throw: pin angle [rad], pin, the webs in front of and behind it.

    reciprocating_mass [kg]: piston + small end, acting along the cylinder axis
    (global y) at the pin centre.  rotating_mass [kg]: the con-rod's big end, which
    turns with the pin: a radial (y and z) point mass at the pin centre; both per
    cylinder (a V's pin carries two).
    """

    angle: float
    pin: Cylinder
    front_web: AnyWeb
    rear_web: AnyWeb
    front_counterweight: AddedCounterweight | None = None
    rear_counterweight: AddedCounterweight | None = None
    reciprocating_mass: float = 0.0
    rotating_mass: float = 0.0


@dataclass(frozen=True)
class LumpedMass:
    """Pulley, damper, gear or flywheel: rigid mass on the crank axis.

    x [m] axial position of its centre of gravity (on the axis); mass [kg];
    inertia [kg m²] 3×3 tensor about its CG in global axes (xx is polar).
    """

    name: str
    x: float
    mass: float
    inertia: tuple[tuple[float, float, float], ...]


@dataclass(frozen=True)
class NoseDamper:
    """A torsional vibration damper on the crank axis at x [m] (its hub on the shaft):
    a ring of polar inertia ``ring_inertia`` [kg m²] coupled to the hub by a torsional
    spring ``stiffness`` [N m/rad] and dashpot ``damping`` [N m s/rad].  A tuned rubber
    damper has both; a viscous (Houdaille) damper has stiffness 0, the ring on its
    silicone film only.  ``ring_mass`` [kg] rides radially with the hub."""

    x: float
    ring_inertia: float
    stiffness: float
    damping: float
    ring_mass: float = 0.0


@dataclass(frozen=True)
class FlyingWeb:
    """The web of a split pin between its two half-pins: thickness [m] along x, width [m]
    (radial, across the line joining the half-pin centres)."""

    thickness: float
    width: float


@dataclass(frozen=True)
class Crankshaft:
    """A crankshaft with ``len(throws)`` throws and ``len(throws)+1`` mains.

    bank_angle: None for an inline engine (one cylinder per throw along +y); for a V
    engine two cylinders share each pin, their axes at ±bank_angle/2 from +y (odd
    cylinders at +bank/2, towards +z; ``crankfe.core.dynamics.loads``).
    """

    material: Material
    crank_radius: float
    journals: tuple[Cylinder, ...]
    throws: tuple[Throw, ...]
    nose: Cylinder | None = None
    flange: Cylinder | None = None
    lumped_masses: tuple[LumpedMass, ...] = field(default_factory=tuple)
    bank_angle: float | None = None  # V engine: angle between the banks [rad]; None inline
    split_angle: float = 0.0  # split-pin V: half-pins at a ∓ split/2 [rad] (docs/case-format.md)
    flying_web: FlyingWeb | None = None  # split-pin V: the web between the two half-pins
    rotation: int = 1  # +1: from +y towards +z (clockwise seen from the front), −1 the other way
    damper: NoseDamper | None = None  # a torsional damper (on the nose, usually)

    @property
    def n_throws(self) -> int:
        return len(self.throws)


def unit_radial(angle: float) -> np.ndarray:
    """Unit vector from the crank axis towards the pin of a throw at ``angle``."""
    return np.array([0.0, math.cos(angle), math.sin(angle)])


def unit_tangential(angle: float) -> np.ndarray:
    """Unit tangential vector e_t = e_x × e_r of a throw at ``angle``."""
    return np.array([0.0, -math.sin(angle), math.cos(angle)])


@dataclass(frozen=True)
class WebPlacement:
    """Where one web sits: throw index, side, faces and the parts it joins.

    journal_face_x / pin_face_x: axial coordinates of the face touching the main
    journal / the crank pin; x0 < x1 are the block's axial bounds.
    """

    throw: int
    side: str  # "front" | "rear"
    web: AnyWeb
    angle: float
    x0: float
    x1: float
    journal_face_x: float
    pin_face_x: float
    journal: Cylinder
    pin: Cylinder


def _x_start(crank: Crankshaft) -> float:
    return crank.nose.length if crank.nose is not None else 0.0


def journal_spans(crank: Crankshaft) -> list[tuple[float, float]]:
    """Axial (start, end) of every main journal, front to rear."""
    spans: list[tuple[float, float]] = []
    x = _x_start(crank)
    for i, journal in enumerate(crank.journals):
        spans.append((x, x + journal.length))
        x += journal.length
        if i < crank.n_throws:
            t = crank.throws[i]
            x += t.front_web.thickness + t.pin.length + t.rear_web.thickness
    return spans


def pin_spans(crank: Crankshaft) -> list[tuple[float, float]]:
    """Axial (start, end) of every crank pin."""
    jspans = journal_spans(crank)
    out = []
    for i, t in enumerate(crank.throws):
        x0 = jspans[i][1] + t.front_web.thickness
        out.append((x0, x0 + t.pin.length))
    return out


@dataclass(frozen=True)
class PinPiece:
    """A crank pin, or one half-pin of a split pin (``half`` "a": the front one, the odd
    cylinder's, at a − σ/2; "b": the rear one, the even cylinder's, at a + σ/2; "": a
    whole pin): its throw, axial span [m] and angle [rad]."""

    throw: int
    half: str
    x0: float
    x1: float
    angle: float

    @property
    def centre(self) -> float:
        return 0.5 * (self.x0 + self.x1)


def is_split(crank: Crankshaft) -> bool:
    """True for a split-pin V (its throws' pins in two halves joined by a flying web)."""
    return crank.split_angle != 0.0 and crank.flying_web is not None


def pin_pieces(crank: Crankshaft) -> list[PinPiece]:
    """Every pin, or on a split-pin V both half-pins of every throw, front to rear: the
    pin between the webs in two halves of length (l − t_f)/2 either side of the flying
    web of thickness t_f, at the throw angle ∓ split/2."""
    out = []
    for i, ((a, c), t) in enumerate(zip(pin_spans(crank), crank.throws)):
        if not is_split(crank) or crank.flying_web is None:
            out.append(PinPiece(i, "", a, c, t.angle))
            continue
        h, half = 0.5 * (c - a - crank.flying_web.thickness), 0.5 * crank.split_angle
        out += [
            PinPiece(i, "a", a, a + h, t.angle - half),
            PinPiece(i, "b", c - h, c, t.angle + half),
        ]
    return out


def flying_web_ends(crank: Crankshaft) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """(throw, A, B) of every flying web: the centres of the faces it joins, A the end of
    half-pin a (x, r cos a_a, r sin a_a), B the start of half-pin b.  crankfe models the
    flying web as a straight bar from A to B (section thickness × width)."""
    pieces = {(p.throw, p.half): p for p in pin_pieces(crank)}
    out = []
    for i in range(crank.n_throws):
        a, b = pieces.get((i, "a")), pieces.get((i, "b"))
        if a is not None and b is not None:
            ea, eb = unit_radial(a.angle), unit_radial(b.angle)
            r = crank.crank_radius
            out.append((i, np.array([a.x1, 0, 0]) + r * ea, np.array([b.x0, 0, 0]) + r * eb))
    return out


def axis_spans(crank: Crankshaft) -> list[tuple[float, float]]:
    """Axial (start, end) of the parts on the crank axis: nose+J1, J2 … Jn, Jn+1+flange."""
    spans = journal_spans(crank)
    if crank.nose is not None:
        spans[0] = (0.0, spans[0][1])
    if crank.flange is not None:
        spans[-1] = (spans[-1][0], spans[-1][1] + crank.flange.length)
    return spans


def shaft_length(crank: Crankshaft) -> float:
    """Overall length from the nose front face to the flange rear face [m]."""
    end = journal_spans(crank)[-1][1]
    return end + (crank.flange.length if crank.flange is not None else 0.0)


def web_placements(crank: Crankshaft) -> list[WebPlacement]:
    """Every web with its axial position and the journal and pin it joins."""
    jspans = journal_spans(crank)
    pspans = pin_spans(crank)
    ends = {(p.throw, p.half): p for p in pin_pieces(crank)}
    out: list[WebPlacement] = []
    for i, t in enumerate(crank.throws):
        # a split pin's front web joins its half-pin a, the rear web its half-pin b
        front, rear = ends.get((i, "a"), ends.get((i, ""))), ends.get((i, "b"), ends.get((i, "")))
        assert front is not None and rear is not None
        fpin, rpin = (Cylinder(t.pin.diameter, p.x1 - p.x0) if p.half else t.pin
                      for p in (front, rear))  # fmt: skip
        fx0 = jspans[i][1]
        fx1 = pspans[i][0]
        out.append(
            WebPlacement(
                i, "front", t.front_web, front.angle, fx0, fx1, fx0, fx1, crank.journals[i], fpin
            )
        )
        rx0 = pspans[i][1]
        rx1 = jspans[i + 1][0]
        out.append(
            WebPlacement(
                i, "rear", t.rear_web, rear.angle, rx0, rx1, rx1, rx0, crank.journals[i + 1], rpin
            )
        )
    return out


def _positive(path: CorePath, value: object) -> None:  # any value: the API takes Python objects
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
        raise GeometryError(path, f"must be a positive length, got {value!r}")


def validate(crank: Crankshaft) -> None:
    """Raise :class:`GeometryError` for impossible geometry (first problem found)."""
    m = crank.material
    _positive(("material", "E"), m.E)
    _positive(("material", "rho"), m.rho)
    if not (-1.0 < m.nu < 0.5):
        raise GeometryError(
            ("material", "nu"), f"Poisson's ratio must lie in (-1, 0.5), got {m.nu}"
        )
    _positive(("crank_radius",), crank.crank_radius)
    if crank.n_throws < 1:
        raise GeometryError(("throws",), "a crankshaft needs at least one throw")
    if len(crank.journals) != crank.n_throws + 1:
        raise GeometryError(
            ("journals",),
            f"{crank.n_throws} throws need {crank.n_throws + 1} main journals, "
            f"got {len(crank.journals)}",
        )
    for i, j in enumerate(crank.journals):
        _positive(("journals", i, "diameter"), j.diameter)
        _positive(("journals", i, "length"), j.length)
    for name in ("nose", "flange"):
        c = getattr(crank, name)
        if c is not None:
            _positive((name, "diameter"), c.diameter)
            _positive((name, "length"), c.length)
    for i, t in enumerate(crank.throws):
        _validate_throw(crank, i, t)
    _validate_split(crank)
    length = shaft_length(crank)
    for k, lm in enumerate(crank.lumped_masses):
        if lm.mass < 0.0:
            raise GeometryError(("lumped_masses", k, "mass"), "must not be negative")
        if not (0.0 <= lm.x <= length):
            raise GeometryError(
                ("lumped_masses", k, "x"), f"{lm.x} m lies off the shaft (0 … {length:.6g} m)"
            )
        if not any(s[0] <= lm.x <= s[1] for s in axis_spans(crank)):
            raise GeometryError(
                ("lumped_masses", k, "x"),
                f"{lm.x:.6g} m is not on the nose, a main journal or the flange",
            )
    _validate_damper(crank)


def _validate_damper(crank: Crankshaft) -> None:
    """A damper's ring has inertia, its coupling a spring or a dashpot, its hub a place
    on the crank axis (nose, a main journal or the flange)."""
    d = crank.damper
    if d is None:
        return
    if not d.ring_inertia > 0.0:
        raise GeometryError(("damper", "ring_inertia"), "must be positive")
    for name in ("stiffness", "damping", "ring_mass"):
        if getattr(d, name) < 0.0:
            raise GeometryError(("damper", name), "must not be negative")
    if d.stiffness == 0.0 and d.damping == 0.0:
        raise GeometryError(("damper", "damping"), "a damper needs a stiffness or a damping")
    if not any(s[0] <= d.x <= s[1] for s in axis_spans(crank)):
        raise GeometryError(("damper", "x"), f"{d.x:.6g} m is not on the nose, a main journal "
                            "or the flange")  # fmt: skip


def _validate_split(crank: Crankshaft) -> None:
    """A split pin's flying web: positive thickness and width, thinner than every pin."""
    fw = crank.flying_web
    if not is_split(crank) or fw is None:
        return
    _positive(("engine", "flying_web", "thickness"), fw.thickness)
    _positive(("engine", "flying_web", "width"), fw.width)
    for i, t in enumerate(crank.throws):
        if t.pin.length <= fw.thickness:
            raise GeometryError(
                ("throws", i, "pin", "length"),
                f"{t.pin.length:.6g} m leaves no half-pins beside the flying web "
                f"({fw.thickness:.6g} m thick)",
            )


def _validate_shaped(
    path: CorePath, web: FanWeb | OutlineWeb, r: float, journal_radius: float, pin_radius: float
) -> None:
    """A fan or outline web's checks (:func:`crankfe.core.geometry.webregion.check_web`), with
    its dimensions positive; errors carry the web's key path."""
    from crankfe.core.geometry.webregion import check_web

    if isinstance(web, FanWeb):
        for name in ("arm_width", "pin_boss_radius", "journal_boss_radius"):
            _positive((*path, name), getattr(web, name))
        if web.counterweight is not None:
            _positive((*path, "counterweight", "radius"), web.counterweight.radius)
    try:
        check_web(web, r, journal_radius, pin_radius)
    except GeometryError as err:
        raise GeometryError((*path, *err.path), err.message) from None


def _validate_throw(crank: Crankshaft, i: int, t: Throw) -> None:
    p = ("throws", i)
    r = crank.crank_radius
    _positive((*p, "pin", "diameter"), t.pin.diameter)
    _positive((*p, "pin", "length"), t.pin.length)
    for key in ("reciprocating_mass", "rotating_mass"):
        if getattr(t, key) < 0.0:
            raise GeometryError((*p, key), "must not be negative")
    for side, web, journal in (
        ("front_web", t.front_web, crank.journals[i]),
        ("rear_web", t.rear_web, crank.journals[i + 1]),
    ):
        w = (*p, side)
        _positive((*w, "thickness"), web.thickness)
        if not isinstance(web, Web):
            _validate_shaped(w, web, r, journal.radius, t.pin.radius)
            continue
        _positive((*w, "width"), web.width)
        if web.pin_extent < t.pin.radius:
            raise GeometryError(
                (*w, "pin_extent"),
                f"{web.pin_extent:.6g} m is less than the pin radius {t.pin.radius:.6g} m: "
                "the pin does not reach its web",
            )
        if web.counterweight_extent < journal.radius:
            raise GeometryError(
                (*w, "counterweight_extent"),
                f"{web.counterweight_extent:.6g} m is less than the journal radius "
                f"{journal.radius:.6g} m: the web misses its journal",
            )
        half = 0.5 * web.width
        if half < max(t.pin.radius, journal.radius):
            raise GeometryError(
                (*w, "width"),
                f"{web.width:.6g} m is narrower than the journal or pin it must cover",
            )
    for side in ("front_counterweight", "rear_counterweight"):
        cw = getattr(t, side)
        if cw is not None:
            if cw.mass < 0.0:
                raise GeometryError((*p, side, "mass"), "must not be negative")
            if cw.centroid_radius < 0.0:
                raise GeometryError((*p, side, "centroid_radius"), "must not be negative")
    if r <= 0.0:
        raise GeometryError(("crank_radius",), "must be positive")


def local_frame(angle: float, towards_pin: float) -> np.ndarray:
    """(3, 3) matrix Q whose columns are the web's local axes in global coordinates.

    towards_pin: +1 when the pin face lies at larger x than the journal face, else −1.
    """
    e1 = np.array([towards_pin, 0.0, 0.0])
    e2 = np.array([0.0, np.cos(angle), np.sin(angle)])
    e3 = np.cross(e1, e2)
    return np.stack([e1, e2, e3], axis=1)
