"""The ``requirements:`` section of a case file (issue 21): limits a design must meet.

One item per requirement, told apart by its ``quantity``; each has a ``name`` (unique:
it names the JUnit test case), its limit (``min`` or ``max``, or a Campbell ``margin``)
and where it applies.  :func:`requirements_from_spec` checks the names of load cases
and journals and gives the core :class:`~crankfe.core.requirements.Requirement` list.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BeforeValidator, Field, WithJsonSchema

from crankfe.core.requirements import Requirement

from . import units as u
from .schema_base import SIQuantity, StrictModel, core_default
from .schema_loads import Speed
from .yamlsrc import Source

__all__ = ["RequirementSpec", "requirements_from_spec"]

VELOCITY = u.Dimension("velocity", (1, 0, -1, 0), "m/s")
ACCELERATION = u.Dimension("acceleration", (1, 0, -2, 0), "m/s^2")
UNBALANCE = u.Dimension("static unbalance", (1, 1, 0, 0), "kg m")
#: the dimension of each response quantity's RMS
RESPONSE_DIMENSIONS = {"displacement": u.LENGTH, "velocity": VELOCITY, "acceleration": ACCELERATION,
                       "bearing_force": u.FORCE}  # fmt: skip


def _nonneg(dim: u.Dimension) -> SIQuantity:
    def parse(value: object) -> float:
        si = u.to_si(value, dim)
        if si < 0.0:
            raise ValueError(f"must not be negative, got {value!r}")
        return si

    doc = f"{dim.name} [{dim.si_unit}], >= 0: a number or a string with units"
    return SIQuantity(
        parse, {"anyOf": [{"type": "number"}, {"type": "string"}], "description": doc}
    )


def _percent(value: object) -> float:
    text = value.strip().removesuffix("%").strip() if isinstance(value, str) else value
    si = u.to_si(text, u.DIMENSIONLESS)
    if not 0.0 <= si < 100.0:
        raise ValueError(f"must be a percentage from 0 to 100, got {value!r}")
    return si


Percent = Annotated[
    float,
    BeforeValidator(_percent),
    WithJsonSchema({"anyOf": [{"type": "number"}, {"type": "string"}],
                    "description": "a percentage: 5 or '5 %'"}),
]  # fmt: skip
Limit = Annotated[
    float | str,
    WithJsonSchema({"anyOf": [{"type": "number"}, {"type": "string"}],
                    "description": "in the unit of the response quantity: a number (SI) "
                    "or a string with units"}),
]  # fmt: skip
Response = Literal[
    "displacement", "velocity", "acceleration",
    "relative_displacement", "relative_velocity", "relative_acceleration", "bearing_force",
]  # fmt: skip
Component = Literal["y", "z", "radial"]


class _Requirement(StrictModel):
    name: str = Field(min_length=1, description="unique: names the JUnit test case")


class FirstModeReq(_Requirement):
    """The crankshaft's first elastic mode (an installed case's block modes on their mounts
    left out) at or above ``min``."""

    quantity: Literal["first_mode"]
    min: Annotated[float, _nonneg(u.FREQUENCY)]


class CampbellReq(_Requirement):
    """No natural frequency within ``margin`` % of an engine order k · rpm / 60 over
    the speed range ``rpm`` (default: the run-up's)."""

    quantity: Literal["campbell_margin"]
    margin: Percent
    orders: list[Annotated[float, Field(gt=0)]] = Field(min_length=1)
    rpm: tuple[Speed, Speed] | None = None


class RmsReq(_Requirement):
    """The RMS of ``response`` at the main journals at most ``max``, per load case and
    journal (default: every one)."""

    quantity: Literal["rms"]
    response: Response
    max: Limit
    component: Component = core_default(Requirement, "component")
    load_case: str | None = None
    journal: str | None = None


class BearingForceReq(_Requirement):
    """The RMS bearing force at most ``max`` [N], per load case and journal."""

    quantity: Literal["bearing_force"]
    max: Annotated[float, _nonneg(u.FORCE)]
    component: Component = core_default(Requirement, "component")
    load_case: str | None = None
    journal: str | None = None


class RunupPeakReq(_Requirement):
    """The run-up's peak RMS (of ``response``, default the run-up's quantity) at most ``max``."""

    quantity: Literal["runup_peak"]
    max: Limit
    response: Response | None = None
    journal: str | None = None


class StaticUnbalanceReq(_Requirement):
    quantity: Literal["static_unbalance"]
    max: Annotated[float, _nonneg(UNBALANCE)]


class CoupleUnbalanceReq(_Requirement):
    quantity: Literal["couple_unbalance"]
    max: Annotated[float, _nonneg(u.INERTIA)]


class MassReq(_Requirement):
    quantity: Literal["mass"]
    max: Annotated[float, _nonneg(u.MASS)]


RequirementSpec = Annotated[
    FirstModeReq | CampbellReq | RmsReq | BearingForceReq | RunupPeakReq
    | StaticUnbalanceReq | CoupleUnbalanceReq | MassReq,
    Field(discriminator="quantity"),
]  # fmt: skip
AnyReq = (
    FirstModeReq | CampbellReq | RmsReq | BearingForceReq | RunupPeakReq
    | StaticUnbalanceReq | CoupleUnbalanceReq | MassReq
)  # fmt: skip


def _response_limit(
    value: float | str, response: str, src: Source, at: tuple[str | int, ...]
) -> float:
    base = response.removeprefix("relative_")
    try:
        si = u.to_si(value, RESPONSE_DIMENSIONS[base])
    except ValueError as exc:
        raise src.error(at, str(exc)) from None
    if si < 0.0:
        raise src.error(at, f"must not be negative, got {value!r}")
    return si


def _one(r: AnyReq, i: int, src: Source) -> Requirement:
    at = ("requirements", i, "max")
    if isinstance(r, FirstModeReq):
        return Requirement(r.name, r.quantity, r.min)
    if isinstance(r, CampbellReq):
        return Requirement(r.name, r.quantity, r.margin, orders=tuple(r.orders), rpm=r.rpm)
    if isinstance(r, RmsReq):
        limit = _response_limit(r.max, r.response, src, at)
        return Requirement(r.name, r.quantity, limit, r.response, r.component, r.load_case,
                           r.journal)  # fmt: skip
    if isinstance(r, BearingForceReq):
        return Requirement(r.name, r.quantity, r.max, "bearing_force", r.component,
                           r.load_case, r.journal)  # fmt: skip
    if isinstance(r, RunupPeakReq):
        limit = _response_limit(r.max, r.response or "acceleration", src, at)
        return Requirement(r.name, r.quantity, limit, r.response, journal=r.journal)
    return Requirement(r.name, r.quantity, r.max)


def requirements_from_spec(
    specs: list[AnyReq], src: Source, n_journals: int, load_cases: tuple[str, ...] | None
) -> tuple[Requirement, ...]:
    """The core requirements; a duplicate name, an unknown journal or load case is a
    :class:`~crankfe.io.errors.CaseError` on its key."""
    out: list[Requirement] = []
    journals = {f"J{k + 1}" for k in range(n_journals)}
    for i, spec in enumerate(specs):
        if spec.name in {r.name for r in out}:
            raise src.error(("requirements", i, "name"), f"duplicate name {spec.name!r}")
        journal = getattr(spec, "journal", None)
        if journal is not None and journal not in journals:
            raise src.error(("requirements", i, "journal"), f"must name a main journal "
                            f"J1 … J{n_journals}, got {journal!r}")  # fmt: skip
        lc = getattr(spec, "load_case", None)
        if lc is not None and lc not in (load_cases or ()):
            known = ", ".join(load_cases or ()) or "none: the case has no load_cases"
            raise src.error(("requirements", i, "load_case"), f"unknown load case {lc!r} "
                            f"(the case's: {known})")  # fmt: skip
        out.append(_one(spec, i, src))
    return tuple(out)
