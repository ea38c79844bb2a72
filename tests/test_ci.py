"""CI-native crankfe (issue 21): requirements that gate a pipeline (exit 3, /requirements,
JUnit, JSON, GitHub's step summary), ``crankfe diff``, logs that keep every number, a
closed pipe that exits 0, ``check --all``.

Everything runs on the one-throw TINY case of tests/_hostile_inputs.py (a second of
solving in all) and on i4_installed's cached firing run.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import pytest
from _hostile_inputs import TINY
from typer.testing import CliRunner

from crankfe import cli

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()

REQUIREMENTS = """
requirements:
  - {name: first mode, quantity: first_mode, min: 1 kHz}
  - {name: clear of orders, quantity: campbell_margin, margin: 5 %, orders: [1, 2],
     rpm: [800, 6000]}
  - {name: journal acceleration, quantity: rms, response: acceleration, max: 50 m/s^2}
  - {name: bearing force J1, quantity: bearing_force, max: 50 kN, journal: J1}
  - {name: mass, quantity: mass, max: 20 kg}
  - {name: balance, quantity: static_unbalance, max: 0.1 kg m}
"""


def tiny(tmp_path: Path, extra: str = REQUIREMENTS, name: str = "tiny") -> Path:
    """TINY with ``extra`` appended, written as ``name``.yaml."""
    path = tmp_path / f"{name}.yaml"
    path.write_text(TINY + extra, encoding="utf-8")
    return path


def invoke(*args: str, env: dict[str, str] | None = None) -> tuple[int, str, str]:
    r = runner.invoke(cli.app, [str(a) for a in args], env=env)
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r.exit_code, r.stdout, r.stderr


# --- (1) requirements in case files ---------------------------------------------------


def test_requirements_section_reads_units_and_rejects_bad_items(tmp_path: Path) -> None:
    """Limits with units come out SI; an unknown quantity, a duplicate name, an unknown
    journal or a limit of the wrong dimension is one line on its key (before: the key
    ``requirements`` itself was unknown)."""
    import crankfe

    case = crankfe.load_case(tiny(tmp_path))
    by = {r.name: r for r in case.requirements}
    assert by["first mode"].limit == 1000.0 and by["journal acceleration"].limit == 50.0
    assert by["clear of orders"].limit == 5.0 and by["clear of orders"].rpm == (800.0, 6000.0)
    assert by["bearing force J1"].journal == "J1" and by["mass"].sense == "max"
    bad = {
        "{name: x, quantity: masss, max: 1 kg}": ("requirements[0].quantity", "must be"),
        "{name: x, quantity: mass, max: 1 kg, journal: J1}": ("requirements[0].journal",
                                                               "unknown key"),
        "{name: x, quantity: rms, response: velocity, max: 3 kg}": ("requirements[0].max",
                                                                    "velocity"),
        "{name: x, quantity: bearing_force, max: 1 kN, journal: J7}": (
            "requirements[0].journal", "J1 … J2"),
    }  # fmt: skip
    for item, (key, what) in bad.items():
        code, _, err = invoke("check", tiny(tmp_path, f"requirements:\n  - {item}\n", "bad"))
        assert code == 2 and f":20: {key}: " in err and what in err, (item, err)
    dup = "requirements:\n" + "".join(
        f"  - {{name: x, quantity: mass, max: {m}}}\n" for m in (1, 2)
    )
    code, _, err = invoke("check", tiny(tmp_path, dup, "dup"))
    assert code == 2 and "requirements[1].name: duplicate name 'x'" in err


def test_fresh_and_reopened_results_are_judged_alike_and_stored(tmp_path: Path) -> None:
    """A fresh firing result carries its verdicts; /requirements holds them; the
    reopened file gives the same report, and judging the reopened result again gives
    it too (one code).  What firing cannot judge (unbalance) is listed as skipped."""
    import crankfe
    from crankfe.api.requirements import evaluate

    study = crankfe.Study.from_file(tiny(tmp_path))
    fresh = study.firing()
    report = fresh.requirements
    assert report is not None and report.skipped == ("balance",)
    verdicts = {v.name: v for v in report.verdicts}
    assert verdicts["first mode"].passed and not verdicts["journal acceleration"].passed
    assert verdicts["bearing force J1"].where.split()[1] == "J1"
    path = fresh.save(tmp_path / "t.h5")
    with h5py.File(path, "r") as f:
        assert list(f["requirements/passed"][()]) == [v.passed for v in report.verdicts]
    again = crankfe.open(path)
    assert again.requirements == report
    assert evaluate(study.case.requirements, again) == report
    checked = evaluate(study.case.requirements, study.check())
    assert {v.name for v in checked.verdicts} == {"mass", "balance"}


def test_a_failed_requirement_exits_3_after_writing_everything(tmp_path: Path) -> None:
    """firing: the requirements table (value, limit, margin, pass/FAIL) is printed, the
    files are written, exit 3, and ``show`` prints the stored verdicts; with the failing
    limit raised, exit 0; check judges mass and unbalance only."""
    out = tmp_path / "out"
    code, stdout, _ = invoke("firing", tiny(tmp_path), "--out", out, "--no-plots")
    assert code == 3, stdout
    assert re.search(r"journal acceleration .*≤ 50 m/s\^2 .* FAIL", stdout)
    assert (out / "tiny_firing.h5").exists() and "requirements: 4 passed, 1 failed" in stdout
    code, shown, _ = invoke("show", out / "tiny_firing.h5")  # the verdicts as stored
    assert code == 0 and "requirements: 4 passed, 1 failed" in shown
    fixed = tiny(tmp_path, REQUIREMENTS.replace("max: 50 m/s^2", "max: 1 km/s^2"), "fixed")
    assert invoke("firing", fixed, "--out", out, "--no-plots")[0] == 0
    code, stdout, _ = invoke("check", tiny(tmp_path))
    assert code == 0 and "requirements: 2 passed, 0 failed" in stdout


def test_bundled_case_has_requirements_that_pass() -> None:
    """cases/i4_installed.yaml carries a requirements section, every item judged by
    check or firing (the README's pipeline gates on it)."""
    import crankfe

    kinds = {r.kind for r in crankfe.load_case(ROOT / "cases" / "i4_installed.yaml").requirements}
    assert {"mass", "static_unbalance", "first_mode", "rms", "bearing_force"} <= kinds


# --- (2) JUnit, JSON, step summary ------------------------------------------------------


def test_junit_json_and_step_summary(tmp_path: Path) -> None:
    """--junit: one test case per requirement (failures and skips counted); --json: the
    crankfe-summary/1 document; GITHUB_STEP_SUMMARY: the Markdown appended."""
    step = tmp_path / "summary.md"
    step.write_text("earlier step\n", encoding="utf-8")
    junit, js = tmp_path / "r" / "j.xml", tmp_path / "r" / "s.json"
    code, stdout, _ = invoke("firing", tiny(tmp_path), "--out", tmp_path / "o", "--no-plots",
                             "--junit", junit, "--json", js,
                             env={"GITHUB_STEP_SUMMARY": str(step)})  # fmt: skip
    assert code == 3 and f"wrote {junit}" in stdout
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("tests") == "6" and suite.get("failures") == "1"
    names = [c.get("name") for c in suite.iter("testcase")]
    assert names[0] == "first mode" and "balance" in names
    doc = json.loads(js.read_text(encoding="utf-8"))
    assert doc["schema"] == "crankfe-summary/1" and doc["exit_code"] == 3
    assert doc["results"]["highest_journal"] in ("J1", "J2") and not doc["passed"]
    assert [r["name"] for r in doc["requirements"] if not r["passed"]] == ["journal acceleration"]
    text = step.read_text(encoding="utf-8")
    assert text.startswith("earlier step\n") and "FAILED (1 of 5 requirements)" in text
    code, stdout, _ = invoke("check", tiny(tmp_path), "--json", "-")
    assert code == 0 and json.loads(stdout)["results"]["mass_kg"] > 0


def test_an_unwritable_ci_file_is_bad_input_before_any_work(tmp_path: Path) -> None:
    """--junit naming a directory, --json under a file: one line, exit 2, nothing written
    (before the fix: a traceback after the analysis)."""
    out = tmp_path / "out"
    code, _, err = invoke("modal", tiny(tmp_path), "--out", out, "--junit", tmp_path)
    assert code == 2 and err.strip() == f"{tmp_path}:0: --junit: is a directory: give a file name"
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = invoke("check", tiny(tmp_path), "--json", blocker / "s.json")
    assert code == 2 and "--json: " in err and "is not a directory" in err
    assert not out.exists()


# --- (4) logs keep every number -----------------------------------------------------------


def test_narrow_pipe_keeps_every_number_in_the_md_format(tmp_path: Path) -> None:
    """At COLUMNS=24 off a terminal the RMS table is plain, no cell is cut ('…'), each
    row's numbers are those of the _rms.md file (one format), and no prose line, title
    included, is broken (before: '1.…', '(method ⏎ modal)')."""
    out = tmp_path / "out"
    code, stdout, _ = invoke("firing", tiny(tmp_path, ""), "--out", out, "--no-plots",
                             env={"COLUMNS": "24"})  # fmt: skip
    assert code == 0 and "…" not in stdout
    md = (out / "tiny_firing_rms.md").read_text(encoding="utf-8")
    for row in (line for line in md.splitlines() if line.startswith("| LC")):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert re.search(r"[\s│]+".join(map(re.escape, cells)), stdout), (cells, stdout)
    assert re.search(r"\(method modal\)", stdout)
    assert (
        "tiny one-throw crank: RMS acceleration [m/s^2] at the main journals (radial)\n" in stdout
    )


def test_one_number_format_per_table() -> None:
    """number_format: one fixed-point format for values of one decade range (no
    '1.269e+04' beside '3356'), scientific for a wider spread."""
    from crankfe.io.tables import number_format

    fmt = number_format([12686.0, 3356.3, 2544.0])
    assert [fmt(v) for v in (12686.0, 3356.3)] == ["12686", "3356"]
    wide = number_format([1.0e-5, 3.0e2])
    assert wide(300.0) == "3.000e+02" and wide(1e-5) == "1.000e-05"


HIGH_MODE = "requirements:\n  - {name: stiff, quantity: first_mode, min: 5 kHz}\n"


@pytest.mark.parametrize("requirement, expected", [("", 0), (HIGH_MODE, 3)])
def test_closed_pipe_exits_with_the_commands_own_code(
    tmp_path: Path, requirement: str, expected: int
) -> None:
    """A reader that closes stdout at once (``| head -0``): the files are all written and
    the exit code is the command's (0, or 3 for a failed requirement), never click's 1,
    nor a traceback."""
    case, out = tiny(tmp_path, requirement), tmp_path / "out"
    env = dict(os.environ, CRANKFE_QUIET="1")
    p = subprocess.Popen([sys.executable, "-m", "crankfe", "modal", str(case), "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)  # fmt: skip
    assert p.stdout is not None and p.stderr is not None
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=120) == expected, err
    assert "Traceback" not in err and (out / "tiny.h5").exists()


def test_bundled_cases_use_current_keys() -> None:
    """No bundled case warns (before: the deprecated ``on:`` of i4_runup, v8_crossplane)."""
    import crankfe

    for path in sorted((ROOT / "cases").glob("*.yaml")):
        text = path.read_text(encoding="utf-8")
        if "crankshaft:" in text:
            assert crankfe.load_case(path).warnings == (), path.name


# --- (5) check --all --------------------------------------------------------------------


def test_check_all_lists_every_problem(tmp_path: Path) -> None:
    """check --all: every schema problem on its own ``file:line: key`` line, in file
    order, exit 2 (before: the first and '(and 2 more problems)')."""
    text = TINY.replace("rho: 7850 kg/m^3}", "rho: 7850 kg/m^3, colour: red}")
    text = text.replace("crank_radius: 43 mm", "crank_radius: -43 mm")
    text = text.replace("pins: {diameter: 48 mm, length: 26 mm}", "pins: {diameter: 48 mm}")
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    code, stdout, err = invoke("check", "--all", path)
    lines = err.strip().splitlines()
    assert code == 2 and not stdout
    assert [line.split(": ")[1] for line in lines] == [
        "material.colour",
        "crankshaft.crank_radius",
        "crankshaft.pins.length",
    ]
    assert all(line.startswith(f"{path}:") for line in lines) and "more problem" not in err
    assert invoke("check", "--all", tiny(tmp_path, ""))[0] == 0


def test_check_all_lists_the_problems_past_the_schema(tmp_path: Path) -> None:
    """check --all past the schema: problems of parts that do not depend on each other
    each get their line (a measurement point beyond the shaft, a requirement on a journal
    the crank does not have), in file order; without --all one of them alone."""
    extra = ("measurement_points: [{name: far, x: 0.5 m}]\n"
             "requirements:\n  - {name: J9 force, quantity: bearing_force, max: 1 kN, "
             "journal: J9}\n")  # fmt: skip
    path = tiny(tmp_path, extra, "semantic")
    code, stdout, err = invoke("check", "--all", path)
    lines = err.strip().splitlines()
    assert code == 2 and not stdout, err
    assert [line.split(": ")[1] for line in lines] == [
        "measurement_points[0].x",
        "requirements[0].journal",
    ], err
    code, _, err = invoke("check", path)
    assert code == 2 and len(err.strip().splitlines()) == 1 and err.strip() in lines


# --- (3) crankfe diff ---------------------------------------------------------------------


def test_diff_exit_codes_and_mac_pairing(tmp_path: Path) -> None:
    """The same result: exit 0; stiffer bearings (+30 %): the modes move beyond 1 % →
    exit 3, within 50 % → 0; a modal and a firing file: exit 2.  Modes pair by MAC."""
    out = tmp_path / "out"
    base, stiff = tiny(tmp_path, ""), tiny(tmp_path, "", "stiff")
    stiff.write_text(stiff.read_text().replace("ky: 5e8 N/m, kz: 5e8", "ky: 6.5e8 N/m, kz: 6.5e8"))
    for case in (base, stiff):
        assert invoke("modal", case, "--out", out)[0] == 0
    a, b = out / "tiny.h5", out / "stiff.h5"
    code, stdout, _ = invoke("diff", a, a)
    assert code == 0 and "within the tolerance" in stdout and "MAC 1.000" in stdout
    js = tmp_path / "d.json"
    code, stdout, _ = invoke("diff", a, b, "--json", js)
    doc = json.loads(js.read_text())
    assert code == 3 and "**beyond**" in stdout and doc["schema"] == "crankfe-diff/1"
    assert not doc["within"] and any(c["beyond"] for c in doc["changes"])
    assert invoke("diff", a, b, "--rtol", "50%")[0] == 0
    assert invoke("firing", base, "--out", out, "--no-plots")[0] == 0
    code, _, err = invoke("diff", a, out / "tiny_firing.h5")
    assert code == 2 and "different kinds" in err


RUNUP = """
  runup: {rpm: {from: 1000, to: 3000, step: 500}}
requirements:
  - {name: quiet run-up, quantity: runup_peak, max: 1 m/s^2}
  - {name: clear of orders, quantity: campbell_margin, margin: 5, orders: [0.5, 1, 2]}
"""
HARMONIC = ("excitation: {type: harmonic, rpm: 3000, pressure_trace: [[0, 1 bar], "
            "[90, 2 bar], [180, 60 bar], [360, 1 bar], [540, 1 bar]]}")  # fmt: skip


def test_runup_judges_its_peak_and_margin_and_diffs_itself(tmp_path: Path) -> None:
    """runup: the peak over the speeds and journals against its limit (exit 3), the
    Campbell margin over the run-up's own range without ``rpm``; a run-up compared with
    its reopened file moves nothing."""
    import crankfe
    from crankfe.api.diff import compare

    text = TINY.replace(TINY.splitlines()[-1], "  " + HARMONIC) + RUNUP.lstrip("\n")
    case = tmp_path / "ru.yaml"
    case.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    code, stdout, _ = invoke("runup", case, "--out", out, "--no-plots")
    assert code == 3 and re.search(r"quiet run-up .* J\d at \d+ rpm .* FAIL", stdout), stdout
    assert re.search(r"clear of orders .*1000–3000 rpm .* pass", stdout), stdout
    again = crankfe.open(out / "ru_runup.h5")
    fresh = crankfe.Study.from_file(case).runup()
    diff = compare(fresh, again)
    assert diff.beyond(0.0) == () and "run-up peak rpm" in [c.what for c in diff.changes]


# --- (6) the CI recipe ------------------------------------------------------------------


def test_ci_recipe_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """docs/ci.md's workflow is valid YAML that uploads artefacts; its crankfe commands,
    run here in order, pass on the bundled case and write the JUnit files, and the same
    commands on a case with a broken requirement exit 3."""
    import yaml

    text = (ROOT / "docs" / "ci.md").read_text(encoding="utf-8")
    workflow = yaml.safe_load(re.search(r"```yaml\n(.*?)```", text, re.S).group(1))
    steps = workflow["jobs"]["crankfe"]["steps"]
    assert any("upload-artifact" in s.get("uses", "") for s in steps)
    commands = [line.strip() for s in steps for line in s.get("run", "").splitlines()
                if line.strip().startswith("crankfe ")]  # fmt: skip
    assert len(commands) >= 2
    (tmp_path / "cases").symlink_to(ROOT / "cases")
    monkeypatch.chdir(tmp_path)
    for command in commands:
        code, stdout, err = invoke(*command.split()[1:])
        assert code == 0, (command, stdout, err)
    junit = sorted(tmp_path.glob("reports/*.xml"))
    assert junit and all(ET.parse(p).getroot().find("testsuite") is not None for p in junit)
    broken = (ROOT / "cases" / "i4_installed.yaml").read_text().replace("max: 26 kg", "max: 20 kg")
    (tmp_path / "broken.yaml").write_text(broken)
    first = commands[0].split()[1:]
    code, _, _ = invoke(*[("broken.yaml" if a.endswith("i4_installed.yaml") else a) for a in first])
    assert code == 3


def test_first_mode_is_the_cranks_not_the_block_on_its_mounts(result_files) -> None:
    """An installed crank's first six modes are the engine block on its mounts (each
    with ≥ 50 % of its kinetic energy in the block, ~15–35 Hz); ``first_mode`` — the
    requirement, the summary's ``first_mode_hz`` — is the crankshaft's first elastic
    mode, the first with most of its energy in the shaft (reference: the result's own
    energy fractions; the free-free crank of i4_reference, with no block, keeps mode 1)."""
    import crankfe
    from crankfe.api.requirements import evaluate
    from crankfe.api.summary import key_results
    from crankfe.core.dynamics.modal import BLOCK_SHARE, ENERGY_COMPONENTS
    from crankfe.core.requirements import Requirement

    block = ENERGY_COMPONENTS.index("block")
    installed, free = crankfe.open(result_files["run"]), crankfe.open(result_files["modal"])
    e = installed.modes.energy_fractions
    k = next(j for j in range(e.shape[0]) if e[j, block] < BLOCK_SHARE)
    assert k >= 1 and all(e[j, block] >= BLOCK_SHARE for j in range(k))  # block modes first
    req = Requirement("stiff", "first_mode", 400.0)
    (v,) = evaluate((req,), installed).verdicts
    assert v.value == installed.frequencies[k] > 400.0 > installed.frequencies[k - 1]
    assert v.where.startswith(f"mode {k + 1},") and "block" in v.where
    assert key_results(installed)["first_mode_hz"] == v.value
    (v_free,) = evaluate((req,), free).verdicts
    assert v_free.value == free.frequencies[0] and v_free.where.startswith("mode 1,")


def test_first_mode_of_a_result_with_no_elastic_mode(tmp_path: Path) -> None:
    """A modal solve below the first mode (f_max 20 Hz on the one-throw TINY crank) has
    no elastic mode: ``first_mode`` is judged NaN ("no elastic mode of the crank", a
    failed limit) and the summary's ``first_mode_hz`` is None — no traceback (a review
    found both crashing on the empty energy-fraction table)."""
    import crankfe
    from crankfe.api.requirements import evaluate
    from crankfe.api.summary import key_results
    from crankfe.core.requirements import Requirement

    path = tiny(tmp_path, "", "none")
    path.write_text(path.read_text(encoding="utf-8").replace(
        "analysis: {n_modes: 4}", "analysis: {f_max: 20 Hz}"), encoding="utf-8")  # fmt: skip
    res = crankfe.Study.from_file(path).modal()
    assert res.frequencies.size == 0
    (v,) = evaluate((Requirement("stiff", "first_mode", 1000.0),), res).verdicts
    assert v.where == "no elastic mode of the crank" and v.value != v.value and not v.passed
    assert key_results(res)["first_mode_hz"] is None
