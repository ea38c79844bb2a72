"""Unit slips the schema cannot see (issue 25, deliverable 3): lengths judged against the
crank (crankfe/io/lengths.py), "did you mean" for an unknown unit, and a tab in the
indentation said as a tab.

References: the bounds are the documented rules (1 % of the pin radius, 100 crank radii,
a journal at least 0.1 diameters long, a crank radius of 1 mm…3 m) applied by hand to the
bundled I4 (crank radius 43 mm, pin diameter 48 mm, journal diameter 55 mm); lines are found
by searching the texts written here.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from crankfe.io.case import load_case
from crankfe.io.errors import CaseError
from crankfe.io.units import LENGTH, MODULUS, UnitError, to_si

ROOT = Path(__file__).resolve().parent.parent
INSTALLED = (ROOT / "cases" / "i4_installed.yaml").read_text(encoding="utf-8")
RULE = "(a length lies within 1 % of the pin radius and 100 crank radii here: 0.24 mm…4300 mm)"


def _error(tmp_path: Path, old: str, new: str, text: str = INSTALLED) -> tuple[int, str]:
    """(line, message after the line) of the error of ``text`` with ``old`` → ``new``."""
    assert old in text
    (tmp_path / "case.yaml").write_text(text.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(CaseError) as err:
        load_case(tmp_path / "case.yaml")
    return err.value.line, f"{err.value.key}: {err.value.message}"


def _line(text: str, needle: str) -> int:
    return next(i for i, t in enumerate(text.splitlines(), 1) if needle in t)


@pytest.mark.parametrize(
    ("value", "says"),
    [
        ("24 um", f"24 um: did you mean 24 mm? {RULE}"),  # 0.024 mm < 0.24 mm
        ("0.01 mm", f"0.01 mm: did you mean 0.01 m? {RULE}"),  # 0.01 cm = 0.1 mm is too small
        ("24", f"24 (plain numbers are metres): did you mean 24 mm? {RULE}"),  # 24 m > 4.3 m
        ("24 m", f"24 m: did you mean 24 mm? {RULE}"),  # mm nearer the crank radius than cm
    ],
)
def test_a_journal_length_slip_names_the_likely_unit(tmp_path: Path, value: str, says: str) -> None:
    """The issue's journal lengths that passed ``check`` as valid: each is an error at the
    key's line naming the unit that fits (the same number within the bounds, nearest the
    crank radius)."""
    line, msg = _error(tmp_path, "    length: 24 mm", f"    length: {value}")
    assert (line, msg) == (
        _line(INSTALLED, "    length: 24 mm"),
        f"crankshaft.journals.length: {says}",
    )


def test_a_journal_shorter_than_a_tenth_of_its_diameter(tmp_path: Path) -> None:
    """2 mm on a 55 mm journal (L/D 0.036 < 0.1; journals 2 and 4 take the common length)."""
    _, msg = _error(tmp_path, "    length: 24 mm", "    length: 2 mm")
    assert msg == ("crankshaft.journals.length: journal 2: 2 mm: did you mean 2 cm? (0.036 of "
                   "its 55 mm diameter; a journal is at least 0.1 diameters long)")  # fmt: skip


def test_the_crank_radius_and_pins_are_judged_first(tmp_path: Path) -> None:
    """The scales of the other rules: a plain 43 (metres) crank radius, a 48 m pin (else
    every journal would look short against it)."""
    assert _error(tmp_path, "crank_radius: 43 mm", "crank_radius: 43")[1] == (
        "crankshaft.crank_radius: 43 (plain numbers are metres): did you mean 43 mm? (a crank "
        "radius lies within 1 mm…3000 mm)")  # fmt: skip
    assert _error(tmp_path, "diameter: 48 mm", "diameter: 48 m")[1] == (
        "crankshaft.pins.diameter: 48 m: did you mean 48 mm? (a pin's diameter lies within "
        "1 % and 100× the crank radius here: 0.43 mm…4300 mm)")  # fmt: skip


def test_a_coordinate_may_be_zero_or_negative_but_not_far(tmp_path: Path) -> None:
    """The block's cg x as a plain 220 (metres, > 4.3 m) is a slip; its 0 mm z is fine."""
    line, msg = _error(tmp_path, "cg: [220 mm,", "cg: [220,")
    assert line == _line(INSTALLED, "cg: [220 mm,")
    assert msg.startswith(
        "boundary.block.cg[0]: 220 (plain numbers are metres): did you mean 220 mm?"
    )


