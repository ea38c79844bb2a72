"""``crankfe optimize`` on problems the geometry alone answers (no model is built): the
closed-form radius that zeroes a web's static unbalance, a constrained two-variable
problem against a grid, resuming after an interruption, bad input, the file and its
reopening (issue 22)."""

from __future__ import annotations

import itertools
import math
import os
from pathlib import Path

import h5py
import numpy as np
import pytest

from crankfe.api.optimize import load_optimize, optimize
from crankfe.io.errors import CaseError
from crankfe.io.results_optimize import OptimizeStore
from crankfe.studies.optimize_eval import evaluate_point

ROOT = Path(__file__).resolve().parent.parent
FAN = ROOT / "cases" / "i4_fan.yaml"  # free-free: no load cases
RECT = ROOT / "cases" / "i4_installed.yaml"  # rectangular webs (cheap mass properties)
M, RHO = 0.05, 0.07  # the fan case's piece on web 1: 50 g at 70 mm
R0, ALPHA, T, RHO_M = 0.085, math.radians(70.0), 0.015, 7850.0  # web 1's counterweight
M_R, RHO_R = 0.05, 0.04  # the rectangle case's piece on web 1: 50 g at 40 mm
E0, T_R, W_R = 0.05, 0.019, 0.08  # its web: counterweight extent, thickness, width


def _with_piece(tmp: Path, source: Path, name: str, m: float, rho: float) -> Path:
    """``source`` with a piece m at ρ on web 1: the shaft's static unbalance is the
    piece's m ρ (the bare shaft is balanced by symmetry)."""
    text = source.read_text(encoding="utf-8")
    piece = (
        f"  counterweights: [{{web: 1, mass: {m * 1e3:g} g, centroid_radius: {rho * 1e3:g} mm}}]\n"
    )
    path = tmp / name
    path.write_text(text.replace("  nose:", piece + "  nose:", 1), encoding="utf-8")
    return path


def _write(tmp: Path, text: str, name: str = "opt.yaml") -> Path:
    _with_piece(tmp, FAN, "fan_piece.yaml", M, RHO)
    _with_piece(tmp, RECT, "rect_piece.yaml", M_R, RHO_R)
    path = tmp / name
    path.write_text(text, encoding="utf-8")
    return path


CLOSED = """
name: zero the static unbalance
base_case: fan_piece.yaml
variables:
  - {name: r1, webs: [1], key: counterweight.radius, min: 75 mm, max: 95 mm}
objective: {minimize: static_unbalance}
search: {population: 5, generations: 0, local_evaluations: 30, tolerance: 1e-5}
"""


def test_closed_form_radius_zeroes_static_unbalance(tmp_path: Path) -> None:
    """Reference: the first moment of web 1's fan counterweight, an annular sector beyond
    the journal boss, grows with its radius r as ρ t (2 sin α)(r³ − r₀³)/3; the 50 g piece
    at 70 mm on the same side is balanced (U_s = 0, ISO 21940-2) at
    r* = (r₀³ − 3 m ρ / (2 ρ_m t sin α))^(1/3) = 82.75 mm.  Found to 1e-4 relative."""
    exact = (R0**3 - 3.0 * M * RHO / (2.0 * RHO_M * T * math.sin(ALPHA))) ** (1.0 / 3.0)
    res = optimize(_write(tmp_path, CLOSED), tmp_path / "out")
    (r,) = res.optimum.x
    assert abs(r / exact - 1.0) < 1e-4, (r, exact)
    assert res.optimum.objective < 1e-5 * M * RHO
    assert res.run.base.objective == pytest.approx(M * RHO, rel=1e-9)


CLOSED_RECT = CLOSED.replace("fan_piece", "rect_piece").replace(
    "{name: r1, webs: [1], key: counterweight.radius, min: 75 mm, max: 95 mm}",
    "{name: e1, webs: [1], key: counterweight_extent, min: 35 mm, max: 60 mm}",
)


