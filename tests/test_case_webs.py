"""Web shapes in case files (issue 9): ``shape: rectangle | fan | outline`` per web with
overrides, their one-line errors at the YAML key, ``crankfe check``'s per-web table, the
bundled fan cases, and sweeps over fan counterweights."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from crankfe import cli
from crankfe.core.geometry.geometry import GeometryError, Web
from crankfe.core.geometry.webregion import web_local_mass_properties
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb, OutlineVertex, OutlineWeb
from crankfe.io.case import CaseError, load_case
from crankfe.io.schema import json_schema

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"
FAN = CASES / "i4_fan.yaml"
FAN_TEXT = FAN.read_text(encoding="utf-8")
runner = CliRunner()

CW = FanCounterweight(0.085, math.radians(70), 0.015)
ARM = FanWeb(0.019, 0.060, 0.033, 0.040, None)
FULL = FanWeb(0.019, 0.060, 0.033, 0.040, CW)


def write(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def mutate(tmp_path: Path, old: str, new: str) -> tuple[Path, str]:
    assert old in FAN_TEXT, old
    text = FAN_TEXT.replace(old, new, 1)
    return write(tmp_path, text), text


def line_of(text: str, fragment: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if fragment in line)


def webs_of(case) -> list:  # type: ignore[no-untyped-def]
    return [w for t in case.crankshaft.throws for w in (t.front_web, t.rear_web)]


# --- the bundled cases -------------------------------------------------------------------


def test_every_bundled_file_loads() -> None:
    """Every case, sweep and optimisation file in cases/ reads without error (test data
    excepted)."""
    from crankfe.io.sweep_plan import load_plan

    files = sorted(CASES.glob("*.yaml"))
    assert {"i4_fan.yaml", "i4_fan_installed.yaml", "counterweights_fan.yaml"} <= {
        f.name for f in files
    }
    for path in files:
        text = path.read_text(encoding="utf-8")
        if re.search(r"^modes:", text, re.MULTILINE):  # measured frequencies (correlate)
            continue
        if re.search(r"^variables:", text, re.MULTILINE):  # an optimisation file
            from crankfe.io.schema_optimize import load_problem

            assert load_problem(path).variables
        elif re.search(r"^base_case:", text, re.MULTILINE):
            assert len(load_plan(path).variants) > 1
        else:
            assert load_case(path).crankshaft.n_throws >= 1


def test_fan_case_has_four_counterweights_on_webs_1_4_5_8() -> None:
    webs = webs_of(load_case(FAN))
    assert webs == [FULL, ARM, ARM, FULL, FULL, ARM, ARM, FULL]
    installed = load_case(CASES / "i4_fan_installed.yaml")
    assert installed.crankshaft.journals == load_case(FAN).crankshaft.journals
    for a, b in zip(webs_of(installed), webs, strict=True):
        assert a.counterweight == b.counterweight or (
            a.counterweight.half_angle == pytest.approx(b.counterweight.half_angle, rel=1e-15)
        )
    assert not installed.free and all(t.reciprocating_mass == 0.55 for t in
                                      installed.crankshaft.throws)  # fmt: skip


def test_fan_case_equals_the_validation_crank() -> None:
    geometries = pytest.importorskip("validation.geometries")
    solid = geometries.GEOMETRIES["i4_fan4"] if hasattr(geometries, "GEOMETRIES") else None
    solid = solid or geometries._i4_fan4()
    case = load_case(FAN).crankshaft
    assert case.journals == solid.journals and case.throws == solid.throws
    assert (case.nose, case.flange) == (solid.nose, solid.flange)


# --- the format --------------------------------------------------------------------------

MINIMAL = """\
material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}
crankshaft:
  crank_radius: 43 mm
  throw_angles: [0, 180]
  journals: {diameter: 55 mm, length: 24 mm}
  pins: {diameter: 48 mm, length: 26 mm}
  webs:
