"""Side files and the pressure trace (issue 25, deliverables 1 and 2): every problem of a
pressure file is one line at the case key that names it, then the side file with its own
line; an implausible trace (half a cycle, a spike, a peak out of range) is refused.

References: the line numbers are found independently, by searching the texts written here;
the bundled trace (cases/i4_pressure_trace.csv, 1° steps over 0…719°) is the plausible one.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from crankfe.io.case import load_case
from crankfe.io.errors import CaseError
from crankfe.io.trace_check import PEAK_RANGE, trace_problem

ROOT = Path(__file__).resolve().parent.parent
RUNUP = (ROOT / "cases" / "i4_runup.yaml").read_text(encoding="utf-8")
TRACE = (ROOT / "cases" / "i4_pressure_trace.csv").read_text(encoding="utf-8").splitlines()
KEY = "load_cases.excitation.pressure_file"


def _line_of(text: str, needle: str) -> int:
    """1-based line of the first line of ``text`` containing ``needle``."""
    return next(i for i, t in enumerate(text.splitlines(), 1) if needle in t)


def _load(tmp_path: Path, trace: list[str] | None, name: str = "p.csv", edit: str = "") -> str:
    """The error line of the run-up case with its pressure file ``name`` (None: absent)."""
    text = RUNUP.replace("pressure_file: i4_pressure_trace.csv", f"pressure_file: {name}")
    text = text.replace("pressure_unit: bar", f"pressure_unit: bar{edit}")
    (tmp_path / "case.yaml").write_text(text, encoding="utf-8")
    if trace is not None:
        (tmp_path / name).write_text("\n".join(trace) + "\n", encoding="utf-8")
    with pytest.raises(CaseError) as err:
        load_case(tmp_path / "case.yaml")
    return str(err.value)


def _at(tmp_path: Path) -> str:
    """``case.yaml:LINE: load_cases.excitation.pressure_file`` of the file written."""
    text = (tmp_path / "case.yaml").read_text(encoding="utf-8")
    return f"{tmp_path / 'case.yaml'}:{_line_of(text, 'pressure_file:')}: {KEY}"


def test_a_missing_pressure_file_names_the_case_key_that_asked_for_it(tmp_path: Path) -> None:
    """The issue's example: ``case.yaml:71: load_cases.excitation.pressure_file:
    nowhere.csv: no such file`` (was ``nowhere.csv:0: (file): no such file``)."""
    msg = _load(tmp_path, None, "nowhere.csv")
    assert msg == f"{_at(tmp_path)}: nowhere.csv: no such file"
    assert ":0:" not in msg


def test_a_directory_as_pressure_file_names_the_key(tmp_path: Path) -> None:
    """``pressure_file: .`` (was ``.:0: (file): is a directory, not a file``)."""
    assert _load(tmp_path, None, ".") == f"{_at(tmp_path)}: .: is a directory, not a file"


def test_a_bad_row_names_the_key_then_the_side_file_line(tmp_path: Path) -> None:
    """A text cell on the trace's 101st data row: the case key, then ``p.csv:LINE:``."""
    rows = list(TRACE)
    k = next(i for i, r in enumerate(rows) if r.startswith("100,"))
    rows[k] = "100,x"
    msg = _load(tmp_path, rows)
    assert msg.startswith(f"{_at(tmp_path)}: p.csv:{k + 1}: pressure: expected a number")


def test_the_bundled_trace_is_plausible() -> None:
    """The bundled run-up case loads: its trace passes every check (0…719°, peak 23.6 bar)."""
    exc = load_case(ROOT / "cases" / "i4_runup.yaml").load_cases.excitation
    assert exc.crank_angle[0] == 0.0 and exc.crank_angle[-1] == 719.0
    assert max(exc.pressure) == pytest.approx(23.6128e5)


def test_half_a_four_stroke_cycle_is_refused(tmp_path: Path) -> None:
    """The issue's 0–360° trace of a four-stroke case (it ran, J1 peak 65 against 84 m/s²):
    the gap where the cycle wraps (361°) is wider than its widest step (1°)."""
    rows = [r for r in TRACE if not r[:1].isdigit() or float(r.split(",")[0]) < 360]
    msg = _load(tmp_path, rows)
    assert msg == (f"{_at(tmp_path)}: p.csv: the trace covers 0…359 degrees of the "
                   "720-degree cycle (a gap of 361 degrees where it wraps round, its widest "
                   "step 1): give the whole cycle")  # fmt: skip


