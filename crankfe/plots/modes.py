"""Report figures (matplotlib, Agg backend; imported only by the drawing commands).

FRF magnitude (dB re 1 (m/s²)/N) and phase per plane set (paper Fig. 5), with a test
overlay; mode shapes as deflection along the shaft, uy for in-plane and uz for
out-plane modes (θx of torsion, ux of axial ones), with test points (Fig. 6); the MAC
matrix; the frequency errors of an update.  Colours: :mod:`crankfe.plots.style` (one
per mode family).  Each figure is saved as PNG (150 dpi) and SVG.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.artist import Artist

from crankfe.core.model.dofmap import DofMap, DofRef
from crankfe.core.model.model import DOF_NAMES
from crankfe.plots.style import (
    DYNAMIC_RANGE_DB,
    MARKERS,
    curve_style,
    db_range,
    family_colour,
    legend_outside,
)

__all__ = [
    "ErrorColumns",
    "along_shaft",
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
    """Accelerance curves accel[f, k] [(m/s²)/N], magnitude in dB and phase in degrees,
    one colour and style each, the legend right of the axes.  The dB axis spans
    :data:`~crankfe.plots.style.DYNAMIC_RANGE_DB` below the largest value: a curve that
    stays under that floor (a cross term at round-off) is left out, and the legend says
    how many were.

    test: (frequencies, accelerance[f, k], labels) drawn in the colour of the crankfe
    curve of the same label, dashed with markers (one marker shape per test curve).
    """
    fig, (ax_m, ax_p) = plt.subplots(
        2, 1, sharex=True, figsize=(10, 6.5), gridspec_kw={"height_ratios": [2.2, 1]}
    )
    sim = [_db(accel[:, k]) for k in range(len(labels))]
    tests = [] if test is None else [_db(test[1][:, k]) for k in range(len(test[2]))]
    lo, hi = db_range(np.concatenate([c.ravel() for c in sim + tests] or [np.zeros(0)]))
    colour: dict[str, dict[str, str]] = {}
    dropped = 0
    for k, (lab, db) in enumerate(zip(labels, sim)):
        if db.max() < lo:
            dropped += 1
            continue
        st = colour.setdefault(lab, curve_style(len(colour)))
        ax_m.plot(freqs, db, lw=1.0, label=f"crankfe {lab}" if test else lab, **st)
        ax_p.plot(freqs, np.degrees(np.angle(accel[:, k])), lw=0.6, **st)
    if test is not None:
        tf, _, tlab = test
        for k, (lab, db) in enumerate(zip(tlab, tests)):
            if db.max() < lo:
                dropped += 1
                continue
            c = colour.get(lab, curve_style(len(colour) + k))["color"]
            ax_m.plot(tf, db, color=c, ls="--", lw=0.7, marker=MARKERS[k % len(MARKERS)], ms=3,
                      markevery=max(1, tf.size // 30), mfc="none", label=f"test {lab}")  # fmt: skip
    ax_m.set_ylim(lo, hi)
    ax_m.set_ylabel("accelerance |A| [dB re 1 (m/s²)/N]")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("frequency [Hz]")
    ax_p.set_yticks([-180, -90, 0, 90, 180])
    ax_m.set_title(title, fontsize=9)
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both", lw=0.3)
    note = f"{dropped} below −{DYNAMIC_RANGE_DB:.0f} dB left out" if dropped else None
    legend_outside(ax_m, title=note)
    fig.subplots_adjust(left=0.08, right=0.84, top=0.93, bottom=0.08, hspace=0.08)
    return fig


def plot_mode_shapes(
    x: np.ndarray,
    shapes: np.ndarray,
    titles: Sequence[str],
    test: tuple[np.ndarray, np.ndarray] | None = None,
    components: Sequence[str] | None = None,
    families: Sequence[str] | None = None,
    title: str = "",
) -> plt.Figure:
    """Deflection along the shaft: shapes[point, mode] vs x [mm], each normalised to max 1,
    its component (``uy`` …) on the y axis and its family's colour; ``title`` over all.

    test: (x_test [m], shapes_test[point, mode]) drawn as markers, scaled by least squares.
    """
    n = shapes.shape[1]
    cols = min(n, 2)
    rows = int(np.ceil(n / cols))
    height = 2.0 * rows + 1.0
    fig, axes = plt.subplots(rows, cols, figsize=(10, height), squeeze=False, sharex=True)
    order = np.argsort(x)
    for j in range(rows * cols):
        ax = axes.flat[j]
        if j >= n:
            ax.set_visible(False)
            continue
        s = shapes[order, j]
        s = s / (np.max(np.abs(s)) or 1.0)
        fam = families[j] if families is not None else ""
        ax.plot(1e3 * x[order], s, "-o", ms=3, lw=1.2, color=family_colour(fam),
                label=f"crankfe, {fam}" if fam else "crankfe")  # fmt: skip
        if test is not None and j < test[1].shape[1]:
            xt, st = test[0], test[1][:, j]
            ref = np.interp(xt, x[order], s)
            scale = (st @ ref) / (st @ st) if st @ st > 0 else 1.0
            ax.plot(1e3 * xt, scale * st, "s", ms=4, mfc="none", color="k", label="test")
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.set_title(titles[j], fontsize=9)
        comp = components[j] if components is not None else "deflection"
        ax.set_ylabel(f"{comp} [normalised]", fontsize=8)
        ax.set_ylim(-1.15, 1.15)
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("x along the shaft [mm]")
    _family_legend(fig, list(axes.flat[:n]))
    if title:
        fig.suptitle(title, fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.8, top=1 - 0.75 / height, bottom=0.5 / height,
                        hspace=0.55, wspace=0.3)  # fmt: skip
    return fig


def _family_legend(fig: plt.Figure, axes: Sequence[plt.Axes]) -> None:
    """One legend entry per label over ``axes`` (each family once, the test), right of
    the panels."""
    seen: dict[str, Artist] = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen), loc="upper left", bbox_to_anchor=(0.81, 0.9),
               fontsize=8)  # fmt: skip


def plot_mac(
    mac: np.ndarray, row_labels: Sequence[str], col_labels: Sequence[str], title: str = ""
) -> plt.Figure:
    """MAC matrix (analysis rows × test columns) as an annotated grey-scale image."""
    fig, ax = plt.subplots(figsize=(1.6 + 0.55 * mac.shape[1], 1.4 + 0.5 * mac.shape[0]))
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
    ax.set_xlabel("test mode [number: frequency]")
    ax.set_ylabel("crankfe mode [number: frequency]")
    ax.set_title(title or "MAC of crankfe and test modes", fontsize=9)
    fig.colorbar(im, ax=ax, label="MAC [1]")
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
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for k, (table, label) in enumerate(((before, "before"), (after, "after"))):
        modes = np.asarray(table.test_mode)
        err = np.asarray(table.error_pct)
        ax.bar(np.arange(modes.size) + (k - 0.5) * 0.4, err, 0.4, label=f"{label} updating",
               color=curve_style(k)["color"])  # fmt: skip
    ax.set_xticks(np.arange(modes.size), [f"test {m}" for m in modes])
    ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_xlabel("test mode")
    ax.set_ylabel("(crankfe − test) / test [%]")
    ax.set_title(title, fontsize=9)
    legend_outside(ax)
    ax.grid(True, axis="y", alpha=0.3)
    fig.subplots_adjust(left=0.1, right=0.8, top=0.88, bottom=0.15)
    return fig


def along_shaft(
    shapes: np.ndarray, families: Sequence[str], dofmap: DofMap, nodes: np.ndarray
) -> tuple[np.ndarray, tuple[str, ...]]:
    """(values[point, mode], the component of each mode): uy of in-plane modes, uz of
    out-plane modes (the larger for 'mixed'), θx (``rx``) of torsion and ux of axial
    modes at ``nodes``."""
    comps = [DOF_NAMES.index(c) for c in ("ux", "uy", "uz", "rx")]
    at = {c: shapes[dofmap.indices(DofRef(int(n), c) for n in nodes)] for c in comps}
    own = {"torsion": DOF_NAMES.index("rx"), "axial": DOF_NAMES.index("ux")}
    y, z = DOF_NAMES.index("uy"), DOF_NAMES.index("uz")
    pick, names = [], []
    for j, fam in enumerate(families):
        if fam in own:
            c = own[fam]
        else:
            big_y = np.abs(at[y][:, j]).max() >= np.abs(at[z][:, j]).max()
            c = y if fam == "in-plane" or (fam != "out-plane" and big_y) else z
        pick.append(at[c][:, j])
        names.append(DOF_NAMES[c])
    return np.array(pick).T.reshape(len(nodes), len(pick)), tuple(names)


def shapes_along_shaft(
    shapes: np.ndarray, families: list[str], dofmap: DofMap, nodes: np.ndarray
) -> np.ndarray:
    """The values of :func:`along_shaft` (without the components)."""
    return along_shaft(shapes, families, dofmap, nodes)[0]
