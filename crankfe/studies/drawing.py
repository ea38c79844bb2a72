"""Figures from a result file: mode shapes along the shaft and FRF plane sets."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

__all__ = ["draw_result", "shapes_along_shaft"]


def _strs(ds: h5py.Dataset) -> list[str]:
    return [v.decode() if isinstance(v, bytes) else str(v) for v in ds[()]]


def shapes_along_shaft(
    shapes: np.ndarray, families: list[str], first_dof: np.ndarray
) -> np.ndarray:
    """uy of in-plane modes, uz of out-plane modes (the larger for 'mixed') at the nodes
    whose first DOF (ux) are ``first_dof``."""
    uy, uz = shapes[first_dof + 1], shapes[first_dof + 2]
    pick = []
    for j, fam in enumerate(families):
        use_y = fam == "in-plane" or (
            fam != "out-plane" and np.abs(uy[:, j]).max() >= np.abs(uz[:, j]).max()
        )
        pick.append(uy[:, j] if use_y else uz[:, j])
    return np.array(pick).T


def draw_result(h5: str | Path, out: str | Path) -> list[Path]:
    """Mode shapes (≤ 10 modes) and, if /frf exists, the in-plane and out-plane FRF sets."""
    from crankfe import plots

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
        start = (
            f["model/dof_start"][()]
            if "dof_start" in f["model"]
            else 6 * np.arange(nodes.max() + 1)
        )
        shp = shapes_along_shaft(r["shapes"][()][:, :10], fam, start[nodes[sel]])
        titles = [f"mode {j + 1}: {fz:.1f} Hz, {fm}" for j, (fz, fm) in enumerate(zip(freqs, fam))]
        written += plots.save(plots.plot_mode_shapes(x, shp, titles), out / f"{stem}_mode_shapes")
        if "frf" in f:
            written += _draw_frf(f["frf"], out, stem)
    return written


def _draw_frf(g: h5py.Group, out: Path, stem: str) -> list[Path]:
    from crankfe import plots

    inputs, outputs = _strs(g["inputs"]), _strs(g["outputs"])
    A, fr = g["accelerance"][()], g["frequencies"][()]
    written: list[Path] = []
    for d, plane in (("uy", "in-plane"), ("uz", "out-plane")):
        col = next((i for i, lab in enumerate(inputs) if lab.endswith(":" + d)), None)
        rows = [k for k, lab in enumerate(outputs) if lab.endswith(":" + d)]
        if col is None or not rows:
            continue
        title = f"{stem}: {plane} accelerance, force at {inputs[col]} (paper Fig. 5)"
        fig = plots.plot_frf_set(fr, A[:, rows, col], [outputs[k] for k in rows], title)
        written += plots.save(fig, out / f"{stem}_{plane}")
    return written
