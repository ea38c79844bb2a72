"""Typed parts and one-way layers (issue 11): what used to be found by parsing names."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from crankfe.core import loads as ld
from crankfe.core.assembly import assemble
from crankfe.core.builder import ModelBuilder
from crankfe.core.frf import Damping
from crankfe.core.modal import ModalSettings, solve_modes
from crankfe.core.model import FEModel, Material, NamedPoint, PointMass, Spring
from crankfe.studies.response import journal_response


def _mass_on_bearing(m: float, k: float, role: str) -> FEModel:
    """A rigid mass on one spring pair per axis (pairs at ±a keep the axes uncoupled);
    the springs are named freely ("brg…"), and their ``role`` says what they are."""
    a, axes, springs = 0.1, np.eye(3), []
    for i in range(3):
        for sgn in (1.0, -1.0):
            kk = (k if i == 1 else 10.0 * k) / 2
            springs.append(Spring(f"brg{i}{sgn:+.0f}", 0, sgn * a * axes[(i + 1) % 3], -1,
                                  np.zeros(3), axes[i], kk, 0.0, role, 1))  # fmt: skip
    return FEModel(
        material=Material(2e11, 0.3, 7850.0), nodes=np.zeros((1, 3)),
        beam_nodes=np.zeros((0, 2), dtype=int), beam_section=np.zeros(0, dtype=int),
        beam_orientation=np.zeros((0, 3)), sections=(), superelements=(),
        point_masses=(PointMass("m", 0, m, np.eye(3) * m * a**2, np.zeros(3)),),
        springs=tuple(springs),
        named_points=(NamedPoint("J1", 0, "journal"), NamedPoint("P1", 0, "pin")),
        planar=True, expected_rigid_modes=0,
    )  # fmt: skip


@pytest.mark.parametrize("role", ["bearing", "other"])
def test_bearing_force_comes_from_the_spring_role_not_its_name(role: str) -> None:
    """A static spring's force is k·δ, so the RMS bearing force along y of a mass on
    bearing springs (total stiffness k along y) is exactly k × the RMS y displacement
    (Hooke's law).  The springs are not named ``J1_set…``: before springs carried a role,
    the force was found by parsing names and came out 0.  Springs of another role carry
    no bearing force."""
    m, k = 2.0, 8.0e5
    model = _mass_on_bearing(m, k, role)
    mats = assemble(model)
    modes = solve_modes(model, ModalSettings(n_modes=6), free=False)
    fn = math.sqrt(k / m) / (2 * math.pi)
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, 1.0)
    spec = ld.RandomSpectrum(f_min=0.5 * fn, f_max=2.0 * fn, df=0.05 * fn / 20, level=3.0)
    force = ld.force_spectrum(lc, ld.LoadSet((lc,), spec), ld.CrankInfo(0.043, (0.0,), (0.0,)))
    r = journal_response(model, mats, modes, force, Damping(modal_ratio=0.02, discrete=False),
                         ("J1",), ("displacement", "bearing_force"))  # fmt: skip
    x_rms = r.value("displacement", "J1", "y")
    f_rms = r.value("bearing_force", "J1", "y")
    assert x_rms > 0
    if role == "bearing":
        assert f_rms == pytest.approx(k * x_rms, rel=1e-9)
    else:
        assert f_rms == 0.0


def test_model_builder_hands_out_no_mutable_state() -> None:
    """The builder's parts are added through methods; what it shows are tuples/copies, so
    no caller can append behind its back (the private ``_Builder`` exposed its lists)."""
    b = ModelBuilder(crank=None)  # type: ignore[arg-type]  # no beam lines needed here
    n0 = b.add_node(np.array([0.0, 0.0, 0.0]))
    n1 = b.add_node(np.array([0.1, 0.0, 0.0]))
    b.add_beam(n0, n1, 0)
    assert b.beams == ((0, 1, 0),) and isinstance(b.beams, tuple)
    p = b.position(n1)
    p[0] = 9.0
    assert b.position(n1)[0] == 0.1
    assert not any(hasattr(b, name) for name in ("nodes", "springs", "point_masses"))


def test_firing_honours_the_case_rigid_tol(monkeypatch) -> None:
    """A real 0.5 Hz mode (a 2 kg mass on 19.7 N/m: f = √(k/m)/2π) with the case's
    ``rigid_tol`` at 0.1 Hz: the firing study keeps it as a mode (pipeline.py used the
    default 1 Hz, took it for a rigid-body mode and stopped)."""
    from types import SimpleNamespace

    from crankfe.core.modal import ModalSettings as Settings
    from crankfe.studies.pipeline import run_firing

    m, fn = 2.0, 0.5
    k = m * (2 * math.pi * fn) ** 2
    model = _mass_on_bearing(m, k, "bearing")
    lc = ld.LoadCase("LC1", "vertical", 1, 0.086, 1.0)
    loads = ld.LoadSet((lc,), ld.RandomSpectrum(0.1, 5.0, 0.01), compare_point="J1")
    throw = SimpleNamespace(angle=0.0, reciprocating_mass=0.0)
    crank = SimpleNamespace(crank_radius=0.043, throws=(throw,))
    case = SimpleNamespace(load_cases=loads, damping=Damping(modal_ratio=0.02, discrete=False),
                           free=False, modal=Settings(rigid_tol=0.1), crankshaft=crank)  # fmt: skip
    modes = solve_modes(model, Settings(n_modes=6, rigid_tol=0.1), free=False)
    assert modes.frequencies[0] == pytest.approx(fn, rel=1e-9)
    import crankfe.studies.pipeline as pipeline

    info = ld.CrankInfo(0.043, (0.0,), (0.0,), (0.0,))  # one pin at x = 0, to ground
    monkeypatch.setattr(pipeline, "crank_info", lambda _case: info)
    study = run_firing(case, model)
    assert study.rms_table()[0, 0] > 0


# --- update: the case rewrite and the plausibility of its result ------------------------

ROOT = Path(__file__).resolve().parent.parent


def test_update_rewrites_an_override_keeping_every_comment(tmp_path: Path) -> None:
    """``--param crankshaft.journals.overrides.1.length`` reaches the override of journal
    1 (its YAML key is the integer 1; the dotted key used to be looked up as the string
    "1" and not found) and the rewrite changes only that value: every other byte,
    comments included, is kept, and the result reads back with the new length."""
    from crankfe.io.case import load_case
    from crankfe.io.update_case import case_with, parameter

    case = load_case(ROOT / "cases" / "i4_reference.yaml")
    p = parameter(case, "crankshaft.journals.overrides.1.length=0.8x:1.2x")
    assert p.p0 == pytest.approx(0.030)
    text = case_with(case, (p,), np.array([0.0321]))
    old, new = case.text.splitlines(), text.splitlines()
    changed = [i for i, (a, b) in enumerate(zip(old, new, strict=True)) if a != b]
    assert len(changed) == 1 and "1: {length: 0.0321}" in new[changed[0]]
    path = tmp_path / "i4_reference.yaml"
    path.write_text(text, encoding="utf-8")
    assert load_case(path).crankshaft.journals[0].length == pytest.approx(0.0321)


def test_update_table_flags_implausible_values() -> None:
    """A value at its bound or moved by more than 50 % (E +89 %) is marked "NO" in the
    update table and warned about; a small change is "yes"."""
    from crankfe.io.update_case import Parameter
    from crankfe.studies.correlate import Pair
    from crankfe.studies.update import UpdateResult
    from crankfe.studies.update_report import report

    params = (Parameter("material.E", 210e9, 105e9, 420e9), Parameter("a.b", 1.0, 0.5, 2.0))
    pairs = (Pair(1, 1, "in-plane", 101.0, 100.0, 1.0, float("nan")),)
    res = UpdateResult(params, np.array([396.9e9, 1.05]), pairs, pairs, np.array([1.0, 0.5]),
                       np.eye(2), 5, (False, False), "done")  # fmt: skip
    text = report("x", res)
    rows = {line.split("|")[1].strip(): line for line in text.splitlines() if "| " in line}
    assert "NO: changed +89 %" in rows["material.E"] and "| yes |" in rows["a.b"]
    assert "WARNING: material.E changed by +89 %" in text
    at_bound = UpdateResult(params, np.array([420e9, 1.0]), pairs, pairs, np.array([1.0, 0.5]),
                            np.eye(2), 5, (True, False), "done")  # fmt: skip
    assert "NO: at a bound, changed +100 %" in report("x", at_bound)
