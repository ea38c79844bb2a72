"""HDF5 results and mode tables: round trip, layout, atomic writing."""

from __future__ import annotations

import csv
from datetime import datetime
from pathlib import Path

import h5py
import numpy as np
import pytest
from _crankfe_io_fakes import fake_model, fake_result

import crankfe
from crankfe.io import results as res
from crankfe.io.case import Case, load_case

REFERENCE = Path(__file__).resolve().parent.parent / "cases" / "i4_reference.yaml"


@pytest.fixture(scope="module")
def case() -> Case:
    return load_case(REFERENCE)


def test_h5_layout_and_attributes(tmp_path: Path, case: Case) -> None:
    model, result = fake_model(), fake_result(3)
    path = tmp_path / "out.h5"
    res.write_modal_h5(path, case, model, result)
    with h5py.File(path, "r") as f:
        assert f.attrs["crankfe_version"] == crankfe.__version__
        assert f.attrs["units"] == "SI"
        assert f.attrs["case_name"] == "i4_reference"
        assert f.attrs["case_text"] == REFERENCE.read_text(encoding="utf-8")
        created = datetime.fromisoformat(str(f.attrs["created_utc"]))
        assert created.utcoffset() is not None and created.utcoffset().total_seconds() == 0
        np.testing.assert_array_equal(f["model/nodes"][()], model.nodes)
        np.testing.assert_array_equal(f["model/beam_nodes"][()], model.beam_nodes)
        assert f["model/sections/name"].asstr()[()].tolist() == ["journal"]
        assert f["model/sections/A"][0] == pytest.approx(model.sections[0].A)
        assert f["model/superelements/name"].asstr()[()].tolist() == ["web 1"]
        np.testing.assert_array_equal(f["model/superelements/nodes"][()], [1, 2])
        np.testing.assert_array_equal(f["model/superelements/0/K"][()], model.superelements[0].Ke)
        assert f["model/point_masses/mass"][()].tolist() == [1.2, 0.55]
        assert f["model/point_masses/directions"][1].tolist() == [False, True, False]
        assert f["model/springs/node_b"][0] == -1 and f["model/springs/k"][0] == 5e8
        assert f["model/named_points/name"].asstr()[()].tolist() == ["J1", "nose"]
        np.testing.assert_array_equal(f["model/named_points/xyz"][0], model.nodes[1])
        np.testing.assert_array_equal(f["modal/frequencies"][()], result.frequencies)
        np.testing.assert_array_equal(f["modal/shapes"][()], result.shapes)
        assert f["modal/families"].asstr()[()].tolist() == list(result.families)
        comps = f["modal/energy_fractions"].attrs["components"].tolist()
        assert [c.decode() if isinstance(c, bytes) else c for c in comps] == [
            "y-bending", "z-bending", "torsion", "axial", "block"
        ]  # fmt: skip
        assert f["modal/effective_mass"].shape == (3, 6)
        assert f["modal/rigid_shapes"].shape == (18, 6)
        assert f["modal"].attrs["orthogonality_error"] == pytest.approx(3.2e-13)
        assert f["modal/mass_properties/mass"][()] == 11.5


def test_shapes_stored_as_dof_by_mode_whatever_the_solver_layout(
    tmp_path: Path, case: Case
) -> None:
    model, result = fake_model(), fake_result(2)
    transposed = result.__class__(**{**result.__dict__, "shapes": result.shapes.T})
    res.write_modal_h5(tmp_path / "t.h5", case, model, transposed)
    with h5py.File(tmp_path / "t.h5", "r") as f:
        np.testing.assert_array_equal(f["modal/shapes"][()], result.shapes)


def test_read_summary_round_trip(tmp_path: Path, case: Case) -> None:
    model, result = fake_model(), fake_result(4)
    files = res.write_outputs(tmp_path, case, model, result)
    s = res.read_summary(files.h5)
    assert (s.case_name, s.case_title) == ("i4_reference", case.title)
    assert (s.n_nodes, s.n_beams, s.n_superelements, s.n_dof) == (3, 2, 1, 18)
    assert (s.n_point_masses, s.n_springs) == (2, 1)
    assert s.named_points == ("J1", "nose")
    np.testing.assert_array_equal(s.frequencies, result.frequencies)
    assert s.families == result.families and s.free
    assert s.mass == 11.5 and s.rigid_frequencies.size == 6
    assert "modal/shapes" in s.datasets and "model/nodes" in s.datasets


