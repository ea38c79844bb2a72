"""Report figures (matplotlib, Agg backend; imported only by the drawing commands).

FRF magnitude (dB re 1 (m/s²)/N) and phase per plane set (paper Fig. 5), with a test
overlay; mode shapes as deflection along the shaft, uy for in-plane and uz for
out-plane modes, with test points (Fig. 6); the MAC matrix.  Each figure is saved as
PNG (150 dpi) and SVG.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from crankfe.core.model.dofmap import DofMap, DofRef

__all__ = [
    "ErrorColumns",
    "plot_frf_set",
    "plot_mac",
    "plot_mode_shapes",
    "plot_update",
    "save",
    "shapes_along_shaft",
]


def save(fig: plt.Figure, base: Path, dpi: int = 150) -> tuple[Path, Path]:
    """Write ``base.png`` (at ``dpi``) and ``base.svg``, each atomically; close the figure."""
    from crankfe.core.runtime.atomic import staged

    png, svg = base.with_suffix(".png"), base.with_suffix(".svg")
    try:
        for path, res in ((png, dpi), (svg, None)):
            with staged(path) as tmp:  # an interrupt never leaves a truncated figure
                fig.savefig(tmp, dpi=res, format=path.suffix[1:])
    finally:
        plt.close(fig)
    return png, svg


def _db(a: np.ndarray) -> np.ndarray:
    return 20.0 * np.log10(np.maximum(np.abs(a), 1e-300))


def plot_frf_set(
    freqs: np.ndarray,
    accel: np.ndarray,
    labels: Sequence[str],
    title: str,
    test: tuple[np.ndarray, np.ndarray, Sequence[str]] | None = None,
) -> plt.Figure:
    """Accelerance curves accel[f, k] [(m/s²)/N], magnitude in dB and phase in degrees.

    test: (frequencies, accelerance[f, k], labels) drawn dashed over the matching labels.
    """
    fig, (ax_m, ax_p) = plt.subplots(
        2, 1, sharex=True, figsize=(9, 6.5), gridspec_kw={"height_ratios": [2.2, 1]}
    )
    colors = plt.cm.viridis(np.linspace(0, 0.9, max(1, len(labels))))
    for k, lab in enumerate(labels):
        ax_m.plot(freqs, _db(accel[:, k]), color=colors[k], lw=0.9, label=lab)
        ax_p.plot(freqs, np.degrees(np.angle(accel[:, k])), color=colors[k], lw=0.6)
    if test is not None:
        tf, ta, tlab = test
        for k, lab in enumerate(tlab):
            ax_m.plot(
                tf,
                _db(ta[:, k]),
                "--",
                color="tab:red",
                lw=0.8,
                label=f"test {lab}" if k < 3 else None,
            )
    ax_m.set_ylabel("accelerance |A| [dB re 1 (m/s²)/N]")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    ax_p.set_yticks([-180, -90, 0, 90, 180])
    ax_m.set_title(title)
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both", lw=0.3)
    ax_m.legend(fontsize=6, ncol=4, loc="lower right")
    fig.tight_layout()
    return fig


def plot_mode_shapes(
    x: np.ndarray,
    shapes: np.ndarray,
    titles: Sequence[str],
    test: tuple[np.ndarray, np.ndarray] | None = None,
) -> plt.Figure:
    """Deflection along the shaft: shapes[point, mode] vs x [mm], each normalised to max 1.

    test: (x_test [m], shapes_test[point, mode]) drawn as markers, scaled by least squares.
    """
    n = shapes.shape[1]
    cols = min(n, 2)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(9, 2.0 * rows + 0.6), squeeze=False, sharex=True)
    order = np.argsort(x)
    for j in range(rows * cols):
        ax = axes.flat[j]
        if j >= n:
            ax.set_visible(False)
            continue
        s = shapes[order, j]
        s = s / (np.max(np.abs(s)) or 1.0)
        ax.plot(1e3 * x[order], s, "-o", ms=3, lw=1.2, label="crankfe")
        if test is not None and j < test[1].shape[1]:
            xt, st = test[0], test[1][:, j]
            ref = np.interp(xt, x[order], s)
            scale = (st @ ref) / (st @ st) if st @ st > 0 else 1.0
            ax.plot(1e3 * xt, scale * st, "s", ms=4, mfc="none", color="tab:red", label="test")
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.set_title(titles[j], fontsize=9)
        ax.set_ylabel("deflection [–]")
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("x along the shaft [mm]")
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def plot_mac(mac: np.ndarray, row_labels: Sequence[str], col_labels: Sequence[str]) -> plt.Figure:
    """MAC matrix (analysis rows × test columns) as an annotated grey-scale image."""
    fig, ax = plt.subplots(figsize=(1.0 + 0.55 * mac.shape[1], 1.0 + 0.5 * mac.shape[0]))
    im = ax.imshow(mac, vmin=0.0, vmax=1.0, cmap="Greys")
    for (i, j), v in np.ndenumerate(mac):
        ax.text(
            j,
            i,
            f"{v:.2f}",
            ha="center",
            va="center",
            fontsize=6,
            color="white" if v > 0.6 else "black",
        )
    ax.set_xticks(range(mac.shape[1]), col_labels, rotation=90, fontsize=7)
    ax.set_yticks(range(mac.shape[0]), row_labels, fontsize=7)
    ax.set_xlabel("test mode")
    ax.set_ylabel("crankfe mode")
    fig.colorbar(im, ax=ax, label="MAC [–]")
    fig.tight_layout()
    return fig


class ErrorColumns(Protocol):
    """A table of paired modes with ``test_mode`` and ``error_pct`` columns
    (:class:`crankfe.api.results.PairTable`)."""

    @property
    def test_mode(self) -> np.ndarray: ...
    @property
    def error_pct(self) -> np.ndarray: ...


def plot_update(before: ErrorColumns, after: ErrorColumns, title: str) -> plt.Figure:
    """Frequency error [%] of every paired test mode before and after an update
    (``before``/``after``: tables with ``test_mode`` and ``error_pct`` columns)."""
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for k, (table, label) in enumerate(((before, "before"), (after, "after"))):
        modes = np.asarray(table.test_mode)
        err = np.asarray(table.error_pct)
        ax.bar(np.arange(modes.size) + (k - 0.5) * 0.4, err, 0.4, label=label)
    ax.set_xticks(np.arange(modes.size), [f"test {m}" for m in modes])
    ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_ylabel("frequency error (crankfe − test) / test [%]")
    ax.set_title(title, fontsize=9)
    ax.legend()
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def shapes_along_shaft(
    shapes: np.ndarray, families: list[str], dofmap: DofMap, nodes: np.ndarray
) -> np.ndarray:
    """uy of in-plane modes, uz of out-plane modes (the larger for 'mixed'), θx of
    torsion and ux of axial modes at ``nodes``."""
    uy = shapes[dofmap.indices(DofRef(int(n), 1) for n in nodes)]
    uz = shapes[dofmap.indices(DofRef(int(n), 2) for n in nodes)]
    own = {"torsion": 3, "axial": 0}
    pick = []
    for j, fam in enumerate(families):
        if fam in own:
            pick.append(shapes[dofmap.indices(DofRef(int(n), own[fam]) for n in nodes), j])
            continue
        use_y = fam == "in-plane" or (
            fam != "out-plane" and np.abs(uy[:, j]).max() >= np.abs(uz[:, j]).max()
        )
        pick.append(uy[:, j] if use_y else uz[:, j])
    return np.array(pick).T