def test_closed_form_extent_zeroes_static_unbalance(tmp_path: Path) -> None:
    """Reference: a rectangular web's first moment along its throw is ρ t w ((r + p)² − e²)/2
    (a block from s = −e to r + p), so the 50 g piece at 40 mm on web 1's counterweight
    side is balanced at e* = sqrt(e₀² − 2 m ρ / (ρ_m t w)) = 46.53 mm.  Found to 1e-4."""
    exact = math.sqrt(E0**2 - 2.0 * M_R * RHO_R / (RHO_M * T_R * W_R))
    res = optimize(_write(tmp_path, CLOSED_RECT), tmp_path / "out")
    assert abs(res.optimum.x[0] / exact - 1.0) < 1e-4, (res.optimum.x, exact)


def test_mass_properties_by_difference_match_the_whole_shaft(tmp_path: Path) -> None:
    """The evaluation's shortcut (base shaft − changed webs + new webs) against the whole
    shaft's exact mass properties (crankfe.core.geometry.crankmass), to round-off."""
    from crankfe.core.geometry.crankmass import geometry_mass_properties
    from crankfe.core.model.design import changes_at
    from crankfe.core.model.variants import apply_changes
    from crankfe.studies.optimize_eval import shaft_mass_properties

    problem = load_optimize(_write(tmp_path, FAN2))
    for x in ((0.08, 1.0), (0.093, 1.4)):
        crank = apply_changes(problem.case.crankshaft, changes_at(problem, x))
        a, b = shaft_mass_properties(problem, crank), geometry_mass_properties(crank)
        assert a.mass == pytest.approx(b.mass, rel=1e-14)
        assert np.abs(a.cg - b.cg).max() < 1e-15 and np.abs(a.inertia - b.inertia).max() < 1e-15


FAN2 = """
name: lightest balanced fan web 1
base_case: fan_piece.yaml
variables:
  - {name: r1, webs: [1], key: counterweight.radius, min: 75 mm, max: 95 mm}
  - {name: a1, webs: [1], key: counterweight.half_angle, min: 50, max: 85}
objective: {minimize: mass}
constraints:
  static_unbalance: {max: 5e-4 kg m}
"""

GRID = """
name: lightest balanced web 1
base_case: rect_piece.yaml
variables:
  - {name: e1, webs: [1], key: counterweight_extent, min: 35 mm, max: 60 mm}
  - {name: w1, webs: [1], key: width, min: 60 mm, max: 100 mm}
objective: {minimize: mass}
constraints:
  static_unbalance: {max: 5e-4 kg m}
search: {population: 10, generations: 2, local_evaluations: 30, tolerance: 1e-6}
"""


def test_two_variables_against_a_grid_with_the_constraint_holding(tmp_path: Path) -> None:
    """Reference: a 21 × 21 grid of web 1's counterweight extent and width, each point
    evaluated alone.  A narrower web or a shorter counterweight lightens the shaft, but
    either moves the first moment against the piece, so the lightest design lies on the
    curve U_s = 5e-4 kg m: the optimum is at most the grid's lightest feasible point and
    meets the limit there."""
    path = _write(tmp_path, GRID)
    res = optimize(path, tmp_path / "out")
    problem = load_optimize(path)
    best = math.inf
    for x in itertools.product(np.linspace(0.035, 0.06, 21), np.linspace(0.06, 0.1, 21)):
        e = evaluate_point(problem, tuple(float(v) for v in x))
        best = min(best, e.objective) if e.feasible else best
    o = res.optimum
    assert o.feasible and o.values[0] <= 5e-4
    assert o.objective <= best, (o.objective, best)
    assert o.values[0] == pytest.approx(5e-4, rel=1e-3)  # on the constraint, as reasoned


