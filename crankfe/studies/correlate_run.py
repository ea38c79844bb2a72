"""The ``crankfe correlate`` run: test data → (identified) test modes → pairs, MAC, files."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfe.core.dynamics.frf import Damping
from crankfe.core.dynamics.modal import ModalResult
from crankfe.core.dynamics.testdata import TestData
from crankfe.core.model.dofmap import PointDof
from crankfe.core.model.model import FEModel

from .correlate import Pair, correlate, identify_modes, poles_to_test
from .inputs import InputError

__all__ = ["CorrelationResult", "run_correlation", "table_markdown"]


@dataclass(frozen=True)
class CorrelationResult:
    """Pairs, MAC (analysis × test) or None, the test modes used, notes, sim FRF for overlay."""

    pairs: tuple[Pair, ...]
    mac: np.ndarray | None
    test: TestData
    modes: ModalResult
    notes: tuple[str, ...]
    sim_frf: np.ndarray | None
    table_markdown: str


def shapes_at(model: FEModel, modes: ModalResult, dofs: tuple[str, ...], file: str) -> np.ndarray:
    """Analysis shapes at test DOF "point:dir" (InputError for an unknown point)."""
    rows = []
    for d in dofs:
        ref = PointDof.parse(d)
        try:
            rows.append(model.dofmap.index(ref))
        except KeyError:
            msg = f"test DOF on {ref.point!r}, which is not a crankfe point"
            raise InputError((d,), msg, file) from None
    return np.asarray(modes.shapes)[rows]


def run_correlation(
    model: FEModel, modes: ModalResult, test: TestData, file: str
) -> CorrelationResult:
    """Identify modes from FRFs if the test has no modes, then pair and build the table."""
    notes: list[str] = []
    sim_frf = None
    if test.frf is not None:
        sim_frf = _sim_frf(model, modes, test)
    frf = test.frf
    if test.n_modes == 0 and frf is not None:
        f_lo, f_hi = frf.frequencies[[0, -1]]
        seeds = modes.frequencies[(modes.frequencies > f_lo) & (modes.frequencies < f_hi)]
        test = poles_to_test(identify_modes(frf, seeds), frf, test.source)
        notes.append(
            f"identified {test.n_modes} modes from {len(frf.outputs)} FRFs "
            f"({seeds.size} FE seeds in the band)"
        )
        if test.n_modes < seeds.size:
            notes.append(f"{seeds.size - test.n_modes} FE modes have no clear test peak (missing)")
    if test.n_modes == 0:
        raise InputError(("(test)",), "no test modes found", file)
    phi = shapes_at(model, modes, test.dofs, file) if test.shapes is not None else None
    pairs, mac = correlate(modes.frequencies, modes.families, phi, test)
    for p in pairs:
        if np.isfinite(p.mac) and p.mac < 0.5:
            notes.append(f"test mode {p.test_mode}: best MAC only {p.mac:.2f} (doubtful pair)")
    table = table_markdown(pairs, test)
    return CorrelationResult(tuple(pairs), mac, test, modes, tuple(notes), sim_frf, table)


def _sim_frf(model: FEModel, modes: ModalResult, test: TestData) -> np.ndarray:
    """Analysis FRF of the test's kind at the test DOF (modal, 0.5 % damping, no residual)."""
    from crankfe.core.dynamics.frf import frf_modal
    from crankfe.core.model.assembly import assemble

    frf = test.frf
    assert frf is not None
    inp = model.dofmap.indices([PointDof.parse(frf.input)])
    outs = model.dofmap.indices(PointDof.parse(o) for o in frf.outputs)
    res = frf_modal(
        model,
        assemble(model),
        modes,
        frf.frequencies,
        inp,
        outs,
        Damping(modal_ratio=0.005),
        residual=False,
    )
    return getattr(res, frf.kind)[:, :, 0]


def table_markdown(pairs: list[Pair], test: TestData) -> str:
    """The Table-1 view: mode, family, simulation Hz, experiment Hz, error %, MAC."""
    lines = [
        f"Correlation with {test.source}",
        "",
        "| test mode | crankfe mode | family | crankfe Hz | test Hz | error % | MAC |",
        "|---:|---:|---|---:|---:|---:|---:|",
    ]
    for p in pairs:
        mac = f"{p.mac:.3f}" if np.isfinite(p.mac) else "–"
        lines.append(
            f"| {p.test_mode} | {p.sim_mode} | {p.family} | {p.sim_hz:.1f} | "
            f"{p.exp_hz:.1f} | {p.error_pct:+.2f} | {mac} |"
        )
    err = np.array([p.error_pct for p in pairs])
    lines += [
        "",
        f"mean |error| {np.mean(np.abs(err)):.2f} %, worst {err[np.argmax(np.abs(err))]:+.2f} %",
    ]
    return "\n".join(lines) + "\n"
