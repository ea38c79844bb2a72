"""The figures of each kind of result (``crankfe plot``; matplotlib, the ``plot`` extra).

Mode shapes (and FRF sets) of every result on a model; Figs. 7–8 of a firing or run
result; the RMS against speed, order cuts, Campbell diagram and waterfall of a run-up;
Fig. 10 of a sweep; the MAC matrix of a correlation; the frequency errors before and
after an update.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import h5py

from crankfe.studies.correlate_run import CorrelationResult

from .results import (
    CorrelationResults,
    FiringResults,
    ModelResult,
    OptimizeResults,
    Result,
    RunupResults,
    SweepResults,
    UpdateResults,
)

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import RunupStudy
    from crankfe.plots.firing import FiringData

__all__ = ["draw", "firing_figures", "runup_figures"]


def draw(result: Result, out: str | Path, stem: str | None = None) -> list[Path]:
    """Every figure of ``result`` into ``out`` (file names ``<stem>_…``, default the
    name of the file it was read from, else the case's); the paths written."""
    out = Path(out)
    stem = stem or (result.info.source.stem if result.info.source else result.info.case_name)
    written: list[Path] = []
    if isinstance(result, ModelResult):
        written += _model_figures(result, out, stem)
    if isinstance(result, FiringResults):
        written += firing_figures(result.firing, out, stem)
    if isinstance(result, RunupResults):
        written += runup_figures(result.runup, out, stem)
    if isinstance(result, SweepResults) and result.sweep.best is not None:
        from crankfe.plots.firing import plot_sweep

        written.append(plot_sweep(result.sweep, out / f"{stem}_fig10_variants.png"))
    if isinstance(result, OptimizeResults):
        from crankfe.plots.optimize import plot_convergence, plot_design_space

        written.append(plot_convergence(result.run, out / f"{stem}_convergence.png"))
        written.append(plot_design_space(result.run, out / f"{stem}_design_space.png"))
    if isinstance(result, CorrelationResults):
        written += _correlation_figures(result, out, stem)
    if isinstance(result, UpdateResults):
        from crankfe.plots.modes import plot_update, save

        written += save(
            plot_update(result.before, result.after, result.info.analysis), out / f"{stem}_errors"
        )
    return written


def _model_figures(result: ModelResult, out: Path, stem: str) -> list[Path]:
    """Mode shapes and FRF sets, drawn from the result's file (a temporary one when
    the result was not read from a file)."""
    if result.info.source is not None:
        return _renamed(draw_file(result.info.source, out), result.info.source.stem, stem)
    with tempfile.TemporaryDirectory() as td:
        h5 = result.save(Path(td) / f"{stem}.h5")
        return draw_file(h5, out)


def _renamed(paths: list[Path], old: str, new: str) -> list[Path]:
    if old == new:
        return paths
    moved = []
    for p in paths:
        target = p.with_name(p.name.replace(old, new, 1))
        p.replace(target)
        moved.append(target)
    return moved


def firing_figures(firing: FiringData, out: Path, stem: str) -> list[Path]:
    """Figs. 7 and 8 of a firing study, fresh or read back."""
    from crankfe.plots.firing import plot_comparison, plot_journal_rms

    return [
        plot_comparison(firing, out / f"{stem}_fig7_load_cases.png"),
        plot_journal_rms(firing, out / f"{stem}_fig8_journal_rms.png"),
    ]


def runup_figures(s: RunupStudy, out: Path, stem: str) -> list[Path]:
    """RMS against speed, order cuts, Campbell diagram with the critical speeds, waterfall."""
    from crankfe.plots import runup as pr

    names = ("rms", "order_cuts", "campbell", "waterfall")
    fns = (pr.plot_runup_rms, pr.plot_order_cuts, pr.plot_campbell, pr.plot_waterfall)
    written = [fn(s, out / f"{stem}_{name}.png") for name, fn in zip(names, fns)]
    if s.angular is not None:  # the torsional view (not in files before it existed)
        from crankfe.plots.torsion import plot_angular

        written.append(plot_angular(s, out / f"{stem}_angular.png", stem))
    if s.whirl is not None:  # runup.gyroscopic: the speed-dependent modes
        from crankfe.plots.whirl import plot_whirl_campbell

        written.append(plot_whirl_campbell(s, out / f"{stem}_whirl.png", stem))
    return written


def _correlation_figures(r: CorrelationResults, out: Path, stem: str) -> list[Path]:
    """The MAC matrix (with test shapes), and the FRF overlay of a fresh correlation."""
    if isinstance(r.origin, CorrelationResult):  # fresh: the overlay needs the test FRFs
        return correlation_figures(out, stem.removesuffix("_correlation"), r.origin)
    if r.mac is None or r.pairs.n == 0:
        return []
    from crankfe.plots import modes as plots

    n = min(r.mac.shape[0], int(r.pairs.sim_mode.max()) + 2)
    fig = plots.plot_mac(
        r.mac[:n],
        [f"{j + 1}: {f:.0f} Hz" for j, f in enumerate(r.sim_frequencies[:n])],
        [f"{j + 1}: {f:.0f} Hz" for j, f in enumerate(r.test_frequencies)],
    )
    return list(plots.save(fig, out / f"{stem}_mac"))


def draw_file(h5: str | Path, out: str | Path) -> list[Path]:
    """Mode shapes (≤ 10 modes) and, if /frf exists, the in-plane and out-plane FRF sets."""
    from crankfe.io.results import file_dofmap
    from crankfe.plots import modes as plots

    h5, out = Path(h5), Path(out)
    stem = h5.stem
    written: list[Path] = []
    with h5py.File(h5, "r") as f:
        m, r = f["model/named_points"], f["modal"]
        names, kinds, nodes = _strs(m["name"]), _strs(m["kind"]), m["node"][()]
        sel = [i for i, k in enumerate(kinds) if k == "measurement"] or list(range(len(names)))
        x = m["xyz"][()][sel, 0]
        fam = _strs(r["families"])[:10]
        freqs = r["frequencies"][()][:10]
        dm = file_dofmap(f["model"])
        shp = plots.shapes_along_shaft(r["shapes"][()][:, :10], fam, dm, nodes[sel])
        titles = [f"mode {j + 1}: {fz:.1f} Hz, {fm}" for j, (fz, fm) in enumerate(zip(freqs, fam))]
        written += plots.save(plots.plot_mode_shapes(x, shp, titles), out / f"{stem}_mode_shapes")
        if "frf" in f:
            written += _draw_frf(f["frf"], out, stem)
    return written


def _draw_frf(g: h5py.Group, out: Path, stem: str) -> list[Path]:
    from crankfe.core.model.dofmap import PointDof
    from crankfe.plots import modes as plots

    inputs, outputs = _strs(g["inputs"]), _strs(g["outputs"])
    A, fr = g["accelerance"][()], g["frequencies"][()]
    written: list[Path] = []
    for d, plane in (("uy", "in-plane"), ("uz", "out-plane")):
        col = next((i for i, r in enumerate(map(PointDof.parse, inputs)) if r.component == d), None)
        rows = [k for k, lab in enumerate(outputs) if PointDof.parse(lab).component == d]
        if col is None or not rows:
            continue
        title = f"{stem}: {plane} accelerance, force at {inputs[col]} (paper Fig. 5)"
        fig = plots.plot_frf_set(fr, A[:, rows, col], [outputs[k] for k in rows], title)
        written += plots.save(fig, out / f"{stem}_{plane}")
    return written


def correlation_figures(out: Path, name: str, res: CorrelationResult) -> list[Path]:
    """The MAC matrix and the FRF overlay of a correlation (as available)."""
    from crankfe.plots import modes as plots

    written: list[Path] = []
    if res.mac is not None:
        n = min(res.mac.shape[0], max(p.sim_mode for p in res.pairs) + 2)
        fig = plots.plot_mac(
            res.mac[:n],
            [f"{j + 1}: {f:.0f} Hz" for j, f in enumerate(res.modes.frequencies[:n])],
            [f"{j + 1}: {f:.0f} Hz" for j, f in enumerate(res.test.frequencies)],
        )
        written += plots.save(fig, out / f"{name}_mac")
    frf = res.test.frf
    if frf is not None and res.sim_frf is not None:
        k = min(6, len(frf.outputs))
        fig = plots.plot_frf_set(
            frf.frequencies,
            res.sim_frf[:, :k],
            frf.outputs[:k],
            f"{name}: crankfe (solid) vs test (dashed), input {frf.input}",
            test=(frf.frequencies, frf.H[:, :k], frf.outputs[:k]),
        )
        written += plots.save(fig, out / f"{name}_frf_overlay")
    return written


def _strs(ds: h5py.Dataset) -> list[str]:
    return [v.decode() if isinstance(v, bytes) else str(v) for v in ds[()]]
