"""Numbers with units → SI floats, checked against the dimension a key expects.

A small self-contained parser (no pint).  A quantity is a number optionally followed
by a unit expression::

    "55 mm"   "210 GPa"   "7850 kg/m^3"   "0.5 kg m^2"   "1e8 N/m"   "2000 N s/m"
    "2 kHz"   "180 deg"   "3.1 rad"       "4.5e-3 kg·m²"

Unit expressions are products of unit symbols separated by spaces, ``*`` or ``·``;
every factor after a ``/`` is in the denominator (``N s/m`` = N·s/m, ``kg/m^3``,
``W/m K`` = W/(m·K)).  Powers are written ``^2``, ``^-1``, ``2`` (``m2``) or ``²``/``³``.
Symbols: m, g, s, Hz, N, Pa, J, bar, rad, deg (or °), rpm, with the SI prefixes p n u µ
m c d k M G T.

Dimensions are tracked as exponents of (m, kg, s, rad); the radian is kept as its own
dimension so that an angle cannot be given where a length is expected.

Plain numbers are SI, with one exception: a plain number for an *angle* is in degrees
(throw angles are always quoted in degrees; write ``"3.14 rad"`` for radians).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

__all__ = [
    "ANGLE",
    "ANGLE_DEFAULT",
    "DAMPING",
    "DENSITY",
    "DIMENSIONLESS",
    "FREQUENCY",
    "INERTIA",
    "LENGTH",
    "MASS",
    "MODULUS",
    "STIFFNESS",
    "TORSIONAL_DAMPING",
    "TORSIONAL_STIFFNESS",
    "Dimension",
    "UnitError",
    "parse_quantity",
    "to_si",
]

Exponents = tuple[int, int, int, int]  # powers of m, kg, s, rad


class UnitError(ValueError):
    """A value that is not a number, has an unknown unit or the wrong dimension."""


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a key expects: name, exponents of (m, kg, s, rad), SI unit."""

    name: str
    exponents: Exponents
    si_unit: str


LENGTH = Dimension("length", (1, 0, 0, 0), "m")
MASS = Dimension("mass", (0, 1, 0, 0), "kg")
INERTIA = Dimension("moment of inertia", (2, 1, 0, 0), "kg m^2")
STIFFNESS = Dimension("stiffness", (0, 1, -2, 0), "N/m")
DAMPING = Dimension("damping", (0, 1, -1, 0), "N s/m")
MODULUS = Dimension("elastic modulus", (-1, 1, -2, 0), "Pa")
DENSITY = Dimension("density", (-3, 1, 0, 0), "kg/m^3")
FREQUENCY = Dimension("frequency", (0, 0, -1, 0), "Hz")
ANGLE = Dimension("angle", (0, 0, 0, 1), "deg")
DIMENSIONLESS = Dimension("dimensionless number", (0, 0, 0, 0), "")
FORCE = Dimension("force", (1, 1, -2, 0), "N")
TIME = Dimension("time", (0, 0, 1, 0), "s")
ANGULAR_VELOCITY = Dimension("angular velocity", (0, 0, -1, 1), "rad/s")
TORSIONAL_STIFFNESS = Dimension("torsional stiffness", (2, 1, -2, -1), "N m/rad")
TORSIONAL_DAMPING = Dimension("torsional damping", (2, 1, -1, -1), "N m s/rad")

_KNOWN = (
    LENGTH, MASS, INERTIA, STIFFNESS, DAMPING, MODULUS, DENSITY, FREQUENCY, ANGLE,
    DIMENSIONLESS, FORCE, TIME, ANGULAR_VELOCITY, TORSIONAL_STIFFNESS, TORSIONAL_DAMPING,
)  # fmt: skip

# SI factors are exact fractions where possible, so "26 mm" is exactly the float 0.026.
Factor = Fraction | float
_ONE = Fraction(1)

