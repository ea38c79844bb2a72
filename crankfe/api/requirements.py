"""Judging a case's requirements on a result (issue 21): one code for a fresh result,
a reopened one and ``crankfe check``'s summary.

:func:`evaluate` gives a :class:`~crankfe.core.requirements.RequirementsReport`: a
verdict for each requirement the subject holds the numbers of, and the names of the
others (a modal result cannot judge an RMS limit).  What judges what:

* ``first_mode``, ``campbell_margin``: any result with modes (modal, FRF, firing, run,
  run-up); a Campbell margin without ``rpm`` only a run-up (its speed range);
* ``rms``, ``bearing_force``: firing and run results (the RMS table);
* ``runup_peak``: run-up results;
* ``mass``: ``check`` and every result with a model;
* ``static_unbalance``, ``couple_unbalance``: ``check``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from crankfe.core.requirements import (
    UNITS,
    Requirement,
    RequirementsReport,
    Verdict,
    campbell_separation,
)

from .check import CaseSummary
from .results import FiringResults, ModelResult, Result, RunupResults

if TYPE_CHECKING:
    from crankfe.core.dynamics.ranking import RmsTable

__all__ = ["evaluate", "judged"]

Subject = Result | CaseSummary
R = TypeVar("R", bound=Result)


def _verdict(r: Requirement, value: float, unit: str, where: str = "") -> Verdict:
    return Verdict(r.name, r.kind, float(value), r.limit, r.sense, unit, where)


def _first_mode(r: Requirement, s: Subject) -> Verdict | None:
    """The crankshaft's first elastic mode (an installed case's block modes left out)."""
    if not isinstance(s, ModelResult):
        return None
    first = s.modes.first_crank_mode()
    if first is None:
        return _verdict(r, float("nan"), "Hz", "no elastic mode of the crank")
    k, f = first
    where = f"mode {k + 1}, {s.families[k]}"
    if k:
        where += f" (modes 1–{k}: the block on its mounts)" if k > 1 else " (mode 1: the block)"
    return _verdict(r, f, "Hz", where)


def _campbell(r: Requirement, s: Subject) -> Verdict | None:
    if not isinstance(s, ModelResult):
        return None
    rpm = r.rpm
    if rpm is None and isinstance(s, RunupResults):
        rpm = (float(s.runup.rpm[0]), float(s.runup.rpm[-1]))
    if rpm is None:
        return None
    sep, mode, order = campbell_separation(s.frequencies, r.orders, rpm)
    if mode == 0:
        return _verdict(r, sep, "%", f"no elastic mode in the result, {rpm[0]:g}–{rpm[1]:g} rpm")
    f = s.frequencies[mode - 1]
    where = f"mode {mode} ({f:.1f} Hz), order {order:g}, {rpm[0]:g}–{rpm[1]:g} rpm"
    return _verdict(r, sep, "%", where)


def _cells(t: RmsTable, r: Requirement) -> tuple[np.ndarray, list[str], list[str]] | None:
    if r.response not in t.quantities:
        return None
    a = np.asarray(t.values(r.response, r.component))
    lcs = [lc for lc in t.load_cases if r.load_case in (None, lc)]
    js = [j for j in t.journals if r.journal in (None, j)]
    rows = [t.load_cases.index(lc) for lc in lcs]
    cols = [t.journals.index(j) for j in js]
    return a[np.ix_(rows, cols)], lcs, js


def _rms(r: Requirement, s: Subject) -> Verdict | None:
    if not isinstance(s, FiringResults) or r.response is None:
        return None
    from crankfe.core.dynamics.quantities import UNITS as RESPONSE_UNITS

    cells = _cells(s.table, r)
    if cells is None:
        return None
    a, lcs, js = cells
    i, j = np.unravel_index(int(np.argmax(a)), a.shape)
    unit = RESPONSE_UNITS[r.response]
    return _verdict(r, float(a[i, j]), unit, f"{lcs[i]} {js[j]} ({r.component})")


def _runup_peak(r: Requirement, s: Subject) -> Verdict | None:
    if not isinstance(s, RunupResults):
        return None
    from crankfe.core.dynamics.quantities import UNITS as RESPONSE_UNITS

    u = s.runup
    q = r.response or u.quantity
    if q not in u.quantities:
        return None
    t = np.asarray(u.table(q))  # (speed, journal), radial
    cols = [k for k, j in enumerate(u.journals) if r.journal in (None, j)]
    sub = t[:, cols]
    i, j = np.unravel_index(int(np.argmax(sub)), sub.shape)
    return _verdict(r, float(sub[i, j]), RESPONSE_UNITS[q],
                    f"{u.journals[cols[j]]} at {u.rpm[i]:g} rpm ({q})")  # fmt: skip


def _mass(r: Requirement, s: Subject) -> Verdict | None:
    if isinstance(s, CaseSummary):
        return _verdict(r, s.mass_properties.mass, "kg")
    if isinstance(s, ModelResult):
        return _verdict(r, s.summary.mass, "kg")
    return None


def _unbalance(r: Requirement, s: Subject) -> Verdict | None:
    if not isinstance(s, CaseSummary):
        return None
    value = s.static_unbalance if r.kind == "static_unbalance" else s.couple_unbalance
    return _verdict(r, abs(value), UNITS[r.kind])


JUDGES: dict[str, Callable[[Requirement, Subject], Verdict | None]] = {
    "first_mode": _first_mode,
    "campbell_margin": _campbell,
    "rms": _rms,
    "bearing_force": _rms,
    "runup_peak": _runup_peak,
    "mass": _mass,
    "static_unbalance": _unbalance,
    "couple_unbalance": _unbalance,
}


def evaluate(requirements: Sequence[Requirement], subject: Subject) -> RequirementsReport:
    """The verdicts of ``requirements`` on ``subject`` (a result, fresh or reopened, or
    a :class:`~crankfe.api.check.CaseSummary`), and the names of those it cannot judge."""
    verdicts: list[Verdict] = []
    skipped: list[str] = []
    for r in requirements:
        v = JUDGES[r.kind](r, subject)
        if v is None:
            skipped.append(r.name)
        else:
            verdicts.append(v)
    return RequirementsReport(tuple(verdicts), tuple(skipped))


def judged(result: R, requirements: Sequence[Requirement]) -> R:
    """``result`` carrying the verdicts of ``requirements`` (saved under
    ``/requirements``); unchanged when there are none."""
    if not requirements:
        return result
    return replace(result, requirements=evaluate(requirements, result))
