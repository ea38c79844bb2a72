"""Figures from a result file: mode shapes along the shaft and FRF plane sets."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from crankfe.core.model.dofmap import DofMap, DofRef, PointDof

__all__ = ["draw_result", "file_dofmap", "shapes_along_shaft"]


def _strs(ds: h5py.Dataset) -> list[str]:
    return [v.decode() if isinstance(v, bytes) else str(v) for v in ds[()]]


def file_dofmap(model: h5py.Group) -> DofMap:
    """The DOF map of a result file's ``/model`` (dof_size and node_kind: see
    docs/results-format.md).  A file older than node_kind reads as displacement nodes of
    its dof_size; one older than dof_size, as 6 DOF on every node (as it was written)."""
    n = int(model["nodes"].shape[0])
    if "dof_size" not in model:
        return DofMap.of(n, {})
    kinds = _strs(model["node_kind"]) if "node_kind" in model else ["displacement"] * n
    return DofMap(model["dof_size"][()], np.array([k == "generalised" for k in kinds]))


def shapes_along_shaft(
    shapes: np.ndarray, families: list[str], dofmap: DofMap, nodes: np.ndarray
) -> np.ndarray:
    """uy of in-plane modes, uz of out-plane modes (the larger for 'mixed') at ``nodes``."""
    uy = shapes[dofmap.indices(DofRef(int(n), 1) for n in nodes)]
    uz = shapes[dofmap.indices(DofRef(int(n), 2) for n in nodes)]
    pick = []
    for j, fam in enumerate(families):
        use_y = fam == "in-plane" or (
            fam != "out-plane" and np.abs(uy[:, j]).max() >= np.abs(uz[:, j]).max()
        )
        pick.append(uy[:, j] if use_y else uz[:, j])
    return np.array(pick).T


def draw_result(h5: str | Path, out: str | Path) -> list[Path]:
    """Mode shapes (≤ 10 modes) and, if /frf exists, the in-plane and out-plane FRF sets."""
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
        shp = shapes_along_shaft(r["shapes"][()][:, :10], fam, dm, nodes[sel])
        titles = [f"mode {j + 1}: {fz:.1f} Hz, {fm}" for j, (fz, fm) in enumerate(zip(freqs, fam))]
        written += plots.save(plots.plot_mode_shapes(x, shp, titles), out / f"{stem}_mode_shapes")
        if "frf" in f:
            written += _draw_frf(f["frf"], out, stem)
    return written


def _draw_frf(g: h5py.Group, out: Path, stem: str) -> list[Path]:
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