def test_tables_hold_the_modes(tmp_path: Path, case: Case) -> None:
    result = fake_result(3)
    files = res.write_outputs(tmp_path, case, fake_model(), result)
    assert files.csv.name == "i4_reference_modes.csv"
    rows = list(csv.DictReader(files.csv.open(encoding="utf-8")))
    assert [int(r["mode"]) for r in rows] == [1, 2, 3]
    assert float(rows[0]["frequency_Hz"]) == pytest.approx(result.frequencies[0], abs=1e-6)
    assert rows[1]["family"] == "out-plane"
    assert float(rows[0]["y-bending_percent"]) == pytest.approx(70.0)
    assert float(rows[2]["meff_rz_kgm2"]) == pytest.approx(result.effective_mass[2, 5], rel=1e-6)
    md = files.markdown.read_text(encoding="utf-8")
    assert md.startswith(f"# {case.title}: elastic modes")
    assert "| 1 | 512.2 | in-plane | 70.0 | 10.0 | 15.0 | 5.0 | " in md  # no block: no column
    assert "block" not in md
    assert "6 rigid-body modes" in md


def test_outputs_leave_no_temporary_files(tmp_path: Path, case: Case) -> None:
    res.write_outputs(tmp_path / "new" / "dir", case, fake_model(), fake_result())
    names = sorted(p.name for p in (tmp_path / "new" / "dir").iterdir())
    assert names == ["i4_reference.h5", "i4_reference_modes.csv", "i4_reference_modes.md"]


def _boom(*_: object) -> str:
    raise RuntimeError("disk full")


def test_failure_while_writing_writes_nothing(
    tmp_path: Path, case: Case, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the HDF5 temporary is complete when the CSV step fails: it must vanish too
    monkeypatch.setattr(res, "modes_csv", _boom)
    with pytest.raises(RuntimeError, match="disk full"):
        res.write_outputs(tmp_path, case, fake_model(), fake_result())
    assert list(tmp_path.iterdir()) == []


def test_failure_keeps_the_previous_result(
    tmp_path: Path, case: Case, monkeypatch: pytest.MonkeyPatch
) -> None:
    files = res.write_outputs(tmp_path, case, fake_model(), fake_result(2))
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    monkeypatch.setattr(res, "write_model", _boom)  # the /model writer, as results calls it
    with pytest.raises(RuntimeError):
        res.write_outputs(tmp_path, case, fake_model(), fake_result(5))
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert files.h5.name in before


def test_long_case_text_goes_to_a_dataset(tmp_path: Path, case: Case) -> None:
    long_text = case.text + "#" * 70_000 + "\n"
    long_case = Case(**{**case.__dict__, "text": long_text})
    res.write_modal_h5(tmp_path / "l.h5", long_case, fake_model(), fake_result())
    with h5py.File(tmp_path / "l.h5", "r") as f:
        assert f["case_text"].asstr()[()] == long_text


def test_markdown_prints_round_off_effective_masses_as_zero() -> None:
    """Free-free, the elastic modes' effective masses are round-off (the rigid modes hold
    all of the mass, Σ over all modes = the mass): 1e-23 kg prints 0, a real 3.2 kg stays;
    a model without a block has no block column."""
    from crankfe.io.tables import mode_rows, modes_markdown

    energy = np.array([[0.9, 0.0, 0.0, 0.1, 0.0]])
    meff = np.array([[1e-23, 3.2, 4e-30, 1e-25, 2e-20, 0.05]])
    rows = mode_rows(np.array([206.3]), ("in-plane",), energy, meff)
    text = modes_markdown("t", rows, 6, 1e-15, scale=(11.5, 0.6))
    row = text.splitlines()[-1]
    assert row == "| 1 | 206.3 | in-plane | 90.0 | 0.0 | 0.0 | 10.0 | 0 | 3.2 | 0 | 0 | 0 | 0.05 |"
    assert "block" not in text
