"""The ``damping:`` and ``frf:`` case sections: conversion, defaults and one-line errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from _crankfe_io_fakes import MINIMAL

from crankfe.io.case import CaseError, load_case
from crankfe.io.schema_frf import DEFAULT_LOSS_FACTOR


def _case(tmp_path: Path, extra: str):
    path = tmp_path / "c.yaml"
    path.write_text(MINIMAL + extra, encoding="utf-8")
    return load_case(path)


def test_default_damping_is_the_documented_loss_factor(tmp_path: Path) -> None:
    case = _case(tmp_path, "")
    assert case.damping.loss_factor == DEFAULT_LOSS_FACTOR == 0.02
    assert case.damping.rayleigh is None and case.damping.modal_ratio == 0.0
    assert case.damping.discrete


def test_rayleigh_anchors_give_the_requested_ratios(tmp_path: Path) -> None:
    """ζ(ω) = α/(2ω) + βω/2 must equal ζ1, ζ2 at f1, f2 (Chopra, Dynamics of Structures §11.4)."""
    case = _case(
        tmp_path,
        "damping: {rayleigh: {f1: 300 Hz, zeta1: 0.005, f2: 2 kHz, zeta2: 0.012}}\n",
    )
    a, b = case.damping.rayleigh
    for f, z in ((300.0, 0.005), (2000.0, 0.012)):
        w = 2 * math.pi * f
        assert a / (2 * w) + b * w / 2 == pytest.approx(z, rel=1e-12)


def test_modal_ratio_list_and_units(tmp_path: Path) -> None:
    case = _case(tmp_path, "damping: {modal_ratio: [0.01, 0.02], rayleigh: {beta: 1e-6 s}}\n")
    assert case.damping.modal_ratio == (0.01, 0.02)
    assert case.damping.rayleigh == (0.0, 1e-6)


def test_frf_grid_linear_and_log(tmp_path: Path) -> None:
    case = _case(tmp_path, "frf: {f_min: 10 Hz, f_max: 20 Hz, df: 2.5 Hz}\n")
    np.testing.assert_allclose(case.frf.frequencies(), [10, 12.5, 15, 17.5, 20])
    case = _case(tmp_path, "frf: {f_min: 1 Hz, f_max: 1 kHz, n_points: 4, spacing: log}\n")
    np.testing.assert_allclose(case.frf.frequencies(), [1, 10, 100, 1000])
    assert [e.point for e in case.frf.excitation] == ["nose", "nose"]


@pytest.mark.parametrize(
    ("extra", "key", "fragment"),
    [
        ("damping: {modal_ratio: 2}\n", "damping", "fraction of critical"),
        ("damping: {rayleigh: {f1: 1 Hz, zeta1: 0.01}}\n", "damping.rayleigh", "all four"),
        (
            "damping: {rayleigh: {f1: 10 Hz, zeta1: 0.1, f2: 1 kHz, zeta2: 0.0001}}\n",
            "damping.rayleigh",
            "negative",
        ),
        ("damping: {loss_factor: 5 kg}\n", "damping.loss_factor", "dimensionless"),
        ("frf: {f_min: 10, f_max: 5}\n", "frf", "must exceed"),
        ("frf: {spacing: log, df: 1}\n", "frf", "n_points"),
        ("frf: {directions: [uy, q]}\n", "frf", "unknown direction"),
        ("frf: {methd: modal}\n", "frf.methd", "unknown key"),
    ],
)
def test_bad_sections_are_one_line_errors(tmp_path: Path, extra: str, key: str, fragment: str):
    with pytest.raises(CaseError) as err:
        _case(tmp_path, extra)
    msg = str(err.value)
    assert "\n" not in msg and f":8: {key}:" in msg and fragment in msg, msg
