"""``crankfe firing`` / ``run`` / ``sweep`` end to end: files, HDF5 groups, exit codes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
from typer.testing import CliRunner

from crankfe import cli
from crankfe.io.tables import number_format

ROOT = Path(__file__).resolve().parent.parent
INSTALLED = ROOT / "cases" / "i4_installed.yaml"
runner = CliRunner()


def _small(tmp_path: Path, extra: str = "") -> Path:
    """The installed I4 with a coarse 1…2000 Hz grid (fast) and optional extra keys."""
    text = INSTALLED.read_text(encoding="utf-8")
    old = "excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz}"
    assert old in text
    text = text.replace(old, "excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 4 Hz}")
    path = tmp_path / "small.yaml"
    path.write_text(text + extra, encoding="utf-8")
    return path


def test_firing_writes_groups_tables_and_names_the_highest(tmp_path: Path) -> None:
    out = tmp_path / "out"
    res = runner.invoke(cli.app, ["firing", str(_small(tmp_path)), "--out", str(out),
                                  "--no-plots"])  # fmt: skip  # drawn by `plot` below
    assert res.exit_code == 0, res.output
    assert "highest load case at J2: LC" in res.stdout
    with h5py.File(out / "small_firing.h5") as f:
        assert {"model", "modal", "loads", "response", "rms"} <= set(f)
        rms = f["rms/acceleration"][()]
        reported = f["rms/relative_acceleration"][()]  # what the tables show
        assert rms.shape == (3, 5, 3)
        np.testing.assert_allclose(rms[..., 2] ** 2, rms[..., 0] ** 2 + rms[..., 1] ** 2)
        assert f["rms"].attrs["highest_load_case"] == "LC3"
        assert f["rms"].attrs["excitation"].startswith("flat random band 1–2000 Hz")
        assert f["rms"].attrs["quantity"] == "relative_acceleration"  # a block: relative
        assert f["rms/relative_acceleration"].attrs["frame"].startswith("relative")
        assert f["rms/acceleration"].attrs["frame"].startswith("absolute")
        psd = f["response/LC3/acceleration/psd"][()]
        freq = f["response/LC3/frequencies"][()]
        cum = f["response/LC3/acceleration/cumulative_rms"][()]
        np.testing.assert_allclose(cum[-1], np.sqrt(np.trapezoid(psd, freq, axis=0)))
        np.testing.assert_allclose(cum[-1], rms[2, :, :2])
        assert f["loads/LC3"].attrs["gas_force"] == np.pi * 0.086**2 * 60e5 / 4
    assert (out / "small_firing_rms.csv").read_text().count("\n") == 1 + 3 * 7 * 5
    # show and plot read the firing file back: RMS table, ranking, Figs. 7 and 8
    shown = runner.invoke(cli.app, ["show", str(out / "small_firing.h5")])
    assert shown.exit_code == 0, shown.output
    table = next(line for line in shown.stdout.splitlines() if "LC3" in line)
    fmt = number_format(reported[..., 2])  # one format for the table, as in _rms.md
    assert fmt(reported[2, 0, 2]) in table and "highest load case at J2: LC3" in shown.stdout
    again = tmp_path / "again"
    drawn = runner.invoke(cli.app, ["plot", str(out / "small_firing.h5"), "--out", str(again)])
    assert drawn.exit_code == 0, drawn.output
    for fig in ("fig7_load_cases", "fig8_journal_rms"):
        assert (again / f"small_firing_{fig}.png").stat().st_size > 10_000


def test_missing_or_bad_load_cases_exit_2_nothing_written(tmp_path: Path) -> None:
    out = tmp_path / "out"
    ref = ROOT / "cases" / "i4_reference.yaml"
    res = runner.invoke(cli.app, ["firing", str(ref), "--out", str(out)])
    assert res.exit_code == 2 and "load_cases" in res.stderr and not out.exists()
    bad = _small(tmp_path).read_text().replace("pin: 1 ", "pin: 7 ")
    (tmp_path / "bad.yaml").write_text(bad)
    res = runner.invoke(cli.app, ["firing", str(tmp_path / "bad.yaml"), "--out", str(out)])
    assert res.exit_code == 2 and "load_cases.pin: there is no pin 7" in res.stderr
    assert res.stderr.count("\n") == 1 and not out.exists()


def test_run_holds_modal_frf_and_firing_in_one_file(tmp_path: Path) -> None:
    out = tmp_path / "out"
    res = runner.invoke(cli.app, ["run", str(_small(tmp_path)), "--out", str(out), "--no-plots"])
    assert res.exit_code == 0, res.output
    with h5py.File(out / "small.h5") as f:
        assert {"model", "modal", "loads", "response", "rms"} <= set(f)
        assert "frf" in f  # the issue-#3 FRF group rides along


def test_help_stays_fast_and_light() -> None:
    heavy = "('numpy', 'h5py', 'matplotlib', 'scipy')"
    code = f"import sys, crankfe.cli; print(sorted(m for m in {heavy} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_figures_drawn_beside_the_run_and_skipped_when_matplotlib_is_broken(
    tmp_path: Path, monkeypatch
) -> None:
    """`firing` with figures: Figs. 7 and 8 are drawn (on the child process that imports
    matplotlib while the case is read, crankfe.core.runtime.parallel.Prepared) and reported.  A
    matplotlib that is installed but fails to import (its import made to raise
    ImportError, which the forked child inherits) skips the figures with one line, exit
    0, the results written and reported."""
    from crankfe.plots import firing as plots_firing

    case = _small(tmp_path)
    out = tmp_path / "out"
    res = runner.invoke(cli.app, ["firing", str(case), "--out", str(out)])
    assert res.exit_code == 0, res.output
    for fig in ("fig7_load_cases", "fig8_journal_rms"):
        png = out / f"small_firing_{fig}.png"
        assert png.stat().st_size > 10_000 and f"wrote {png}" in res.stdout

    def broken() -> None:
        raise ImportError("libfreetype.so.6: not found")

    monkeypatch.setattr(plots_firing, "pyplot", broken)
    out2 = tmp_path / "out2"
    res = runner.invoke(cli.app, ["firing", str(case), "--out", str(out2)])
    assert res.exit_code == 0 and res.exception is None, res.output
    assert "plots skipped: matplotlib cannot be imported: libfreetype" in res.stdout
    assert f"wrote {out2 / 'small_firing.h5'}" in res.stdout and not list(out2.glob("*.png"))
