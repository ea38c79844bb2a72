"""``crankfe optimize`` on the model's response (issue 22): a one-variable weighted-sum
problem on a coarse installed twin against a dense scan, evaluated on two worker
processes, and its optimum case file run again as a case."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from crankfe.api.optimize import load_optimize, optimize
from crankfe.studies.optimize_eval import evaluate_point

ROOT = Path(__file__).resolve().parent.parent

#: the installed I4 cut to two throws, coarse (about 0.2 s an evaluation)
TWIN = {
    "throw_angles: [0, 180, 180, 0]": "throw_angles: [0, 180]",
    "overrides: {1: {length: 30 mm}, 3: {length: 26 mm}, 5: {length: 30 mm}}":
        "overrides: {1: {length: 30 mm}, 3: {length: 30 mm}}",
    "mesh: {max_element_length: 10 mm}":
        "mesh: {max_element_length: 40 mm, web_element_size: 30 mm, interface_degree: 1}",
    "excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz}":
        "excitation: {type: random, f_min: 1 Hz, f_max: 1000 Hz, df: 4 Hz}",
}  # fmt: skip

ONE = """
name: a piece on the twin
base_case: twin.yaml
variables:
  - {name: m, webs: [1, 4], key: mass, centroid_radius: 60 mm, min: 0 g, max: 3 kg}
objective:
  minimize: sum
  sum:
    - {minimize: rms, quantity: relative_acceleration, journal: J2, load_case: LC3}
    - {minimize: mass, weight: 2}
search: {population: 5, generations: 1, local_evaluations: 8, tolerance: 1e-3}
"""


@pytest.fixture(scope="module")
def solved(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object]:
    tmp = tmp_path_factory.mktemp("opt_fe")
    text = (ROOT / "cases" / "i4_installed.yaml").read_text(encoding="utf-8")
    for old, new in TWIN.items():
        assert old in text
        text = text.replace(old, new)
    (tmp / "twin.yaml").write_text(text, encoding="utf-8")
    (tmp / "one.yaml").write_text(ONE, encoding="utf-8")
    res = optimize(tmp / "one.yaml", tmp / "out", workers=2)
    res.export(tmp / "out")  # the HDF5 file, <name>_optimum.yaml, the table
    return tmp, res


def test_one_variable_against_a_dense_scan(solved: tuple[Path, object]) -> None:
    """Reference: 11 designs 0.3 kg apart, each evaluated alone.  The J2 response falls
    as the pieces grow and the mass term rises, so the sum has its minimum inside the
    range: the optimum is at most the scan's best and within one scan step of it."""
    tmp, res = solved
    problem = load_optimize(tmp / "one.yaml")
    base = evaluate_point(problem, None)
    xs = np.linspace(0.0, 3.0, 11)
    values = [evaluate_point(problem, (float(x),), base.terms).objective for x in xs]
    k = int(np.argmin(values))
    assert 0 < k < len(xs) - 1  # an inside minimum: the test can tell a good search
    assert res.optimum.objective <= values[k]
    assert abs(res.optimum.x[0] - xs[k]) <= xs[1] - xs[0]


def test_optimum_case_runs_and_gives_the_optimum(solved: tuple[Path, object]) -> None:
    """The written ``<name>_optimum.yaml`` is a case whose firing study gives, at J2
    under LC3, the RMS the optimiser recorded for its optimum (the table's row too)."""
    import crankfe

    tmp, res = solved
    case = tmp / "out" / "one_optimum.yaml"
    firing = crankfe.Study.from_file(case).firing()
    rms = firing.table.value("LC3", "J2")
    assert rms == pytest.approx(res.optimum.terms[0], rel=1e-6)
    row = next(r for r in res.comparison if r.label == "RMS relative_acceleration LC3 J2")
    assert row.optimum == pytest.approx(rms, rel=1e-9) and row.base > row.optimum