# symbol -> (SI factor, exponents, accepts a prefix)
_UNITS: dict[str, tuple[Factor, Exponents, bool]] = {
    "m": (_ONE, (1, 0, 0, 0), True),
    "g": (Fraction(1, 1000), (0, 1, 0, 0), True),
    "s": (_ONE, (0, 0, 1, 0), True),
    "Hz": (_ONE, (0, 0, -1, 0), True),
    "N": (_ONE, (1, 1, -2, 0), True),
    "Pa": (_ONE, (-1, 1, -2, 0), True),
    "J": (_ONE, (2, 1, -2, 0), True),
    "bar": (Fraction(10**5), (-1, 1, -2, 0), False),
    "rad": (_ONE, (0, 0, 0, 1), True),
    "deg": (math.pi / 180.0, (0, 0, 0, 1), False),
    "°": (math.pi / 180.0, (0, 0, 0, 1), False),
    "rpm": (2.0 * math.pi / 60.0, (0, 0, -1, 1), False),
}

_PREFIXES = {
    p: Fraction(10) ** e
    for p, e in (("p", -12), ("n", -9), ("u", -6), ("µ", -6), ("μ", -6), ("m", -3),
                 ("c", -2), ("d", -1), ("k", 3), ("M", 6), ("G", 9), ("T", 12))
}  # fmt: skip

_SUPERSCRIPTS = {"¹": 1, "²": 2, "³": 3, "⁴": 4}
_NUMBER = re.compile(r"^\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")
_FACTOR = re.compile(r"^([A-Za-zµμ°]+)(?:\^?([+-]?\d+)|([¹²³⁴]))?$")


def _symbol(sym: str) -> tuple[Factor, Exponents]:
    """SI factor and exponents of one (possibly prefixed) unit symbol."""
    if sym in _UNITS:
        factor, exps, _ = _UNITS[sym]
        return factor, exps
    prefix, base = sym[:1], sym[1:]
    if prefix in _PREFIXES and base in _UNITS and _UNITS[base][2]:
        factor, exps, _ = _UNITS[base]
        return _PREFIXES[prefix] * factor, exps
    hint = _did_you_mean(sym)
    raise UnitError(f"unknown unit {sym!r}" + (f" (did you mean {hint!r}?)" if hint else ""))


# the spellings a suggestion prefers (``MM`` → ``mm``, not megametres)
_COMMON = ("um", "mm", "cm", "m", "g", "kg", "s", "ms", "Hz", "kHz", "N", "kN", "Pa",
           "kPa", "MPa", "GPa", "bar", "J", "rad", "mrad", "deg", "rpm")  # fmt: skip


def _did_you_mean(sym: str) -> str | None:
    """The known unit symbol ``sym`` was likely meant as: the same letters in another case
    (``Gpa`` → ``GPa``, common spellings first), else the closest common spelling."""
    import difflib

    known = [
        *_COMMON,
        *_UNITS,
        *(p + b for b, (_, _, ok) in _UNITS.items() if ok for p in _PREFIXES),
    ]
    same = [k for k in dict.fromkeys(known) if k.lower() == sym.lower()]
    if same:
        return same[0]
    close = difflib.get_close_matches(sym, _COMMON, n=1, cutoff=0.6)
    return close[0] if close else None


def _factor(token: str) -> tuple[Factor, Exponents]:
    """One factor like ``mm``, ``m^3``, ``s²``, ``m2``."""
    match = _FACTOR.match(token)
    if match is None:
        raise UnitError(f"cannot read unit {token!r}")
    sym, power, sup = match.groups()
    n = int(power) if power is not None else _SUPERSCRIPTS.get(sup or "", 1)
    factor, (m, kg, s, rad) = _symbol(sym)
    return factor**n, (m * n, kg * n, s * n, rad * n)


