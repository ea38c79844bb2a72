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
import numpy as np

from crankfe.core.dynamics.modal import BLOCK_SHARE
from crankfe.core.dynamics.modal import crank_modes as _of_crank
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
    from matplotlib.figure import Figure

    from crankfe.core.dynamics.records import RunupStudy
    from crankfe.plots.firing import FiringData

__all__ = ["crank_modes", "draw", "draw_file", "file_figures", "firing_figures", "frf_figures",
           "mode_shapes_figure", "runup_figures", "spread"]  # fmt: skip


def draw(result: Result, out: str | Path, stem: str | None = None) -> list[Path]:
    """Every figure of ``result`` into ``out`` (file names ``<stem>_…``, default the
    name of the file it was read from, else the case's); the paths written."""
    out = Path(out)
    stem = stem or (result.info.source.stem if result.info.source else result.info.case_name)
    written: list[Path] = []
    if isinstance(result, ModelResult):
        written += _model_figures(result, out, stem)
    case = result.info.case_name
    if isinstance(result, FiringResults):
        written += firing_figures(result.firing, out, stem, case)
    if isinstance(result, RunupResults):
        written += runup_figures(result.runup, out, stem, case)
    if isinstance(result, SweepResults) and result.sweep.best is not None:
        from crankfe.plots.firing import plot_sweep

        written.append(plot_sweep(result.sweep, out / f"{stem}_fig10_variants.png"))
    if isinstance(result, OptimizeResults):
        from crankfe.plots.optimize import plot_convergence, plot_design_space

        written.append(plot_convergence(result.run, out / f"{stem}_convergence.png"))
        best = "optimum" if result.status == "done" else "best so far"
        written.append(plot_design_space(result.run, out / f"{stem}_design_space.png", best))
    if isinstance(result, CorrelationResults):
        written += _correlation_figures(result, out, stem)
    if isinstance(result, UpdateResults):
        from crankfe.plots.modes import plot_update, save

        title = f"{case}: frequency error of each paired test mode\n{result.info.analysis}"
        written += save(plot_update(result.before, result.after, title), out / f"{stem}_errors")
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


def firing_figures(firing: FiringData, out: Path, stem: str, case: str = "") -> list[Path]:
    """Figs. 7 and 8 of a firing study, fresh or read back (titled with ``case``, else
    the stem)."""
    from crankfe.plots.firing import plot_comparison, plot_journal_rms

    case = case or stem
    return [
        plot_comparison(firing, out / f"{stem}_fig7_load_cases.png", case),
        plot_journal_rms(firing, out / f"{stem}_fig8_journal_rms.png", case),
    ]


def runup_figures(s: RunupStudy, out: Path, stem: str, case: str = "") -> list[Path]:
    """RMS against speed, order cuts, Campbell diagram with the critical speeds, waterfall
    (titled with ``case``, else the stem)."""
    from crankfe.plots import runup as pr

    names = ("rms", "order_cuts", "campbell", "waterfall")
    fns = (pr.plot_runup_rms, pr.plot_order_cuts, pr.plot_campbell, pr.plot_waterfall)
    written = [fn(s, out / f"{stem}_{name}.png", case or stem) for name, fn in zip(names, fns)]
    if s.angular is not None:  # the torsional view (not in files before it existed)
        from crankfe.plots.torsion import plot_angular

        written.append(plot_angular(s, out / f"{stem}_angular.png", case or stem))
    if s.whirl is not None:  # runup.gyroscopic: the speed-dependent modes
        from crankfe.plots.whirl import plot_whirl_campbell

        written.append(plot_whirl_campbell(s, out / f"{stem}_whirl.png", case or stem))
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
        f"{r.info.case_name}: MAC of crankfe and test modes",
    )
    return list(plots.save(fig, out / f"{stem}_mac"))


def draw_file(h5: str | Path, out: str | Path) -> list[Path]:
    """Mode shapes (≤ 10 of the crank's own modes) and, if /frf exists, the in-plane and
    out-plane FRF sets, as ``<stem>_mode_shapes``, ``<stem>_in-plane`` … (PNG and SVG)."""
    from crankfe.plots.modes import save

    h5, out = Path(h5), Path(out)
    written: list[Path] = []
    for name, fig in file_figures(h5):
        written += save(fig, out / f"{h5.stem}_{name}")
    return written


def file_figures(h5: Path) -> list[tuple[str, Figure]]:
    """(name, figure) of the mode shapes and FRF sets of a result file (not saved)."""
    with h5py.File(h5, "r") as f:
        case = _text(f.attrs.get("case_name", h5.stem))
        figs = [("mode_shapes", mode_shapes_figure(f, case))]
        if "frf" in f:
            figs += frf_figures(f["frf"], h5.stem, case)
    return figs