def test_this_process_and_its_worker_share_the_designs(tmp_path: Path, monkeypatch) -> None:
    """With 2 workers the parent evaluates designs beside one pool process
    (``crankfe.core.runtime.parallel.shared_map``): designs are evaluated in both
    processes, and every evaluation (vector, objective, margins) and the optimum equal a
    one-process run's bit for bit
    (reference: ``workers=1``; each design is a function of its vector alone)."""
    import functools
    import os

    import crankfe.studies.optimize as opt

    where = tmp_path / "pids.txt"
    original = opt.evaluate_trimmed

    @functools.wraps(original)  # pickled by name: the forked worker resolves this one
    def noted(*args: object, **kwargs: object) -> object:
        with where.open("a", encoding="utf-8") as f:
            f.write(f"{os.getpid()}\n")
        return original(*args, **kwargs)

    path = _write(tmp_path, GRID)
    one = optimize(path, tmp_path / "one")
    monkeypatch.setattr(opt, "evaluate_trimmed", noted)
    two = optimize(path, tmp_path / "two", workers=2)
    pids = where.read_text(encoding="utf-8").split()
    assert str(os.getpid()) in pids and len(set(pids)) == 2
    key = {e.x: (e.objective, e.values) for e in one.run.evaluations}
    assert {e.x: (e.objective, e.values) for e in two.run.evaluations} == key
    assert two.optimum.x == one.optimum.x


class _StopError(Exception):
    pass


def _stopped_after(n: int, path: Path, out: Path) -> None:
    """The optimisation of ``path`` into ``out`` stopped after n evaluations (as by kill
    -9: its file holds what finished)."""
    seen: list[object] = []

    def stop(e: object) -> None:
        seen.append(e)
        if len(seen) == n:
            raise _StopError

    with pytest.raises(_StopError):
        optimize(path, out, on_evaluation=stop)


def test_resumed_run_redoes_nothing_and_ends_at_the_same_optimum(tmp_path: Path) -> None:
    """A run stopped after 7 evaluations (as by kill -9: the file holds what finished)
    and run again evaluates only the rest, asks for the same vectors in the same order
    (both phases are deterministic for a seed) and ends at the uninterrupted run's
    optimum, bit for bit."""
    path = _write(tmp_path, GRID)
    whole = optimize(path, tmp_path / "a")
    _stopped_after(7, path, tmp_path / "b")
    problem = load_optimize(path)
    assert len(OptimizeStore(tmp_path / "b" / "opt.h5", problem).finished()) == 7
    again: list[object] = []
    resumed = optimize(path, tmp_path / "b", on_evaluation=again.append)
    assert len(again) == len(whole.run.evaluations) - 7
    assert resumed.optimum.x == whole.optimum.x
    assert [e.x for e in resumed.run.evaluations] == [e.x for e in whole.run.evaluations]
    replay: list[object] = []
    optimize(path, tmp_path / "b", on_evaluation=replay.append)
    assert replay == []  # a finished run replays every evaluation


def test_file_holds_every_evaluation_with_units_and_reopens(tmp_path: Path) -> None:
    """/optimize: every evaluation's variables, objective, limits, feasibility, the
    optimum and the table, with ``units``; ``crankfe.open`` gives the same optimum."""
    import crankfe

    res = optimize(_write(tmp_path, GRID), tmp_path / "out")
    h5 = tmp_path / "out" / "opt.h5"
    with h5py.File(h5, "r") as f:
        assert f.attrs["kind"] == "optimize" and f.attrs["status"] == "done"
        ev = f["optimize/evaluations"]
        assert ev["x"].shape == (len(res.run.evaluations), 2)
        assert list(ev["x"].attrs["units"]) == ["m", "m"]
        assert ev["objective"].attrs["units"] == "kg"
        assert list(ev["values"].attrs["units"]) == ["kg m"]
        assert ev["seconds"].attrs["units"] == "s"
        assert f["optimize/optimum/x"][()].tolist() == list(res.optimum.x)
    again = crankfe.open(h5)
    assert isinstance(again, crankfe.OptimizeResults)
    assert again.optimum == res.optimum and again.comparison == res.comparison


