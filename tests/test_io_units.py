"""Unit parsing: SI values of known strings, dimension checks, angles in degrees."""

from __future__ import annotations

import math

import pytest

from crankfe.io import units as u


@pytest.mark.parametrize(
    ("text", "dim", "si"),
    [
        ("55 mm", u.LENGTH, 0.055),
        ("26 mm", u.LENGTH, 0.026),
        ("4.3 cm", u.LENGTH, 0.043),
        ("0.46 m", u.LENGTH, 0.46),
        ("210 GPa", u.MODULUS, 210e9),
        ("80e3 MPa", u.MODULUS, 80e9),
        ("7850 kg/m^3", u.DENSITY, 7850.0),
        ("7.85 g/cm^3", u.DENSITY, 7850.0),
        ("7850 kg/m³", u.DENSITY, 7850.0),
        ("0.55 kg", u.MASS, 0.55),
        ("550 g", u.MASS, 0.55),
        ("0.5 kg m^2", u.INERTIA, 0.5),
        ("0.5 kg*m^2", u.INERTIA, 0.5),
        ("0.5 kg·m²", u.INERTIA, 0.5),
        ("3500 kg mm^2", u.INERTIA, 3.5e-3),
        ("1e8 N/m", u.STIFFNESS, 1e8),
        ("500 N/mm", u.STIFFNESS, 5e5),
        ("2000 N s/m", u.DAMPING, 2000.0),
        ("2 N*s/mm", u.DAMPING, 2000.0),
        ("2000 Hz", u.FREQUENCY, 2000.0),
        ("2 kHz", u.FREQUENCY, 2000.0),
        ("180 deg", u.ANGLE, math.pi),
        ("90°", u.ANGLE, math.pi / 2),
        ("3.1 rad", u.ANGLE, 3.1),
        ("-5 mm", u.LENGTH, -0.005),
        ("  12  ", u.LENGTH, 12.0),
    ],
)
def test_known_strings_give_si_values(text: str, dim: u.Dimension, si: float) -> None:
    assert u.to_si(text, dim) == pytest.approx(si, rel=1e-15)


def test_millimetres_are_exact_floats() -> None:
    # exact rational scaling: "26 mm" is the same float as the literal 0.026
    assert u.to_si("26 mm", u.LENGTH) == 0.026
    assert u.to_si("43 mm", u.LENGTH) == 0.043


def test_plain_numbers_are_si_except_angles_in_degrees() -> None:
    assert u.to_si(0.055, u.LENGTH) == 0.055
    assert u.to_si(7850, u.DENSITY) == 7850.0
    assert u.to_si(180, u.ANGLE) == pytest.approx(math.pi)
    assert u.to_si("180", u.ANGLE) == pytest.approx(math.pi)


@pytest.mark.parametrize(
    ("value", "dim", "fragment"),
    [
        ("55 kg", u.LENGTH, "expected a length (m), got '55 kg', which is a mass (kg)"),
        ("180 deg", u.LENGTH, "which is an angle (deg)"),
        ("210 GPa", u.DENSITY, "expected a density (kg/m^3)"),
        ("0.09 kg m", u.INERTIA, "a quantity in m kg"),
        ("55 furlong", u.LENGTH, "unknown unit 'furlong'"),
        ("mm 55", u.LENGTH, "is not a number"),
        ("55 mm/", u.LENGTH, "cannot read unit"),
        (True, u.LENGTH, "expected a length"),
        ([1, 2], u.LENGTH, "expected a length"),
        (float("nan"), u.LENGTH, "finite"),
        (".inf", u.LENGTH, "not a number"),
    ],
)
def test_bad_values_name_expected_and_got(value: object, dim: u.Dimension, fragment: str) -> None:
    with pytest.raises(u.UnitError) as info:
        u.to_si(value, dim)
    assert fragment in str(info.value)


def test_parse_quantity_reports_dimension_and_unit_flag() -> None:
    assert u.parse_quantity("1 N") == (1.0, (1, 1, -2, 0), True)
    assert u.parse_quantity("3") == (3.0, (0, 0, 0, 0), False)


@pytest.mark.parametrize("value", ["180 kg", "half a turn", True, [1], float("inf")])
def test_every_angle_error_states_the_default(value: object) -> None:
    """A plain-number angle is in degrees (a radian value would be silently wrong), so
    every angle error says so and how to write radians."""
    with pytest.raises(u.UnitError) as info:
        u.to_si(value, u.ANGLE)
    assert "plain numbers are degrees" in str(info.value) and "rad" in str(info.value)


def test_firing_phases_and_pressure_trace_angles_take_units() -> None:
    """Harmonic excitation angles (firing phases, pressure-trace crank angles) accept
    'rad' and 'deg' like every other angle (π rad = 180°); plain numbers stay degrees."""
    from crankfe.io.schema_loads import HarmonicSpec

    spec = HarmonicSpec.model_validate({
        "type": "harmonic", "rpm": 3000,
        "pressure_trace": [[0, 1e5], [f"{math.pi} rad", 2e5], ["360 deg", 1e5], [540, 1e5]],
        "phases": [0, "3.141592653589793 rad", "540 deg", 180.0],
    })  # fmt: skip
    assert [a for a, _ in spec.pressure_trace] == pytest.approx([0, 180, 360, 540], abs=1e-12)
    assert spec.phases == pytest.approx([0, 180, 540, 180], abs=1e-12)
