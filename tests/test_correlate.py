"""Correlation: MAC pairing against a perturbed-model 'test' (known answer), modal
identification on closed-form FRFs, UFF round trip, update on a cheap parameter, CLI errors."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from crankfe.cli import app
from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.model.build import build_model
from crankfe.io.case import load_case
from crankfe.io.testdata import MeasuredFRF, TestData, read_test
from crankfe.io.testdata_uff import write_uff
from crankfe.io.update_case import case_with, check_params, frequencies
from crankfe.studies.correlate import identify_modes
from crankfe.studies.correlate_run import run_correlation
from crankfe.studies.update import run_update

CASES = Path(__file__).resolve().parent.parent / "cases"
REF = CASES / "i4_reference.yaml"


@pytest.fixture(scope="module")
def ref():
    case = load_case(REF)
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    return case, model, solve_modes(model, ModalSettings(14), free=True)


def _test_dofs(model) -> tuple[str, ...]:
    return tuple(
        f"{p.name}:{d}" for p in model.named_points if p.kind == "measurement" for d in ("uy", "uz")
    )


def test_perturbed_E_scales_frequencies_by_sqrt_and_pairs_by_mac(ref) -> None:
    """E × 1.02 (ν fixed, no springs) scales K only: f_test = √1.02 f, same shapes."""
    case, model, modes = ref
    crank = replace(case.crankshaft, material=replace(case.crankshaft.material, E=210e9 * 1.02))
    stiff = build_model(crank, case.supports, case.mesh, case.points)
    t = solve_modes(stiff, ModalSettings(10), free=True)
    dofs = _test_dofs(model)
    from crankfe.studies.correlate_run import shapes_at

    phi = shapes_at(stiff, t, dofs, "t")
    keep = [0, 1, 2, 4, 5, 6, 7, 8, 9]  # drop test mode 4: pairing must not shift by order
    test = TestData(
        "synthetic", t.frequencies[keep], (None,) * 9, np.full(9, np.nan), dofs, phi[:, keep]
    )
    res = run_correlation(model, modes, test, "t")
    assert [p.sim_mode for p in res.pairs] == [k + 1 for k in keep]
    for p in res.pairs:
        assert p.error_pct == pytest.approx(100 * (1 / np.sqrt(1.02) - 1), abs=0.01)
        assert p.mac > 0.999


def _two_mode_frf(f: np.ndarray) -> MeasuredFRF:
    """Accelerance of two SDOF modes (300 Hz, ζ 0.4 %; 800 Hz, ζ 1 %) at 3 outputs."""
    w = 2 * np.pi * f
    H = np.zeros((f.size, 3), complex)
    for fr, z, phi in ((300.0, 0.004, (1.0, 0.5, -0.3)), (800.0, 0.01, (0.4, -1.0, 0.8))):
        wr = 2 * np.pi * fr
        H += -(w[:, None] ** 2) * np.outer(1 / (wr**2 - w**2 + 2j * z * wr * w), phi) / 2.0
    return MeasuredFRF(f, H, ("A:uy", "B:uy", "C:uy"), "A:uy", "accelerance")


def test_identification_recovers_closed_form_poles_and_guards() -> None:
    frf = _two_mode_frf(np.arange(100.0, 1200.0, 0.5))
    poles = identify_modes(frf, np.array([290.0, 310.0, 600.0, 830.0]))
    # two seeds on the 300 Hz peak → one pole; the 600 Hz seed has no peak → missing
    assert len(poles) == 2
    assert poles[0].frequency == pytest.approx(300.0, rel=1e-3)
    assert poles[1].frequency == pytest.approx(800.0, rel=1e-3)
    assert poles[0].damping == pytest.approx(0.004, rel=0.05)
    assert poles[1].damping == pytest.approx(0.01, rel=0.05)
    r = poles[1].residues / poles[1].residues[1]
    np.testing.assert_allclose(r.real, [-0.4, 1.0, -0.8], atol=0.02)


def test_uff_round_trip(tmp_path: Path) -> None:
    pts = {"nose": np.zeros(3), "P1": np.array([0.112, 0.043, 0.0]), "J3": np.array([0.245, 0, 0])}
    dofs = tuple(f"{p}:{d}" for p in pts for d in ("ux", "uy", "uz"))
    rng = np.random.default_rng(3)
    shapes, freqs = rng.standard_normal((9, 3)), np.array([196.25, 271.5, 431.0])
    frf = replace(
        _two_mode_frf(np.geomspace(10, 1000, 64)),
        outputs=("nose:uy", "P1:uy", "J3:uz"),
        input="nose:uy",
    )
    path = tmp_path / "x.uff"
    write_uff(path, pts, dofs, freqs, shapes, frf)
    # the reader maps nodes by coordinates, here shifted by 1 mm (within its 5 mm tolerance)
    back = read_test(path, {k: v + 1e-3 for k, v in pts.items()})
    assert back.dofs == dofs
    # UFF ASCII keeps about 6 significant digits of frequencies, abscissae and shapes
    np.testing.assert_allclose(back.frequencies, freqs, rtol=1e-6)
    np.testing.assert_allclose(back.shapes, shapes, rtol=1e-5, atol=1e-5)
    assert back.frf.outputs == frf.outputs and back.frf.kind == "accelerance"
    np.testing.assert_allclose(back.frf.H, frf.H, rtol=1e-9)
    np.testing.assert_allclose(back.frf.frequencies, frf.frequencies, rtol=1e-5)


def test_update_recovers_a_known_flywheel_mass(ref, tmp_path: Path) -> None:
    """Test = the same case with a 8.0 kg flywheel; update from 7.0 kg must find 8.0 kg."""
    case, _, _ = ref
    path = tmp_path / "heavy.yaml"
    path.write_text(case.text.replace("mass: 7.0 kg", "mass: 8.0 kg"), encoding="utf-8")
    heavy = load_case(path)
    m = build_model(heavy.crankshaft, heavy.supports, heavy.mesh, heavy.points)
    t = solve_modes(m, ModalSettings(6), free=True)
    test = TestData("synthetic", t.frequencies, t.families, np.full(6, np.nan))
    params = check_params(case, ["lumped_masses.flywheel.mass=0.5x:2x"])
    res = run_update(frequencies(case, params, 12), params, test, max_evals=16)
    assert res.values[0] == pytest.approx(8.0, rel=0.01)
    assert max(abs(p.error_pct) for p in res.after) < 0.05
    assert max(abs(p.error_pct) for p in res.before) > 0.5
    text = case_with(case, params, res.values)
    assert "flywheel" in text and load_case  # the updated text is a case file:
    path.write_text(text, encoding="utf-8")
    assert load_case(path).crankshaft.lumped_masses[-1].mass == pytest.approx(res.values[0], 1e-5)


runner = CliRunner()


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["frf", str(REF), "--method", "fast"], "--method"),
        (["correlate", str(REF), "--test", "nope.yaml"], "nope.yaml:0: (file): no such file"),
        (["correlate", str(REF), "--test", "BAD"], "must increase"),
        (
            [
                "update",
                str(REF),
                "--test",
                str(CASES / "paper_table1.yaml"),
                "--param",
                "crankshaft.webs.thicknes",
            ],
            "no such key",
        ),
        (["plot", "missing.h5"], "no such file"),
    ],
)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path: Path, args, fragment) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("modes:\n  - {frequency: 500 Hz}\n  - {frequency: 400 Hz}\n", encoding="utf-8")
    args = [str(bad) if a == "BAD" else a for a in args]
    out = tmp_path / "out"
    if args[0] != "plot":
        args += ["--out", str(out)]
    r = runner.invoke(app, args)
    assert r.exit_code == 2, r.output
    assert fragment in r.output and len(r.output.strip().splitlines()) == 1, r.output
    assert not out.exists()