@pytest.mark.parametrize(
    ("change", "key", "what"),
    [
        (("webs: [1]", "webs: [2]"), "variables[0].key", "web 2 has no fan counterweight"),
        (("key: counterweight.radius", "key: counterweight_extent"), "variables[0].key",
         "is not a rectangular web"),
        (("min: 75 mm", "min: 95 mm"), "variables[0].max", "must exceed min"),
        (("min: 75 mm", "min: 75 mm, kee: 1"), "variables[0].kee", ""),
        (("objective:", "objectve: 1\nobjective:"), "objectve", ""),
        (("{minimize: mass}", "{minimize: rms, journal: J2, load_case: LC3}"),
         "objective.minimize", "has no load_cases section"),
        (("min: 75 mm", "min: 30 mm"), "variables[0].min", "at its min"),
        (("key: counterweight.radius, min: 75 mm, max: 95 mm", "key: mass, min: 0 g, max: 1 kg"),
         "variables[0].key", "fixed centroid_radius"),
        (("webs: [1]", "webs: [1, 9]"), "variables[0].webs", "web 9 does not exist"),
        (("{minimize: mass}", "{minimize: mass, weight: 2}"), "objective.weight",
         "belongs to a term of a weighted sum"),
        (("{max: 5e-4 kg m}", "{max: -1e-4 kg m}"), "constraints.static_unbalance.max",
         "never below 0"),
        (("webs: [1]", "webs: []"), "variables[0].webs", "list at least one web"),
        (("base_case: fan_piece.yaml", "base_case: ."), "base_case", "a folder, not a case"),
    ],
)  # fmt: skip
def test_bad_input_is_one_line_at_its_key(
    tmp_path: Path, change: tuple[str, str], key: str, what: str
) -> None:
    """Bad input names the file, the line and the key, as every crankfe file does."""
    text = FAN2.replace(*change)
    assert text != FAN2
    with pytest.raises(CaseError) as info:
        load_optimize(_write(tmp_path, text))
    exc = info.value
    assert exc.key == key, str(exc)
    assert what in exc.message and "\n" not in str(exc) and exc.line > 0


HARMONIC = ("excitation: {type: harmonic, rpm: 3000, pressure_trace: [[0, 1 bar], "
            "[90, 2 bar], [180, 60 bar], [360, 1 bar], [540, 1 bar]]}")  # fmt: skip


def test_objective_and_requirements_the_file_cannot_judge(tmp_path: Path) -> None:
    """A Campbell margin without its rpm (no run-up to take it from) is bad input, as in
    a sweep file; so is a run-up peak (term or requirement) on a base case without a
    pressure trace, or without ``load_cases.runup`` when the term gives no ``rpm``, or
    with a key only an RMS takes; and a journal the crank does not have."""
    req = "requirements:\n  - {name: c, quantity: campbell_margin, margin: 10 %, orders: [2]}\n"
    with pytest.raises(CaseError, match="a Campbell margin needs its rpm"):
        load_optimize(_write(tmp_path, FAN2 + req))
    req = "requirements:\n  - {name: p, quantity: runup_peak, max: 10 m/s^2}\n"
    with pytest.raises(CaseError, match="no harmonic excitation") as info:
        load_optimize(_write(tmp_path, FAN2 + req))
    assert info.value.key == "requirements[0]" and "\n" not in str(info.value)
    term = (f"base_case: {RECT}\nvariables:\n  - {{name: e, webs: [2], key: "
            "counterweight_extent, min: 40 mm, max: 60 mm}\n"
            "objective: {minimize: runup_peak, journal: J2}\n")  # fmt: skip
    with pytest.raises(CaseError, match="has no harmonic excitation") as info:
        load_optimize(_write(tmp_path, term))
    assert info.value.key == "objective.minimize"
    text = RECT.read_text(encoding="utf-8")
    text = text.replace("excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz}",
                        HARMONIC)  # fmt: skip
    (tmp_path / "harmonic.yaml").write_text(text, encoding="utf-8")
    term = term.replace(str(RECT), "harmonic.yaml")
    with pytest.raises(CaseError, match=r"has no load_cases\.runup") as info:
        load_optimize(_write(tmp_path, term))
    assert info.value.key == "objective.minimize"
    load_optimize(_write(tmp_path, term.replace("journal: J2", "rpm: {from: 1000, to: 2000, "
                                                "step: 500}")))  # fmt: skip
    with pytest.raises(CaseError, match="runup_peak term names its response") as info:
        load_optimize(_write(tmp_path, term.replace("journal: J2", "quantity: velocity")))
    assert info.value.key == "objective.quantity"
    installed = FAN2.replace("fan_piece.yaml", str(ROOT / "cases" / "i4_fan_installed.yaml"))
    bad = installed.replace("{minimize: mass}", "{minimize: rms, journal: J9}")
    with pytest.raises(CaseError, match="'J9' is not a main journal") as info:
        load_optimize(_write(tmp_path, bad))
    assert info.value.key == "objective.journal"


