"""FRF benchmark: reference I4, 1–2000 Hz at 1 Hz, every measurement point × (ux, uy, uz),
one excitation (nose, y), modal superposition and direct solve.  Prints wall times.

The model has 19 default measurement points (nodes exist only on the beam lines; the
paper's test had 30), so the FRF matrix is 2000 × 57 × 1.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from crankfe.core.dynamics.frf import Damping, dof_index, frf_direct, frf_modal
from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.model.assembly import assemble
from crankfe.core.model.build import build_model
from crankfe.io.case import load_case


def main() -> None:
    case = load_case(Path(__file__).resolve().parent.parent / "cases" / "i4_reference.yaml")
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    mats = assemble(model)
    pts = [p.name for p in model.named_points if p.kind == "measurement"]
    out = np.array([dof_index(model, p, d) for p in pts for d in ("ux", "uy", "uz")])
    inp = np.array([dof_index(model, "nose", "uy")])
    f = np.arange(1.0, 2001.0)
    damping = Damping(rayleigh=(0.0, 6e-7))
    t0 = time.perf_counter()
    modes = solve_modes(model, ModalSettings(None, 4000.0), free=True)
    t1 = time.perf_counter()
    hm = frf_modal(model, mats, modes, f, inp, out, damping).receptance
    t2 = time.perf_counter()
    hd = frf_direct(model, mats, f, inp, out, damping).receptance
    t3 = time.perf_counter()
    big = np.abs(hd) > 1e-6 * np.abs(hd).max()
    err = np.abs(hm - hd)[big] / np.abs(hd)[big]
    print(
        f"{len(pts)} points x 3 directions = {out.size} outputs, {f.size} frequencies, "
        f"{model.n_dof} DOF"
    )
    print(f"modes up to 4 kHz ({modes.n_modes}): {t1 - t0:.3f} s")
    print(f"modal superposition + residual: {t2 - t1:.3f} s")
    print(f"direct (sparse LU per frequency): {t3 - t2:.3f} s")
    print(f"modal vs direct: median {np.median(err):.2e}, 95th pct {np.percentile(err, 95):.2e}")


if __name__ == "__main__":
    main()
