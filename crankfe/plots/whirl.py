"""The gyroscopic Campbell diagram (matplotlib, Agg; imported only when drawing): the
speed-dependent natural frequencies coloured by their whirl, the engine-order lines and
the crossings on them."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.plots.firing import pyplot, save_figure
from crankfe.plots.style import legend_outside

if TYPE_CHECKING:
    from crankfe.core.dynamics.records import RunupStudy

__all__ = ["plot_whirl_campbell"]

_STYLE = {1: ("C3", "-", "forward whirl"), -1: ("C0", "--", "backward whirl"),
          0: ("0.5", ":", "no whirl")}  # fmt: skip


def plot_whirl_campbell(s: RunupStudy, path: Path, case: str = "") -> Path:
    """Every speed-dependent frequency as points coloured by whirl (forward red, backward
    blue dashed, none grey), the order lines k n/60 and the crossings (dots)."""
    from crankfe.core.dynamics.campbell import order_lines

    c = s.whirl
    if c is None:
        raise ValueError("the run-up has no gyroscopic modes (runup.gyroscopic: false)")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 5.5))
    f_top = float(s.orders.max() * s.rpm[-1] / 60.0)
    for fo in order_lines(s.orders, c.rpm[[0, -1]]):
        ax.plot(c.rpm[[0, -1]], fo, color="0.8", lw=0.6)
    seen: set[int] = set()
    for j in range(c.frequencies.shape[1]):
        if c.frequencies[0, j] > f_top:
            continue
        for sign, (colour, line, label) in _STYLE.items():
            y = np.where(c.whirl[:, j] == sign, c.frequencies[:, j], np.nan)
            if not np.isfinite(y).any():
                continue
            ax.plot(c.rpm, y, line, color=colour, lw=1.1,
                    label=None if sign in seen else label)  # fmt: skip
            seen.add(sign)
    ax.plot([x.rpm for x in s.whirl_critical], [x.frequency for x in s.whirl_critical], "o",
            ms=2.5, color="k", label="critical speed")  # fmt: skip
    ax.set_xlim(c.rpm[0], c.rpm[-1])
    ax.set_ylim(0, f_top)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    head = f"{case}: " if case else ""
    ax.set_title(f"{head}Campbell diagram with gyroscopic terms (polar inertia "
                 f"{c.covered:.3g} kg m²), {len(s.whirl_critical)} "
                 "crossings", fontsize=9)  # fmt: skip
    legend_outside(ax)
    ax.grid(True, alpha=0.3)
    return save_figure(fig, plt, path)
