"""The modal response's truncation (issue 24, item 8): the firing response by modal
superposition against a direct solve of the full model, on every bundled case with load
cases.

Reference: the direct method (``load_cases.method: direct``, :func:`frf_direct`: every
mode of the model, the dashpots exact), which is itself checked against a sparse LU per
frequency in tests/test_frf_physics.py.  The bound the docs state (docs/firing-and-sweep.md):
0.2 % on the RMS of every quantity, journal and load case, with the modes to twice the
band and the residual vectors of the inputs and the dashpots.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import crankfe
from crankfe.core.dynamics.frf import FRFResult
from crankfe.core.dynamics.records import FiringStudy
from crankfe.studies.pipeline import run_firing

ROOT = Path(__file__).resolve().parent.parent
BOUND = 0.002  # the documented bound: 0.2 % of the direct solve's RMS


def _with_load_cases() -> list[str]:
    """The bundled case files (cases/*.yaml) that are cases and have load cases."""
    out = []
    for path in sorted((ROOT / "cases").glob("*.yaml")):
        try:
            case = crankfe.load_case(path)
        except crankfe.CaseError:  # a sweep file or a test-data file, not a case
            continue
        if case.load_cases is not None:
            out.append(path.stem)
    return out


def _worst(direct: FiringStudy, modal: FiringStudy) -> tuple[float, str]:
    """The largest relative difference of the radial RMS over load cases, quantities
    and journals, and where."""
    worst, where = 0.0, ""
    for rd, rm in zip(direct.responses, modal.responses, strict=True):
        for q, name in enumerate(rd.quantities):
            a, b = rd.rms[q][:, 2], rm.rms[q][:, 2]
            err = np.abs(b - a) / a
            k = int(np.argmax(err))
            if err[k] > worst:
                worst, where = float(err[k]), f"{rd.load_case} {name} {rd.journals[k]}"
    return worst, where


def _both(name: str) -> tuple[FiringStudy, FiringStudy]:
    """(direct, modal) firing studies of the case; the direct FRF solved once per set of
    inputs, outputs and frequencies (the load cases of a random case share them)."""
    import crankfe.studies.response as response

    study = crankfe.Study.from_file(ROOT / "cases" / f"{name}.yaml")
    case, model, mats = study.case, study.model, study.matrices
    assert case.load_cases is not None and case.load_cases.method == "modal"
    exact = replace(case, load_cases=replace(case.load_cases, method="direct"))
    solved: dict[bytes, FRFResult] = {}

    def once(*args: Any) -> FRFResult:
        key = b"|".join(np.ascontiguousarray(a).tobytes() for a in args[3:6])
        if key not in solved:
            solved[key] = direct_frf(*args)
        return solved[key]

    direct_frf = response.receptance
    setattr(response, "receptance", once)  # noqa: B010 (a stand-in of another signature)
    try:
        direct = run_firing(exact, model, mats)
    finally:
        setattr(response, "receptance", direct_frf)  # noqa: B010
    return direct, run_firing(case, model, mats)


def test_the_bundled_cases_with_load_cases_are_found() -> None:
    """The parametrisation below covers the installed random and harmonic cases."""
    found = _with_load_cases()
    assert {"i4_installed", "i4_fan_installed", "i4_runup", "v8_crossplane"} <= set(found)


@pytest.mark.parametrize("name", _with_load_cases())
def test_the_modal_response_is_within_the_bound_of_a_direct_solve(name: str) -> None:
    """Every quantity's radial RMS at every journal under every load case, by the default
    modal method, within 0.2 % of the direct solve (measured: ≤ 0.014 %)."""
    direct, modal = _both(name)
    assert modal.method == "modal" and direct.method == "direct"
    worst, where = _worst(direct, modal)
    assert worst < BOUND, f"{name}: {100 * worst:.3f} % at {where}"


def test_a_static_residual_alone_misses_the_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    """What the residual vectors correct: with the static residual flexibility in their
    place (the earlier default), cases/i4_installed.yaml's relative acceleration at J2
    under LC2 is 0.72 % off the direct solve (the issue's measurement), above the bound."""
    import crankfe.studies.response as response
    from crankfe.core.dynamics.frf import Damping, frf_modal
    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.model.assembly import SystemMatrices
    from crankfe.core.model.model import FEModel

    def static(model: FEModel, mats: SystemMatrices, modes: ModalResult | None,
               f: np.ndarray, inputs: np.ndarray, outputs: np.ndarray,
               damping: Damping) -> FRFResult:  # fmt: skip
        assert modes is not None
        return frf_modal(model, mats, modes, f, inputs, outputs, damping, residual=True)

    direct, default = _both("i4_installed")
    monkeypatch.setattr(response, "receptance", static)
    study = crankfe.Study.from_file(ROOT / "cases" / "i4_installed.yaml")
    modal = run_firing(study.case, study.model, study.matrices)
    worst, where = _worst(direct, modal)
    assert worst == pytest.approx(0.0072, abs=0.0002), where
    assert where == "LC2 relative_acceleration J2"
    assert _worst(direct, default)[0] < 0.1 * worst


def test_the_poles_give_the_reduced_solve() -> None:
    """:func:`pole_basis` against Z(iω)⁻¹ solved at every frequency, Z = −ω² 1 + iω Ĉ + diag(κ)
    (the companion linearisation is exact: Tisseur & Meerbergen 2001, §3), on a seeded
    system of 7 coordinates: one rigid mode no damping reaches (κ = 0, its row of Ĉ zero:
    the exact −ψψᵀ/ω²), one rigid mode a dashpot reaches, five with a loss factor."""
    from crankfe.core.dynamics.truncation import pole_basis

    rng = np.random.default_rng(24)
    m = 7
    B = rng.standard_normal((m, 3))
    B[0] = 0.0  # the undamped rigid mode
    Ct = 40.0 * B @ B.T + np.diag([0.0, 0.0, *(2 * 0.02 * rng.uniform(50, 900, m - 2))])
    kappa = np.concatenate([[0.0, 0.0], (1 + 0.02j) * rng.uniform(50, 900, m - 2) ** 2])
    po, pi = rng.standard_normal((4, m)), rng.standard_normal((3, m))
    w = np.linspace(5.0, 1200.0, 50)
    exact = np.stack([po @ np.linalg.solve(-(x**2) * np.eye(m) + 1j * x * Ct + np.diag(kappa),
                                           pi.T) for x in w])  # fmt: skip
    H = pole_basis(po, pi, kappa, Ct).receptance(w)
    assert np.abs(H - exact).max() < 1e-10 * np.abs(exact).max()