def test_command_writes_files_shows_and_plots(tmp_path: Path) -> None:
    """`crankfe optimize` end to end: the HDF5 file, the optimum case (which reads back
    to the optimum's radius), the table; `show` prints it again, `plot` redraws the
    convergence and design-space figures; bad input is exit 2 with nothing written."""
    from typer.testing import CliRunner

    from crankfe import cli
    from crankfe.io.case import load_case

    path = _write(tmp_path, CLOSED_RECT)
    out = tmp_path / "out"
    runner = CliRunner()
    res = runner.invoke(cli.app, ["optimize", str(path), "--out", str(out)])
    assert res.exit_code == 0, res.output
    for name in ("opt.h5", "opt_optimum.yaml", "opt_optimize.md", "opt_convergence.png",
                 "opt_design_space.png"):  # fmt: skip
        assert f"wrote {out / name}" in res.stdout
    case = load_case(out / "opt_optimum.yaml")
    r = case.crankshaft.throws[0].front_web.counterweight_extent
    import crankfe

    assert r == pytest.approx(crankfe.open(out / "opt.h5").optimum.x[0], rel=1e-8)
    shown = runner.invoke(cli.app, ["show", str(out / "opt.h5")])
    assert shown.exit_code == 0 and "e1 (counterweight_extent)" in shown.stdout
    redrawn = runner.invoke(cli.app, ["plot", str(out / "opt.h5"), "--out", str(tmp_path / "p")])
    assert redrawn.exit_code == 0 and "opt_design_space.png" in redrawn.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text(CLOSED_RECT.replace("min: 35 mm", "min: 61 mm"), encoding="utf-8")
    failed = runner.invoke(cli.app, ["optimize", str(bad), "--out", str(tmp_path / "none")])
    assert failed.exit_code == 2 and not (tmp_path / "none").exists()
    assert failed.stderr.count("\n") == 1 and "variables[0].max" in failed.stderr


def test_front_door_names_stay_functions_once_their_modules_are_imported() -> None:
    """``crankfe.optimize`` and ``crankfe.sweep`` are the functions even after
    ``crankfe.api.optimize`` / ``crankfe.api.sweep`` (modules of the same names, which
    then shadow them on ``crankfe.api``) have been imported."""
    import crankfe
    import crankfe.api.optimize
    import crankfe.api.sweep

    assert callable(crankfe.optimize) and callable(crankfe.sweep)
    assert crankfe.optimize is crankfe.api.optimize.optimize


def test_search_keys_are_not_part_of_an_evaluations_fingerprint(tmp_path: Path) -> None:
    """What changes the path but not one design's value (seed, budget, reuse_cores) leaves
    the fingerprint alone, so a rerun with more generations reuses every evaluation; the
    objective and a limit change it."""
    a = load_optimize(_write(tmp_path, GRID))
    other = GRID.replace(
        "search: {population: 10,", "search: {reuse_cores: false, seed: 5, population: 11,"
    )
    b = load_optimize(_write(tmp_path, other, "b.yaml"))
    assert b.search.reuse_cores is False and b.search.seed == 5
    assert a.fingerprint == b.fingerprint
    c = load_optimize(_write(tmp_path, GRID.replace("max: 5e-4 kg m", "max: 6e-4 kg m"), "c.yaml"))
    assert c.fingerprint != a.fingerprint


