"""Firing and sweep figures (matplotlib, Agg; imported only by the commands that draw).

Fig. 7: response spectra of LC3 vs LC1 and LC3 vs LC2 at the comparison journal;
Fig. 8: RMS at every main journal per load case; Fig. 10: RMS per counterweight variant.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Protocol

import numpy as np

from crankfe.plots.style import curve_style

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


class LoadCaseInfo(Protocol):
    """What a legend says of a load case: its name, pin and direction."""

    @property
    def name(self) -> str: ...
    @property
    def pin(self) -> int: ...
    @property
    def direction(self) -> str: ...


class LoadCases(Protocol):
    @property
    def cases(self) -> Sequence[LoadCaseInfo]: ...


class FiringData(Protocol):
    """What Figs. 7–8 draw: a fresh firing study or one read back from its file."""

    @property
    def table(self) -> RmsTable: ...
    @property
    def responses(self) -> Sequence[Spectra]: ...
    @property
    def loads(self) -> LoadCases: ...


__all__ = ["comparison_figure", "journal_rms_figure", "load_case_labels", "plot_comparison",
           "plot_journal_rms", "plot_sweep", "sweep_figure"]  # fmt: skip

_DIRECTION = {"vertical": "vertical (y)", "lateral": "lateral (z)", "both": "both (y and z)"}


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def load_case_labels(study: FiringData) -> dict[str, str]:
    """Load case → its legend entry, "LC1: P1, vertical (y)" (the name alone when the
    study does not say)."""
    out = {n: n for n in study.table.load_cases}
    for lc in study.loads.cases:
        out[lc.name] = f"{lc.name}: P{lc.pin}, {_DIRECTION.get(lc.direction, lc.direction)}"
    return out


def _words(q: str) -> str:
    return q.replace("_", " ")


def comparison_figure(study: FiringData, case: str = "") -> Figure:
    """Fig. 7: the radial response spectrum (S_y + S_z) of each load case against LC3 (or
    the highest), a PSD or engine-order lines (stems), each panel's log axis spanning
    :data:`~crankfe.plots.style.DYNAMIC_RANGE_DB` below its peak."""
    from crankfe.core.dynamics.quantities import UNITS
    from crankfe.plots.style import legend_outside, log_range

    plt = pyplot()
    t = study.table
    q, unit = t.quantity, UNITS[t.quantity]
    qi = study.responses[0].quantities.index(q)
    ji = t.journals.index(t.compare_point)
    names, labels = t.load_cases, load_case_labels(study)
    ref = "LC3" if "LC3" in names else t.highest_load_case()
    others = [n for n in names if n != ref] or [ref]
    fig, axes = plt.subplots(len(others), 1, figsize=(9, 3.0 * len(others) + 1.2), squeeze=False)
    lines = study.responses[0].kind != "psd"
    for ax, other in zip(axes[:, 0], others):
        curves = []
        for name in dict.fromkeys((ref, other)):
            r = study.responses[names.index(name)]
            s = r.psd[qi][:, ji, :].sum(axis=-1)
            curves.append((name, r.frequencies, np.sqrt(s) if lines else s))
        lo, hi = log_range(np.concatenate([c[2] for c in curves]), power=not lines)
        for k, (name, f, v) in enumerate(curves):
            if lines:  # engine-order lines: stems from the axis floor, not joined
                _stems(ax, f, v, lo, k, labels[name])
            else:
                ax.semilogy(f, v, lw=1.0, label=labels[name], **curve_style(k))
        ax.set_ylim(lo, hi)
        ax.set_ylabel(f"RMS per line [{unit}]" if lines else f"PSD [({unit})²/Hz]")
        ax.set_title(f"{ref} and {other}: radial {_words(q)} at {t.compare_point}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        legend_outside(ax, title="load case: pin, direction")
    axes[-1, 0].set_xlabel("frequency [Hz]")
    fig.suptitle(f"{case + ': ' if case else ''}Fig. 7, response spectra at {t.compare_point}; "
                 f"highest load case {t.highest_load_case()}\n{t.excitation}\n{t.frame()}",
                 fontsize=9)  # fmt: skip
    fig.subplots_adjust(**(_margins(fig, top=1.0) | {"right": 0.74}))
    return fig


def plot_comparison(study: FiringData, path: Path, case: str = "") -> Path:
    """Fig. 7 (:func:`comparison_figure`) written to ``path``."""
    return save_figure(comparison_figure(study, case), pyplot(), path, {})


def journal_rms_figure(study: FiringData, case: str = "") -> Figure:
    """Fig. 8: grouped bars of the radial RMS at every journal, one bar per load case,
    the legend naming each load case's pin and direction."""
    from crankfe.core.dynamics.quantities import UNITS
    from crankfe.plots.style import legend_outside

    plt = pyplot()
    t = study.table
    table = t.values()
    labels = load_case_labels(study)
    x = np.arange(len(t.journals))
    width = 0.8 / max(1, table.shape[0])
    fig, ax = plt.subplots(figsize=(9, 4.2))
    for k, (name, row) in enumerate(zip(t.load_cases, table)):
        ax.bar(x + (k - (table.shape[0] - 1) / 2) * width, row, width, label=labels[name],
               color=curve_style(k)["color"])  # fmt: skip
    ax.set_xticks(x, t.journals)
    ax.set_xlabel("main journal")
    q = t.quantity
    ax.set_ylabel(f"RMS {_words(q)} [{UNITS[q]}]")
    ax.set_title(f"{case + ': ' if case else ''}Fig. 8, radial RMS at the main journals; "
                 f"highest {t.highest_journal()} under {t.highest_load_case()}\n{t.excitation}"
                 f"\n{t.frame()}", fontsize=9)  # fmt: skip
    legend_outside(ax, title="load case: pin, direction")
    ax.grid(True, axis="y", alpha=0.3)
    fig.subplots_adjust(**(_margins(fig, top=0.6, bottom=0.55) | {"left": 0.1, "right": 0.74}))
    return fig


