"""A cylinder-pressure trace read and judged before it excites anything: from
``pressure_trace`` (inline) or ``pressure_file`` (a CSV side file), every problem one
line naming the trace's own line.

Plausibility (docs/case-format.md, "Pressure traces"):

* the crank angles increase and the trace covers the engine cycle the case declares
  (``strokes: 4``, the default: 720°): the gap where the cycle wraps round (from the last
  angle to the first + 720°) is no wider than the widest step inside the trace — a
  0…360° trace of a four-stroke engine is refused, not interpolated across the gap;
* every pressure is a finite, non-negative *absolute* pressure;
* no single point is far from its neighbours (:data:`SPIKE_FACTOR`): a corrupt sample is
  an error, not something to scale to ``gas_pressure``;
* the trace's peak lies within :data:`PEAK_RANGE` (1–300 bar: a motored engine's
  compression reaches ~15 bar, a heavy diesel's firing peak ~250 bar) — outside it, a unit
  slip (``pressure_unit``, or plain numbers, which are Pa).
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import CaseError

if TYPE_CHECKING:
    from .schema_loads import HarmonicSpec
    from .yamlsrc import KeyPath, Source

__all__ = ["CYCLE_DEG", "PEAK_RANGE", "SPIKE_FACTOR", "SPIKE_MIN_SAMPLES", "read_trace",
           "trace_problem"]  # fmt: skip

CYCLE_DEG = {4: 720.0}  # strokes → degrees of crank angle per working cycle
PEAK_RANGE = (1e5, 3e7)  # [Pa]: 1 … 300 bar
SPIKE_FACTOR = 5.0  # a spike jumps from both neighbours by > this × the widest other step
SPIKE_MIN_SAMPLES = 8  # fewer samples cannot tell a spike from a coarse peak
UNITS = {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6}

Problem = tuple[int | None, str, str]  # (sample index or None: the whole trace, column, what)


def _bar(p: float) -> str:
    return f"{p / 1e5:.4g} bar"


def _coverage(angles: list[float], cycle: float) -> str | None:
    """The cycle covered, else what is missing (angles already increasing)."""
    steps = [b - a for a, b in itertools.pairwise(angles)]
    span = angles[-1] - angles[0]
    if span > cycle:
        return f"the crank angles span {span:g} degrees, more than the {cycle:g}-degree cycle"
    wrap = angles[0] + cycle - angles[-1]
    if wrap > max(steps) * (1 + 1e-9):
        return (f"the trace covers {angles[0]:g}…{angles[-1]:g} degrees of the {cycle:g}-degree "
                f"cycle (a gap of {wrap:g} degrees where it wraps round, its widest step "
                f"{max(steps):g}): give the whole cycle")  # fmt: skip
    return None


def _spike(p: list[float]) -> Problem | None:
    """A sample that jumps away from both (cyclic) neighbours, the same way, by more than
    :data:`SPIKE_FACTOR` × the widest step between the other samples."""
    n = len(p)
    if n < SPIKE_MIN_SAMPLES:
        return None
    steps = [abs(p[(k + 1) % n] - p[k]) for k in range(n)]  # step k: sample k → k + 1
    top = sorted(range(n), key=steps.__getitem__)[-3:]
    for i in range(n):
        up, down = p[i] - p[i - 1], p[i] - p[(i + 1) % n]
        if up * down <= 0.0:
            continue
        skip = ((i - 1) % n, i)  # the two steps that touch sample i
        others = max((steps[k] for k in top if k not in skip), default=0.0)
        if min(abs(up), abs(down)) > SPIKE_FACTOR * others:
            return i, "pressure", (
                f"{_bar(p[i])} is a single point far from its neighbours ({_bar(p[i - 1])} "
                f"and {_bar(p[(i + 1) % n])}; the widest step elsewhere is {_bar(others)}): "
                "a corrupt sample?")  # fmt: skip
    return None


def trace_problem(
    angles: list[float], pressure: list[float], strokes: int, unit: str
) -> Problem | None:
    """The first implausibility of a trace (θ [deg], p [Pa]), else None; ``unit``: how the
    pressures were given ("Pa" … "MPa"; "SI": plain numbers or strings with units)."""
    shown = "Pa" if unit == "SI" else unit
    for i, v in enumerate(pressure):
        if not v >= 0.0:  # also NaN
            return i, "pressure", (
                f"{v / UNITS.get(shown, 1.0):g} {shown}: must be a finite, non-negative "
                "absolute pressure (a gauge trace: add the ambient 1.013 bar)")  # fmt: skip
    for i, (a, b) in enumerate(itertools.pairwise(angles)):
        if not b > a:
            return i + 1, "angle", f"crank angle {b:g} does not increase (after {a:g}; degrees)"
    spike = _spike(pressure)
    if spike is not None:
        return spike
    k = max(range(len(pressure)), key=pressure.__getitem__)
    lo, hi = PEAK_RANGE
    if not lo <= pressure[k] <= hi:
        return k, "pressure", (
            f"the trace's peak {_bar(pressure[k])} lies outside the plausible {_bar(lo)}…"
            f"{_bar(hi)} of a cylinder pressure: {_unit_hint(unit, pressure[k])}")  # fmt: skip
    problem = _coverage(angles, CYCLE_DEG[strokes])
    return None if problem is None else (None, "(file)", problem)


def _unit_hint(unit: str, peak: float) -> str:
    """What to check: plain numbers, or the ``pressure_unit`` that would make ``peak``
    (read in ``unit``) plausible — of those, the nearest a typical 60 bar."""
    if unit == "SI":
        return "plain numbers are Pa; write e.g. '60 bar'"
    number = peak / UNITS[unit]
    lo, hi = PEAK_RANGE
    fits = [u for u, f in UNITS.items() if lo <= number * f <= hi]
    best = min(fits, key=lambda u: abs(math.log(number * UNITS[u] / 60e5)), default=None)
    return f"did you mean pressure_unit: {best}?" if best else f"check pressure_unit ({unit})"


def _is_number(text: str) -> bool:
    """True for a CSV cell holding a number (header and comment lines are skipped)."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_file(path: Path, unit: float) -> tuple[list[float], list[float], list[int]]:
    """(crank angles [deg], pressures [Pa], line numbers) of a pressure CSV; a first cell
    that is no number marks a header or comment line; errors ``file:line: column: what``."""
    from .sidefile import number, read_rows

    angles, pressure, lines = [], [], []
    for line, cells in read_rows(path):
        if not _is_number(cells[0]):
            continue
        if len(cells) < 2:
            raise CaseError(str(path), line, "(row)", "expected two columns: angle, pressure")
        angles.append(number(path, line, "angle", cells[0]))
        pressure.append(number(path, line, "pressure", cells[1]) * unit)
        lines.append(line)
    if len(angles) < 4:
        raise CaseError(str(path), 0, "(file)", f"{len(angles)} numeric rows (angle, pressure): "
                        "a pressure trace needs at least 4")  # fmt: skip
    return angles, pressure, lines


