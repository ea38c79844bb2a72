"""`requirements:` in sweep files (issue 21): parsed with the case's item syntax, limited
to what a variant computes, judged on every variant, kept by the resumable store and the
HDF5 file, shown in the ranking, written as JUnit/JSON; `crankfe sweep` exits 3 when no
variant meets every requirement.  The small added-mass sweep of tests/test_sweep.py
(four variants, no web condensed again) keeps this cheap."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from crankfe import cli
from crankfe.api.sweep import sweep as run_api_sweep
from crankfe.io.case import CaseError
from crankfe.io.results_firing import SweepStore
from crankfe.io.sweep_plan import load_plan
from crankfe.studies import sweep as sw

ROOT = Path(__file__).resolve().parent.parent
INSTALLED = ROOT / "cases" / "i4_installed.yaml"

SWEEP = """\
base_case: {base}
target: J2
load_case: LC3
requirements:
  - {{name: light, quantity: mass, max: 100 kg}}
  - {{name: balanced, quantity: static_unbalance, max: 1e-4 kg m}}
  - {{name: first mode, quantity: first_mode, min: {first_mode}}}
  - {{name: J3 rms, quantity: rms, response: acceleration, max: 1e9 m/s^2, journal: J3}}
  - {{name: bearing, quantity: bearing_force, max: 1e9 N}}
steps:
  - {{name: s1, change: [{{webs: [1, 4, 5, 8], mass: 80 g, centroid_radius: 60 mm}}]}}
  - {{name: s2, change: [{{webs: [2, 3, 6, 7], mass: 80 g, centroid_radius: 60 mm}}]}}
variants:
  - {{name: lopsided, change: [{{webs: [1], mass: 80 g, centroid_radius: 60 mm}}]}}
