"""The command line end to end: exit codes, one-line errors, outputs, lazy imports."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from _crankfe_io_fakes import fake_model, fake_result
from typer.testing import CliRunner

from crankfe import cli
from crankfe.api.study import Study
from crankfe.io.results import read_summary

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "cases" / "i4_reference.yaml"
INSTALLED = ROOT / "cases" / "i4_installed.yaml"
ONE_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+): (?P<key>[^\s:]+): (?P<what>[^\n]+)\n$")

runner = CliRunner()


def _core_ready() -> bool:
    try:
        from crankfe.core.geometry.massprops import geometry_mass_properties  # noqa: F401
        from crankfe.core.model.build import build_model  # noqa: F401
    except ImportError:
        return False
    return True


needs_core = pytest.mark.skipif(
    not _core_ready(), reason="numerical core (crankfe.core.model.build) is not importable yet"
)


def mutated(tmp_path: Path, old: str, new: str) -> Path:
    text = REFERENCE.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


BAD_INPUTS = {
    "unknown key": ("    length: 26 mm", "    lenght: 26 mm", "crankshaft.pins.lenght"),
    "wrong unit": ("crank_radius: 43 mm", "crank_radius: 43 GPa", "crankshaft.crank_radius"),
    "negative length": ("    diameter: 48 mm", "    diameter: -48 mm", "crankshaft.pins.diameter"),
    "zero length": ("  nose:  {diameter: 38 mm, length: 50 mm}",
                    "  nose:  {diameter: 38 mm, length: 0 mm}", "crankshaft.nose.length"),
    "pin not reaching web": ("pin_extent: 30 mm", "pin_extent: 10 mm",
                             "crankshaft.webs.pin_extent"),
    "web missing journal": ("counterweight_extent: 50 mm", "counterweight_extent: 5 mm",
                            "crankshaft.webs.counterweight_extent"),
    "override index": ("      3: {length: 26 mm}", "      0: {length: 26 mm}",
                       "crankshaft.journals.overrides.0"),
    "bad yaml": ("name: I4 reference", "name: [I4 reference", "(yaml)"),
}  # fmt: skip


@pytest.mark.parametrize("command", ["check", "modal", "draw"])
@pytest.mark.parametrize("problem", sorted(BAD_INPUTS))
def test_bad_input_one_line_exit_2_nothing_written(
    tmp_path: Path, command: str, problem: str
) -> None:
    old, new, key = BAD_INPUTS[problem]
    path = mutated(tmp_path, old, new)
    out = tmp_path / "out"
    args = [command, str(path)] + (["--out", str(out)] if command != "check" else [])
    result = runner.invoke(cli.app, args)
    assert result.exit_code == 2, result.output
    match = ONE_LINE.match(result.stderr)
    assert match is not None, result.stderr
    assert match["file"] == str(path) and match["key"] == key and int(match["line"]) > 0
    assert result.stdout == ""
    assert not out.exists()


@pytest.mark.parametrize("command", ["check", "modal", "draw"])
def test_missing_file_exit_2(tmp_path: Path, command: str) -> None:
    result = runner.invoke(cli.app, [command, str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2
    assert result.stderr == f"{tmp_path / 'nope.yaml'}:0: (file): no such file\n"


def test_console_script_prints_no_traceback(tmp_path: Path) -> None:
    path = mutated(tmp_path, "crank_radius: 43 mm", "crank_radius: 43 kg")
    proc = subprocess.run(
        [sys.executable, "-m", "crankfe.cli", "modal", str(path), "--out", str(tmp_path / "o")],
        capture_output=True, text=True, check=False, cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1
    assert ONE_LINE.match(proc.stderr)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_help_does_not_import_heavy_modules() -> None:
    code = (
        "import sys, crankfe.cli; "
        "print(sorted(m for m in ('numpy', 'scipy', 'h5py', 'pydantic', 'yaml', 'rich') "
        "if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "[]"


COMMANDS = ("check", "draw", "modal", "show", "schema", "firing", "sweep", "run", "frf",
            "plot", "correlate", "update", "runup", "diff", "export", "optimize")  # fmt: skip


def test_help_lists_the_commands() -> None:
    result = runner.invoke(cli.app, ["--help"])
    assert result.exit_code == 0
    for command in COMMANDS:
        assert command in result.stdout
    assert {c.name or c.callback.__name__ for c in cli.app.registered_commands} == set(COMMANDS)


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_has_help(command: str) -> None:
    """``crankfe COMMAND --help`` exits 0 and shows that command's usage line."""
    result = runner.invoke(cli.app, [command, "--help"])
    assert result.exit_code == 0, result.output
    assert f" {command} [OPTIONS]" in result.stdout


