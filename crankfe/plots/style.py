"""What every figure shares: one colour per mode family, the colours and line styles of
curves that are no family (journals, load cases, FRF outputs), the dynamic range that
bounds a logarithmic axis, and the legend placed outside the data.

No matplotlib import here (colours are names, helpers take the axes they act on).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.legend import Legend

__all__ = [
    "CURVE_COLOURS",
    "DYNAMIC_RANGE_DB",
    "FAMILY_COLOURS",
    "LINE_STYLES",
    "MARKERS",
    "curve_style",
    "db_range",
    "family_colour",
    "legend_outside",
    "log_range",
]

#: The one colour of each mode family, in every figure (Campbell, mode shapes, FRF).
FAMILY_COLOURS = {
    "in-plane": "#1f77b4",  # blue
    "out-plane": "#ff7f0e",  # orange
    "torsion": "#2ca02c",  # green
    "axial": "#8c564b",  # brown
    "mixed": "#9467bd",  # purple
}
_OTHER = "#7f7f7f"  # a family this version does not know

#: Curves that are no family: colour-blind-safe (Okabe–Ito) colours …
CURVE_COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")
#: … and line styles and markers, cycled more slowly, so each of 28 curves differs.
LINE_STYLES = ("-", "--", "-.", ":")
MARKERS = ("o", "s", "^", "D", "v", "x", "+")

#: A log axis spans at most this far below its largest value [dB]: what lies lower is
#: round-off (a cross term of 1e-20) or too small to matter beside the peak.
DYNAMIC_RANGE_DB = 80.0


def family_colour(family: str) -> str:
    """The colour of mode family ``family`` (grey for one not in :data:`FAMILY_COLOURS`)."""
    return FAMILY_COLOURS.get(family, _OTHER)


def curve_style(k: int) -> dict[str, str]:
    """Colour and line style of the k-th curve of a figure (distinct for k < 28)."""
    n = len(CURVE_COLOURS)
    return {"color": CURVE_COLOURS[k % n], "linestyle": LINE_STYLES[(k // n) % len(LINE_STYLES)]}


def db_range(values_db: Iterable[float], span: float = DYNAMIC_RANGE_DB) -> tuple[float, float]:
    """(bottom, top) of a dB axis: from ``span`` below the largest finite value (or the
    smallest, if higher) to 5 dB above it, on 10 dB steps."""
    v = np.asarray(list(values_db), dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return -span, 0.0
    top = float(v.max())
    bottom = max(float(v.min()), top - span)
    return 10.0 * np.floor(bottom / 10.0), 10.0 * np.ceil((top + 5.0) / 10.0)


def log_range(
    values: Iterable[float], span_db: float = DYNAMIC_RANGE_DB, power: bool = False
) -> tuple[float, float]:
    """(bottom, top) of a log axis of amplitudes (``power``: of squares, e.g. a PSD):
    ``span_db`` below the largest positive value (or the smallest, if higher) to twice it."""
    v = np.asarray(list(values), dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return 1e-3, 1.0
    top = float(v.max())
    ratio = 10.0 ** (-span_db / (10.0 if power else 20.0))
    return max(float(v.min()), top * ratio) / 1.5, 2.0 * top


def legend_outside(ax: Axes, title: str | None = None, **kw: object) -> Legend:
    """The legend of ``ax`` right of its axes, top-aligned, never over the data."""
    style: dict[str, object] = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0),
                                "borderaxespad": 0.0, "fontsize": 7, "title": title,
                                "title_fontsize": 7} | kw  # fmt: skip
    return ax.legend(**style)