def test_one_corrupt_point_is_an_error_at_its_line(tmp_path: Path) -> None:
    """1e300 bar at one sample (was scaled to the 60 bar peak, exit 0): a spike, at its line."""
    rows = list(TRACE)
    k = next(i for i, r in enumerate(rows) if r.startswith("200,"))
    rows[k] = "200,1e300"
    msg = _load(tmp_path, rows)
    assert msg.startswith(f"{_at(tmp_path)}: p.csv:{k + 1}: pressure: 1e+300 bar is a single "
                          "point far from its neighbours")  # fmt: skip


def test_a_peak_out_of_range_suggests_the_unit(tmp_path: Path) -> None:
    """The bundled trace read as kPa peaks at 0.236 bar, below 1 bar: ``did you mean bar``."""
    peak = max(range(6, len(TRACE)), key=lambda k: float(TRACE[k].split(",")[1]))
    (tmp_path / "p.csv").write_text("\n".join(TRACE) + "\n", encoding="utf-8")
    text = RUNUP.replace("pressure_file: i4_pressure_trace.csv", "pressure_file: p.csv")
    (tmp_path / "case.yaml").write_text(text.replace("unit: bar", "unit: kPa"), encoding="utf-8")
    with pytest.raises(CaseError) as err:
        load_case(tmp_path / "case.yaml")
    assert str(err.value) == (f"{_at(tmp_path)}: p.csv:{peak + 1}: pressure: the trace's peak "
                              "0.2361 bar lies outside the plausible 1 bar…300 bar of a "
                              "cylinder pressure: did you mean pressure_unit: bar?")  # fmt: skip


def test_the_stroke_count_is_a_key_and_only_four_is_modelled(tmp_path: Path) -> None:
    """``strokes: 2`` is refused at its own line, saying what is modelled."""
    msg = _load(tmp_path, TRACE, edit="\n    strokes: 2")
    text = (tmp_path / "case.yaml").read_text(encoding="utf-8")
    assert msg == (f"{tmp_path / 'case.yaml'}:{_line_of(text, 'strokes:')}: "
                   "load_cases.excitation.strokes: 2: only four-stroke engines are modelled "
                   "(strokes: 4, a 720-degree cycle; the default)")  # fmt: skip


@pytest.mark.parametrize(
    ("angles", "bar", "problem"),
    [
        ([0, 180, 360, 540], [60, 5, 1, 5], None),  # tests/test_loads.py's coarse trace
        ([0, 90, 180, 360], [1, 2, 60, 1], (None, "(file)")),  # 0…360: the wrap gap 360 > 180
        ([0, 180, 360, 720], [1, 60, 2, 1], None),  # both ends given: no gap at the wrap
        ([0, 180, 360, 721], [1, 60, 2, 1], (None, "(file)")),  # more than the cycle
        ([0, 180, 360, 540], [1, 301, 2, 1], (1, "pressure")),  # above 300 bar
        ([0, 180, 360, 540], [0.1, 0.9, 0.2, 0.1], (1, "pressure")),  # below 1 bar
        (list(range(0, 720, 60)), [1, 2, 3, 4, 5, 6, 70, 8, 9, 10, 11, 12], (6, "pressure")),
        (list(range(0, 720, 60)), [1, 2, 3, 4, 5, 6, 17, 8, 9, 10, 11, 12], None),  # 10 < 5×11
    ],
)
def test_trace_rules(
    angles: list[float], bar: list[float], problem: tuple[object, str] | None
) -> None:
    """Each rule of crankfe.io.trace_check on small traces, worked by hand: a wrap gap no
    wider than the widest step; a peak in 1…300 bar; a spike jumps from both neighbours
    by more than 5× the widest other step (70 − 8 = 62 > 5 × 11, the 12 → 1 wrap step;
    17 − 8 = 9 is not)."""
    got = trace_problem([float(a) for a in angles], [b * 1e5 for b in bar], 4, "bar")
    assert (None if got is None else got[:2]) == problem
    assert PEAK_RANGE == (1e5, 3e7)
