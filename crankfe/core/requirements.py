"""Design requirements and their verdicts, as data (issue 21).

A :class:`Requirement` is what a case's ``requirements:`` section asks (a quantity, a
limit and where it applies); a :class:`Verdict` is one requirement judged on a result:
the value found, where, the margin and pass or fail.  Which result can judge which
requirement, and how, is :mod:`crankfe.api.requirements`; here are the types and the
Campbell separation, which needs only numbers.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "KINDS",
    "UNITS",
    "Requirement",
    "RequirementsReport",
    "Verdict",
    "campbell_separation",
]

#: every kind of requirement, and whether its limit is a lower ("min") or upper bound
KINDS: dict[str, str] = {
    "first_mode": "min",
    "campbell_margin": "min",
    "rms": "max",
    "bearing_force": "max",
    "runup_peak": "max",
    "static_unbalance": "max",
    "couple_unbalance": "max",
    "mass": "max",
}
#: the SI unit of each kind's value (rms and runup_peak: the response quantity's)
UNITS: dict[str, str] = {
    "first_mode": "Hz",
    "campbell_margin": "%",
    "bearing_force": "N",
    "static_unbalance": "kg m",
    "couple_unbalance": "kg m^2",
    "mass": "kg",
}


@dataclass(frozen=True)
class Requirement:
    """One requirement: ``kind`` (a key of :data:`KINDS`), its ``limit`` (SI; for a
    Campbell margin, the margin in %), and where it applies: ``response`` (an RMS
    quantity), ``component`` (y, z, radial), ``load_case`` and ``journal`` (None: all),
    ``orders`` and ``rpm`` (the engine orders and speed range of a Campbell margin;
    ``rpm`` None: the run-up's range)."""

    name: str
    kind: str
    limit: float
    response: str | None = None
    component: str = "radial"
    load_case: str | None = None
    journal: str | None = None
    orders: tuple[float, ...] = ()
    rpm: tuple[float, float] | None = None

    @property
    def sense(self) -> str:
        """ "min" (value ≥ limit passes) or "max" (value ≤ limit passes)."""
        return KINDS[self.kind]


@dataclass(frozen=True)
class Verdict:
    """A requirement judged: the ``value`` found (SI, ``unit``), ``where`` it was
    found (the worst load case, journal, mode…), the limit and the outcome."""

    name: str
    kind: str
    value: float
    limit: float
    sense: str
    unit: str
    where: str = ""

    @property
    def passed(self) -> bool:
        """Within the limit (NaN, a value not found, never passes; a Campbell margin with
        no mode to judge is infinite and passes)."""
        if np.isnan(self.value):
            return False
        return self.value >= self.limit if self.sense == "min" else self.value <= self.limit

    @property
    def margin_pct(self) -> float:
        """How far inside the limit, in % of the limit (negative: violated)."""
        if self.limit == 0.0:
            return 0.0 if self.value == 0.0 else (-np.inf if self.sense == "max" else np.inf)
        m = (self.limit - self.value) if self.sense == "max" else (self.value - self.limit)
        return float(100.0 * m / abs(self.limit))


@dataclass(frozen=True)
class RequirementsReport:
    """The verdicts of one result, in the order of the case file, and the
    requirements that this result cannot judge (``skipped``: their names)."""

    verdicts: tuple[Verdict, ...] = ()
    skipped: tuple[str, ...] = ()

    @property
    def failed(self) -> tuple[Verdict, ...]:
        return tuple(v for v in self.verdicts if not v.passed)

    @property
    def passed(self) -> bool:
        """True when every judged requirement passes (also when none was judged)."""
        return not self.failed


def campbell_separation(
    frequencies: Sequence[float] | np.ndarray, orders: Sequence[float], rpm: tuple[float, float]
) -> tuple[float, int, float]:
    """The smallest separation [%] of a natural frequency from every engine order's
    excitation band k · rpm / 60 over ``rpm`` (0 inside a band), with the mode (1-based)
    and order behind it; (inf, 0, nan) without modes or orders."""
    f = np.asarray(frequencies, dtype=float)
    best = (np.inf, 0, float("nan"))
    for k in orders:
        lo, hi = k * rpm[0] / 60.0, k * rpm[1] / 60.0
        below = np.where(f < lo, (lo - f) / lo, 0.0)
        above = np.where(f > hi, (f - hi) / hi, 0.0)
        sep = 100.0 * (below + above)
        if sep.size and float(sep.min()) < best[0]:
            i = int(sep.argmin())
            best = (float(sep[i]), i + 1, float(k))
    return best