@pytest.mark.parametrize(("module", "command"), [("crankfe", "update"), ("crankfe.cli", "firing")])
def test_python_dash_m_runs_every_command_group(module: str, command: str) -> None:
    """``python -m crankfe`` and ``python -m crankfe.cli`` register the firing and FRF
    groups too (before the cli package, ``-m crankfe.cli firing --help`` said "No such
    command": the group modules were imported at the bottom of the running module)."""
    proc = subprocess.run([sys.executable, "-m", module, command, "--help"],
                          capture_output=True, text=True, check=False)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert f"{command} [OPTIONS]" in proc.stdout


def test_schema_is_json_schema_forbidding_unknown_keys() -> None:
    result = runner.invoke(cli.app, ["schema"])
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["additionalProperties"] is False
    assert {"material", "crankshaft"} <= set(schema["required"])
    defs = schema["$defs"]
    assert defs["WebsSpec"]["additionalProperties"] is False
    assert "plain numbers are degrees" in json.dumps(defs["CrankshaftSpec"])


# --- modal and show without the core: build and solve replaced by fakes ------------------


@pytest.fixture
def fake_core(monkeypatch: pytest.MonkeyPatch) -> None:
    import crankfe.core.dynamics.modal as modal

    monkeypatch.setattr(Study, "_build", lambda self, condense=True: fake_model())
    monkeypatch.setattr(modal, "solve_modes", lambda *_, **__: fake_result(3))


