"""Comparing two results of the same kind (``crankfe diff``, issue 21): did a design
revision move a number by more than a tolerance?

:func:`compare` pairs what both results hold and lists each pair as a :class:`Change`:

* modes paired by MAC (greedy, largest first) when both models have the same DOFs,
  else by order (noted), with their frequency shifts;
* RMS of the ranking quantity per load case and journal (firing, run);
* the run-up's peak and its critical speeds, paired by mode and order;
* a sweep's RMS per variant, and its best variant (a different one is a change beyond
  any tolerance);
* a correlation's paired test modes (by test mode number): the FE frequency, its error
  to the test and the MAC; a test mode paired with another FE mode is noted;
* an update's parameter values, and the pairs after updating as a correlation's.

Fresh and reopened results compare by the same code; ``crankfe diff`` reopens both.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .results import (
    CorrelationResults,
    FiringResults,
    ModelResult,
    PairTable,
    Result,
    RunupResults,
    SweepResults,
    UpdateResults,
)

__all__ = ["COMPARED", "Change", "Diff", "DiffError", "compare", "parse_rtol"]

#: the kinds of result :func:`compare` compares
COMPARED = ("modal", "frf", "firing", "run", "runup", "sweep", "correlation", "update")
MAC_PAIRED = 0.5  # below: a pair noted as weak (the shapes may have changed character)


class DiffError(ValueError):
    """Two results that cannot be compared (different kinds, or a kind not compared)."""


@dataclass(frozen=True)
class Change:
    """One number in both results: what it is, its values in A and B, its unit; a
    ``flag`` change (a different best variant) has no values and is always beyond; a
    ``points`` change (a number that is itself a percentage, such as a frequency error
    to the test) changes by B − A percentage points, not relative to A."""

    what: str
    a: float
    b: float
    unit: str = ""
    flag: bool = False
    points: bool = False

    @property
    def change_pct(self) -> float:
        """(B − A) / |A| in %, or B − A for ``points``; 0 when both are equal."""
        if self.a == self.b:
            return 0.0
        if self.points:
            return self.b - self.a
        return math.inf if self.a == 0.0 else 100.0 * (self.b - self.a) / abs(self.a)

    def beyond(self, rtol: float) -> bool:
        """Whether the change exceeds ``rtol`` (a fraction: 0.01 is 1 %, or 1 point)."""
        return self.flag or not abs(self.change_pct) <= 100.0 * rtol


@dataclass(frozen=True)
class Diff:
    """The comparison of A and B: their kind, the changes and notes (unpaired modes,
    journals in one result only, how modes were paired)."""

    kind: str
    changes: tuple[Change, ...]
    notes: tuple[str, ...] = ()

    def beyond(self, rtol: float) -> tuple[Change, ...]:
        return tuple(c for c in self.changes if c.beyond(rtol))

    def as_dict(self, rtol: float, a: str, b: str) -> dict[str, Any]:
        """The ``crankfe-diff/1`` JSON document (docs/ci.md)."""
        num = lambda x: float(x) if math.isfinite(x) else None  # noqa: E731
        rows = [{"what": c.what, "a": num(c.a), "b": num(c.b), "unit": c.unit,
                 "change_pct": num(c.change_pct), "beyond": c.beyond(rtol)}
                for c in self.changes]  # fmt: skip
        within = not self.beyond(rtol)
        return {"schema": "crankfe-diff/1", "kind": self.kind, "a": a, "b": b, "rtol": rtol,
                "within": within, "changes": rows, "notes": list(self.notes)}  # fmt: skip

    def markdown(self, rtol: float, a: str, b: str) -> str:
        """The comparison as Markdown: every change, those beyond ``rtol`` in bold."""
        n = len(self.beyond(rtol))
        lines = [f"### crankfe diff ({self.kind}): {a} → {b}, rtol {100 * rtol:g} %", "",
                 "| quantity | A | B | change % | |", "|---|---:|---:|---:|---|"]  # fmt: skip
        for c in self.changes:
            unit = f" {c.unit}" if c.unit else ""
            va, vb = ("-", "-") if c.flag else (f"{c.a:.6g}{unit}", f"{c.b:.6g}{unit}")
            pct = "-" if c.flag else f"{c.change_pct:+.3g}"
            lines.append(f"| {c.what} | {va} | {vb} | {pct} | "
                         f"{'**beyond**' if c.beyond(rtol) else ''} |")  # fmt: skip
        lines += ["", *(f"- {note}" for note in self.notes), *([""] if self.notes else [])]
        verdict = "within the tolerance" if not n else f"{n} of {len(self.changes)} beyond"
        lines.append(f"{len(self.changes)} numbers compared: {verdict}.")
        return "\n".join(lines) + "\n"


def parse_rtol(text: str) -> float:
    """``1%``, ``0.5 %`` or a fraction ``0.01`` → a fraction (ValueError if not ≥ 0)."""
    t = text.strip()
    value = float(t.removesuffix("%").strip()) / 100.0 if t.endswith("%") else float(t)
    if not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f"must be a tolerance >= 0 (1% or 0.01), got {text!r}")
    return value


def _pairs(a: ModelResult, b: ModelResult) -> tuple[list[tuple[int, int, float]], str]:
    """(mode of A, mode of B, MAC) pairs, and how they were paired."""
    sa, sb = np.asarray(a.modes.shapes), np.asarray(b.modes.shapes)
    n = min(sa.shape[1], sb.shape[1])
    if sa.shape[0] != sb.shape[0]:
        return [(k, k, math.nan) for k in range(n)], "models of different DOFs: modes by order"
    from crankfe.studies.correlate import mac_matrix

    mac = mac_matrix(sa, sb)
    pairs, used_a, used_b = [], set(), set()
    for flat in np.argsort(-mac, axis=None):
        i, j = np.unravel_index(int(flat), mac.shape)
        if i not in used_a and j not in used_b:
            pairs.append((int(i), int(j), float(mac[i, j])))
            used_a.add(i)
            used_b.add(j)
    return sorted(pairs), "modes paired by MAC"


def _modes(a: ModelResult, b: ModelResult) -> tuple[list[Change], list[str]]:
    pairs, how = _pairs(a, b)
    fa, fb = a.frequencies, b.frequencies
    out, notes = [], [how]
    for i, j, mac in pairs:
        m = "" if math.isnan(mac) else f", MAC {mac:.3f}"
        out.append(Change(f"mode {i + 1}→{j + 1} ({a.families[i]}{m}) f", fa[i], fb[j], "Hz"))
        if mac < MAC_PAIRED:
            notes.append(f"mode {i + 1} of A and {j + 1} of B pair weakly (MAC {mac:.2f})")
    if fa.size != fb.size:
        notes.append(f"A has {fa.size} modes, B {fb.size}: the unpaired ones are not compared")
    return out, notes


def _rms(a: FiringResults, b: FiringResults) -> tuple[list[Change], list[str]]:
    from crankfe.core.dynamics.quantities import UNITS

    q = a.table.quantity
    if q not in b.table.quantities:
        return [], [f"B has no RMS {q}"]
    ta, tb = a.table, b.table
    va, vb = ta.values(q), tb.values(q)
    out = []
    for lc in (lc for lc in ta.load_cases if lc in tb.load_cases):
        for j in (j for j in ta.journals if j in tb.journals):
            x = va[ta.load_cases.index(lc), ta.journals.index(j)]
            y = vb[tb.load_cases.index(lc), tb.journals.index(j)]
            out.append(Change(f"RMS {q} {lc} {j}", float(x), float(y), UNITS[q]))
    return out, []


def _runup(a: RunupResults, b: RunupResults) -> tuple[list[Change], list[str]]:
    from crankfe.core.dynamics.quantities import UNITS

    (ja, ra, pa), (jb, rb, pb) = a.peak(), b.peak()
    q = a.runup.quantity
    out = [Change(f"run-up peak RMS {q}", pa, pb, UNITS[q]), Change("run-up peak rpm", ra, rb)]
    notes = [] if ja == jb else [f"the peak moved from {ja} to {jb}"]
    crit_b = {(c.mode, c.order): c for c in b.runup.critical}
    for c in a.runup.critical:
        other = crit_b.get((c.mode, c.order))
        if other is None:
            notes.append(f"critical speed order {c.order:g} × mode {c.mode}: not in B's range")
        else:
            name = f"critical speed order {c.order:g} × mode {c.mode}"
            out.append(Change(name, c.rpm, other.rpm, "rpm"))
    return out, notes


def _sweep(a: SweepResults, b: SweepResults) -> tuple[list[Change], list[str]]:
    rows_b = {r.name: r for r in b.sweep.rows}
    out = []
    for r in a.sweep.rows:
        other = rows_b.get(r.name)
        if other is not None and r.ok and other.ok:
            out.append(Change(f"variant {r.name} RMS", r.rms, other.rms, a.sweep.unit))
    best_a, best_b = a.sweep.best, b.sweep.best
    name_a = "none" if best_a is None else best_a.name
    name_b = "none" if best_b is None else best_b.name
    if name_a != name_b:
        out.append(Change(f"best variant {name_a} → {name_b}", math.nan, math.nan, flag=True))
    ranks_a = [row.variant.name for row in a.ranking() if row.rank is not None]
    ranks_b = [row.variant.name for row in b.ranking() if row.rank is not None]
    return out, [] if ranks_a == ranks_b else ["the ranking order changed"]


def _paired(a: PairTable, b: PairTable, label: str = "") -> tuple[list[Change], list[str]]:
    """Changes of the test modes paired in both tables, matched by test mode number:
    the FE frequency [Hz], the frequency error to the test [points of %], the MAC."""
    rows_b = {int(t): k for k, t in enumerate(b.test_mode)}
    out, notes = [], []
    for i, t in enumerate(int(t) for t in a.test_mode):
        j = rows_b.get(t)
        if j is None:
            notes.append(f"{label}test mode {t}: paired in A only")
            continue
        what = f"{label}test mode {t} ({a.family[i]})"
        if a.sim_mode[i] != b.sim_mode[j]:
            notes.append(f"{what}: FE mode {a.sim_mode[i]} in A, {b.sim_mode[j]} in B")
        if a.test_hz[i] != b.test_hz[j]:
            notes.append(f"{what}: the test frequency differs ({a.test_hz[i]:.6g} → "
                         f"{b.test_hz[j]:.6g} Hz): different test data")  # fmt: skip
        out.append(Change(f"{what} FE f", float(a.sim_hz[i]), float(b.sim_hz[j]), "Hz"))
        ea, eb = float(a.error_pct[i]), float(b.error_pct[j])
        out.append(Change(f"{what} error to test", ea, eb, "%", points=True))
        if not (math.isnan(a.mac[i]) or math.isnan(b.mac[j])):
            out.append(Change(f"{what} MAC", float(a.mac[i]), float(b.mac[j])))
    notes += [f"{label}test mode {int(t)}: paired in B only"
              for t in b.test_mode if int(t) not in set(int(x) for x in a.test_mode)]  # fmt: skip
    return out, notes


def _update(a: UpdateResults, b: UpdateResults) -> tuple[list[Change], list[str]]:
    out, notes = [], []
    values_b = dict(zip(b.parameters, b.values, strict=True))
    for name, value in zip(a.parameters, a.values, strict=True):
        if name in values_b:
            out.append(Change(f"parameter {name}", float(value), float(values_b[name])))
        else:
            notes.append(f"parameter {name}: updated in A only")
    c, n = _paired(a.after, b.after, "after update: ")
    return out + c, notes + n


#: what each type of result adds to a comparison (a run is a model and a firing result)
_COMPARERS: tuple[tuple[type, Callable[[Any, Any], tuple[list[Change], list[str]]]], ...] = (
    (ModelResult, _modes),
    (FiringResults, _rms),
    (RunupResults, _runup),
    (SweepResults, _sweep),
    (CorrelationResults, lambda a, b: _paired(a.pairs, b.pairs)),
    (UpdateResults, _update),
)


def compare(a: Result, b: Result) -> Diff:
    """The changes from ``a`` to ``b`` (:class:`DiffError` unless both are of one kind
    in :data:`COMPARED`)."""
    if a.kind != b.kind:
        raise DiffError(f"results of different kinds: {a.kind} and {b.kind}")
    if a.kind not in COMPARED:
        raise DiffError(f"{a.kind} results are not compared (diff compares "
                        f"{', '.join(COMPARED)})")  # fmt: skip
    changes: list[Change] = []
    notes: list[str] = []
    for kind, comparer in _COMPARERS:
        if isinstance(a, kind) and isinstance(b, kind):
            c, n = comparer(a, b)
            changes, notes = changes + c, notes + n
    return Diff(a.kind, tuple(changes), tuple(notes))