def test_table_is_made_while_the_cores_are_kept(tmp_path: Path, monkeypatch) -> None:
    """The base-against-optimum table (optimize_eval.comparison) is made before the web
    cores are let go: the optimum's web is then coupled to the cores as its evaluation's
    was (on the fan I4, session 13: the table's J2 RMS equal to the evaluation's, where a
    direct re-condensation after the run gave 2e-9 apart), and the cores are let go
    after it.  Here the keeping state is recorded by a stand-in for the table."""
    from crankfe.core.reduction import reuse
    from crankfe.studies import optimize as study

    seen: list[bool] = []

    def table(problem: object, run: object) -> tuple[()]:
        seen.append(reuse.keeps_cores())
        return ()

    monkeypatch.setattr(study, "comparison", table)
    optimize(_write(tmp_path, CLOSED), tmp_path / "out")
    assert seen == [True] and not reuse.keeps_cores()


def test_progress_row_shows_the_best_design_finished_so_far(tmp_path: Path) -> None:
    """The progress row's detail after each evaluation names the best feasible design
    finished so far in this run — the batch under way included (it was updated once a
    generation, and said "none feasible" until the first generation ended) — and the base
    case is no candidate: reference, the recorded evaluations in the order they finished."""
    from crankfe.core.runtime.progress import Stage, reporting

    details: list[tuple[int, str]] = []

    class Rows:
        def begin(self, s: Stage) -> None: ...

        def update(self, s: Stage) -> None:
            if s.label == "evaluations":
                details.append((s.done, s.detail))

        def end(self, s: Stage) -> None: ...

    with reporting(Rows()):
        res = optimize(_write(tmp_path, CLOSED), tmp_path / "out")
    done = {d: text for d, text in details}
    order = sorted(res.run.evaluations, key=lambda e: e.index)
    assert order[0].phase == "base" and done[1] == "(the base case)"
    for k in range(2, len(order) + 1):
        feasible = [e.objective for e in order[1:k] if e.feasible]
        assert feasible, "every design of this problem is feasible"
        assert f"best {min(feasible):.5g} " in done[k] + " ", (k, done[k])


def test_optimum_case_keeps_the_file_and_flags_the_changed_lines_comment() -> None:
    """``<name>_optimum.yaml`` of cases/optimize_fan.yaml: the base case's text with the
    two values replaced in place, every other line byte for byte, and the comment ending
    the changed line (``# 140 deg sector``, which described the base's 70°) marked as the
    base case's, after the keys the optimiser set (a review found it kept as it was)."""
    from crankfe.io.optimum_case import optimum_case

    problem = load_optimize(ROOT / "cases" / "optimize_fan.yaml")
    base = (ROOT / "cases" / "i4_fan_installed.yaml").read_text(encoding="utf-8")
    text = optimum_case(problem, (0.095, math.radians(56.25)))
    old, new = base.splitlines(), text.splitlines()
    changed = [(a, b) for a, b in zip(old, new[len(new) - len(old) :]) if a != b]
    assert len(changed) == 1, changed  # the header above the base's first line aside
    before, after = changed[0]
    assert "radius: 85 mm" in before and "# 140 deg sector" in before
    assert "radius: 95 mm" in after and "half_angle: 56.25 deg" in after
    assert after.endswith(
        "# radius, half_angle set by crankfe optimize (the base case's: 140 deg sector)"
    )


