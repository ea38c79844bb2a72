"""Firing and sweep figures (matplotlib, Agg; imported only by the commands that draw).

Fig. 7: response spectra of LC3 vs LC1 and LC3 vs LC2 at the comparison journal;
Fig. 8: RMS at every main journal per load case; Fig. 10: RMS per counterweight variant.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from crankfe.core.dynamics.ranking import RmsTable
    from crankfe.core.dynamics.records import SweepResult


class Spectra(Protocol):
    """One load case's journal spectra: psd[q] is (f, journal, 2) in y and z."""

    @property
    def kind(self) -> str: ...
    @property
    def frequencies(self) -> np.ndarray: ...
    @property
    def quantities(self) -> tuple[str, ...]: ...
    @property
    def psd(self) -> Sequence[np.ndarray] | np.ndarray: ...


class FiringData(Protocol):
    """What Figs. 7–8 draw: a fresh firing study or one read back from its file."""

    @property
    def table(self) -> RmsTable: ...
    @property
    def responses(self) -> Sequence[Spectra]: ...


__all__ = ["plot_comparison", "plot_journal_rms", "plot_sweep"]


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_comparison(study: FiringData, path: Path) -> Path:
    """Fig. 7: radial response spectrum (S_y + S_z) of each load case against LC3."""
    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    t = study.table
    q = t.quantity
    qi = study.responses[0].quantities.index(q)
    ji = t.journals.index(t.compare_point)
    names = t.load_cases
    ref = "LC3" if "LC3" in names else t.highest_load_case()
    others = [n for n in names if n != ref] or [ref]
    fig, axes = plt.subplots(len(others), 1, figsize=(8, 3.2 * len(others)), squeeze=False)
    kind = study.responses[0].kind
    for ax, other in zip(axes[:, 0], others):
        for name, style in ((ref, "-"), (other, "--")):
            r = study.responses[names.index(name)]
            s = r.psd[qi][:, ji, :].sum(axis=-1)
            if kind == "psd":
                ax.semilogy(r.frequencies, s, style, label=name)
            else:  # engine-order lines: stems at the orders' frequencies, not joined
                _stems(ax, r.frequencies, np.sqrt(s), style, name)
        unit = UNITS[q]
        # the quantity in the title: "relative_acceleration PSD [...]" overran the axes
        ax.set_ylabel(f"PSD [({unit})²/Hz]" if kind == "psd" else f"RMS per line [{unit}]")
        ax.set_title(f"{ref} vs {other}: {q} at {t.compare_point} (radial)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[-1, 0].set_xlabel("frequency [Hz]")
    fig.suptitle(f"Highest load case: {t.highest_load_case()}\n{t.excitation}\n"
                 f"{t.frame()}", fontsize=9)  # fmt: skip
    return save_figure(fig, plt, path, _margins(fig, top=0.95))


def plot_journal_rms(study: FiringData, path: Path) -> Path:
    """Fig. 8: grouped bars of the radial RMS at every journal, one bar per load case."""
    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    t = study.table
    table = t.values()
    x = np.arange(len(t.journals))
    width = 0.8 / max(1, table.shape[0])
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (name, row) in enumerate(zip(t.load_cases, table)):
        ax.bar(x + (k - (table.shape[0] - 1) / 2) * width, row, width, label=name)
    ax.set_xticks(x, t.journals)
    q = t.quantity
    ax.set_ylabel(f"RMS {q} [{UNITS[q]}]")
    ax.set_title(f"RMS at the main journals; highest: {t.highest_journal()} "
                 f"under {t.highest_load_case()}\n{t.excitation}\n{t.frame()}",
                 fontsize=9)  # fmt: skip
    ax.legend()
    ax.grid(True, axis="y", alpha=0.3)
    margins = _margins(fig, top=0.6, bottom=0.4)
    return save_figure(fig, plt, path, margins | {"left": 0.12})


def _stems(ax: Axes, f: np.ndarray, v: np.ndarray, style: str, name: str) -> None:
    """Line spectrum on a log axis: a stem from the axis floor to each line's RMS."""
    keep = v > 0
    f, v = f[keep], v[keep]
    floor = float(v.min()) / 10 if v.size else 1.0
    (dots,) = ax.semilogy(f, v, "o" if style == "-" else "x", linestyle="none", label=name)
    ax.vlines(f, floor, v, colors=dots.get_color(), linestyles="solid" if style == "-" else
              "dashed", linewidth=1.0)  # fmt: skip


def _wrap(name: str, width: int = 14) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(name, width, break_on_hyphens=True)) or name


