"""The front door (issue 20): ``crankfe.Study`` under every command, results that save and
reopen themselves as their own type, one assembly and one eigensolution for ``run``.

References: the reopened results are compared with the fresh ones of the same process
(same type, same numbers, same ranking); the counts are of calls into the core."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

import crankfe
from crankfe import cli

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"
runner = CliRunner()


def _count_core_calls(monkeypatch: pytest.MonkeyPatch) -> Counter[str]:
    """Count calls of assemble and solve_modes, wherever a module holds them."""
    import crankfe.core.dynamics.modal as modal
    import crankfe.core.model.assembly as assembly

    counts: Counter[str] = Counter()
    for name, target in (("assemble", assembly.assemble), ("solve_modes", modal.solve_modes)):

        def counted(*a, _f=target, _n=name, **k):  # type: ignore[no-untyped-def]
            counts[_n] += 1
            return _f(*a, **k)

        for mod in list(sys.modules.values()):
            if (mod.__name__ or "").startswith("crankfe") and getattr(mod, name, None) is target:
                monkeypatch.setattr(mod, name, counted)
    return counts


def test_run_assembles_once_and_solves_the_modes_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``crankfe run`` on the installed I4: one assembly, one eigensolution (before the
    front door: 4 assemblies and 3 solves), and its file holds modal, FRF and firing."""
    counts = _count_core_calls(monkeypatch)
    out = tmp_path / "out"
    res = runner.invoke(cli.app, ["run", str(CASES / "i4_installed.yaml"), "-o", str(out),
                                  "--no-plots"])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert counts == {"assemble": 1, "solve_modes": 1}
    with h5py.File(out / "i4_installed.h5") as f:
        assert f.attrs["kind"] == "run" and {"modal", "frf", "rms", "loads"} <= set(f)


def test_run_serves_the_modal_table_from_the_wide_solve() -> None:
    """The modes ``run`` serves for the modal table equal a direct solve of the case's
    own ``analysis`` settings to 1e-9 (the same eigenpairs from a wider solve)."""
    from crankfe.core.dynamics.modal import solve_modes

    study = crankfe.Study.from_file(CASES / "i4_installed.yaml")
    run = study.run()
    alone = solve_modes(study.model, study.case.modal, study.case.free)
    np.testing.assert_allclose(run.frequencies, alone.frequencies, rtol=1e-9)
    assert run.families == tuple(alone.families)
    assert run.modes.orthogonality_error < 1e-9


@pytest.fixture(scope="module")
def files(result_files: dict[str, Path]) -> dict[str, Path]:
    """One file of every kind, each written by its command (tests/_result_files.py)."""
    return result_files


def test_open_returns_a_distinct_type_for_every_kind(files: dict[str, Path]) -> None:
    """Every kind of file opens as its own type, read from its ``kind`` attribute."""
    types = {kind: type(crankfe.open(path)) for kind, path in files.items()}
    assert len(set(types.values())) == len(types) == 8
    for kind, t in types.items():
        assert t.kind == kind
        with h5py.File(files[kind]) as f:
            assert f.attrs["kind"] == kind and f.attrs["schema_version"] == 1