def mode_shapes_figure(f: h5py.File, case: str) -> Figure:
    """The crank's first ten modes along the shaft at the measurement points (else at
    every named point), each in its own component and family colour; an installed
    case's block-on-mount modes are left out, and the title says which."""
    from crankfe.io.results import file_dofmap
    from crankfe.plots import modes as plots

    m, r = f["model/named_points"], f["modal"]
    kinds, nodes = _strs(m["kind"]), m["node"][()]
    sel = [i for i, k in enumerate(kinds) if k == "measurement"] or list(range(len(kinds)))
    fams, freqs = _strs(r["families"]), r["frequencies"][()]
    modes, left_out = crank_modes(r["energy_fractions"][()])
    fam = [fams[j] for j in modes]
    shp, comps = plots.along_shaft(r["shapes"][()][:, modes], fam, file_dofmap(f["model"]),
                                   nodes[sel])  # fmt: skip
    titles = [f"mode {j + 1}: {freqs[j]:.1f} Hz, {fams[j]}" for j in modes]
    title = f"{case}: mode shapes along the shaft, each normalised to max |value| = 1"
    if left_out:
        title += (f"\n(modes {_ranges(left_out)} left out: the block on its mounts, "
                  f"≥ {BLOCK_SHARE:.0%} of their kinetic energy in the block)")  # fmt: skip
    return plots.plot_mode_shapes(m["xyz"][()][sel, 0], shp, titles, components=comps,
                                  families=fam, title=title)  # fmt: skip


def _text(v: object) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def crank_modes(energy_fractions: np.ndarray, n: int = 10) -> tuple[list[int], list[int]]:
    """(the first ``n`` modes of the crank, the block's modes before the last of them):
    a block mode has ≥ :data:`~crankfe.core.dynamics.modal.BLOCK_SHARE` of its kinetic
    energy in the block (:func:`crankfe.core.dynamics.modal.crank_modes`).  When every
    mode is the block's, the first ``n`` of them and none left out."""
    is_crank = _of_crank(energy_fractions)
    crank = [j for j in range(is_crank.size) if is_crank[j]][:n]
    if not crank:  # every mode solved is the block's (a short solve): show them
        return list(range(min(n, is_crank.size))), []
    return crank, [j for j in range(crank[-1] + 1) if not is_crank[j]]


def _ranges(modes: list[int]) -> str:
    """1-based mode numbers as runs: [0, 1, 2, 5] → "1–3, 6"."""
    runs: list[list[int]] = []
    for j in modes:
        if runs and j == runs[-1][-1] + 1:
            runs[-1].append(j)
        else:
            runs.append([j])
    return ", ".join(f"{r[0] + 1}" if len(r) == 1 else f"{r[0] + 1}–{r[-1] + 1}" for r in runs)


def frf_figures(g: h5py.Group, stem: str, case: str) -> list[tuple[str, Figure]]:
    """The in-plane (uy) and out-plane (uz) accelerance of at most six points spread
    along the shaft (the driving point among them), force at the first input of each."""
    from crankfe.core.model.dofmap import PointDof
    from crankfe.plots import modes as plots

    inputs, outputs = _strs(g["inputs"]), _strs(g["outputs"])
    A, fr = g["accelerance"][()], g["frequencies"][()]
    figs: list[tuple[str, Figure]] = []
    for d, plane in (("uy", "in-plane"), ("uz", "out-plane")):
        col = next((i for i, r in enumerate(map(PointDof.parse, inputs)) if r.component == d), None)
        rows = [k for k, lab in enumerate(outputs) if PointDof.parse(lab).component == d]
        if col is None or not rows:
            continue
        at = PointDof.parse(inputs[col]).point
        shown = spread(rows, keep=[k for k in rows if PointDof.parse(outputs[k]).point == at])
        title = (
            f"{case}: {plane} accelerance, force at {inputs[col]} (paper Fig. 5)\n"
            f"{len(shown)} of {len(rows)} points along the shaft; all in {stem}.h5 /frf"
        )
        figs.append((plane, plots.plot_frf_set(fr, A[:, shown, col],
                                               [outputs[k] for k in shown], title)))  # fmt: skip
    return figs


def spread(items: list[int], n: int = 6, keep: list[int] | None = None) -> list[int]:
    """At most ``n`` of ``items`` evenly spread over them (first and last included), with
    ``keep`` among them, in their order."""
    if len(items) <= n:
        return list(items)
    keep = [k for k in keep or [] if k in items][:n]
    picks = np.round(np.linspace(0, len(items) - 1, n - len(keep))).astype(int)
    chosen = {items[i] for i in picks} | set(keep)
    return [k for k in items if k in chosen]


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
            f"{name}: MAC of crankfe and test modes",
        )
        written += plots.save(fig, out / f"{name}_mac")
    frf = res.test.frf
    if frf is not None and res.sim_frf is not None:
        k = min(6, len(frf.outputs))
        fig = plots.plot_frf_set(
            frf.frequencies,
            res.sim_frf[:, :k],
            frf.outputs[:k],
            f"{name}: accelerance, crankfe (solid) and test (dashed, markers), "
            f"force at {frf.input}",
            test=(frf.frequencies, frf.H[:, :k], frf.outputs[:k]),
        )
        written += plots.save(fig, out / f"{name}_frf_overlay")
    return written


def _strs(ds: h5py.Dataset) -> list[str]:
    return [v.decode() if isinstance(v, bytes) else str(v) for v in ds[()]]
