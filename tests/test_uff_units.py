"""UFF units: dataset 164 and the unit fields of dataset 58 records are read and the
data converted to SI (or refused), instead of every file being taken as SI."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pyuff = pytest.importorskip("pyuff")

from crankfe.io.case import CaseError  # noqa: E402
from crankfe.io.testdata import read_test  # noqa: E402

POINTS = {"nose": np.zeros(3), "J3": np.array([0.245, 0.0, 0.0])}
F = np.linspace(10.0, 100.0, 10)
H = (1.0 + 0.5j) * np.linspace(1.0, 2.0, 10)


def _write(path: Path, scale_xyz: float, units: dict | None, labels: tuple[str, str]) -> Path:  # type: ignore[type-arg]
    xyz = np.array(list(POINTS.values())) * scale_xyz
    sets = [] if units is None else [pyuff.prepare_164(**units, return_full_dict=False)]
    sets.append(pyuff.prepare_2411(
        node_nums=np.array([1, 2]), def_cs=np.zeros(2, int), disp_cs=np.zeros(2, int),
        color=np.ones(2, int), x=xyz[:, 0], y=xyz[:, 1], z=xyz[:, 2],
        return_full_dict=False))  # fmt: skip
    sets.append(pyuff.prepare_58(
        binary=0, id1="H", id2="NONE", id3="NONE", id4="NONE", id5="NONE", func_type=4,
        rsp_node=2, rsp_dir=2, ref_node=1, ref_dir=2, ord_data_type=6,
        ordinate_spec_data_type=12, abscissa_spec_data_type=18, orddenom_spec_data_type=13,
        ordinate_len_unit_exp=1, orddenom_force_unit_exp=1,
        ordinate_axis_units_lab=labels[0], orddenom_axis_units_lab=labels[1],
        rsp_ent_name="t", ref_ent_name="t", data=H, x=F, abscissa_spacing=0,
        return_full_dict=False))  # fmt: skip
    pyuff.UFF(str(path)).write_sets(sets, mode="add")
    return path


def test_accelerance_in_g_per_newton_is_converted(tmp_path: Path) -> None:
    """g/N → (m/s²)/N by g_n = 9.80665 m/s² (ISO 80000-3); before, the file came in
    9.81× off with no warning."""
    back = read_test(_write(tmp_path / "g.uff", 1.0, None, ("g", "N")), POINTS)
    np.testing.assert_allclose(back.frf.H[:, 0], 9.80665 * H, rtol=1e-6)


def test_dataset_164_millimetres_scale_coordinates_and_frfs(tmp_path: Path) -> None:
    """A file in mm and N (dataset 164, user system: length factor 1000, force 1),
    no labels: node coordinates are mm (x_SI = x/1000, so they map onto the points in
    m) and an accelerance with length exponent 1 over force exponent 1 is (mm/s²)/N,
    H_SI = H/1000 (the factor rule of dataset 164)."""
    units = dict(units_code=9, units_description="mm N", temp_mode=2, length=1000.0,
                 force=1.0, temp=1.0, temp_offset=273.15)  # fmt: skip
    back = read_test(_write(tmp_path / "mm.uff", 1000.0, units, ("NONE", "NONE")), POINTS)
    assert back.frf.outputs == ("J3:uy",) and back.frf.input == "nose:uy"
    np.testing.assert_allclose(back.frf.H[:, 0], H / 1000.0, rtol=1e-6)


def test_unknown_unit_label_is_refused_in_one_line(tmp_path: Path) -> None:
    path = _write(tmp_path / "x.uff", 1.0, None, ("furlong/s^2", "N"))
    with pytest.raises(CaseError) as err:
        read_test(path, POINTS)
    msg = str(err.value)
    assert "\n" not in msg and "(uff) record 1" in msg and "'furlong/s^2'" in msg