def read_trace(
    h: HarmonicSpec, base: Path, src: Source
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(θ [deg], p [Pa]) of a harmonic excitation's trace, read and judged; a problem is
    one line at the case key (a file's: ``key: p.csv:12: pressure: what``)."""
    from .sidefile import side_error

    exc_key: KeyPath = ("load_cases", "excitation")
    if h.strokes not in CYCLE_DEG:
        raise src.error((*exc_key, "strokes"), f"{h.strokes}: only four-stroke engines are "
                        "modelled (strokes: 4, a 720-degree cycle; the default)")  # fmt: skip
    if h.pressure_file is not None:
        key: KeyPath = (*exc_key, "pressure_file")
        try:
            angles, pressure, lines = _read_file(base / h.pressure_file, UNITS[h.pressure_unit])
            problem = trace_problem(angles, pressure, h.strokes, h.pressure_unit)
            if problem is not None:
                i, column, message = problem
                raise CaseError(h.pressure_file, 0 if i is None else lines[i], column, message)
        except CaseError as err:
            raise side_error(src, key, h.pressure_file, err) from None
    else:
        assert h.pressure_trace is not None  # HarmonicSpec's validator: one of the two
        angles = [a for a, _ in h.pressure_trace]
        pressure = [p for _, p in h.pressure_trace]
        problem = trace_problem(angles, pressure, h.strokes, "SI")
        if problem is not None:
            i, _, message = problem
            raise src.error((*exc_key, "pressure_trace", *(() if i is None else (i,))), message)
    return tuple(angles), tuple(pressure)
