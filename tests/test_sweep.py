"""Counterweight sweep: unbalance against hand computations, additive changes, the fast
dense eigensolver against the core's, resumable store, failing variants, workers."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from crankfe.core.geometry.geometry import web_placements
from crankfe.io.case import load_case
from crankfe.io.results_firing import SweepStore
from crankfe.io.sweep_plan import load_plan
from crankfe.studies import sweep as sw

ROOT = Path(__file__).resolve().parent.parent
INSTALLED = ROOT / "cases" / "i4_installed.yaml"


def _web_x(crank, web: int) -> float:
    wp = web_placements(crank)[web - 1]
    return 0.5 * (wp.x0 + wp.x1)


def test_unbalance_hand_computation() -> None:
    """Symmetric 0/180/180/0 crank: U_s = U_c = 0.  A point piece m at radius ρ on web 1
    (opposite pin 1: at y = −ρ) gives U_s = m ρ and U_c = m ρ |x_w − x_cg'| with x_cg' the
    new CG (products about the CG; the base products vanish).  Pieces on webs 1 and 3
    (opposite sides) are a pure couple m ρ |x_1 − x_3|."""
    crank = load_case(INSTALLED).crankshaft
    base = sw.unbalance(crank)
    assert base.static < 1e-12 and base.couple < 1e-12
    m, rho = 0.08, 0.06
    one = sw.apply_changes(crank, (sw.Change((1,), m, rho),))
    u = sw.unbalance(one)
    from crankfe.core.geometry.crankmass import geometry_mass_properties

    mp0 = geometry_mass_properties(crank)
    x_cg = (mp0.mass * mp0.cg[0] + m * _web_x(crank, 1)) / (mp0.mass + m)
    assert abs(u.static - m * rho) < 1e-12
    assert abs(u.couple - m * rho * abs(_web_x(crank, 1) - x_cg)) < 1e-12
    pair = sw.unbalance(sw.apply_changes(crank, (sw.Change((1, 3), m, rho),)))
    assert pair.static < 1e-12
    assert abs(pair.couple - m * rho * abs(_web_x(crank, 1) - _web_x(crank, 3))) < 1e-12


def test_pieces_combine_additively() -> None:
    """Two pieces on one web = one counterweight with the summed mass, the mass-weighted
    radius and the parallel-axis inertia; adding then removing a piece restores the web."""
    crank = load_case(INSTALLED).crankshaft
    two = sw.apply_changes(crank, (sw.Change((2,), 0.1, 0.05), sw.Change((2,), 0.3, 0.07)))
    cw = two.throws[0].rear_counterweight
    assert abs(cw.mass - 0.4) < 1e-15 and abs(cw.centroid_radius - 0.065) < 1e-15
    expect = 0.1 * 0.015**2 + 0.3 * 0.005**2
    assert abs(cw.inertia[0][0] - expect) < 1e-15 and cw.inertia[1][1] == 0.0
    gone = sw.apply_changes(crank, (sw.Change((2,), 0.1, 0.05), sw.Change((2,), -0.1, 0.05)))
    assert gone.throws[0].rear_counterweight is None
    wider = sw.apply_changes(crank, (sw.Change((), counterweight_extent=0.005),))
    assert all(t.front_web.counterweight_extent == pytest.approx(0.055) for t in wider.throws)


SWEEP = """
base_case: {base}
target: J2
load_case: LC3
limits: {{static_unbalance: 1e-4 kg m}}
steps:
  - {{name: s1, change: [{{webs: [1, 4, 5, 8], mass: 80 g, centroid_radius: 60 mm}}]}}
  - {{name: s2, change: [{{webs: [2, 3, 6, 7], mass: 80 g, centroid_radius: 60 mm}}]}}
variants:
  - {{name: lopsided, change: [{{webs: [1], mass: 80 g, centroid_radius: 60 mm}}]}}
  - {{name: broken, change: [{{webs: [1], mass: -1 kg, centroid_radius: 60 mm}}]}}
