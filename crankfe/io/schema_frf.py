"""Case-file sections ``damping:`` and ``frf:`` (pydantic v2), and their conversion.

``damping`` → :class:`crankfe.core.dynamics.frf.Damping`; ``frf`` → :class:`FRFSettings`.
Keys, units and defaults are documented in ``docs/case-format.md`` and
``docs/frf-and-correlation.md``.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from crankfe.core.dynamics.frf import Damping
from crankfe.core.dynamics.frf_settings import Excitation, FRFSettings
from crankfe.core.model.model import DOF_NAMES

from . import units as u
from .schema_base import SIQuantity, StrictModel, core_default

__all__ = [
    "DEFAULT_LOSS_FACTOR",
    "DampingSpec",
    "Excitation",
    "FRFSettings",
    "FrfSpec",
    "damping_from_spec",
    "frf_settings_from_spec",
]

# Without a damping section: η = 0.02 (ζ ≈ 1 % at resonance).  A rule of the case format,
# not of the damping model: the core's Damping() is undamped (its fields' defaults are 0).
DEFAULT_LOSS_FACTOR = 0.02


def _quantity(dim: u.Dimension, positive: bool) -> SIQuantity:
    """An SI float of ``dim`` (> 0 if ``positive`` else ≥ 0); numbers or strings with units.

    (Independent of :mod:`crankfe.io.schema`, which imports this module.)
    """

    def parse(value: object) -> float:
        si = u.to_si(value, dim)
        if si < 0.0 or (positive and si == 0.0):
            raise ValueError(f"must be {'positive' if positive else 'non-negative'}, got {value!r}")
        return si

    unit = f" [{dim.si_unit}]" if dim.si_unit else ""
    doc = f"{dim.name}{unit}: a number or a string with units"
    schema = {"anyOf": [{"type": "number"}, {"type": "string"}], "description": doc}
    return SIQuantity(parse, schema)


class _Strict(StrictModel):
    """Unknown keys, booleans for numbers and non-finite floats are errors."""


Frequency = Annotated[float, _quantity(u.FREQUENCY, True)]
# Rayleigh α [1/s]: a number or "5 s^-1"
PerSecond = Annotated[float, _quantity(u.FREQUENCY, False)]
Seconds = Annotated[float, _quantity(u.TIME, False)]  # Rayleigh β [s]
NonNegRatio = Annotated[float, _quantity(u.DIMENSIONLESS, False)]
DIRECTIONS = DOF_NAMES  # a measured direction is a DOF of a node


class RayleighSpec(_Strict):
    """C = αM + βK: give alpha/beta, or two (frequency, ratio) anchors f1, zeta1, f2, zeta2."""

    alpha: PerSecond | None = Field(None, description="mass-proportional α [1/s]")
    beta: Seconds | None = Field(None, description="stiffness-proportional β [s]")
    f1: Frequency | None = None
    zeta1: NonNegRatio | None = None
    f2: Frequency | None = None
    zeta2: NonNegRatio | None = None

    @model_validator(mode="after")
    def _one_form(self) -> RayleighSpec:
        direct = self.alpha is not None or self.beta is not None
        anchors = (self.f1, self.zeta1, self.f2, self.zeta2)
        if direct and any(a is not None for a in anchors):
            raise ValueError("give alpha/beta or f1, zeta1, f2, zeta2, not both")
        if not direct and any(a is None for a in anchors):
            raise ValueError("give alpha and/or beta, or all four of f1, zeta1, f2, zeta2")
        if not direct and self.f1 == self.f2:
            raise ValueError("f1 and f2 must differ")
        alpha, beta = self.coefficients()
        if alpha < 0 or beta < 0:
            raise ValueError(
                f"these anchors give a negative coefficient (alpha={alpha:.4g} 1/s, "
                f"beta={beta:.4g} s): the damping would be negative between or beyond them"
            )
        return self

    def coefficients(self) -> tuple[float, float]:
        """(α, β); from anchors ζ(ω) = α/2ω + βω/2 solved at ω1, ω2 (Chopra §11.4)."""
        f1, z1, f2, z2 = self.f1, self.zeta1, self.f2, self.zeta2
        if f1 is None or z1 is None or f2 is None or z2 is None:  # the validator: all or none
            return float(self.alpha or 0.0), float(self.beta or 0.0)
        w1, w2 = 2 * math.pi * f1, 2 * math.pi * f2
        alpha = 2 * w1 * w2 * (z1 * w2 - z2 * w1) / (w2**2 - w1**2)
        beta = 2 * (z2 * w2 - z1 * w1) / (w2**2 - w1**2)
        return alpha, beta


def _ratio_ok(v: float) -> bool:
    return 0.0 <= v < 1.0


class DampingSpec(_Strict):
    """Damping; the parts add.  Without this section: loss factor 0.02 only."""

    modal_ratio: NonNegRatio | list[NonNegRatio] = Field(
        core_default(Damping, "modal_ratio"),
        description="viscous ratio ζ of every mode, or one per elastic mode (last repeats)",
    )
    rayleigh: RayleighSpec | None = None
    loss_factor: NonNegRatio = Field(
        core_default(Damping, "loss_factor"), description="structural loss factor η: K(1 + iη)"
    )
    discrete: bool = Field(
        core_default(Damping, "discrete"), description="include the bearing and mount dashpots"
    )

    @model_validator(mode="after")
    def _limits(self) -> DampingSpec:
        ratios = self.modal_ratio if isinstance(self.modal_ratio, list) else [self.modal_ratio]
        if not ratios or not all(_ratio_ok(r) for r in ratios):
            raise ValueError("modal_ratio must be in [0, 1) (a fraction of critical, not %)")
        if not 0.0 <= self.loss_factor < 2.0:
            raise ValueError("loss_factor must be in [0, 2)")
        return self


class ExcitationSpec(_Strict):
    """One excitation: a named point and a direction (ux, uy, uz, rx, ry, rz; or x, y, z)."""

    point: str = Field(min_length=1)
    direction: str = "uy"

    @model_validator(mode="after")
    def _dir(self) -> ExcitationSpec:
        if _direction(self.direction) not in DIRECTIONS:
            raise ValueError(f"direction must be one of {', '.join(DIRECTIONS)} or x, y, z")
        return self


def _direction(d: str) -> str:
    return d if d in DIRECTIONS else f"u{d}"


def _frf(name: str) -> Any:
    """The default of :class:`FRFSettings` field ``name``."""
    return core_default(FRFSettings, name)


class FrfSpec(_Strict):
    """Frequency grid, excitation, outputs and method of ``crankfe frf``."""

    f_min: Frequency = _frf("f_min")
    f_max: Frequency = _frf("f_max")
    df: Frequency | None = Field(
        _frf("df"), description=f"linear step [Hz] (default {FRFSettings.DEFAULT_DF:g} Hz)"
    )
    n_points: int | None = Field(
        _frf("n_points"), ge=2, description="number of points instead of df"
    )
    spacing: Literal["linear", "log"] = _frf("spacing")
    excitation: list[ExcitationSpec] = Field(
        default_factory=lambda: [
            ExcitationSpec(point=e.point, direction=e.direction) for e in _frf("excitation")
        ],
        min_length=1,
    )
    outputs: list[str] | None = Field(
        _frf("outputs"), description="named points (default: measurement)"
    )
    directions: list[str] = Field(default_factory=lambda: list(_frf("directions")), min_length=1)
    method: Literal["auto", "modal", "direct"] = _frf("method")
    modes_up_to: float = Field(
        _frf("modes_up_to"), gt=1.0, description="modal method: modes below this × f_max"
    )
    residual: bool = _frf("residual")

    @model_validator(mode="after")
    def _grid(self) -> FrfSpec:
        if self.f_max <= self.f_min:
            raise ValueError(f"f_max ({self.f_max:g} Hz) must exceed f_min ({self.f_min:g} Hz)")
        if self.df is not None and self.n_points is not None:
            raise ValueError("give df or n_points, not both")
        if self.spacing == "log" and self.df is not None:
            raise ValueError("log spacing takes n_points, not df")
        bad = [d for d in self.directions if _direction(d) not in DIRECTIONS]
        if bad:
            raise ValueError(f"unknown direction {bad[0]!r}; use {', '.join(DIRECTIONS)}")
        return self


def damping_from_spec(spec: DampingSpec | None) -> Damping:
    """The core :class:`Damping`; no section → loss factor :data:`DEFAULT_LOSS_FACTOR`."""
    if spec is None:
        return Damping(loss_factor=DEFAULT_LOSS_FACTOR)
    ratio = spec.modal_ratio
    modal = tuple(float(r) for r in ratio) if isinstance(ratio, list) else float(ratio)
    rayleigh = spec.rayleigh.coefficients() if spec.rayleigh is not None else None
    return Damping(modal, rayleigh, float(spec.loss_factor), bool(spec.discrete))


def frf_settings_from_spec(spec: FrfSpec | None) -> FRFSettings:
    """The converted ``frf:`` section (defaults when absent)."""
    if spec is None:
        return FRFSettings()
    return FRFSettings(
        f_min=spec.f_min,
        f_max=spec.f_max,
        df=spec.df,
        n_points=spec.n_points,
        spacing=spec.spacing,
        excitation=tuple(Excitation(e.point, _direction(e.direction)) for e in spec.excitation),
        outputs=tuple(spec.outputs) if spec.outputs is not None else None,
        directions=tuple(_direction(d) for d in spec.directions),
        method=spec.method,
        modes_up_to=spec.modes_up_to,
        residual=spec.residual,
    )
