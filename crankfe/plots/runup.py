"""Run-up figures (matplotlib, Agg; imported only by ``crankfe runup``): journal RMS
against speed, order cuts, the Campbell diagram and a waterfall."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.plots.firing import pyplot, save_figure

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import RunupStudy

__all__ = ["plot_campbell", "plot_order_cuts", "plot_runup_rms", "plot_waterfall"]


def _subtitle(s: RunupStudy) -> str:
    from crankfe.core.dynamics.quantities import FRAMES

    return f"{s.load_case}; {s.excitation}\n{FRAMES[s.quantity]}"


def plot_runup_rms(s: RunupStudy, path: Path) -> Path:
    """Radial RMS of the ranking quantity at every journal against engine speed."""
    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    for ji, j in enumerate(s.journals):
        ax.semilogy(s.rpm, s.table()[:, ji], label=j)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel(f"RMS {s.quantity} [{UNITS[s.quantity]}]")
    ax.set_title(f"Run-up: journal RMS\n{_subtitle(s)}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return save_figure(fig, plt, path)


def plot_order_cuts(s: RunupStudy, path: Path, n_orders: int = 6) -> Path:
    """The largest orders' RMS against speed at the journal of the run-up's peak."""
    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    q = s.quantities.index(s.quantity)
    j = s.journals.index(s.peak()[0])
    cuts = s.order_rms[q, :, :, j, 2]  # (r, o)
    top = np.argsort(cuts.max(axis=0))[::-1][:n_orders]
    fig, ax = plt.subplots(figsize=(8, 4))
    for o in sorted(top):
        ax.semilogy(s.rpm, cuts[:, o], label=f"order {s.orders[o]:g}")
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel(f"RMS {s.quantity} [{UNITS[s.quantity]}]")
    ax.set_title(f"Order cuts at {s.journals[j]}\n{_subtitle(s)}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, plt, path)


def plot_campbell(s: RunupStudy, path: Path) -> Path:
    """Natural frequencies (by family) against speed, engine-order lines, crossings."""
    from crankfe.core.dynamics.campbell import order_lines

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 5))
    f_top = float(s.orders.max() * s.rpm[-1] / 60.0)
    for fo in order_lines(s.orders, s.rpm[[0, -1]]):
        ax.plot(s.rpm[[0, -1]], fo, color="0.7", lw=0.7)
    colors: dict[str, str] = {}
    for f, fam in zip(s.natural_frequencies, s.families):
        if f <= f_top:
            new = fam not in colors
            c = colors.setdefault(fam, f"C{len(colors)}")
            ax.axhline(f, color=c, lw=1.0, label=(fam or "mode") if new else None)
    ax.plot([c.rpm for c in s.critical], [c.frequency for c in s.critical], "o", ms=3,
            color="k", label="critical speed")  # fmt: skip
    ax.legend(fontsize=8)
    ax.set_xlim(s.rpm[0], s.rpm[-1])
    ax.set_ylim(0, f_top)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(f"Campbell diagram: orders {s.orders.min():g}–{s.orders.max():g}, "
                 f"{len(s.critical)} critical speeds (dots)", fontsize=9)  # fmt: skip
    return save_figure(fig, plt, path)


def plot_waterfall(s: RunupStudy, path: Path) -> Path:
    """Colour map of every order line's RMS at (speed, frequency k · rpm / 60)."""
    from matplotlib.colors import LogNorm

    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    q = s.quantities.index(s.quantity)
    j = s.journals.index(s.peak()[0])
    amp = s.order_rms[q, :, :, j, 2]
    rr, oo = np.meshgrid(s.rpm, s.orders, indexing="ij")
    fig, ax = plt.subplots(figsize=(8, 5))
    pos = amp > 0
    sc = ax.scatter(rr[pos], (oo * rr / 60.0)[pos], c=amp[pos], s=4, cmap="viridis",
                    norm=LogNorm(vmin=max(amp[pos].max() * 1e-4, amp[pos].min())))  # fmt: skip
    fig.colorbar(sc, ax=ax, label=f"RMS {s.quantity} [{UNITS[s.quantity]}]")
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(f"Waterfall at {s.journals[j]}\n{_subtitle(s)}", fontsize=9)
    return save_figure(fig, plt, path)
