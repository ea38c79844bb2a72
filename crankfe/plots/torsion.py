"""Torsional run-up figures (matplotlib, Agg; imported only when drawing): the angular
vibration θx at the pulley and the flywheel and the shaft's twist against engine speed,
and the twist's order cuts."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.plots.firing import pyplot, save_figure
from crankfe.plots.style import legend_outside

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import RunupStudy

__all__ = ["plot_angular"]


def plot_angular(s: RunupStudy, path: Path, case: str = "", n_orders: int = 6) -> Path:
    """Two panels: the overall RMS of every angular channel [deg] against speed, and the
    amplitude (0-peak) [deg] of the ``n_orders`` largest orders of the twist."""
    a = s.angular
    if a is None:
        raise ValueError("the run-up has no angular vibration (a file written before it)")
    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    rms = np.degrees(a.rms)
    for ci, ch in enumerate(a.channels):
        top.semilogy(s.rpm, rms[:, ci], label=ch, lw=1.2)
    top.set_ylabel("overall RMS θx [deg]")
    head = f"{case}: " if case else ""
    top.set_title(f"{head}angular vibration about the crank axis (pulley = nose, flywheel = "
                  f"flange, twist = pulley − flywheel)\n{s.load_case}; {s.excitation}",
                  fontsize=9)  # fmt: skip
    legend_outside(top, title="channel")
    twist = np.degrees(a.order_amplitude[:, :, a.channels.index("twist")])
    for o in sorted(np.argsort(twist.max(axis=0))[::-1][:n_orders]):
        bottom.semilogy(s.rpm, twist[:, o], label=f"order {s.orders[o]:g}", lw=1.0)
    bottom.set_ylabel("twist, order amplitude [deg]")
    bottom.set_xlabel("engine speed [rpm]")
    legend_outside(bottom, title="twist")
    for ax in (top, bottom):
        ax.grid(True, which="both", alpha=0.3)
    return save_figure(fig, plt, path)
