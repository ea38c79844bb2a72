"""Journal motion relative to the block (issue 10, item 3), checked against an
independent path: a bearing spring's force is k times the relative displacement of
its two ends (Hooke's law on the spring as assembled, crankfe.core.model.assembly), so with
one undamped spring set per bearing at the journal's centre the bearing-force RMS is
k × the relative-displacement RMS; with bearings to ground relative = absolute."""

from __future__ import annotations

import dataclasses

import numpy as np
from _coarse_engine import coarse_engine

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.frf import Damping
from crankfe.core.dynamics.records import describe_excitation
from crankfe.studies.pipeline import crank_info
from crankfe.studies.response import journal_response

JOURNALS = ("J1", "J2", "J3", "J4", "J5")
QUANT = ("relative_displacement", "displacement", "bearing_force")


def _response(block: bool):  # type: ignore[no-untyped-def]
    case, model, mats = coarse_engine(block)
    loads = dataclasses.replace(case.load_cases, excitation=ld.RandomSpectrum(5.0, 1500.0, 25.0))
    force = ld.force_spectrum(loads.case("LC3"), loads, crank_info(case))
    return journal_response(model, mats, None, force, Damping(loss_factor=0.02), JOURNALS, QUANT)


def test_bearing_force_is_stiffness_times_relative_displacement() -> None:
    """On a block (on zero mounts): F_brg = k δ_rel at every journal (y and z), and the
    relative motion differs from the absolute one (the block moves)."""
    r = _response(block=True)
    k = 5e8  # bearing ky = kz of the bundled case [N/m]
    rel, absolute, force = r.rms[0, :, :2], r.rms[1, :, :2], r.rms[2, :, :2]
    print("F/(k δ_rel) − 1:", np.round(force / (k * rel) - 1, 12).ravel())
    np.testing.assert_allclose(force, k * rel, rtol=1e-6)
    assert np.max(np.abs(absolute / rel - 1)) > 1e-2


def test_relative_equals_absolute_with_bearings_to_ground() -> None:
    """Without a block the bearings go to ground: relative = absolute = F_brg / k."""
    r = _response(block=False)
    np.testing.assert_allclose(r.rms[0], r.rms[1], rtol=1e-12)
    np.testing.assert_allclose(r.rms[2, :, :2], 5e8 * r.rms[0, :, :2], rtol=1e-6)


def test_excitation_is_named() -> None:
    """Tables and figures say what the input means: comparative flat band or a trace."""
    assert "comparative" in describe_excitation(ld.RandomSpectrum(1.0, 2000.0, 1.0))
    exc = ld.HarmonicExcitation(3000.0, (0.0, 180.0, 360.0, 540.0), (1.0, 2.0, 3.0, 2.0))
    assert describe_excitation(exc).startswith("pressure trace at 3000 rpm")
