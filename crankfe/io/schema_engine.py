"""Case-file section ``engine:`` (pydantic v2): the layout (inline or V with its bank
angle, split pins), the sense of rotation; and the check of a harmonic excitation's
firing order or phases against the throws (:mod:`crankfe.core.dynamics.firing`).  Keys
are documented in ``docs/case-format.md`` and ``docs/firing-and-sweep.md``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import model_validator

from crankfe.core.dynamics import firing as fo
from crankfe.core.geometry.geometry import Crankshaft

from . import units as u
from .schema_base import SIQuantity, StrictModel, core_default

if TYPE_CHECKING:
    from crankfe.core.dynamics.loads import HarmonicExcitation, RandomSpectrum

    from .yamlsrc import Source

__all__ = ["ROTATION_SENSE", "EngineSpec", "FlyingWebSpec", "check_firing"]

#: the ``rotation`` key's words → the sense s of crankfe.core.dynamics.firing
Rotation = Literal["clockwise", "counterclockwise"]
ROTATION_SENSE: dict[Rotation, int] = {"clockwise": 1, "counterclockwise": -1}
_ROTATION_WORD: dict[int, Rotation] = {v: k for k, v in ROTATION_SENSE.items()}


def _si(dim: u.Dimension, positive: bool = False) -> SIQuantity:
    def parse(value: object) -> float:
        si = u.to_si(value, dim)
        if positive and si <= 0.0:
            raise ValueError(f"must be positive, got {value!r}")
        return si

    doc = f"{dim.name} [{dim.si_unit}]: a number or a string with units"
    if dim == u.ANGLE:
        doc += f" ({u.ANGLE_DEFAULT})"
    return SIQuantity(parse, {"anyOf": [{"type": "number"}, {"type": "string"}],
                              "description": doc})  # fmt: skip


Angle = Annotated[float, _si(u.ANGLE)]
PosLength = Annotated[float, _si(u.LENGTH, positive=True)]


class FlyingWebSpec(StrictModel):
    """The flying web of a split pin: thickness along the axis, width (default: the pin
    diameter)."""

    thickness: PosLength
    width: PosLength | None = None


class EngineSpec(StrictModel):
    """The engine layout: inline (one cylinder per throw) or V (two per throw, on one
    pin or on two half-pins ``split_angle`` apart joined by a flying web); the sense of
    rotation seen from the front (the pulley end): clockwise turns from +y towards +z."""

    layout: Literal["inline", "V"] = "inline"
    bank_angle: Angle | None = None
    split_angle: Angle | None = None
    flying_web: FlyingWebSpec | None = None
    rotation: Rotation = _ROTATION_WORD[core_default(Crankshaft, "rotation")]

    @model_validator(mode="after")
    def _bank(self) -> EngineSpec:
        if self.layout == "inline" and self.bank_angle is not None:
            raise ValueError("bank_angle is for layout: V")
        if self.layout == "V" and self.bank_angle is None:
            raise ValueError("layout V needs bank_angle (e.g. 90 deg)")
        if self.bank_angle is not None and not 0.0 <= self.bank_angle < math.pi:
            raise ValueError("bank_angle must be in [0, 180) degrees")
        if self.split_angle is not None and self.layout != "V":
            raise ValueError("split_angle is for layout: V (two half-pins per throw)")
        if self.split_angle is not None and not 0.0 < abs(self.split_angle) < math.pi:
            raise ValueError("split_angle must lie between -180 and 180 degrees, not 0")
        if (self.split_angle is None) != (self.flying_web is None):
            raise ValueError("split pins need both split_angle and flying_web {thickness}")
        return self

    @property
    def sense(self) -> int:
        """+1 clockwise seen from the front (+y towards +z), −1 counterclockwise."""
        return ROTATION_SENSE[self.rotation]


def check_firing(
    exc: RandomSpectrum | HarmonicExcitation,
    throw_angles: tuple[float, ...],
    bank_angle: float | None,
    src: Source,
    split_angle: float = 0.0,
    rotation: int = 1,
) -> None:
    """A harmonic excitation's firing order or phases against the throws (and banks):
    a CaseError at the key the user wrote (the excitation itself when the default order
    is to be derived and none fits)."""
    if getattr(exc, "crank_angle", None) is None:  # random excitation: no firing
        return
    try:
        fo.firing_phases(exc, throw_angles, bank_angle, split_angle, rotation)
    except fo.LoadError as err:
        written = getattr(exc, err.key, None) is not None
        key = ("load_cases", "excitation", err.key) if written else ("load_cases", "excitation")
        raise src.error(key, err.message) from None