def test_a_campbell_margin_is_judged_on_the_designs_own_modes(
    solved: tuple[Path, object],
) -> None:
    """A ``campbell_margin`` requirement as a limit: its value for a design is the
    separation of that design's modes from the orders' bands (core
    ``campbell_separation``, the definition the case's requirement uses), computed from
    an independent modal solve of the design's case (``crankfe.Study``, modes to 2 kHz)."""
    import crankfe
    from crankfe.core.requirements import campbell_separation

    tmp, _ = solved
    req = ("requirements:\n  - {name: clear, quantity: campbell_margin, margin: 5 %, "
           "orders: [2, 4], rpm: [3000, 6000]}\n")  # fmt: skip
    (tmp / "margin.yaml").write_text(ONE + req, encoding="utf-8")
    problem = load_optimize(tmp / "margin.yaml")
    base = evaluate_point(problem, None)
    assert base.ok, base.error
    study = crankfe.Study.from_file(tmp / "twin.yaml")
    from crankfe.core.dynamics.modal import ModalSettings

    modes = study.modes(ModalSettings(None, 2000.0, study.case.modal.rigid_tol))
    want, mode, _ = campbell_separation(modes.frequencies, (2.0, 4.0), (3000.0, 6000.0))
    assert mode == 7 and want > 5.0  # the first crank mode above order 4: not trivially 0
    assert base.values[-1] == pytest.approx(want, rel=1e-6)
    assert problem.limits[-1].margin(base.values[-1]) == pytest.approx(base.margins[-1], rel=1e-12)


HARMONIC = ("excitation: {type: harmonic, rpm: 3000, pressure_trace: [[0, 1 bar], "
            "[90, 2 bar], [180, 60 bar], [360, 1 bar], [540, 1 bar]]}")  # fmt: skip
RUNUP = """
name: run-up on the twin
base_case: hwin.yaml
variables:
  - {name: m, webs: [1, 4], key: mass, centroid_radius: 60 mm, min: 0 g, max: 3 kg}
objective: {minimize: runup_peak, journal: J2, rpm: {from: 1000, to: 3000, step: 1000}}
requirements:
  - {name: quiet, quantity: runup_peak, max: 1 m/s^2}
search: {population: 5, generations: 0, local: none}
"""


def test_a_runup_peak_is_the_designs_own_runup(tmp_path: Path) -> None:
    """A ``runup_peak`` term (J2, its own speeds 1000–3000 by 1000 rpm) and requirement
    (every journal, the base case's run-up, 1000–3000 by 500 rpm) for a design with 1.5 kg
    pieces: their values are those of an independent ``crankfe.Study(...).runup()`` of
    that design's case file (written as the optimum's would be): the requirement the
    :meth:`RunupResults.peak`, the term the J2 column's largest at its own speeds (the
    run-up at one speed does not depend on the others: same modes, same top speed)."""
    import crankfe
    from crankfe.io.optimum_case import optimum_case

    text = (ROOT / "cases" / "i4_installed.yaml").read_text(encoding="utf-8")
    for old, new in TWIN.items():
        text = text.replace(old, new)
    random = TWIN["excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz}"]
    runup = "\n  runup: {rpm: {from: 1000, to: 3000, step: 500}}"
    (tmp_path / "hwin.yaml").write_text(text.replace(random, HARMONIC + runup), encoding="utf-8")
    (tmp_path / "ru.yaml").write_text(RUNUP, encoding="utf-8")
    problem = load_optimize(tmp_path / "ru.yaml")
    design = evaluate_point(problem, (1.5,))
    assert design.ok, design.error
    (tmp_path / "design.yaml").write_text(optimum_case(problem, (1.5,)), encoding="utf-8")
    res = crankfe.Study.from_file(tmp_path / "design.yaml").runup()
    journal, _, peak = res.peak()
    assert design.values[0] == pytest.approx(peak, rel=1e-6)
    j2 = res.runup.table()[np.isin(res.runup.rpm, (1000.0, 2000.0, 3000.0)), 1]
    # the limit's peak is not at J2, and the term's speeds skip J2's own peak (2500 rpm)
    assert j2.size == 3 and journal != "J2" and j2.max() < res.runup.table()[:, 1].max()
    assert design.terms[0] == pytest.approx(float(j2.max()), rel=1e-6)
    assert design.margins[0] == pytest.approx(1.0 - peak, rel=1e-12)  # limit 1 m/s²