"""


@pytest.fixture
def plan(tmp_path: Path) -> sw.SweepPlan:
    path = tmp_path / "cw.yaml"
    path.write_text(SWEEP.format(base=INSTALLED), encoding="utf-8")
    return load_plan(path)


def test_sweep_ranks_rejects_fails_and_resumes(plan: sw.SweepPlan, tmp_path: Path) -> None:
    store = SweepStore(tmp_path / "cw.h5", {"sweep_file": "cw.yaml"})
    seen: list[str] = []
    result = sw.run_sweep(plan, store, on_result=lambda r: seen.append(r.name))
    rows = {r.name: r for r in result.rows}
    assert seen == ["original", "s1", "s2", "lopsided", "broken"]
    assert not rows["broken"].ok and "must not be negative" in rows["broken"].error
    assert rows["lopsided"].rejected and abs(rows["lopsided"].static_unbalance - 0.0048) < 1e-12
    assert result.best is not None and result.best.name in ("original", "s1", "s2")
    assert [r.rms for r in result.ranked] == sorted(r.rms for r in result.ranked)
    # the cumulative step s2 holds both pieces: 8 × 80 g more than the original
    again: list[str] = []
    result2 = sw.run_sweep(
        plan, SweepStore(tmp_path / "cw.h5", {}), on_result=lambda r: again.append(r.name)
    )
    assert again == ["broken"]  # finished variants are skipped; the failed one is retried
    assert {r.name: r.rms for r in result2.rows if r.ok} == {
        n: r.rms for n, r in rows.items() if r.ok
    }


def test_sweep_uses_the_core_modes_and_matches_firing(
    plan: sw.SweepPlan, monkeypatch: pytest.MonkeyPatch
) -> None:
    """One eigen path: a variant's modes come from the core's solver with the case's
    rigid_tol (the sweep had a dense solver of its own, with energy fractions of the
    wrong shape and zero mass), and the base variant gives the RMS that the firing study
    reports at J2 under LC3."""
    from crankfe.core.model.build import build_model
    from crankfe.studies.pipeline import run_firing

    case = sw.context(plan).case
    seen = []
    solve = sw.solve_modes

    def spy(model, settings, free, mats=None):  # type: ignore[no-untyped-def]
        seen.append(res := solve(model, settings, free, mats))
        assert settings.rigid_tol == case.modal.rigid_tol
        return res

    monkeypatch.setattr(sw, "solve_modes", spy)
    base = sw.evaluate(plan, plan.variants[0])
    assert base.ok and len(seen) == 1
    assert seen[0].energy_fractions.shape == (seen[0].n_modes, 5)
    assert seen[0].mass_properties.mass > 0
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    firing = run_firing(case, model)
    lc3 = firing.responses[firing.load_case_names.index("LC3")]
    assert abs(base.rms / lc3.value(sw.context(plan).quantity, "J2") - 1) < 1e-9


def test_two_workers_give_the_same_results(plan: sw.SweepPlan, tmp_path: Path) -> None:
    one = sw.run_sweep(plan, SweepStore(tmp_path / "a.h5", {}), workers=1)
    two = sw.run_sweep(plan, SweepStore(tmp_path / "b.h5", {}), workers=2)
    assert [(r.name, r.ok) for r in one.rows] == [(r.name, r.ok) for r in two.rows]
    for a, b in zip(one.rows, two.rows):
        assert (math.isnan(a.rms) and math.isnan(b.rms)) or a.rms == pytest.approx(b.rms, rel=1e-12)


def test_dask_local_cluster(plan: sw.SweepPlan, tmp_path: Path) -> None:
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed not installed (optional extra crankfe[cluster])"
    )
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False) as cluster:
        res = sw.run_sweep(
            plan, SweepStore(tmp_path / "d.h5", {}), scheduler=cluster.scheduler_address
        )
    assert sum(r.ok for r in res.rows) == 4


def test_store_survives_a_kill_during_the_hdf5_write(tmp_path: Path) -> None:
    """Finished variants live in atomic per-variant files: a truncated (killed) HDF5
    file or a stray temporary file loses nothing, and the next write rebuilds the HDF5."""
    import h5py

    store = SweepStore(tmp_path / "cw.h5", {"sweep_file": "cw.yaml"})
    for k in range(3):
        store.write(sw.VariantResult(name=f"v{k}", key=f"k{k}", ok=True, rms=float(k)))
    (tmp_path / "cw.h5").write_bytes(b"\x89HDF half written")  # a kill mid-write
    (tmp_path / ".cw.h5.tmp").write_bytes(b"junk")
    again = SweepStore(tmp_path / "cw.h5", {})
    assert sorted(again.finished()) == ["v0", "v1", "v2"]
    again.write(sw.VariantResult(name="v3", key="k3", ok=True, rms=3.0))
    with h5py.File(tmp_path / "cw.h5", "r") as f:
        names = sorted(g.attrs["name"] for g in f["variants"].values())
        assert f.attrs["sweep_file"] == "cw.yaml"
    assert names == ["v0", "v1", "v2", "v3"]


def test_changed_target_recomputes_instead_of_reusing(tmp_path: Path) -> None:
    """Resuming after the sweep's target (or base case, load case, quantity, limits)
    changed must recompute every variant, not relabel the old results."""
    path = tmp_path / "cw.yaml"
    text = SWEEP.format(base=INSTALLED)
    path.write_text(text, encoding="utf-8")
    first = sw.run_sweep(load_plan(path), SweepStore(tmp_path / "cw.h5", {}))
    path.write_text(text.replace("target: J2", "target: J4"), encoding="utf-8")
    seen: list[str] = []
    second = sw.run_sweep(load_plan(path), SweepStore(tmp_path / "cw.h5", {}),
                          on_result=lambda r: seen.append(r.name))  # fmt: skip
    assert seen == ["original", "s1", "s2", "lopsided", "broken"]
    j2 = {r.name: r.rms for r in first.rows if r.ok}
    j4 = {r.name: r.rms for r in second.rows if r.ok}
    assert j2.keys() == j4.keys() and all(abs(j4[n] / j2[n] - 1) > 1e-6 for n in j2)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("target: J2", "target: J9"), ":3: target: 'J9' is not a main journal (J1 … J5)"),
        (("load_case: LC3", "load_case: LC7"), ":4: load_case: 'LC7' is not a load case"),
        (
            ("webs: [1, 4, 5, 8]", "webs: [1, 4, 5, 11]"),
            ":7: steps[0].change[0].webs: web 11 does not exist (webs 1 … 8)",
        ),
    ],
)
def test_sweep_file_errors_name_the_line_and_key(tmp_path: Path, edit, message) -> None:
    """Bad references in a sweep file are input errors (one line, file:line: key),
    found before any variant runs."""
    from crankfe.io.case import CaseError

    path = tmp_path / "cw.yaml"
    path.write_text(SWEEP.format(base=INSTALLED).replace(*edit), encoding="utf-8")
    with pytest.raises(CaseError) as err:
        load_plan(path)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_show_and_plot_read_a_sweep_file(tmp_path: Path) -> None:
    """``crankfe show`` prints the ranked variants of a sweep result and ``crankfe plot``
    redraws its Fig. 10 (both used to say "not a crankfe result file"); round-off
    unbalance (1e-17 kg m) prints as 0."""
    from typer.testing import CliRunner

    from crankfe import cli

    attrs = {"plan_name": "cw", "target": "J2", "load_case": "LC3",
             "quantity": "acceleration", "unit": "m/s^2"}  # fmt: skip
    store = SweepStore(tmp_path / "cw.h5", attrs)
    rows = [sw.VariantResult("original", "k0", True, 100.0, 1e-17, 2e-18),
            sw.VariantResult("s1", "k1", True, 97.0, 3e-17, 1e-18),
            sw.VariantResult("lopsided", "k2", True, 90.0, 4.8e-3, 9.7e-4, True)]  # fmt: skip
    for r in rows:
        store.write(r)
    runner = CliRunner()
    shown = runner.invoke(cli.app, ["show", str(tmp_path / "cw.h5")], env={"COLUMNS": "80"})
    assert shown.exit_code == 0, shown.output
    assert "best variant: s1 (97 m/s^2)" in shown.stdout and "-3.00" in shown.stdout
    s1 = next(line for line in shown.stdout.splitlines() if " s1 " in line)
    assert "e-17" not in shown.stdout and "│      0 │" in s1
    drawn = runner.invoke(cli.app, ["plot", str(tmp_path / "cw.h5"), "--out", str(tmp_path)])
    assert drawn.exit_code == 0, drawn.output
    assert (tmp_path / "cw_fig10_variants.png").stat().st_size > 10_000


def test_sweep_command_writes_ranking_and_fig10(tmp_path: Path) -> None:
    """`crankfe sweep` end to end with its figure: the ranking file and Fig. 10 (drawn by
    the child that imports matplotlib while the plan is read, or here with one worker),
    each reported as written; the added-mass variants of SWEEP but the broken one (no
    web is condensed again)."""
    from typer.testing import CliRunner

    from crankfe import cli

    broken = "  - {{name: broken, change: [{{webs: [1], mass: -1 kg, centroid_radius: 60 mm}}]}}\n"
    assert broken in SWEEP  # the command checks every variant first: leave that one out
    path = tmp_path / "cw.yaml"
    path.write_text(SWEEP.replace(broken, "").format(base=INSTALLED), encoding="utf-8")
    out = tmp_path / "out"
    res = CliRunner().invoke(cli.app, ["sweep", str(path), "--out", str(out)])
    assert res.exit_code == 0, res.output
    png = out / "cw_fig10_variants.png"
    assert png.stat().st_size > 10_000 and f"wrote {png}" in res.stdout
    assert f"wrote {out / 'cw_ranking.md'}" in res.stdout
    assert "best variant: " in res.stdout


def test_geometry_variants_coupled_to_kept_cores_match_direct_builds(
    plan: sw.SweepPlan, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A sweep with counterweight-extent variants (every web 2 and 4 mm longer; coarse web
    mesh, t) keeps the webs' cores reduced and couples the original and the variants to
    them (crankfe.core.reduction.twolevel); its RMS at J2 under LC3 equals that of the same variant
    built directly, with nothing kept, to 1e-6 (the coupled modes are a Rayleigh–Ritz
    projection of the direct ones: tests/test_reuse.py)."""
    import dataclasses

    from crankfe.core.reduction import craig_bampton, reuse

    case = sw.context(plan).case
    coarse = dataclasses.replace(case, mesh=dataclasses.replace(case.mesh, web_element_size=0.019))
    longer = [sw.Variant(f"extent+{d}mm", (sw.Change((), counterweight_extent=d * 1e-3),))
              for d in (2, 4)]  # fmt: skip
    variants = (sw.Variant("original"), *longer)  # three geometries share the cores
    swept = dataclasses.replace(plan, variants=variants, case=coarse, name="extent")
    kinds: list[str] = []
    remember = craig_bampton.remember_half
    monkeypatch.setattr(craig_bampton, "remember_half", lambda k, h: (
        kinds.append(type(h).__name__), remember(k, h)))  # fmt: skip
    result = sw.run_sweep(swept, SweepStore(tmp_path / "extent.h5", {}))
    assert kinds and set(kinds) == {"KeptReduced"}
    assert not reuse.keeps_cores()  # keeping ends with the sweep
    for row, variant in zip(result.rows[::2], variants[::2]):
        direct = sw.evaluate(swept, variant)
        assert row.ok and direct.ok
        assert abs(row.rms / direct.rms - 1.0) < 1e-6
    assert abs(result.rows[2].rms / result.rows[0].rms - 1.0) > 1e-3  # the variants differ


def test_cores_are_kept_reduced_only_when_enough_geometries_share_them() -> None:
    """A reduced core pays off from its third use: the base geometry (every variant that
    changes no web) and each variant that changes only the counterweight's extent count;
    a thickness change makes a web of its own and does not."""
    extent = [sw.Variant(f"e{k}", (sw.Change((), counterweight_extent=0.001 * k),)) for k in (1, 2)]
    thick = [sw.Variant(f"t{k}", (sw.Change((), thickness=0.001 * k),)) for k in (1, 2)]
    mass = sw.Variant("m", (sw.Change((1, 4), mass=0.08, centroid_radius=0.06),))
    base = sw.Variant("original")
    assert sw._share_cores([base, *extent])
    assert not sw._share_cores([base, *thick]) and not sw._share_cores([base, mass, extent[0]])
    e3 = sw.Variant("e3", (sw.Change((), counterweight_extent=0.003),))
    assert sw._share_cores([*extent, e3])