WEBS
"""


def minimal(tmp_path: Path, webs: str) -> list:  # type: ignore[no-untyped-def]
    return webs_of(load_case(write(tmp_path, MINIMAL.replace("WEBS", webs))))


def test_rectangle_is_the_default_and_may_be_named(tmp_path: Path) -> None:
    keys = "    thickness: 19 mm\n    width: 80 mm\n    pin_extent: 30 mm\n" \
           "    counterweight_extent: 50 mm"  # fmt: skip
    plain = minimal(tmp_path, keys)
    assert plain == minimal(tmp_path, "    shape: rectangle\n" + keys)
    assert plain == [Web(0.019, 0.080, 0.030, 0.050)] * 4


def test_overrides_change_a_shape_or_its_counterweight(tmp_path: Path) -> None:
    """An override's counterweight keys replace the common ones one by one; a shape
    change inherits only the keys of the new shape (thickness); `none` and null remove
    the counterweight."""
    webs = minimal(
        tmp_path,
        """\
    shape: fan
    thickness: 19 mm
    arm_width: 60 mm
    pin_boss_radius: 33 mm
    journal_boss_radius: 40 mm
    counterweight: {radius: 85 mm, half_angle: 70 deg, thickness: 15 mm}
    overrides:
      1: {counterweight: {radius: 90 mm}}
      2: {counterweight: none}
      3: {counterweight: null, thickness: 20 mm}
      4: {shape: rectangle, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}""",
    )
    assert webs[0].counterweight == FanCounterweight(0.090, math.radians(70), 0.015)
    assert webs[1] == ARM
    assert webs[2] == FanWeb(0.020, 0.060, 0.033, 0.040, None)
    assert webs[3] == Web(0.019, 0.080, 0.030, 0.050)


def test_outline_points_and_arcs(tmp_path: Path) -> None:
    """Plain [s, τ] corners are straight edges; {point, through} and {point, radius} arcs;
    the square outline weighs what the equal rectangle weighs."""
    webs = minimal(
        tmp_path,
        """\
    shape: outline
    thickness: 19 mm
    outline:
      - [-50 mm, -40 mm]
      - [73 mm, -40 mm]
      - [73 mm, 40 mm]
      - [-50 mm, 40 mm]
    overrides:
      2:
        outline:
          - {point: [0 mm, -40 mm], through: [-40 mm, 0 mm]}
          - [0 mm, 40 mm]
          - {point: [43 mm, 33 mm], radius: -33 mm}
          - [43 mm, -33 mm]""",
    )
    square = webs[0]
    assert square.vertices[1] == OutlineVertex((0.073, -0.040))
    rect = Web(0.019, 0.080, 0.030, 0.050)
    a, b = (web_local_mass_properties(w, 0.043, 7850.0) for w in (square, rect))
    assert a.mass == pytest.approx(b.mass, rel=1e-12)
    assert a.cg == pytest.approx(b.cg, abs=1e-15)
    round_ = webs[1]
    assert isinstance(round_, OutlineWeb) and round_.thickness == 0.019
    assert round_.vertices[0] == OutlineVertex((0.0, -0.040), through=(-0.040, 0.0))
    assert round_.vertices[2] == OutlineVertex((0.043, 0.033), radius=-0.033)


def test_json_schema_knows_the_shapes() -> None:
    schema = json.loads(json_schema())
    webs = schema["$defs"]["WebsSpec"]["properties"]
    assert {"shape", "arm_width", "counterweight", "outline", "overrides"} <= set(webs)
    assert "FanCounterweightSpec" in schema["$defs"] and "OutlineArcSpec" in schema["$defs"]


# --- errors: one line, file, line, key ---------------------------------------------------

_OUT = "      2: {counterweight: none}"
_SQUARE = "[[-50 mm, -40 mm], [73 mm, -40 mm], [73 mm, 40 mm], [-50 mm, 40 mm]]"


@pytest.mark.parametrize(
    ("old", "new", "fragment", "key", "what"),
    [
        ("    arm_width: 60 mm ", "    width: 60 mm ", "width: 60", "crankshaft.webs.width",
         "'width' is a key of shape: rectangle, not of fan webs"),
        ("    arm_width: 60 mm ", "    arm_widht: 60 mm ", "arm_widht",
         "crankshaft.webs.arm_widht", "unknown key 'arm_widht' (did you mean 'arm_width'?)"),
        ("    arm_width: 60 mm ", "    ", "webs:", "crankshaft.webs.arm_width",
         "missing required key (fan webs: thickness, arm_width,"),
        ("    shape: fan ", "    shape: fans ", "shape: fans", "crankshaft.webs.shape",
         "'rectangle', 'fan' or 'outline'"),
        (_OUT, "      2: {width: 80 mm}", "2: {width", "crankshaft.webs.overrides.2.width",
         "web 2: 'width' is not a key of a fan web (thickness, arm_width, pin_boss_radius, "
         "journal_boss_radius, counterweight); add shape: rectangle to change its shape"),
        (_OUT, "      2: {shape: rectangle, width: 80 mm}", "2: {shape",
         "crankshaft.webs.overrides.2.pin_extent",
         "missing required key (web 2 is a rectangle web: thickness, width, pin_extent,"),
        (_OUT, "      2: {counterweight: nothing}", "2: {counterweight",
         "crankshaft.webs.overrides.2.counterweight",
         "give a mapping {radius, half_angle, thickness} or none, got 'nothing'"),
        (_OUT, "      2: {counterweight: {radius: 30 mm}}", "2: {counterweight",
         "crankshaft.webs.overrides.2.counterweight.radius",
         "web 2: 0.03 m does not reach past the journal boss (0.04 m)"),
        ("      radius: 85 mm ", "      radius: 35 mm ", "radius: 35",
         "crankshaft.webs.counterweight.radius",
         "web 1: 0.035 m does not reach past the journal boss (0.04 m)"),
        ("      half_angle: 70 ", "      half_angle: 190 ", "half_angle: 190",
         "crankshaft.webs.counterweight.half_angle", "web 1: must lie between 0 and 180°"),
        ("      half_angle: 70 ", "      half_angle: 70 mm ", "half_angle: 70",
         "crankshaft.webs.counterweight.half_angle", "expected an angle"),
        ("      half_angle: 70 ", "      ", "counterweight:",
         "crankshaft.webs.counterweight.half_angle",
         "missing required key (a fan counterweight needs radius and half_angle)"),
        ("      thickness: 15 mm ", "      thickness: 25 mm ", "thickness: 25",
         "crankshaft.webs.counterweight.thickness", "web 1: 0.025 m must be positive and at "
         "most the web's 0.019 m"),
        ("    pin_boss_radius: 33 mm ", "    pin_boss_radius: 20 mm ", "pin_boss_radius",
         "crankshaft.webs.pin_boss_radius", "web 1: 0.02 m is smaller than the pin radius"),
        ("      3: {counterweight: none}", "      3: {journal_boss_radius: 25 mm}", "3: {jou",
         "crankshaft.webs.overrides.3.journal_boss_radius",
         "web 3: 0.025 m is smaller than the journal radius 0.0275 m"),
        ("    arm_width: 60 mm ", "    arm_width: 40 mm ", "arm_width",
         "crankshaft.webs.arm_width", "web 1: 0.04 m is narrower than the pin"),
        (_OUT, "      2: {shape: outline}", "2: {shape", "crankshaft.webs.overrides.2.outline",
         "missing required key (web 2 is an outline web: thickness, outline)"),
        (_OUT, "      2: {shape: outline, outline: [[0, 0], [0.1, 0], [0, 0.1]]}", "2: {shape",
         "crankshaft.webs.overrides.2.outline", "web 2: the outline does not cover the journal"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm], [80 mm, 40 mm], "
         "[80 mm, -40 mm], [-40 mm, 40 mm]]}", "2: {shape",
         "crankshaft.webs.overrides.2.outline", "web 2: the outline crosses itself"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm], [80 mm, -40 mm], "
         "[80 mm, 40 mm], {point: [-40 mm, 40 mm], radius: 10 mm}]}", "2: {shape",
         "crankshaft.webs.overrides.2.outline[3].radius",
         "web 2: 0.01 m is less than half the chord 0.08 m to the next vertex"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm], [80 mm, -40 mm], "
         "{point: [80 mm, 40 mm], through: [90 mm, 0 mm], radius: 50 mm}, [-40 mm, 40 mm]]}",
         "2: {shape", "crankshaft.webs.overrides.2.outline[2]",
         "web 2: give an arc's 'through' point or its radius, not both"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm], [80 mm, -40 mm], "
         "{point: [80 mm, 40 mm], through: [80 mm, 50 mm]}, [80 mm, 60 mm]]}", "2: {shape",
         "crankshaft.webs.overrides.2.outline[2].through", "web 2: the arc's three points"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm], [80 mm, -40 mm], "
         "{point: [80 mm, 40 mm], radius: 0}]}", "2: {shape",
         "crankshaft.webs.overrides.2.outline[2].radius", "an arc's radius must not be zero"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm, 1 mm], [80 mm, 0], "
         "[0, 40 mm]]}", "2: {shape", "crankshaft.webs.overrides.2.outline[0]",
         "at most 2 items"),
        (_OUT, "      2: {shape: outline, outline: [[-40 mm, -40 mm], {pont: [80 mm, 0]}, "
         "[0, 40 mm]]}", "2: {shape", "crankshaft.webs.overrides.2.outline[1].pont",
         "unknown key 'pont' (did you mean 'point'?)"),
        (_OUT, f"      2: {{shape: outline, outline: {_SQUARE}, arm_width: 60 mm}}",
         "2: {shape", "crankshaft.webs.overrides.2.arm_width",
         "web 2: 'arm_width' is not a key of an outline web (thickness, outline)"),
        (_OUT, "      9: {counterweight: none}", "9: {counterweight",
         "crankshaft.webs.overrides.9", "there is no web 9: this crankshaft has 8 (1…8)"),
    ],
)  # fmt: skip
def test_bad_shape_is_one_line_at_its_key(
    tmp_path: Path, old: str, new: str, fragment: str, key: str, what: str
) -> None:
    path, text = mutate(tmp_path, old, new)
    with pytest.raises(CaseError) as info:
        load_case(path)
    err = info.value
    assert (err.key, err.line) == (key, line_of(text, fragment)), str(err)
    assert what in err.message, err.message
    assert str(err) == f"{path}:{err.line}: {key}: {err.message}" and "\n" not in str(err)


def test_bad_shape_exits_2_in_one_line(tmp_path: Path) -> None:
    path, _ = mutate(tmp_path, "      radius: 85 mm ", "      radius: 35 mm ")
    result = runner.invoke(cli.app, ["check", str(path)])
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"{path}:")


def test_core_paths_inside_a_web_map_to_yaml_keys(tmp_path: Path) -> None:
    """A GeometryError inside a shaped web points at the key that set the value: the
    common key, the override's, inside counterweight or an outline's corner."""
    arc = _SQUARE.replace("[73 mm, 40 mm]", "{point: [73 mm, 40 mm], radius: 70 mm}")
    path, text = mutate(tmp_path, "      3: {counterweight: none}",
                        "      3: {shape: outline, outline: " + arc + "}")  # fmt: skip
    case = load_case(path)
    where = {
        ("throws", 0, "front_web", "counterweight", "radius"): (
            "crankshaft.webs.counterweight.radius", "radius: 85 mm", "web 1: "),
        ("throws", 0, "rear_web", "counterweight"): (
            "crankshaft.webs.overrides.2.counterweight", "2: {counterweight", "web 2: "),
        ("throws", 1, "rear_web", "arm_width"): (
            "crankshaft.webs.arm_width", "arm_width: 60", "web 4: "),
        ("throws", 1, "front_web", "vertices", 2, "radius"): (
            "crankshaft.webs.overrides.3.outline[2].radius", "3: {shape", "web 3: "),
        ("throws", 1, "front_web", "vertices", 1): (
            "crankshaft.webs.overrides.3.outline[1]", "3: {shape", "web 3: "),
        ("throws", 1, "front_web", "thickness"): (
            "crankshaft.webs.thickness", "thickness: 19 mm", "web 3: "),
    }  # fmt: skip
    for core_path, (key, fragment, prefix) in where.items():
        err = case.locate(GeometryError(core_path, "is wrong"))
        assert (err.key, err.line, err.message) == (key, line_of(text, fragment),
                                                    prefix + "is wrong")  # fmt: skip


# --- crankfe check ------------------------------------------------------------------------


def test_check_prints_each_webs_shape_and_exact_mass_properties() -> None:
    from crankfe.core.geometry.crankmass import geometry_mass_properties, placed_web_mass_properties
    from crankfe.core.geometry.geometry import web_placements

    result = runner.invoke(cli.app, ["check", str(FAN)])
    assert result.exit_code == 0, result.output
    rows = re.findall(r"^ {18}(\d) (fan, [^\d]*[\d.]* ?m?m?[^\d-]*?\S*)\s+(\S+)\s+(\S+)\s+(\S+)"
                      r"\s+(\S+)\s+(\S+)$", result.stdout, re.MULTILINE)  # fmt: skip
    assert [r[0] for r in rows] == [str(k) for k in range(1, 9)], result.stdout
    crank = load_case(FAN).crankshaft
    x_g = geometry_mass_properties(crank).cg[0]
    for row, wp in zip(rows, web_placements(crank), strict=True):
        local = web_local_mass_properties(wp.web, 0.043, 7850.0)
        x = placed_web_mass_properties(wp, 0.043, 7850.0).cg[0]
        ms = local.mass * local.cg[1]
        assert row[1].strip() == ("fan, no cw" if wp.web.counterweight is None
                                  else "fan, cw 85 mm ±70°")  # fmt: skip
        assert float(row[2]) == pytest.approx(local.mass, abs=5e-5)
        assert float(row[3]) == pytest.approx(x * 1e3, abs=5e-3)
        assert float(row[4]) == pytest.approx(local.cg[1] * 1e3, abs=5e-3)
        assert float(row[5]) == pytest.approx(ms, rel=1e-4)
        assert float(row[6]) == pytest.approx(ms * (x - x_g), rel=1e-4)
    assert "static 0 kg m, couple 0 kg m²" in result.stdout  # 4 counterweights balance


# --- the cache key of a shaped web --------------------------------------------------------


def test_cache_key_of_a_shaped_web() -> None:
    """The persistent cache keys a part by its fields: a web's shape (None, or a frozen
    FanWeb) is part of the key."""
    from crankfe.core.reduction.store import spec_key
    from crankfe.core.reduction.web import WebSpec

    base = (0.019, 0.12, -0.085, 0.076, 0.043, 0.0275, 0.024, 0.01, 0.01, 0.006, 2e11, 0.3, 7850)
    keys = {spec_key(WebSpec(*base, shape=s)) for s in (None, ARM, FULL)}
    assert len(keys) == 3
    assert spec_key(WebSpec(*base, shape=FULL)) == spec_key(WebSpec(*base, shape=FULL))


# --- sweeps over fan counterweights --------------------------------------------------------

SWEEP_FAN = CASES / "counterweights_fan.yaml"


def test_sector_changes_set_change_add_and_remove() -> None:
    from crankfe.core.model.variants import Change, SectorChange, apply_changes

    crank = load_case(FAN).crankshaft
    grown = apply_changes(crank, (
        Change((1,), counterweight=SectorChange(radius_change=0.005, half_angle_change=0.1)),
        Change((1,), counterweight=SectorChange(thickness_change=-0.003)),
        Change((2,), counterweight=SectorChange(radius=0.080, half_angle=1.0)),
        Change((4,), counterweight=SectorChange(remove=True)),
    ))  # fmt: skip
    w1, w2 = grown.throws[0].front_web, grown.throws[0].rear_web
    assert w1.counterweight == FanCounterweight(0.085 + 0.005, math.radians(70) + 0.1, 0.012)
    assert w2.counterweight == FanCounterweight(0.080, 1.0, None)
    assert grown.throws[1].rear_web == ARM and grown.throws[1].front_web == ARM
    thick = apply_changes(crank, (Change((2,), counterweight=SectorChange(
        radius=0.08, half_angle=1.0, thickness_change=-0.004)),))  # fmt: skip
    assert thick.throws[0].rear_web.counterweight.thickness == pytest.approx(0.015)
    assert crank.throws[0].front_web == FULL  # frozen: the base is unchanged


def test_change_repr_and_so_variant_keys_stay_those_of_earlier_versions() -> None:
    from crankfe.core.model.variants import Change, SectorChange

    assert repr(Change((1, 4), 0.08, 0.06)) == (
        "Change(webs=(1, 4), mass=0.08, centroid_radius=0.06, counterweight_extent=0.0, "
        "thickness=0.0, width=0.0)"
    )
    assert "counterweight=SectorChange(radius=0.09" in repr(
        Change((1,), counterweight=SectorChange(0.09))
    )


def test_bundled_fan_sweep_steps_the_shapes_and_the_one_sided_is_unbalanced() -> None:
    from crankfe.core.geometry.geometry import web_placements
    from crankfe.core.model.variants import apply_changes, unbalance
    from crankfe.io.sweep_check import plan_problem
    from crankfe.io.sweep_plan import load_plan

    plan = load_plan(SWEEP_FAN)
    assert plan_problem(plan, plan.case) is None
    by_name = {v.name: apply_changes(plan.case.crankshaft, v.changes) for v in plan.variants}
    front = {n: c.throws[0].front_web.counterweight for n, c in by_name.items()}
    assert front["radius+5mm"].radius == pytest.approx(0.090)
    assert front["angle+10deg"].half_angle == pytest.approx(math.radians(80))
    assert front["radius80mm"].radius == pytest.approx(0.080)
    assert all(w.counterweight is not None for t in by_name["eight"].throws
               for w in (t.front_web, t.rear_web))  # fmt: skip
    for name, crank in by_name.items():
        u = unbalance(crank)
        if name != "one-sided":
            assert u.static < 1e-12 and u.couple < 1e-12, name
    # one-sided: the static unbalance is that of web 1's change alone, m·s_cg
    wp0, wp1 = (web_placements(c)[0] for c in (plan.case.crankshaft, by_name["one-sided"]))
    ms = [(lambda p: p.mass * p.cg[1])(web_local_mass_properties(w.web, 0.043, 7850.0))
          for w in (wp0, wp1)]  # fmt: skip
    assert unbalance(by_name["one-sided"]).static == pytest.approx(abs(ms[1] - ms[0]), rel=1e-9)


_FAN_SWEEP_TEXT = SWEEP_FAN.read_text(encoding="utf-8").replace(
    "base_case: i4_fan_installed.yaml", f"base_case: {CASES / 'i4_fan_installed.yaml'}"
)
_ONE_SIDED = "change: [{webs: [1], counterweight: {radius_change: 10 mm}}]"


@pytest.mark.parametrize(
    ("change", "key", "what"),
    [
        ("change: [{webs: [1], counterweight: {radius_change: -50 mm}}]",
         "variants[2].change[0].counterweight.radius_change",
         "variant 'one-sided': web 1: 0.035 m does not reach past the journal boss"),
        ("change: [{webs: [1], counterweight: {half_angle: 200}}]",
         "variants[2].change[0].counterweight.half_angle",
         "variant 'one-sided': web 1: must lie between 0 and 180°"),
        ("change: [{webs: [2], counterweight: {radius: 85 mm}}]",
         "variants[2].change[0].counterweight",
         "variant 'one-sided': web 2: has no counterweight: give its radius and half_angle"),
        ("change: [{webs: [1], width: 5 mm}]", "variants[2].change[0].width",
         "variant 'one-sided': web 1: not a rectangular web (a fan web): width applies"),
        ("change: [{webs: [1], counterweight: {thickness_change: 5 mm}}]",
         "variants[2].change[0].counterweight.thickness_change",
         "web 1: 0.02 m must be positive and at most the web's 0.019 m"),
        ("change: [{webs: [1], counterweight: {radius_chnage: 5 mm}}]",
         "variants[2].change[0].counterweight.radius_chnage",
         "unknown key 'radius_chnage' (did you mean 'radius_change'?)"),
        ("change: [{webs: [1], counterweight: nothing}]", "variants[2].change[0].counterweight",
         "or none, got 'nothing'"),
        ("change: [{webs: [1], counterweight: {radius: 90 kg}}]",
         "variants[2].change[0].counterweight.radius", "expected a length"),
    ],
)  # fmt: skip
def test_bad_shape_variant_is_one_line_naming_variant_and_key(
    tmp_path: Path, change: str, key: str, what: str
) -> None:
    from crankfe.io.sweep_check import plan_problem
    from crankfe.io.sweep_plan import load_plan

    assert _ONE_SIDED in _FAN_SWEEP_TEXT
    path = write(tmp_path, _FAN_SWEEP_TEXT.replace(_ONE_SIDED, change), "sw.yaml")
    try:
        plan = load_plan(path)
        err = plan_problem(plan, plan.case)
    except CaseError as exc:
        err = exc
    assert err is not None and err.key == key, str(err)
    assert what in err.message, err.message
    assert err.line == line_of(path.read_text(), change[:30]) and "\n" not in str(err)


def test_shape_change_on_a_rectangular_web_is_an_error(tmp_path: Path) -> None:
    """counterweights.yaml's base has rectangular webs: a fan counterweight change fails
    before anything is solved, exit 2, one line."""
    text = (CASES / "counterweights.yaml").read_text(encoding="utf-8")
    text = text.replace("base_case: i4_installed.yaml",
                        f"base_case: {CASES / 'i4_installed.yaml'}")  # fmt: skip
    old = "change: [{counterweight_extent: 5 mm}]"
    path = write(tmp_path, text.replace(old, "change: [{counterweight: {radius: 90 mm}}]"),
                 "sw.yaml")  # fmt: skip
    result = runner.invoke(cli.app, ["sweep", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    assert result.stderr.count("\n") == 1 and not (tmp_path / "out").exists()
    assert "sw.yaml:" in result.stderr and "variants[0].change[0].counterweight: variant " \
        "'extent+5mm': web 1: not a fan web (a rectangle)" in result.stderr  # fmt: skip


def test_docs_web_shapes_example_is_valid(tmp_path: Path) -> None:
    doc = (ROOT / "docs" / "case-format.md").read_text(encoding="utf-8")
    block = doc.split("```yaml\nwebs:\n  shape: fan\n", 1)[1].split("```", 1)[0]
    webs = minimal(tmp_path, "    shape: fan\n" + "".join(
        "  " + line + "\n" for line in block.splitlines()))  # fmt: skip
    assert webs[0] == FULL and webs[1] == ARM
    assert webs[2].counterweight == FanCounterweight(0.090, math.radians(70), 0.015)
    assert isinstance(webs[3], OutlineWeb) and webs[3].thickness == 0.019