def test_show_and_plot_dispatch_on_every_kind(files: dict[str, Path], tmp_path: Path) -> None:
    """``show`` prints every kind (exit 0, something kind-specific), ``plot`` draws its
    figures: the run-up all four of RMS, order cuts, Campbell and waterfall."""
    expect = {"modal": "elastic modes", "frf": "elastic modes", "firing": "highest load case",
              "run": "highest load case", "runup": "critical speeds", "sweep": "best variant",
              "correlation": "MAC", "update": "after"}  # fmt: skip
    for kind, path in files.items():
        res = runner.invoke(cli.app, ["show", str(path)])
        assert res.exit_code == 0, (kind, res.output)
        assert expect[kind] in res.stdout, (kind, res.stdout[-600:])
    res = runner.invoke(cli.app, ["plot", str(files["runup"]), "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    for name in ("rms", "order_cuts", "campbell", "waterfall", "mode_shapes"):
        assert (tmp_path / f"runup_runup_{name}.png").stat().st_size > 10_000, name


def test_fresh_and_reopened_results_agree(tmp_path: Path) -> None:
    """A firing result and the same one reopened: same type, RMS table and ranking."""
    study = crankfe.Study.from_file(CASES / "i4_installed.yaml")
    fresh = study.firing()
    again = crankfe.open(fresh.save(tmp_path / "f.h5"))
    assert type(again) is type(fresh)
    for q in fresh.table.quantities:
        np.testing.assert_array_equal(again.table.values(q), fresh.table.values(q))
    assert again.highest_load_case() == fresh.highest_load_case()
    assert again.highest_journal() == fresh.highest_journal()
    np.testing.assert_array_equal(again.modes.shapes, fresh.modes.shapes)


def test_a_file_of_another_schema_fails_in_one_line(tmp_path: Path) -> None:
    """A result file of an unknown schema, and an HDF5 file with no kind, fail with one
    line naming what wrote them (exit 2 from ``show``)."""
    study = crankfe.Study.from_file(CASES / "i4_reference.yaml")
    path = study.modal().save(tmp_path / "m.h5")
    with h5py.File(path, "a") as f:
        f.attrs["schema_version"] = 99
    with pytest.raises(crankfe.ResultFileError, match=r"schema 99; this crankfe .* reads schema 1"):
        crankfe.open(path)
    res = runner.invoke(cli.app, ["show", str(path)])
    assert res.exit_code == 2 and res.stderr.count("\n") == 1 and "schema 99" in res.stderr
    with h5py.File(path, "a") as f:
        del f.attrs["kind"]
    with pytest.raises(crankfe.ResultFileError, match="no kind and schema_version"):
        crankfe.open(path)


def test_bad_input_is_a_case_error_on_its_key() -> None:
    """The API raises the command line's one-line error, with its key as an attribute."""
    study = crankfe.Study.from_file(CASES / "i4_reference.yaml")
    with pytest.raises(crankfe.CaseError) as info:
        study.firing()
    assert info.value.key == "load_cases" and "missing" in info.value.message


def test_import_crankfe_is_light() -> None:
    """``import crankfe`` imports neither numpy nor the API (they load on first use)."""
    import subprocess

    code = "import sys, crankfe; print('numpy' in sys.modules, 'crankfe.api' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_an_unknown_frf_method_is_bad_input_through_the_api() -> None:
    """``Study.frf(method="bogus")`` is a CaseError on frf.method, as ``--method`` is."""
    study = crankfe.Study.from_file(CASES / "i4_reference.yaml")
    with pytest.raises(crankfe.CaseError, match="must be modal, direct or auto"):
        study.frf(method="bogus")


def test_a_schema_version_that_is_no_number_is_one_line(tmp_path: Path) -> None:
    """A ``schema_version`` of "abc" is a ResultFileError naming the schema, not a crash."""
    path = crankfe.Study.from_file(CASES / "i4_reference.yaml").modal().save(tmp_path / "m.h5")
    with h5py.File(path, "a") as f:
        f.attrs["schema_version"] = "abc"
    with pytest.raises(crankfe.ResultFileError, match="schema -1"):
        crankfe.open(path)


def test_export_renames_nothing_when_a_target_is_a_directory(tmp_path: Path) -> None:
    """A table's name taken by a directory stops the export before any file is renamed
    into place (before: the HDF5 and CSV files were left beside a traceback)."""
    (tmp_path / "i4_reference_modes.md").mkdir()
    modal = crankfe.Study.from_file(CASES / "i4_reference.yaml").modal()
    with pytest.raises(IsADirectoryError):
        modal.export(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["i4_reference_modes.md"]


def test_diff_compares_correlation_and_update(files: dict[str, Path]) -> None:
    """``diff`` on test correlation and model updating (issue 21's leftover): a file
    against itself moves nothing; an update whose parameter moved 2 % and whose pairs
    are the un-updated ones shows the parameter beyond 1 % and each frequency error's
    change in percentage points, equal to the before→after difference of the report."""
    from dataclasses import replace

    from crankfe.api.diff import compare

    corr = crankfe.open(files["correlation"])
    same = compare(corr, corr)
    assert same.beyond(0.0) == () and same.kind == "correlation"
    assert sum(c.what.endswith(" FE f") for c in same.changes) == corr.pairs.n > 0
    upd = crankfe.open(files["update"])
    moved = replace(upd, values=upd.values * 1.02, after=upd.before)
    diff = compare(upd, moved)
    params = [c for c in diff.changes if c.what.startswith("parameter ")]
    assert len(params) == len(upd.parameters) and all(c.beyond(0.01) for c in params)
    assert all(abs(c.change_pct - 2.0) < 1e-9 for c in params)
    errors = [c for c in diff.changes if c.what.endswith("error to test")]
    want = upd.before.error_pct - upd.after.error_pct
    np.testing.assert_allclose([c.change_pct for c in errors], want, atol=1e-12)
    res = runner.invoke(cli.app, ["diff", str(files["update"]), str(files["update"])])
    assert res.exit_code == 0 and "within the tolerance" in res.stdout, res.output