def test_bundled_cases_and_unit_free_keys_pass() -> None:
    """Every bundled case loads; requirements and mesh sizes (microns are fine there) are
    not judged."""
    for name in ("i4_reference", "i4_installed", "i4_fan", "i4_fan_installed", "i4_runup"):
        load_case(ROOT / "cases" / f"{name}.yaml")


@pytest.mark.parametrize(
    ("text", "hint"),
    [("210 Gpa", "GPa"), ("55 MM", "mm"), ("5 Kn", "kN"), ("2 khz", "kHz"), ("3 mmm", "mm")],
)
def test_an_unknown_unit_suggests_the_known_one(text: str, hint: str) -> None:
    """Case-insensitive spelling first (common spellings before e.g. megametres), then the
    closest common spelling (difflib ratio ≥ 0.6)."""
    dim = MODULUS if "pa" in text.lower() else LENGTH
    with pytest.raises(UnitError, match=rf"unknown unit .* \(did you mean '{hint}'\?\)"):
        to_si(text, dim)


def test_no_suggestion_for_a_unit_unlike_any() -> None:
    """'parsec' resembles no unit crankfe reads: no guess."""
    with pytest.raises(UnitError) as err:
        to_si("55 parsec", LENGTH)
    assert str(err.value) == "unknown unit 'parsec'"


def test_e_in_gpa_misspelt_is_an_error_with_the_suggestion(tmp_path: Path) -> None:
    """The issue's ``E: 210 Gpa``: one line at material.E."""
    line, msg = _error(tmp_path, "E: 210 GPa", "E: 210 Gpa")
    assert (line, msg) == (_line(INSTALLED, "E: 210 GPa"),
                           "material.E: unknown unit 'Gpa' (did you mean 'GPa'?)")  # fmt: skip


def test_a_tab_in_the_indentation_says_tab(tmp_path: Path) -> None:
    """Was ``found character that cannot start any token``."""
    k = _line(INSTALLED, "  throw_angles:")
    lines = INSTALLED.splitlines()
    lines[k - 1] = "\t" + lines[k - 1].lstrip(" ")
    (tmp_path / "case.yaml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(CaseError) as err:
        load_case(tmp_path / "case.yaml")
    assert str(err.value) == (f"{tmp_path / 'case.yaml'}:{k}: (yaml): a tab in the indentation "
                              "(column 1): YAML indents with spaces only; replace the tab by "
                              "spaces")  # fmt: skip


def _without(text: str, section: str) -> str:
    """``text`` without its top-level ``section`` (the key, its indented lines and comments)."""
    out, skip = [], False
    for line in text.splitlines():
        if line.startswith(f"{section}:"):
            skip = True
            continue
        if skip and (line.startswith((" ", "#")) or not line.strip()):
            continue
        skip = False
        out.append(line)
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("section", ["material", "crankshaft"])
def test_a_missing_section_says_what_to_add_and_the_example_works(
    tmp_path: Path, section: str
) -> None:
    """A missing top-level section (no line of its own: the file's first) is one line with
    an example; the example is valid for that section's schema (the bundled I4's values)."""
    import yaml
    from pydantic import TypeAdapter

    from crankfe.io.schema import CaseSpec
    from crankfe.io.suggest import EXAMPLES

    text = _without(INSTALLED, section)
    (tmp_path / "case.yaml").write_text(text, encoding="utf-8")
    with pytest.raises(CaseError) as err:
        load_case(tmp_path / "case.yaml")
    example = EXAMPLES[(section,)]
    assert (err.value.line, err.value.key) == (1, section)
    assert err.value.message == f"missing required key: add e.g. {example}"
    field = CaseSpec.model_fields[section]
    TypeAdapter(field.annotation).validate_python(yaml.safe_load(example)[section])
