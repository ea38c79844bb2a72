"""``crankfe runup`` end to end: files, /runup layout, critical speeds, exit codes."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
from typer.testing import CliRunner

from crankfe import cli

ROOT = Path(__file__).resolve().parent.parent
RUNUP = ROOT / "cases" / "i4_runup.yaml"
runner = CliRunner()


def _small(tmp_path: Path) -> Path:
    """The bundled run-up, 1000…6000 rpm by 1000, orders to 3 (fast)."""
    text = RUNUP.read_text(encoding="utf-8")
    for old, new in (("rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}",
                      "rpm: {from: 1000 rpm, to: 6000 rpm, step: 1000 rpm}"),
                     ("max_order: 12 ", "max_order: 3 "),
                     ("pressure_file: i4_pressure_trace.csv",
                      f"pressure_file: {ROOT / 'cases' / 'i4_pressure_trace.csv'}")):  # fmt: skip
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "small.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_runup_writes_its_files_and_the_critical_speeds(tmp_path: Path) -> None:
    """/runup holds RMS (r, j, 3) per quantity, the order cuts whose mean squares sum to
    the RMS, and the crossings 60 f_n / k of the installed modes inside the range."""
    out = tmp_path / "out"
    res = runner.invoke(cli.app, ["runup", str(_small(tmp_path)), "--out", str(out), "--no-plots"])
    assert res.exit_code == 0, res.output
    assert "critical speeds in the range; peak at J" in res.stdout
    with h5py.File(out / "small_runup.h5") as f:
        g = f["runup"]
        np.testing.assert_array_equal(g["rpm"][()], [1000, 2000, 3000, 4000, 5000, 6000])
        assert g.attrs["quantity"] == "relative_acceleration"
        assert g.attrs["excitation"].startswith("pressure trace at every speed")
        rms, cuts = g["rms/relative_acceleration"][()], g["orders_rms/relative_acceleration"][()]
        assert rms.shape == (6, 5, 3) and cuts.shape == (6, 6, 5, 3)
        np.testing.assert_allclose(rms**2, (cuts**2).sum(axis=1), rtol=1e-12)
        c = g["campbell"]
        fn = c["natural_frequencies"][()]
        np.testing.assert_allclose(c["rpm"][()], 60 * c["frequency"][()] / c["order"][()])
        expected = sum(1000 <= 60 * f / k <= 6000 for f in fn for k in g["orders"][()])
        assert c["rpm"].size == expected > 0
    lines = (out / "small_runup_rms.csv").read_text().splitlines()
    assert len(lines) == 1 + 7 * 6 * 5
    assert (out / "small_critical_speeds.csv").read_text().count("\n") == 1 + expected


def test_runup_needs_a_pressure_trace(tmp_path: Path) -> None:
    """A run-up on the random band: exit 2, one line naming load_cases.runup, no files."""
    text = (ROOT / "cases" / "i4_installed.yaml").read_text(encoding="utf-8")
    text = text.replace("  compare_at: J2", "  runup: {rpm: {from: 1000, to: 2000, step: 500}}\n"
                        "  compare_at: J2")  # fmt: skip
    path = tmp_path / "r.yaml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    res = runner.invoke(cli.app, ["runup", str(path), "--out", str(out)])
    assert res.exit_code == 2 and "load_cases.runup" in res.stderr and not out.exists()
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1
    res = runner.invoke(cli.app, ["runup", str(ROOT / "cases" / "i4_installed.yaml")])
    assert res.exit_code == 2 and "load_cases.runup: missing" in res.stderr
