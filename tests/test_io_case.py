"""Case loading: bundled cases give the right core objects; bad input gives one-line errors."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from _crankfe_io_fakes import MINIMAL

from crankfe.core.geometry.geometry import journal_spans, pin_spans, shaft_length
from crankfe.io.case import Case, CaseError, load_case

CASES = Path(__file__).resolve().parent.parent / "cases"
REFERENCE = CASES / "i4_reference.yaml"
# the flywheel's position in the reference case (relative to the flange)
FLYWHEEL_AT = (
    "    relative_to: flange         # x measured from the flange (follows it if webs change)\n"
    "    x: 10 mm"
)
INSTALLED = CASES / "i4_installed.yaml"


def write(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def line_of(text: str, fragment: str) -> int:
    """1-based line of the first line containing ``fragment``."""
    for i, line in enumerate(text.splitlines(), start=1):
        if fragment in line:
            return i
    raise AssertionError(fragment)


def error_of(path: Path) -> CaseError:
    with pytest.raises(CaseError) as info:
        load_case(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}:")
    return info.value


# --- the bundled cases -------------------------------------------------------------


def test_reference_case_matches_the_shared_solid_geometry() -> None:
    case = load_case(REFERENCE)
    c = case.crankshaft
    assert case.name == "i4_reference" and case.free
    assert (c.material.E, c.material.nu, c.material.rho) == (210e9, 0.3, 7850.0)
    assert c.crank_radius == 0.043
    assert [j.length for j in c.journals] == [0.030, 0.024, 0.026, 0.024, 0.030]
    assert {j.diameter for j in c.journals} == {0.055}
    assert [t.angle for t in c.throws] == pytest.approx([0, math.pi, math.pi, 0])
    assert all(t.pin.diameter == 0.048 and t.pin.length == 0.026 for t in c.throws)
    webs = [w for t in c.throws for w in (t.front_web, t.rear_web)]
    assert len(webs) == 8
    assert {(w.thickness, w.width, w.pin_extent, w.counterweight_extent) for w in webs} == {
        (0.019, 0.080, 0.030, 0.050)
    }
    assert (c.nose.diameter, c.nose.length) == (0.038, 0.050)  # type: ignore[union-attr]
    assert (c.flange.diameter, c.flange.length) == (0.085, 0.020)  # type: ignore[union-attr]
    assert all(t.reciprocating_mass == 0.0 for t in c.throws)
    assert shaft_length(c) == pytest.approx(0.460)
    assert case.modal.n_modes == 10 and case.points is None


def test_reference_case_equals_validation_geometry() -> None:
    geometries = pytest.importorskip("validation.geometries")
    solid = geometries._i4_reference()
    case = load_case(REFERENCE)
    assert case.crankshaft.journals == solid.journals
    assert case.crankshaft.throws == solid.throws
    assert (case.crankshaft.nose, case.crankshaft.flange) == (solid.nose, solid.flange)


def test_reference_lumped_masses_sit_on_nose_and_flange() -> None:
    c = load_case(REFERENCE).crankshaft
    by_name = {m.name: m for m in c.lumped_masses}
    assert set(by_name) == {"pulley", "crank_gear", "flywheel"}
    nose_end = journal_spans(c)[0][0]
    assert by_name["pulley"].x < nose_end and by_name["crank_gear"].x < nose_end
    assert by_name["flywheel"].x > journal_spans(c)[-1][1]
    assert by_name["flywheel"].inertia[0][0] == 0.09
    assert by_name["pulley"].inertia[1][1] == 1.9e-3
    for m in c.lumped_masses:
        assert not any(a < m.x < b for a, b in pin_spans(c))


def test_installed_case_has_bearings_block_and_reciprocating_masses() -> None:
    case = load_case(INSTALLED)
    ref = load_case(REFERENCE)
    assert case.crankshaft.journals == ref.crankshaft.journals
    assert not case.free and case.supports.kind == "installed"
    assert len(case.supports.bearings) == 5
    assert all(b.ky == 5e8 and b.kz == 5e8 and b.cy == 2000.0 and b.n_sets == 3
               for b in case.supports.bearings)  # fmt: skip
    block = case.supports.block
    assert block is not None and block.mass == 45.0
    assert block.cg == pytest.approx((0.22, 0.12, 0.0))
    assert [block.inertia[i][i] for i in range(3)] == [0.9, 1.2, 1.1]
    assert len(block.mounts) == 4 and all(m.kx == 2e5 for m in block.mounts)
    assert all(t.reciprocating_mass == 0.55 for t in case.crankshaft.throws)
    assert case.modal.f_max == 2000.0 and case.modal.n_modes is None


# --- options of the format ---------------------------------------------------------


def test_minimal_case_takes_defaults(tmp_path: Path) -> None:
    case = load_case(write(tmp_path, MINIMAL))
    assert isinstance(case, Case)
    assert case.free and case.modal.n_modes == 10 and case.mesh.max_element_length == 0.01
    assert case.crankshaft.nose is None and case.crankshaft.lumped_masses == ()


def test_overrides_g_counterweights_and_per_throw_masses(tmp_path: Path) -> None:
    text = MINIMAL.replace("nu: 0.3", "G: 80.769 GPa")
    text = text.replace("pins: {", "pins: {overrides: {2: {diameter: 50 mm}}, ")
    text = text.replace("webs: {", "webs: {overrides: {4: {width: 90 mm}}, ")
    text += "  counterweights: [{web: 3, mass: 0.8 kg, centroid_radius: 55 mm}]\n"
    text += "  reciprocating_mass: [0.5, 0.6, 0.7, 0.8]\n"
    c = load_case(write(tmp_path, text)).crankshaft
    assert c.material.nu == pytest.approx(0.3, rel=1e-4)
    assert [t.pin.diameter for t in c.throws] == [0.048, 0.050, 0.048, 0.048]
    assert c.throws[1].rear_web.width == 0.090 and c.throws[1].front_web.width == 0.080
    cw = c.throws[1].front_counterweight
    assert cw is not None and (cw.mass, cw.centroid_radius) == (0.8, 0.055)
    assert c.throws[0].front_counterweight is None
    assert [t.reciprocating_mass for t in c.throws] == [0.5, 0.6, 0.7, 0.8]


def test_inertia_as_full_matrix_and_yaml_anchors(tmp_path: Path) -> None:
    text = MINIMAL + (
        "lumped_masses:\n"
        "  pulley: &p {x: 0, mass: 1.0,\n"
        "    inertia: [[3e-3, 1e-4, 0], [1e-4, 2e-3, 0], [0, 0, 2e-3]]}\n"
        "  damper: {<<: *p, x: 10 mm}\n"
    )
    c = load_case(write(tmp_path, text)).crankshaft
    pulley, damper = c.lumped_masses
    assert pulley.inertia[0][1] == 1e-4 and damper.x == 0.010 and damper.inertia == pulley.inertia


# --- every error path: file:line: key: what ----------------------------------------


def mutate(tmp_path: Path, old: str, new: str) -> tuple[Path, str]:
    text = REFERENCE.read_text(encoding="utf-8")
    assert old in text
    text = text.replace(old, new, 1)
    return write(tmp_path, text), text


@pytest.mark.parametrize(
    ("old", "new", "line_fragment", "key", "what"),
    [
        ("    diameter: 48 mm", "    diamter: 48 mm", "diamter", "crankshaft.pins.diamter",
         "unknown key 'diamter' (did you mean 'diameter'?)"),
        ("crank_radius: 43 mm", "crank_radius: 43 kg", "crank_radius", "crankshaft.crank_radius",
         "expected a length (m), got '43 kg', which is a mass (kg)"),
        ("    diameter: 48 mm", "    diameter: -48 mm", "-48 mm", "crankshaft.pins.diameter",
         "must be positive, got '-48 mm'"),
        ("    length: 26 mm", "    length: 0", "length: 0", "crankshaft.pins.length",
         "must be positive, got 0"),
        ("pin_extent: 30 mm", "pin_extent: 20 mm", "pin_extent", "crankshaft.webs.pin_extent",
         "web 1: 0.02 m is less than the pin radius 0.024 m: the pin does not reach its web"),
        ("counterweight_extent: 50 mm", "counterweight_extent: 20 mm", "counterweight_extent: 20",
         "crankshaft.webs.counterweight_extent", "the web misses its journal"),
        ("      5: {length: 30 mm}", "      6: {length: 30 mm}", "6: {length",
         "crankshaft.journals.overrides.6", "there is no journal 6: this crankshaft has 5 (1…5)"),
        ("    # overrides: {3: {counterweight_extent: 60 mm}}",
         "    overrides: {9: {counterweight_extent: 60 mm}}", "overrides: {9",
         "crankshaft.webs.overrides.9", "there is no web 9: this crankshaft has 8 (1…8)"),
        ("    # overrides: {3: {counterweight_extent: 60 mm}}",
         "    overrides: {3: {counterweight_extent: 20 mm}}", "overrides: {3",
         "crankshaft.webs.overrides.3.counterweight_extent", "web 3: 0.02 m is less than"),
        ("      1: {length: 30 mm}", "      J1: {length: 30 mm}", "J1:",
         "crankshaft.journals.overrides.J1", "override keys are numbers"),
        ("type: free ", "type: fre ", "type: fre", "boundary.type",
         "must be 'free' or 'installed', got 'fre'"),
        ("  nu: 0.3 ", "  G: 80 GPa\n  nu: 0.3 ", "material:", "material",
         "give exactly one of nu (Poisson's ratio) or G (shear modulus)"),
        (FLYWHEEL_AT, "    x: 110 mm", "x: 110 mm", "lumped_masses.flywheel.x",
         "is not on the nose, a main journal or the flange"),
        (FLYWHEEL_AT, "    x: 470 mm", "x: 470 mm", "lumped_masses.flywheel.x",
         "lies off the shaft"),
        ("  crank_radius: 43 mm ", "  ", "crankshaft:", "crankshaft.crank_radius",
         "missing required key"),
        ("throw_angles: [0, 180, 180, 0]", "throw_angles: []", "throw_angles",
         "crankshaft.throw_angles", "at least 1 item"),
        ("n_modes: 10 ", "n_modes: 0 ", "n_modes", "analysis.n_modes",
         "greater than or equal to 1"),
        ("  nu: 0.3 ", "  nu: 0.7 ", "nu: 0.7", "material.nu", "Poisson's ratio must lie in"),
        ("    width: 80 mm", "    width: 50 mm", "width: 50", "crankshaft.webs.width",
         "narrower than the journal or pin"),
    ],
)  # fmt: skip
def test_error_is_one_line_with_file_line_key(
    tmp_path: Path, old: str, new: str, line_fragment: str, key: str, what: str
) -> None:
    path, text = mutate(tmp_path, old, new)
    err = error_of(path)
    assert (err.line, err.key) == (line_of(text, line_fragment), key), str(err)
    assert what in err.message
    assert str(err) == f"{path}:{err.line}: {key}: {err.message}"


def test_yaml_syntax_error_names_the_line(tmp_path: Path) -> None:
    path, text = mutate(tmp_path, "  pins:  ", "  pins: [ ")
    err = error_of(path)
    assert err.key == "(yaml)" and "not valid YAML" in err.message
    assert err.line == line_of(text, "pins: [") + 2  # where the parser gives up


def test_duplicate_key_is_an_error(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL + "mesh: {max_element_length: 5 mm}\nmesh: {}\n")
    err = error_of(path)
    assert (err.line, err.key, err.message) == (9, "mesh", "duplicate key")


@pytest.mark.parametrize(
    ("text", "line", "key", "what"),
    [
        ("", 0, "(document)", "the file is empty"),
        ("- a\n- b\n", 1, "(document)", "must be a YAML mapping"),
        ("just text\n", 1, "(document)", "must be a YAML mapping"),
    ],
)
def test_not_a_case_file(tmp_path: Path, text: str, line: int, key: str, what: str) -> None:
    err = error_of(write(tmp_path, text))
    assert (err.line, err.key) == (line, key) and what in err.message


def test_missing_file(tmp_path: Path) -> None:
    err = error_of(tmp_path / "nope.yaml")
    assert str(err) == f"{tmp_path / 'nope.yaml'}:0: (file): no such file"


def test_wrong_number_of_reciprocating_masses(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL + "  reciprocating_mass: [0.5, 0.5]\n")
    err = error_of(path)
    assert (err.line, err.key) == (8, "crankshaft.reciprocating_mass")
    assert "one per throw (4), got a list of 2" in err.message


def test_list_index_in_key_path(tmp_path: Path) -> None:
    path = write(tmp_path, INSTALLED.read_text().replace(
        "[0 mm, 100 mm, -200 mm], kx: 2e5 N/m", "[0 mm, 100 mm, -200 mm], kx: 2e5 N"))  # fmt: skip
    err = error_of(path)
    assert err.key == "boundary.block.mounts[1].kx"
    assert "expected a stiffness (N/m), got '2e5 N', which is a force (N)" in err.message


def test_several_problems_report_the_first_and_count_the_rest(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL.replace("43 mm", "43 kg").replace("26 mm", "-1 mm"))
    err = error_of(path)
    assert err.key == "crankshaft.crank_radius" and err.message.endswith("(and 1 more problem)")


def test_readme_example_is_a_valid_case(tmp_path: Path) -> None:
    readme = (CASES.parent / "README.md").read_text(encoding="utf-8")
    block = readme.split("A short one:\n\n```yaml\n", 1)[1].split("```", 1)[0]
    case = load_case(write(tmp_path, block))
    assert case.crankshaft.n_throws == 4 and case.crankshaft.lumped_masses[0].name == "flywheel"


def test_exponent_without_dot_is_read_as_a_number(tmp_path: Path) -> None:
    # YAML 1.1 reads 5e8 as a string; the unit parser still makes it a number
    text = MINIMAL + "boundary: {type: installed, bearings: {ky: 5e8, kz: 5e8 N/m}}\n"
    bearing = load_case(write(tmp_path, text)).supports.bearings[0]
    assert (bearing.ky, bearing.kz, bearing.n_sets) == (5e8, 5e8, 3)


def test_core_geometry_errors_map_to_yaml_keys() -> None:
    """A GeometryError carries a structured key path into the core objects (a tuple, not
    a string the reader parses back with a regex); the case maps it to the YAML key."""
    from crankfe.core.geometry.geometry import GeometryError

    case = load_case(REFERENCE)
    text = REFERENCE.read_text(encoding="utf-8")
    cases = {
        ("throws", 1, "rear_web", "width"): ("crankshaft.webs.width", "width: 80 mm", "web 4: "),
        ("journals", 2, "length"): (
            "crankshaft.journals.overrides.3.length",
            "3: {length",
            "journal 3: ",
        ),
        ("journals", 1, "length"): ("crankshaft.journals.length", "length: 24 mm", "journal 2: "),
        ("throws", 3, "pin", "diameter"): (
            "crankshaft.pins.diameter",
            "diameter: 48 mm",
            "pin 4: ",
        ),
        ("lumped_masses", 2, "x"): ("lumped_masses.flywheel.x", "x: 10 mm", ""),
        ("material", "E"): ("material.E", "E: 210 GPa", ""),
        ("mesh", "max_element_length"): ("mesh.max_element_length", "max_element_length", ""),
    }
    assert str(GeometryError(("throws", 1, "pin"), "x")) == "throws[1].pin: x"
    for core_path, (key, fragment, prefix) in cases.items():
        err = case.locate(GeometryError(core_path, "is wrong"))
        assert (err.key, err.line, err.message) == (
            key,
            line_of(text, fragment),
            prefix + "is wrong",
        )


def test_lumped_mass_position_relative_to_its_part(tmp_path: Path) -> None:
    """`relative_to: flange` measures x from the flange's front face, which moves when
    the webs get thicker (8 webs × 1 mm): the flywheel moves with it; a bad part is one
    line."""
    from crankfe.core.geometry.geometry import journal_spans

    text = REFERENCE.read_text(encoding="utf-8")
    c0 = load_case(REFERENCE)
    fly0 = next(m for m in c0.crankshaft.lumped_masses if m.name == "flywheel")
    assert fly0.x == pytest.approx(journal_spans(c0.crankshaft)[-1][1] + 0.010, abs=1e-12)
    thick = tmp_path / "thick.yaml"
    thick.write_text(text.replace("thickness: 19 mm", "thickness: 20 mm"), encoding="utf-8")
    fly1 = next(m for m in load_case(thick).crankshaft.lumped_masses if m.name == "flywheel")
    assert fly1.x - fly0.x == pytest.approx(0.008, abs=1e-12)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("relative_to: flange", "relative_to: J9"), encoding="utf-8")
    with pytest.raises(CaseError, match=r"lumped_masses\.flywheel\.relative_to: no part 'J9'"):
        load_case(bad)


def test_on_is_a_deprecated_alias_of_relative_to(tmp_path: Path) -> None:
    """`on:` (a YAML 1.1 boolean: PyYAML dumps it back as `True:`) still works, with one
    warning line naming the file, line and key; the position is the same; giving both
    is an error."""
    text = REFERENCE.read_text(encoding="utf-8")
    old = write(tmp_path, text.replace("relative_to: flange", "on: flange"), "old.yaml")
    case, new = load_case(old), load_case(REFERENCE)
    assert case.crankshaft.lumped_masses == new.crankshaft.lumped_masses
    assert new.warnings == ()
    (line,) = case.warnings
    n = text.splitlines().index(next(t for t in text.splitlines() if "relative_to:" in t)) + 1
    assert line.startswith(f"{old}:{n}: lumped_masses.flywheel.on: deprecated, write relative_to")
    both = text.replace("relative_to: flange", "relative_to: flange\n    on: flange")
    with pytest.raises(CaseError, match=r"flywheel\.on: give relative_to only"):
        load_case(write(tmp_path, both, "both.yaml"))


def test_inertia_forces_reciprocating_mass_must_be_the_one_the_model_carries(
    tmp_path: Path,
) -> None:
    """One piston, one mass: ``inertia_forces.reciprocating_mass`` (the inertia forces'
    m_r) differing from ``crankshaft.reciprocating_mass`` (the mass matrix's) is bad
    input at its own key, naming both values; equal to it, the case loads."""
    from crankfe.io.case import load_case
    from crankfe.io.errors import CaseError

    text = (CASES / "i4_runup.yaml").read_text(encoding="utf-8")
    old = "inertia_forces: {conrod_length: 143 mm, rotating_mass: 0.4 kg}"
    assert old in text
    line = text[: text.index(old)].count("\n") + 1
    for given, ok in (("0.6 kg", False), ("550 g", True)):
        path = tmp_path / "case.yaml"
        src = text.replace(old, old[:-1] + f", reciprocating_mass: {given}}}")
        src = src.replace("pressure_file: i4_pressure_trace.csv",
                          f"pressure_file: {CASES / 'i4_pressure_trace.csv'}")  # fmt: skip
        path.write_text(src, encoding="utf-8")
        if ok:
            load_case(path)
            continue
        with pytest.raises(CaseError) as err:
            load_case(path)
        msg = str(err.value)
        assert msg.startswith(f"{path}:{line}: load_cases.excitation.inertia_forces."
                              "reciprocating_mass: 0.6 kg differs from "
                              "crankshaft.reciprocating_mass (0.55 kg)"), msg  # fmt: skip