def plot_sweep(result: SweepResult, path: Path) -> Path:
    """Fig. 10: RMS at the target journal per variant (in sweep order), best and rejected
    marked (legend); the original's RMS as a dashed line.  When the variants differ by a
    few per cent the y axis starts near the smallest value (said on the axis), so that
    the differences are visible."""
    from matplotlib.patches import Patch

    plt = pyplot()
    rows = [r for r in result.rows if r.ok]
    fig, ax = plt.subplots(figsize=(max(6, 0.7 * len(rows) + 2), 4.2))
    best = result.best
    colors = ["tab:green" if best and r.name == best.name else
              "tab:gray" if r.rejected else "tab:blue" for r in rows]  # fmt: skip
    values = np.array([r.rms for r in rows])
    ax.bar(range(len(rows)), values, color=colors)
    ax.set_xticks(range(len(rows)), [_wrap(r.name) for r in rows], rotation=45, ha="right")
    base = next((r.rms for r in rows if r.name == "original"), None)
    if base is not None:
        ax.axhline(base, color="k", linestyle="--", linewidth=1.0)
    lo, hi = float(values.min()), float(values.max())
    if values.size and hi - lo < 0.2 * hi:
        pad = max(hi - lo, 0.01 * hi)
        ax.set_ylim(max(0.0, lo - 0.5 * pad), hi + 0.3 * pad)
        ax.text(0.01, 0.98, "y axis not from 0", transform=ax.transAxes, va="top", fontsize=8)
    ax.set_ylabel(f"RMS {result.quantity} [{result.unit}]")
    ax.set_title(f"{result.load_case} at {result.target}: best variant "
                 f"{best.name if best else '(none)'}\n{result.excitation}\n{result.frame}",
                 fontsize=9)  # fmt: skip
    handles: list[Artist] = [
        Patch(color="tab:green", label="best"), Patch(color="tab:blue", label="ranked"),
        Patch(color="tab:gray", label="rejected (unbalance limit)")]  # fmt: skip
    if base is not None:
        from matplotlib.lines import Line2D

        handles.append(Line2D([], [], color="k", linestyle="--", label="original"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    return save_figure(fig, plt, path)


def _margins(
    fig: Figure, top: float, bottom: float = 0.55, hspace: float = 0.8
) -> dict[str, float]:
    """subplots_adjust margins from sizes in inches: ``top`` above the first axes (title
    lines), ``bottom`` below the last (tick labels, x label), ``hspace`` between axes
    (the next title, tick labels).  Fixed margins instead of tight_layout, which draws
    the whole figure once more to measure it (0.1–0.15 s a figure)."""
    h = fig.get_figheight()
    n = len(fig.axes)
    axes_h = (h - top - bottom - (n - 1) * hspace) / max(n, 1)
    return {"left": 0.1, "right": 0.98, "top": 1.0 - top / h, "bottom": bottom / h,
            "hspace": hspace / axes_h if n > 1 else 0.2}  # fmt: skip


def save_figure(
    fig: Figure, plt: ModuleType, path: Path, margins: dict[str, float] | None = None
) -> Path:
    """Write ``fig`` atomically; laid out by ``margins`` (:func:`_margins`) or tight_layout."""
    from crankfe.core.runtime.atomic import staged

    if margins is None:
        fig.tight_layout()
    else:
        fig.subplots_adjust(**margins)
    try:
        with staged(path) as tmp:  # an interrupt never leaves a truncated figure
            fig.savefig(tmp, dpi=120, format=path.suffix[1:])
    finally:
        plt.close(fig)
    return path
