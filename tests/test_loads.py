"""The ``load_cases:`` section and load definitions: units, rpm, defaults, inertia forces."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics import loads as ld
from crankfe.io.case import CaseError, load_case
from crankfe.io.schema_loads import parse_rpm

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "cases" / "i4_reference.yaml"


def _case(tmp_path: Path, section: str) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(REFERENCE.read_text(encoding="utf-8") + "\n" + section, encoding="utf-8")
    return path


def test_rpm_is_exact() -> None:
    assert parse_rpm("3000 rpm") == 3000.0 and parse_rpm(3000) == 3000.0
    assert ld.rpm_to_hz(parse_rpm("3000 rpm")) == 50.0
    assert parse_rpm("50 Hz") == 3000.0
    assert abs(parse_rpm("314.159265358979 rad/s") - 3000.0) < 1e-9
    with pytest.raises(ValueError):
        parse_rpm("-5 rpm")


def test_default_load_cases_from_the_case_file(tmp_path: Path) -> None:
    c = load_case(_case(tmp_path, "load_cases: {bore: 86 mm, gas_pressure: 60 bar}\n"))
    assert [lc.name for lc in c.load_cases.cases] == ["LC1", "LC2", "LC3"]
    assert [lc.direction for lc in c.load_cases.cases] == ["vertical", "lateral", "both"]
    lc3 = c.load_cases.case("LC3")
    assert lc3.correlated and lc3.pin == 1 and lc3.gas_pressure == 60e5 and lc3.bore == 0.086
    np.testing.assert_array_equal(lc3.components(), [1.0, 1.0])


HARMONIC = """load_cases:
  bore: 86 mm
  excitation:
    type: harmonic
    rpm: 3000 rpm
    pressure_trace: [[0, 60 bar], [180, 5 bar], [360, 1 bar], [540, 5 bar]]
    inertia_forces: {conrod_length: 129 mm, rotating_mass: 0.4 kg}
  cases:
    LCv: {direction: vertical}
"""


def test_harmonic_section_and_inertia_forces_closed_form(tmp_path: Path) -> None:
    """Zero gas pressure isolates the inertia forces: order 1 along y (m_r + m_o) r ω²,
    along z m_o r ω² (LC 'both'), order 2 along y m_r r ω² A_2 with the exact
    slider-crank A_2 = λ + λ³/4 + 15λ⁵/128 + 35λ⁷/512 (binomial series, λ = 1/3: the
    λ⁹ term is below 1e-5), phases from 1-3-4-2."""
    c = load_case(_case(tmp_path, HARMONIC))
    exc = c.load_cases.excitation
    assert exc.rpm == 3000.0 and exc.frequency == 50.0 and max(exc.pressure) == 60e5
    lc = ld.LoadCase("LCb", "both", 1, 0.086, 0.0)
    info = ld.CrankInfo(0.043, tuple(t.angle for t in c.crankshaft.throws), (0.55,) * 4)
    f = ld.force_spectrum(lc, ld.LoadSet((lc,), exc), info)
    w2 = (2 * math.pi * 50.0) ** 2
    o1, o2 = list(f.orders).index(1.0), list(f.orders).index(2.0)
    col_y = [f.inputs.index((f"P{c}", "uy")) for c in range(1, 5)]
    col_z = [f.inputs.index((f"P{c}", "uz")) for c in range(1, 5)]
    ry, rz = f.amplitudes[o1, col_y], f.amplitudes[o1, col_z]  # pins 1…4
    np.testing.assert_allclose(np.abs(ry), (0.55 + 0.4) * 0.043 * w2, rtol=1e-12)
    np.testing.assert_allclose(np.abs(rz), 0.4 * 0.043 * w2, rtol=1e-12)
    lam = 0.043 / 0.129
    a2 = lam + lam**3 / 4 + 15 * lam**5 / 128 + 35 * lam**7 / 512
    np.testing.assert_allclose(np.abs(f.amplitudes[o2, col_y]), 0.55 * 0.043 * w2 * a2, rtol=1e-5)
    phase = np.angle(ry / ry[0], deg=True) % 360
    np.testing.assert_allclose(phase, [0, 180, 180, 0], atol=1e-9)  # −(0, 540, 180, 360) mod 360
    assert f.frequencies[1] == 50.0


@pytest.mark.parametrize(
    ("section", "key"),
    [
        ("load_cases: {bore: 86 mm, gas_pressure: 60 kg}\n", "load_cases.gas_pressure"),
        ("load_cases: {bore: 86 mm}\n", "load_cases.gas_pressure"),
        ("load_cases: {bore: 86 mm, gas_pressure: 60 bar, pin: 9}\n", "load_cases.pin"),
        (
            "load_cases: {bore: 86 mm, gas_pressure: 6 bar, cases: {X: {direction: up}}}\n",
            "load_cases.cases.X.direction",
        ),
        (
            HARMONIC.replace("rpm: 3000 rpm", "rpm: 3000 rpm\n    firing_order: [1, 2, 3, 4]"),
            "load_cases.excitation.firing_order",
        ),
        (
            "load_cases: {bore: 86 mm, gas_pressure: 60 bar, compare_at: J9}\n",
            "load_cases.compare_at",
        ),
        (
            "load_cases: {bore: 86 mm, gas_pressure: 60 bar, excitation: {type: random, "
            "table: [[3000 Hz, 1], [5000 Hz, 2]]}}\n",
            "load_cases.excitation",
        ),
        (
            "damping: {modal_ratio: 0.02}\n"
            "load_cases: {bore: 86 mm, gas_pressure: 60 bar, method: direct}\n",
            "load_cases.method",
        ),
    ],
)
def test_bad_load_cases_one_line(tmp_path: Path, section: str, key: str) -> None:
    with pytest.raises(CaseError) as err:
        load_case(_case(tmp_path, section))
    assert err.value.key.startswith(key) and err.value.line > 0, str(err.value)
    assert "\n" not in str(err.value)


def test_random_grid_ends_at_f_max() -> None:
    """df is the largest spacing: 1 … 2000 Hz with df = 3 Hz still ends at 2000 Hz."""
    f = ld.RandomSpectrum(1.0, 2000.0, 3.0).frequencies()
    assert f[0] == 1.0 and f[-1] == 2000.0 and np.max(np.diff(f)) <= 3.0