"""
NAMES = ("light", "balanced", "first mode", "J3 rms", "bearing")
VARIANTS = ("original", "s1", "s2", "lopsided")


def _write(tmp_path: Path, first_mode: str = "1 Hz", text: str | None = None) -> Path:
    path = tmp_path / "cw.yaml"
    body = text if text is not None else SWEEP.format(base=INSTALLED, first_mode=first_mode)
    path.write_text(body, encoding="utf-8")
    return path


def test_requirements_are_read_with_units(tmp_path: Path) -> None:
    plan = load_plan(_write(tmp_path))
    by = {r.name: r for r in plan.requirements}
    assert tuple(by) == NAMES
    assert by["balanced"].limit == pytest.approx(1e-4) and by["balanced"].sense == "max"
    assert by["first mode"].limit == 1.0 and by["first mode"].sense == "min"
    assert by["J3 rms"].journal == "J3" and by["bearing"].response == "bearing_force"


@pytest.mark.parametrize(
    ("item", "message"),
    [
        ("{name: c, quantity: campbell_margin, margin: 5, orders: [2], rpm: [800, 6000]}",
         ":5: requirements[0].quantity: campbell_margin is not judged by a sweep"),
        ("{name: p, quantity: runup_peak, max: 1e4}",
         ":5: requirements[0].quantity: runup_peak is not judged by a sweep"),
        ("{name: r, quantity: rms, response: acceleration, max: 1, load_case: LC1}",
         ":5: requirements[0].load_case: a sweep computes only its load case 'LC3'"),
        ("{name: r, quantity: rms, response: acceleration, max: 1, journal: J9}",
         ":5: requirements[0].journal: must name a main journal"),
        ("{name: m, quantity: mass, max: 3 m}", ":5: requirements[0].max:"),
        ("{name: m, quantity: mass}", ":5: requirements[0].max: missing required key"),
    ],
)  # fmt: skip
def test_a_requirement_the_sweep_cannot_judge_is_bad_input(
    tmp_path: Path, item: str, message: str
) -> None:
    """One line ``file:line: key: what``; ``crankfe sweep`` exits 2 before any variant."""
    head, rest = SWEEP.format(base=INSTALLED, first_mode="1 Hz").split("requirements:\n", 1)
    text = head + f"requirements:\n  - {item}\n" + rest[rest.index("steps:") :]
    path = _write(tmp_path, text=text)
    with pytest.raises(CaseError) as err:
        load_plan(path)
    assert message in str(err.value) and "\n" not in str(err.value)
    res = CliRunner().invoke(cli.app, ["sweep", str(path), "--out", str(tmp_path / "o"),
                                       "--no-plots"])  # fmt: skip
    assert res.exit_code == 2 and message in res.stderr
    assert not (tmp_path / "o" / "cw.h5").exists()


def test_each_variant_is_judged_stored_and_resumed(tmp_path: Path) -> None:
    """Verdicts travel with each variant: in the store's parts (a resume skips finished
    variants and keeps theirs), in the HDF5 reopened by ``crankfe.open``; a variant that
    fails a requirement is not ranked as acceptable."""
    import crankfe

    plan = load_plan(_write(tmp_path))
    result = run_api_sweep(plan, tmp_path).sweep  # writes tmp_path/cw.h5
    rows = {r.name: r for r in result.rows}
    assert tuple(rows) == VARIANTS and result.requirements == NAMES
    for r in result.rows:
        assert tuple(v.name for v in r.verdicts) == NAMES
        v = {x.name: x for x in r.verdicts}
        assert v["light"].value == pytest.approx(25.5, abs=1.0) and v["light"].unit == "kg"
        assert v["balanced"].value == pytest.approx(r.static_unbalance)
        assert v["first mode"].passed and v["first mode"].unit == "Hz"
        # the crank's first mode (~450 Hz), past the block's 6 on its mounts (a rigid block
        # has 6 rigid-body DOF, so 6 suspension modes, 16-32 Hz): mode 7, not mode 1
        assert 300.0 < v["first mode"].value < 600.0 and v["first mode"].where == "mode 7"
        assert v["J3 rms"].where == "LC3 J3 (radial)" and v["J3 rms"].value > 0
        assert v["bearing"].unit == "N" and v["bearing"].where.startswith("LC3 J")
    assert rows["lopsided"].failed_requirements == ("balanced",)
    assert "lopsided" not in [r.name for r in result.ranked]
    status = {row.variant.name: row.status for row in result.ranking()}
    assert status["lopsided"] == "fails requirements" and status["original"] == "ok"

    seen: list[str] = []
    store = SweepStore(tmp_path / "cw.h5", {})
    again = sw.run_sweep(plan, store, on_result=lambda r: seen.append(r.name))
    assert seen == [] and again.rows == result.rows  # nothing recomputed, verdicts kept

    opened = crankfe.open(tmp_path / "cw.h5")
    assert isinstance(opened, crankfe.SweepResults)
    assert {r.name: r for r in opened.sweep.rows} == rows  # in the order written
    assert opened.sweep.best == result.best and opened.sweep.requirements == NAMES

    # changed requirements judge every variant again (they are part of the fingerprint)
    stricter = load_plan(_write(tmp_path, first_mode="1000 Hz"))
    third = sw.run_sweep(stricter, store, on_result=lambda r: seen.append(r.name))
    assert seen == list(VARIANTS) and third.best is None
    assert all("first mode" in r.failed_requirements for r in third.rows)


def test_sweep_exit_codes_junit_and_json(tmp_path: Path) -> None:
    """Exit 0 while a variant meets every requirement (others may fail theirs), 3 when
    none does; JUnit holds one test case per variant × requirement; the JSON and the
    printed table name each variant's verdicts."""
    out = tmp_path / "out"
    path = _write(tmp_path)
    junit, js = tmp_path / "sweep.xml", tmp_path / "sweep.json"
    runner = CliRunner()
    args = ["sweep", str(path), "--out", str(out), "--no-plots", "--junit", str(junit),
            "--json", str(js)]  # fmt: skip
    res = runner.invoke(cli.app, args)
    assert res.exit_code == 0, res.output
    assert "requirements per variant" in res.stdout and "fails balanced" in res.stdout
    assert "requirements: 3 of 4 variants meet every requirement" in res.stdout
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("tests") == "20" and suite.get("failures") == "1"
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases[:5]] == [f"original: {n}" for n in NAMES]
    failed = [c for c in cases if c.find("failure") is not None]
    assert [(c.get("classname"), c.get("name")) for c in failed] == [
        ("crankfe.cw.lopsided", "lopsided: balanced")
    ]
    doc = json.loads(js.read_text())
    assert doc["kind"] == "sweep" and doc["exit_code"] == 0 and doc["passed"]
    assert len(doc["requirements"]) == 20 and {r["variant"] for r in doc["requirements"]} == set(
        VARIANTS
    )
    lop = next(r for r in doc["results"]["ranking"] if r["variant"] == "lopsided")
    assert lop["status"] == "fails requirements" and lop["failed_requirements"] == ["balanced"]
    assert "fails balanced" in (out / "cw_ranking.md").read_text()

    _write(tmp_path, first_mode="1000 Hz")  # no variant meets it
    res = runner.invoke(cli.app, args)
    assert res.exit_code == 3, res.output
    assert "no acceptable variant" in res.stdout
    assert (out / "cw.h5").exists() and (out / "cw_ranking.md").exists()
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("failures") == "5"
    doc = json.loads(js.read_text())
    assert doc["exit_code"] == 3 and not doc["passed"]


def test_a_sweep_without_requirements_keeps_its_exit_code(tmp_path: Path) -> None:
    """No requirements: exit 0 even when the limits reject every variant (as before)."""
    head, rest = SWEEP.split("requirements:\n", 1)
    text = head + "limits: {{static_unbalance: 0 kg m}}\n" + rest[rest.index("steps:") :]
    path = _write(tmp_path, text=text.format(base=INSTALLED))
    plan = load_plan(path)
    assert plan.requirements == ()
    res = CliRunner().invoke(cli.app, ["sweep", str(path), "--out", str(tmp_path / "o"),
                                       "--no-plots", "--json", "-"])  # fmt: skip
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["requirements"] == [] and doc["passed"]