def test_reopened_result_exports_what_the_fresh_one_did(tmp_path: Path, monkeypatch) -> None:
    """``crankfe.open(...).export(dir)`` writes the HDF5 file, ``<name>_optimum.yaml`` and
    ``<name>_optimize.md`` as the fresh result's export does (byte for byte: reference,
    the fresh export) while the optimisation file still loads to the same problem; once
    its base case has changed, the HDF5 file and the table alone, with a warning (an
    optimum case from another base case would not be the optimum's)."""
    import crankfe

    _write(tmp_path, CLOSED)
    monkeypatch.chdir(tmp_path)  # the run names its file relatively ...
    fresh = optimize("opt.yaml", "out").export(tmp_path / "fresh")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")  # ... and is reopened from another folder
    again = crankfe.open(tmp_path / "out" / "opt.h5").export(tmp_path / "again")
    assert [p.name for p in again] == [p.name for p in fresh] == [
        "opt.h5", "opt_optimum.yaml", "opt_optimize.md"]  # fmt: skip
    for a, b in zip(fresh[1:], again[1:]):
        assert a.read_bytes() == b.read_bytes(), a.name
    base = tmp_path / "fan_piece.yaml"
    base.write_text(base.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    with pytest.warns(UserWarning, match="no optimum case written"):
        later = crankfe.open(tmp_path / "out" / "opt.h5").export(tmp_path / "later")
    assert [p.name for p in later] == ["opt.h5", "opt_optimize.md"]


def test_a_stopped_run_can_be_inspected(tmp_path: Path) -> None:
    """A file whose run stopped after 7 evaluations (status ``running``) reopens as a
    result with its best design so far — the feasible one of lowest objective among the
    6 designs recorded (reference: those records) — and no table; ``show`` says it is not
    finished, ``plot`` draws its figures, ``export`` copies the HDF5 file alone (a review
    found every one of them refusing it as "damaged")."""
    from typer.testing import CliRunner

    import crankfe
    from crankfe import cli

    path = _write(tmp_path, GRID)
    _stopped_after(7, path, tmp_path / "b")
    h5 = tmp_path / "b" / "opt.h5"
    part = crankfe.open(h5)
    assert isinstance(part, crankfe.OptimizeResults) and part.status == "running"
    designs = [e for e in part.run.evaluations if e.phase != "base" and e.feasible]
    assert len(part.run.evaluations) == 7 and part.comparison == ()
    assert part.optimum.objective == min(e.objective for e in designs)
    assert "(running): 7 evaluations; best so far" in repr(part)
    runner = CliRunner()
    shown = runner.invoke(cli.app, ["show", str(h5)])
    assert shown.exit_code == 0 and "not finished" in shown.stdout, shown.output
    drawn = runner.invoke(cli.app, ["plot", str(h5), "--out", str(tmp_path / "p")])
    assert drawn.exit_code == 0 and "opt_design_space.png" in drawn.stdout, drawn.output
    with pytest.warns(UserWarning, match="has not finished"):
        files = part.export(tmp_path / "e")
    assert [p.name for p in files] == ["opt.h5"] == sorted(os.listdir(tmp_path / "e"))
    assert part.run.base_x == (0.05, 0.08)  # the base case's values, while it runs too


def test_a_changed_lines_comment_is_found_past_quoted_values() -> None:
    """The comment ending a changed value's line is found whatever else the line holds:
    a quoted value before it, a ``#`` inside quotes (no comment), a comment an earlier
    optimum wrote (its base case's words kept, not nested)."""
    from crankfe.io.optimum_case import _base_note, _comment_after

    line = "cw: {radius: 85 mm, half_angle: \"70 deg\", t: '1 # 2'}   # 140 deg sector\nx: 1\n"
    span = _comment_after(line, line.index("85 mm") + 5)
    assert span is not None and line[span[0] : span[1]] == "# 140 deg sector"
    assert _comment_after('name: "a # b"\n', 6) is None
    again = "radius, half_angle set by crankfe optimize (the base case's: 140 deg sector)"
    assert _base_note(again) == "140 deg sector" == _base_note("140 deg sector")


def test_first_mode_objective_is_the_cranks_on_an_installed_case(tmp_path: Path) -> None:
    """``maximize: first_mode`` on the installed I4 (a block on mounts): the base case's
    objective is its crank's first elastic mode, the one a modal study of the same case
    finds past the block's six on their mounts (reference: ``crankfe.Study(...).modal()``
    and its energy fractions), not the 16.6 Hz block mode a review found there."""
    import crankfe
    from crankfe.core.dynamics.modal import crank_modes

    text = CLOSED_RECT.replace("{minimize: static_unbalance}", "{maximize: first_mode}")
    problem = load_optimize(_write(tmp_path, text))
    e = evaluate_point(problem, None)
    modal = crankfe.Study.from_file(tmp_path / "rect_piece.yaml").modal()
    k = int(np.flatnonzero(crank_modes(modal.modes.energy_fractions))[0])
    assert k == 6 and modal.frequencies[0] < 40.0
    assert e.terms[0] == pytest.approx(modal.frequencies[k], rel=1e-9)  # objective: −it