def _unit_expression(text: str) -> tuple[Factor, Exponents]:
    """SI factor and exponents of a whole unit expression (may be empty)."""
    factor: Factor = _ONE
    exps = [0, 0, 0, 0]
    for i, part in enumerate(text.replace("*", " ").replace("·", " ").split("/")):
        tokens = part.split()
        if not tokens and (i > 0 or "/" in text):
            raise UnitError(f"cannot read unit {text!r}")
        sign = 1 if i == 0 else -1
        for token in tokens:
            f, e = _factor(token)
            factor *= f**sign
            exps = [a + sign * b for a, b in zip(exps, e, strict=True)]
    return factor, (exps[0], exps[1], exps[2], exps[3])


def parse_quantity(text: str) -> tuple[float, Exponents, bool]:
    """``"55 mm"`` → (0.055, (1, 0, 0, 0), True); the flag tells whether a unit was given."""
    match = _NUMBER.match(text)
    if match is None:
        raise UnitError(f"{text!r} is not a number with an optional unit")
    number, unit = match.groups()
    _check_size(number, text)
    factor, exps = _unit_expression(unit)
    try:
        if isinstance(factor, Fraction):
            si = float(Fraction(number) * factor)
        else:
            si = float(number) * factor
    except OverflowError:
        si = math.inf
    if not math.isfinite(si):
        raise UnitError(f"{text!r} is too large (not a finite number in SI units)")
    return si, exps, bool(unit)


def _check_size(number: str, text: str) -> None:
    """Refuse, before any exact arithmetic, a mantissa of more than 40 digits or a
    decimal exponent beyond ±400 (``1e999999999`` would take minutes as a fraction)."""
    mantissa, _, exponent = number.lower().partition("e")
    if len(mantissa.replace(".", "").lstrip("+-0")) > 40:
        raise UnitError(f"{text[:60]!r}: a number of more than 40 digits")
    if exponent and (len(exponent.lstrip("+-")) > 4 or abs(int(exponent)) > 400):
        raise UnitError(f"{text[:60]!r} is out of range (decimal exponent beyond ±400)")


def describe(exps: Exponents) -> str:
    """Human name of a dimension: ``a mass (kg)`` or ``a quantity in m kg``."""
    for dim in _KNOWN:
        if dim.exponents == exps:
            article = "an" if dim.name[0] in "aeiou" else "a"
            unit = f" ({dim.si_unit})" if dim.si_unit else ""
            return f"{article} {dim.name}{unit}"
    names = ("m", "kg", "s", "rad")
    unit = " ".join(f"{n}^{e}" if e != 1 else n for n, e in zip(names, exps, strict=True) if e != 0)
    return f"a quantity in {unit}"


def to_si(value: object, dim: Dimension) -> float:
    """Convert a YAML value (number or string with units) to an SI float of dimension ``dim``.

    Plain numbers are SI, except angles, where a plain number is in degrees.
    """
    try:
        return _to_si(value, dim)
    except UnitError as exc:
        if dim == ANGLE:
            raise UnitError(f"{exc} ({ANGLE_DEFAULT})") from None
        raise


ANGLE_DEFAULT = "plain numbers are degrees; write e.g. '3.1416 rad' or '180 deg'"


def _to_si(value: object, dim: Dimension) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UnitError(f"expected a {dim.name} (number or string with units), got {value!r}")
    if isinstance(value, str):
        si, exps, has_unit = parse_quantity(value)
        if has_unit and exps != dim.exponents:
            article = "an" if dim.name[0] in "aeiou" else "a"
            want = (
                f"{article} {dim.name} ({dim.si_unit})" if dim.si_unit else describe(dim.exponents)
            )
            raise UnitError(f"expected {want}, got {value!r}, which is {describe(exps)}")
        if not has_unit and dim == ANGLE:
            si = math.radians(si)
    else:
        si = math.radians(value) if dim == ANGLE else float(value)
    if not math.isfinite(si):
        raise UnitError(f"must be a finite number, got {value!r}")
    return si
