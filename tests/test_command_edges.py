"""What three commands tell a user at their edges (issue 25, deliverable 7): ``crankfe
update``'s evaluation limit is real and its help says what it counts; ``crankfe run`` on a
case without load cases runs modal and FRF and says what it skipped; ``crankfe runup`` on a
case without a run-up names a line and gives an example.

References: the evaluation counts are counted here, on a fake model, independently of
scipy's own nfev/njev; the lines are found by searching the bundled case files.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from crankfe import cli
from crankfe.core.dynamics.testdata import TestData
from crankfe.studies.update import Frequencies, optimiser_steps, run_update

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "cases" / "i4_reference.yaml"
INSTALLED = ROOT / "cases" / "i4_installed.yaml"
runner = CliRunner()


class _Param:
    """A parameter of the fake model: start 1.0, bounds 0.5 … 2."""

    def __init__(self, key: str) -> None:
        self.key, self.p0, self.lower, self.upper = key, 1.0, 0.5, 2.0


def _counted(n: int) -> tuple[list[int], Frequencies]:
    """A fake model of ``n`` parameters, f_k = 100 k x_k^0.5 (in-plane), and its call count."""
    calls = [0]

    def frequencies(x: np.ndarray) -> tuple[np.ndarray, tuple[str, ...]]:
        calls[0] += 1
        k = np.arange(1, n + 1)
        return 100.0 * k * np.sqrt(x), ("in-plane",) * n

    return calls, frequencies


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_evaluation_limit_is_real(n: int) -> None:
    """Every model evaluation counts (the optimiser's, its Jacobians', the before and after
    tables'): at most --max-evals, and the report says how many (was: 23 made for a limit
    of 12, scipy's max_nfev leaving out the Jacobians).  Test frequencies 1.2² × the start's
    need several steps, so the limit binds."""
    test = TestData("t", 100.0 * np.arange(1, n + 1) * 1.2, ("in-plane",) * n, np.full(n, np.nan))
    params = tuple(_Param(f"p{k}") for k in range(n))
    for limit in range(1 + n, 25):
        calls, frequencies = _counted(n)
        res = run_update(frequencies, params, test, max_evals=limit)
        assert calls[0] <= limit and res.n_evaluations == calls[0], (n, limit)
    with pytest.raises(ValueError, match=f"at least {1 + n} model evaluations"):
        optimiser_steps(n, n)


def test_a_generous_limit_converges_as_before() -> None:
    """With room enough the fit is the unlimited one: x = 1.44 (f ∝ √x, f_test = 1.2 f₀)."""
    test = TestData("t", np.array([120.0]), ("in-plane",), np.full(1, np.nan))
    _, frequencies = _counted(1)
    res = run_update(frequencies, (_Param("p"),), test, max_evals=40)
    assert res.values[0] == pytest.approx(1.44, rel=1e-3)


def test_update_help_tells_what_the_limit_counts() -> None:
    """The help of --max-evals says all evaluations count (it said "Limit on model
    evaluations" while a run made 23 for 12)."""
    out = runner.invoke(cli.app, ["update", "--help"], terminal_width=200).stdout
    assert "Limit on model evaluations, all counted" in " ".join(out.split())
    assert "[default: 12]" in out


def test_run_without_load_cases_runs_modal_and_frf(tmp_path: Path) -> None:
    """A one-throw case without load_cases: exit 0, the files of modal and frf, and one
    line saying what was skipped (was exit 2, 'load_cases: missing')."""
    sys.path.insert(0, str(ROOT / "tests"))
    from _hostile_inputs import TINY

    case = tmp_path / "tiny.yaml"
    case.write_text(TINY[: TINY.index("load_cases:")], encoding="utf-8")
    out = tmp_path / "out"
    r = runner.invoke(cli.app, ["run", str(case), "--out", str(out), "--no-plots"])
    assert r.exit_code == 0, r.output
    assert sorted(p.name for p in out.iterdir()) == [
        "tiny.h5", "tiny_frf.csv", "tiny_frf.h5", "tiny_modes.csv", "tiny_modes.md",
    ]  # fmt: skip
    assert "skipped: the firing load cases, RMS and Figs. 7-8: the case has no load_cases" in (
        " ".join(r.stdout.split())
    )


def _line(path: Path, start: str) -> int:
    return next(
        i
        for i, t in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if t.startswith(start)
    )


def test_runup_without_a_runup_names_a_line_and_gives_an_example() -> None:
    """No load_cases at all: line 1 (the file's top), an example of the whole section; load
    cases without a run-up: the load_cases line, the key to add (was ``:0:``, no example)."""
    r = runner.invoke(cli.app, ["runup", str(REFERENCE), "--no-plots"])
    assert r.exit_code == 2 and r.stdout == ""
    assert r.stderr.startswith(f"{REFERENCE}:1: load_cases: missing: crankfe runup needs a "
                               "load_cases section")  # fmt: skip
    assert "runup: {rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}}" in r.stderr
    r = runner.invoke(cli.app, ["runup", str(INSTALLED), "--no-plots"])
    assert r.exit_code == 2
    assert r.stderr == (f"{INSTALLED}:{_line(INSTALLED, 'load_cases:')}: load_cases.runup: "
                        "missing: add under load_cases: runup: {rpm: {from: 800 rpm, to: 6500 "
                        "rpm, step: 25 rpm}} (and a harmonic excitation; "
                        "docs/firing-and-sweep.md)\n")  # fmt: skip
