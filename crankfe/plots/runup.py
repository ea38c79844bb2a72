"""Run-up figures (matplotlib, Agg; imported only by ``crankfe runup``): journal RMS
against speed, order cuts, the Campbell diagram and a waterfall."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.plots.firing import pyplot, save_figure
from crankfe.plots.style import curve_style, family_colour, legend_outside, log_range

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from crankfe.core.dynamics.records import RunupStudy

__all__ = ["campbell_figure", "plot_campbell", "plot_order_cuts", "plot_runup_rms",
           "plot_waterfall"]  # fmt: skip


def _subtitle(s: RunupStudy) -> str:
    from crankfe.core.dynamics.quantities import FRAMES

    return f"{s.load_case}; {s.excitation}\n{FRAMES[s.quantity]}"


def _case(case: str) -> str:
    return f"{case}: " if case else ""


def plot_runup_rms(s: RunupStudy, path: Path, case: str = "") -> Path:
    """Radial RMS of the ranking quantity at every journal against engine speed."""
    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    for ji, j in enumerate(s.journals):
        ax.semilogy(s.rpm, s.table()[:, ji], label=j, **curve_style(ji))
    ax.set_ylim(*log_range(s.table().ravel()))
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel(f"radial RMS {s.quantity.replace('_', ' ')} [{UNITS[s.quantity]}]")
    ax.set_title(f"{_case(case)}run-up, radial RMS at the main journals\n{_subtitle(s)}",
                 fontsize=9)  # fmt: skip
    ax.grid(True, which="both", alpha=0.3)
    legend_outside(ax, title="journal")
    return save_figure(fig, plt, path)


def plot_order_cuts(s: RunupStudy, path: Path, case: str = "", n_orders: int = 6) -> Path:
    """The largest orders' RMS against speed at the journal of the run-up's peak."""
    from crankfe.core.dynamics.quantities import UNITS

    plt = pyplot()
    q = s.quantities.index(s.quantity)
    j = s.journals.index(s.peak()[0])
    cuts = s.order_rms[q, :, :, j, 2]  # (r, o)
    top = np.argsort(cuts.max(axis=0))[::-1][:n_orders]
    fig, ax = plt.subplots(figsize=(9, 4))
    for k, o in enumerate(sorted(top)):
        ax.semilogy(s.rpm, cuts[:, o], label=f"order {s.orders[o]:g}", **curve_style(k))
    ax.set_ylim(*log_range(cuts[:, top].ravel()))
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel(f"radial RMS {s.quantity.replace('_', ' ')} [{UNITS[s.quantity]}]")
    ax.set_title(f"{_case(case)}order cuts at {s.journals[j]} (the {len(top)} largest orders)"
                 f"\n{_subtitle(s)}", fontsize=9)  # fmt: skip
    ax.grid(True, which="both", alpha=0.3)
    legend_outside(ax, title="engine order")
    return save_figure(fig, plt, path)


def campbell_figure(s: RunupStudy, case: str = "") -> Figure:
    """Natural frequencies against speed (one colour per family, each line labelled
    "mode m, f Hz"), the engine-order rays (labelled "k×" at their end), every crossing
    inside the speed range (dots) and the crossing behind the run-up's peak (a star,
    annotated; :meth:`RunupStudy.dominant_crossing`)."""
    from crankfe.core.dynamics.campbell import order_lines

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 5.5))
    ends = s.rpm[[0, -1]]
    f_top = float(s.orders.max() * s.rpm[-1] / 60.0)
    whole = [o for o in s.orders if float(o).is_integer()]
    for k, fo in zip(s.orders, order_lines(s.orders, ends)):
        integer = float(k).is_integer()
        ax.plot(ends, fo, color="0.55" if integer else "0.8", lw=0.7 if integer else 0.5)
        if integer or len(whole) < 8:
            ax.text(ends[-1], fo[-1], f" {k:g}×", fontsize=6, va="center", color="0.35",
                    clip_on=False)  # fmt: skip
    shown = [(m, float(f), fam) for m, (f, fam) in
             enumerate(zip(s.natural_frequencies, s.families)) if f <= f_top]  # fmt: skip
    for _, f, fam in shown:
        ax.axhline(f, color=family_colour(fam), lw=1.0, label=fam or "mode")
    for group in _close_groups(shown, 0.03 * f_top):
        (m0, f0, fam0), (m1, f1, _) = group[0], group[-1]
        text = f" mode {m0 + 1}, {f0:.0f} Hz" if len(group) == 1 else \
            f" modes {m0 + 1}–{m1 + 1}, {f0:.0f}–{f1:.0f} Hz"  # fmt: skip
        ax.text(ends[0], f1, text, fontsize=6, va="bottom", color=family_colour(fam0))
    ax.plot([c.rpm for c in s.critical], [c.frequency for c in s.critical], "o", ms=3,
            color="k", label="critical speed")  # fmt: skip
    peak = s.dominant_crossing()
    if peak is not None:
        ax.plot([peak.rpm], [peak.frequency], "*", ms=14, mfc="none", mec="#D55E00", mew=1.5,
                label=f"behind the peak: {peak.rpm:.0f} rpm")  # fmt: skip
        ax.annotate(f"peak: {peak.rpm:.0f} rpm\nmode {peak.mode} × order {peak.order:g}",
                    (peak.rpm, peak.frequency), xytext=(12, 12), textcoords="offset points",
                    fontsize=7, color="#D55E00")  # fmt: skip
    handles, labels = ax.get_legend_handles_labels()
    once = dict(zip(labels, handles))
    legend_outside(ax, handles=list(once.values()), labels=list(once), bbox_to_anchor=(1.07, 1.0))
    ax.set_xlim(*ends)
    ax.set_ylim(0, f_top)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(f"{_case(case)}Campbell diagram, orders {s.orders.min():g}–{s.orders.max():g}:"
                 f" {len(s.critical)} critical speeds (dots)", fontsize=9)  # fmt: skip
    return fig


def _close_groups(
    modes: list[tuple[int, float, str]], gap: float
) -> list[list[tuple[int, float, str]]]:
    """(mode, frequency, family) in runs whose neighbours lie within ``gap`` [Hz]: one
    label each, so that labels do not overprint."""
    groups: list[list[tuple[int, float, str]]] = []
    for item in modes:
        if groups and item[1] - groups[-1][-1][1] < gap:
            groups[-1].append(item)
        else:
            groups.append([item])
    return groups


def plot_campbell(s: RunupStudy, path: Path, case: str = "") -> Path:
    """The Campbell diagram (:func:`campbell_figure`) written to ``path``."""
    return save_figure(campbell_figure(s, case), pyplot(), path)


def plot_waterfall(s: RunupStudy, path: Path, case: str = "") -> Path:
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
    ax.set_title(f"{_case(case)}waterfall at {s.journals[j]}: every order line's radial RMS"
                 f"\n{_subtitle(s)}", fontsize=9)  # fmt: skip
    return save_figure(fig, plt, path)
