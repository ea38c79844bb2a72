"""Every numeric dataset of every kind of result file carries a ``units`` attribute
(issue 25): an SI unit, or ``"1"`` for a dimensionless number, count, index or flag;
text datasets (labels) carry none.  The singular ``unit`` is no longer written.

Reference: docs/results-format.md ("Units"), the rule each writer follows; the files are
written by the commands themselves (``crankfe modal`` … ``crankfe update``) on the
bundled cases, the run-up and sweep shortened (tests/_result_files.py); a kind added
there is walked here too."""

from __future__ import annotations

from pathlib import Path

import h5py
import pytest

CASES = Path(__file__).resolve().parent.parent / "cases"


_OPTIMIZE = """name: units
base_case: {base}
variables:
  - {{name: e1, webs: [1], key: counterweight_extent, min: 45 mm, max: 55 mm}}
objective: {{minimize: static_unbalance}}
search: {{population: 5, generations: 1, local_evaluations: 5, tolerance: 1e-3}}
"""


@pytest.fixture(scope="module")
def files(result_files: dict[str, Path], tmp_path_factory: pytest.TempPathFactory
          ) -> dict[str, Path]:  # fmt: skip
    """One file of every kind, each written by its command (tests/_result_files.py,
    written once per session), and an optimisation's (geometry only: no model built)."""
    from typer.testing import CliRunner

    from crankfe import cli

    out = tmp_path_factory.mktemp("optimize")
    problem = out / "opt.yaml"
    problem.write_text(_OPTIMIZE.format(base=CASES / "i4_installed.yaml"), encoding="utf-8")
    res = CliRunner().invoke(cli.app, ["optimize", str(problem), "--no-plots", "--out", str(out)])
    assert res.exit_code == 0, res.output
    return {**result_files, "optimize": out / "opt.h5"}


def _walk(f: h5py.File) -> tuple[dict[str, h5py.Dataset], list[str]]:
    """(every dataset by path, every group's path)."""
    found: dict[str, h5py.Dataset] = {}
    groups: list[str] = []

    def visit(name: str, obj: object) -> None:  # visititems stops on a non-None return
        if isinstance(obj, h5py.Dataset):
            found[name] = obj
        else:
            groups.append(name)

    f.visititems(visit)
    return found, groups


def test_every_numeric_dataset_of_every_kind_has_units(files: dict[str, Path]) -> None:
    """No numeric dataset of any kind lacks ``units`` (a non-empty string); no text
    dataset has one; no dataset or group uses the old spelling ``unit``."""
    for kind, path in files.items():
        with h5py.File(path) as f:
            assert f.attrs["kind"] == kind
            found, groups = _walk(f)
            assert kind == "sweep" or len(found) > 5, (kind, sorted(found))
            missing = [n for n, d in found.items() if d.dtype.kind not in "OSU"
                       and not str(d.attrs.get("units", ""))]  # fmt: skip
            assert not missing, (kind, missing)
            text = [n for n, d in found.items() if d.dtype.kind in "OSU" and "units" in d.attrs]
            assert not text, (kind, text)
            old = [n for n in (*found, *groups) if "unit" in f[n].attrs]
            assert not old, (kind, old)


def test_the_units_are_the_quantities_own(files: dict[str, Path]) -> None:
    """Spot checks against the quantities' definitions: frequencies in Hz, a PSD in the
    square of its quantity's unit per Hz, the cumulative RMS in the unit itself, the
    mode shapes in the DOF's units with their mass normalisation stated, a run-up's
    speeds in rpm, force cross spectra in N²/Hz."""
    with h5py.File(files["run"]) as f:
        assert f["modal/frequencies"].attrs["units"] == "Hz"
        assert f["frf/frequencies"].attrs["units"] == "Hz"
        acc = f["response/LC3/acceleration"]
        assert acc.attrs["units"] == "m/s^2"
        assert acc["psd"].attrs["units"] == "(m/s^2)^2/Hz"
        assert acc["cumulative_rms"].attrs["units"] == "m/s^2"
        assert f["rms/bearing_force"].attrs["units"] == "N"
        assert f["loads/LC3/cross"].attrs["units"] == "N^2/Hz"
        shapes = f["modal/shapes"].attrs
        assert shapes["units"].startswith("m (ux, uy, uz rows), rad (rx, ry, rz rows)")
        assert "shapes.T @ M @ shapes = I" in shapes["normalisation"]
        assert f["model/nodes"].attrs["units"] == "m"
        assert f["model/sections/Iy"].attrs["units"] == "m^4"
        assert f["modal/energy_fractions"].attrs["units"] == "1"
    with h5py.File(files["runup"]) as f:
        assert f["runup/rpm"].attrs["units"] == "rpm"
        assert f["runup/campbell/frequency"].attrs["units"] == "Hz"
    with h5py.File(files["correlation"]) as f:
        assert f["pairs/error_pct"].attrs["units"] == "%"
        assert f["frequencies/test"].attrs["units"] == "Hz"
    with h5py.File(files["sweep"]) as f:
        assert f.attrs["rms_units"] == "m/s^2" and "unit" not in f.attrs