def plot_journal_rms(study: FiringData, path: Path, case: str = "") -> Path:
    """Fig. 8 (:func:`journal_rms_figure`) written to ``path``."""
    return save_figure(journal_rms_figure(study, case), pyplot(), path, {})


def _stems(ax: Axes, f: np.ndarray, v: np.ndarray, floor: float, k: int, name: str) -> None:
    """Line spectrum on a log axis: a stem from the axis ``floor`` to each line above it."""
    keep = v > floor
    st = curve_style(k)
    ax.semilogy(f[keep], v[keep], "ox"[k % 2], color=st["color"], linestyle="none", label=name)
    ax.vlines(f[keep], floor, v[keep], colors=st["color"], linewidth=1.0,
              linestyles="dashed" if k % 2 else "solid")  # fmt: skip


def _wrap(name: str, width: int = 8) -> str:
    """A variant's name on lines of about ``width`` characters, broken only after an
    underscore or a space (never inside a number or a unit)."""
    import re

    lines = [""]
    for token in re.split(r"(?<=[_ ])", name):
        if lines[-1] and len(lines[-1]) + len(token) > width:
            lines.append("")
        lines[-1] += token
    return "\n".join(line.rstrip() for line in lines)


def sweep_figure(result: SweepResult) -> Figure:
    """Fig. 10: RMS at the target journal per variant (in sweep order) as points, best,
    ranked and rejected in their colours, with a stem from the original's RMS (dashed)
    and the change in per cent on the right axis.  The y axis spans the data (not from
    0), so that variants ±1 % apart are told apart."""
    from matplotlib.lines import Line2D

    from crankfe.plots.style import legend_outside

    plt = pyplot()
    rows = [r for r in result.rows if r.ok]
    fig, ax = plt.subplots(figsize=(max(7, 0.7 * len(rows) + 3.5), 4.6))
    best = result.best
    status = {"best": "#009E73", "ranked": "#0072B2", "rejected (unbalance limit)": "#999999"}
    kinds = ["best" if best and r.name == best.name else "rejected (unbalance limit)"
             if r.rejected else "ranked" for r in rows]  # fmt: skip
    values = np.array([r.rms for r in rows])
    base = next((r.rms for r in rows if r.name == "original"), None)
    xs = np.arange(len(rows))
    if base is not None:
        ax.axhline(base, color="k", linestyle="--", linewidth=1.0)
        ax.vlines(xs, base, values, colors=[status[k] for k in kinds], linewidth=2.0)
    ax.scatter(xs, values, c=[status[k] for k in kinds], s=36, zorder=3)
    ax.set_xticks(xs, [_wrap(r.name) for r in rows], fontsize=7)
    ax.set_xlabel("variant")
    lo, hi = float(values.min()), float(values.max())
    pad = max(0.15 * (hi - lo), 0.005 * hi)
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_ylabel(f"RMS {_words(result.quantity)} [{result.unit}]")
    if base is not None and base > 0:
        pct = (lambda v: 100.0 * (v / base - 1.0), lambda p: base * (1.0 + p / 100.0))
        sec = ax.secondary_yaxis("right", functions=pct)
        sec.set_ylabel("change from the original [%]")
    ax.set_title(f"{result.plan_name}: Fig. 10, RMS at {result.target} under {result.load_case}"
                 f" per variant; best {best.name if best else '(none)'}\n{result.excitation}"
                 f"\n{result.frame}", fontsize=9)  # fmt: skip
    handles: list[Artist] = [Line2D([], [], marker="o", ls="none", color=c, label=k)
                             for k, c in status.items()]  # fmt: skip
    if base is not None:
        handles.append(Line2D([], [], color="k", linestyle="--", label="original"))
    legend_outside(ax, handles=handles, bbox_to_anchor=(1.1, 1.0))
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def plot_sweep(result: SweepResult, path: Path) -> Path:
    """Fig. 10 (:func:`sweep_figure`) written to ``path``."""
    return save_figure(sweep_figure(result), pyplot(), path)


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