def test_mode_table_fits_80_columns_without_noise_or_empty_block(
    tmp_path: Path, fake_core: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On an 80-column terminal the mode table fits (before: 'out-pla…', 'y-bendi…'), a
    model without a block has no block column, round-off energy (−1e-17) prints 0.0."""
    import crankfe.core.dynamics.modal as modal

    res = fake_result(3)
    noisy = res.energy_fractions.copy()
    noisy[:, 1] = -1e-17
    monkeypatch.setattr(modal, "solve_modes", lambda *_, **__: replace(
        res, energy_fractions=noisy))  # fmt: skip
    result = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", str(tmp_path)],
                           env={"COLUMNS": "80"})  # fmt: skip
    assert result.exit_code == 0, result.output
    lines = [t for t in result.stdout.splitlines() if not t.startswith("wrote ")]  # paths
    assert max(len(line) for line in lines) <= 80
    assert "…" not in result.stdout and "-0.0" not in result.stdout
    header = next(line for line in lines if "mode" in line and "f [Hz]" in line)
    assert "y-bend" in header and "block" not in header


def test_modal_writes_outputs_and_show_reads_them(tmp_path: Path, fake_core: None) -> None:
    out = tmp_path / "res"
    result = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "in-plane" in result.stdout and "512.2" in result.stdout
    assert sorted(p.name for p in out.iterdir()) == [
        "i4_reference.h5", "i4_reference_modes.csv", "i4_reference_modes.md"
    ]  # fmt: skip
    shown = runner.invoke(cli.app, ["show", str(out / "i4_reference.h5")])
    assert shown.exit_code == 0, shown.output
    assert "I4 reference crankshaft, free-free" in shown.stdout
    assert "18 DOF" in shown.stdout and "1500.5" in shown.stdout


def test_analysis_failure_exit_1_nothing_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import crankfe.core.dynamics.modal as modal

    def fail(*_: object, **__: object) -> None:
        raise modal.AnalysisError("found 5 rigid-body modes, expected 6")

    monkeypatch.setattr(Study, "_build", lambda self, condense=True: fake_model())
    monkeypatch.setattr(modal, "solve_modes", fail)
    out = tmp_path / "res"
    result = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", str(out)])
    assert result.exit_code == 1, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert result.stderr == f"{REFERENCE}: analysis failed: found 5 rigid-body modes, expected 6\n"
    assert not out.exists()


def test_numerical_failure_exit_1_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import crankfe.core.dynamics.modal as modal

    def singular(*_: object, **__: object) -> None:
        raise RuntimeError("Factor is exactly singular")

    monkeypatch.delenv("CRANKFE_DEBUG", raising=False)
    monkeypatch.setattr(Study, "_build", lambda self, condense=True: fake_model())
    monkeypatch.setattr(modal, "solve_modes", singular)
    result = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert result.stderr.count("\n") == 1
    assert "analysis failed: RuntimeError: Factor is exactly singular" in result.stderr
    assert not (tmp_path / "o").exists()


def test_show_rejects_a_file_that_is_not_a_result(tmp_path: Path) -> None:
    bogus = tmp_path / "x.h5"
    bogus.write_text("not hdf5")
    result = runner.invoke(cli.app, ["show", str(bogus)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{bogus}:0: (file): not a crankfe result file")


# --- end to end with the real core ------------------------------------------------------


@needs_core
@pytest.mark.parametrize("case", [REFERENCE, INSTALLED], ids=["reference", "installed"])
def test_check_bundled_case(case: Path) -> None:
    result = runner.invoke(cli.app, ["check", str(case)])
    assert result.exit_code == 0, result.output
    for word in ("nodes", "beam elements", "superelements", "DOF", "mass", "CG", "inertia"):
        assert word in result.stdout
    assert re.search(r"journal points\s+J1 J2 J3 J4 J5", result.stdout)


@needs_core
@pytest.mark.parametrize("case", [REFERENCE, INSTALLED], ids=["reference", "installed"])
def test_modal_bundled_case(tmp_path: Path, case: Path) -> None:
    result = runner.invoke(cli.app, ["modal", str(case), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(f"{case.stem}{s}" for s in (".h5", "_modes.csv", "_modes.md"))
    summary = read_summary(tmp_path / f"{case.stem}.h5")
    f = summary.frequencies
    assert f.size >= 1 and np.all(f > 0) and np.all(np.diff(f) >= 0)
    assert summary.free == (case == REFERENCE)
    if case == REFERENCE:
        assert summary.rigid_frequencies.size == 6 and f.size == 10
        assert set(summary.families) == {"in-plane", "out-plane"}
    else:
        assert f.max() < 2000.0
    assert summary.orthogonality_error < 1e-6


def test_deprecated_on_key_warns_in_one_line_and_runs(tmp_path: Path) -> None:
    """`on:` still works (exit 0), with one warning line on stderr naming file, line, key."""
    path = mutated(tmp_path, "relative_to: flange", "on: flange")
    result = runner.invoke(cli.app, ["check", str(path)])
    assert result.exit_code == 0, result.output
    (line,) = result.stderr.splitlines()
    assert line.startswith(f"warning: {path}:") and "lumped_masses.flywheel.on: deprecated" in line


def test_a_result_that_cannot_be_written_is_one_line_exit_1(tmp_path: Path) -> None:
    """A table's file name taken by a directory: one line naming the output, exit 1,
    no traceback and nothing renamed into place (the review of issue 20 found a
    traceback with the HDF5 and CSV files left behind)."""
    (tmp_path / "i4_reference_modes.md").mkdir()
    result = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", str(tmp_path)])
    assert result.exit_code == 1 and result.stderr.count("\n") == 1, result.output
    assert "cannot write the results" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["i4_reference_modes.md"]
