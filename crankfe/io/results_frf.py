"""FRF result files: ``<case>_frf.h5`` (/model, /modal as in :mod:`.results`, plus /frf)
and ``<case>_frf.csv``, written atomically (temporary files, then rename).

/frf layout (SI; frequencies in Hz)::

    frequencies (f,)                 Hz
    receptance, mobility, accelerance (f, out, in) complex128
                                     attrs units: m/N, m/(N s), m/(N s^2) (rad/N … for rotations)
    outputs (out,), inputs (in,)     DOF labels "point:dir"
    points (p,), directions (d,), xyz (p, 3) [m]
    attrs: method, method_reason, residual, damping_modal_ratio, damping_rayleigh_alpha,
           damping_rayleigh_beta, damping_loss_factor, damping_discrete, dof_order_note
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import h5py
import numpy as np

from .results import h5_strings, put, staged, write_h5_file

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import FRFStudy
    from crankfe.core.model.model import FEModel

    from .case import Case

__all__ = ["FRFData", "FRFFiles", "read_frf", "write_frf_outputs"]

UNITS = {"receptance": "m/N", "mobility": "m/(N s)", "accelerance": "m/(N s^2)"}


@dataclass(frozen=True)
class FRFFiles:
    """Paths one ``crankfe frf`` run writes."""

    h5: Path
    csv: Path


@dataclass(frozen=True)
class FRFData:
    """The /frf group read back."""

    frequencies: np.ndarray
    receptance: np.ndarray
    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    points: tuple[str, ...]
    directions: tuple[str, ...]
    xyz: np.ndarray
    method: str


def write_frf_group(f: h5py.File, study: FRFStudy) -> None:
    g = f.create_group("frf")
    r = study.frf
    put(g, "frequencies", r.frequencies, "Hz")
    for name, data in (
        ("receptance", r.receptance),
        ("mobility", r.mobility),
        ("accelerance", r.accelerance),
    ):
        units = UNITS[name] + " (rad/N, m/(N m), rad/(N m) for rotations)"
        ds = put(g, name, data, units, compression="gzip", compression_opts=4)
        ds.attrs["axes"] = "frequency, output, input"
    for name, labels in (("outputs", r.outputs), ("inputs", r.inputs),
                         ("points", study.points), ("directions", study.directions)):  # fmt: skip
        put(g, name, h5_strings(labels), None)
    put(g, "xyz", np.asarray(study.xyz, dtype=float), "m")
    d = study.damping
    alpha, beta = d.rayleigh if d.rayleigh is not None else (0.0, 0.0)
    g.attrs.update(
        method=study.method,
        method_reason=study.method_reason,
        residual=bool(study.residual),
        damping_modal_ratio=np.atleast_1d(np.asarray(d.modal_ratio, dtype=float)),
        damping_rayleigh_alpha=float(alpha),
        damping_rayleigh_beta=float(beta),
        damping_loss_factor=float(d.loss_factor),
        damping_discrete=bool(d.discrete),
    )


def frf_csv(study: FRFStudy) -> str:
    """Receptance as CSV: frequency_Hz, then Re and Im [m/N] of every output/input pair."""
    r = study.frf
    cols = [f"{kind}({o}/{i})" for o in r.outputs for i in r.inputs for kind in ("re", "im")]
    H = r.receptance.reshape(r.frequencies.size, -1)
    table = np.empty((H.shape[0], 1 + 2 * H.shape[1]))
    table[:, 0] = r.frequencies
    table[:, 1::2], table[:, 2::2] = H.real, H.imag
    buf = io.StringIO()
    buf.write(f"# crankfe receptance [m/N], method {study.method}\n")
    np.savetxt(
        buf, table, delimiter=",", header="frequency_Hz," + ",".join(cols), comments="", fmt="%.9e"
    )
    return buf.getvalue()


def write_frf_outputs(out_dir: str | Path, case: Case, model: FEModel, study: FRFStudy) -> FRFFiles:
    """``<case>_frf.h5`` (root attrs, /model, /modal, /frf) and ``<case>_frf.csv``, atomically."""
    out = Path(out_dir)
    files = FRFFiles(out / f"{case.name}_frf.h5", out / f"{case.name}_frf.csv")
    text = frf_csv(study)
    with staged([files.h5, files.csv]) as (h5_tmp, csv_tmp):
        write_h5_file(h5_tmp, case, model, study.modes, "frf")
        with h5py.File(h5_tmp, "a") as f:
            f.attrs["analysis"] = f"frf ({study.method}), " + str(f.attrs["analysis"])
            write_frf_group(f, study)
        csv_tmp.write_text(text, encoding="utf-8")
    return files


def _strs(ds: h5py.Dataset) -> tuple[str, ...]:
    return tuple(v.decode() if isinstance(v, bytes) else str(v) for v in ds[()])


def read_frf(path: str | Path) -> FRFData:
    """Read /frf (KeyError if the file has none, OSError if it is not HDF5)."""
    with h5py.File(path, "r") as f:
        g = f["frf"]
        return FRFData(
            frequencies=g["frequencies"][()],
            receptance=g["receptance"][()],
            outputs=_strs(g["outputs"]),
            inputs=_strs(g["inputs"]),
            points=_strs(g["points"]),
            directions=_strs(g["directions"]),
            xyz=g["xyz"][()],
            method=str(g.attrs["method"]),
        )
