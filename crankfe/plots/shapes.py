"""The crank as modelled (matplotlib, Agg; imported only by ``crankfe draw``).

One figure: on top the side view along the axis (x horizontal, y up: throw 1 at top
dead centre; z projected away), below it one panel per distinct web shape, seen along
+x from the nose (τ = e_x × e_r to the right, the throw up), with its journal and pin
circles, the crank axis and throw line and its dimensions in mm.  Webs of equal shape
(and equal journal and pin) are drawn once, labelled with their numbers (1 … 2n, front
to rear).  The last panel is the end view from the nose (:mod:`.endview`): throws,
banks and counterweights.  Nose and flange are labelled in the side view.  Fixed
margins in inches, no tight_layout (it draws the figure twice).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from crankfe.core.geometry.geometry import Crankshaft, Web, web_placements
from crankfe.core.geometry.webregion import Layer, web_layers, web_local_mass_properties
from crankfe.core.geometry.webshape import FanWeb, OutlineWeb
from crankfe.plots.endview import end_view, region_loops

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from crankfe.core.geometry.geometry import AnyWeb
    from crankfe.core.geometry.region import Region

__all__ = ["DistinctWeb", "distinct_webs", "draw_crank", "plot_crank"]

MM = 1e3
_WEB, _PART, _DIM = "#9fb8d6", "#d9d9d9", "#b03a2e"  # web fill, shaft fill, dimensions
_PER_ROW = 4  # web panels per row


@dataclass(frozen=True)
class DistinctWeb:
    """A web shape with the journal and pin radii [m] it joins, and its web numbers."""

    web: AnyWeb
    journal_radius: float
    pin_radius: float
    numbers: tuple[int, ...]


def distinct_webs(crank: Crankshaft) -> list[DistinctWeb]:
    """The crank's webs grouped by equal shape, journal and pin (first appearance order)."""
    groups: dict[tuple[AnyWeb, float, float], list[int]] = {}
    for k, wp in enumerate(web_placements(crank)):
        groups.setdefault((wp.web, wp.journal.radius, wp.pin.radius), []).append(k + 1)
    return [DistinctWeb(w, rj, rp, tuple(n)) for (w, rj, rp), n in groups.items()]


def _plt() -> ModuleType:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_crank(crank: Crankshaft, title: str = "") -> Figure:
    """The figure (module docstring): axes[0] the side view, then one axes per distinct
    web, titled with its web numbers, mass and CG, and last the end view from the nose
    (:func:`crankfe.plots.endview.end_view`)."""
    plt = _plt()
    webs = distinct_webs(crank)
    n = len(webs) + 1  # the web panels, then the end view
    cols = max(min(_PER_ROW, n), 3)  # a lone web is not stretched over the width
    rows = math.ceil(n / cols)
    boxes = [_panel_box(d, crank.crank_radius) for d in webs]
    w = max(b[1] - b[0] for b in boxes)
    h = max(b[3] - b[2] for b in boxes)
    width, side_h = 12.0, _side_height(crank, 0.92 * 12.0)
    panel_h = float(np.clip(0.92 * width / cols * 0.8 * h / w, 2.0, 5.0))
    top, bottom, gap = 0.75, 0.5, 1.45
    height = top + side_h + gap + rows * panel_h + (rows - 1) * 0.75 + bottom
    fig = plt.figure(figsize=(width, height))
    grid = fig.add_gridspec(
        1 + rows,
        2 * cols,
        height_ratios=[side_h] + [panel_h] * rows,
        left=0.06,
        right=0.98,
        top=1 - top / height,
        bottom=bottom / height,
        hspace=1.2 / ((side_h + rows * panel_h) / (1 + rows)),
        wspace=0.6,
    )
    _side_view(fig.add_subplot(grid[0, :]), crank)
    panels = []
    for i in range(n):
        row, k = divmod(i, cols)
        first = 2 * k + (cols - min(cols, n - row * cols))  # a short row centred
        ax = fig.add_subplot(grid[1 + row, first : first + 2])
        if i < len(webs):
            _web_panel(ax, webs[i], crank)
            panels.append(ax)
        else:
            end_view(ax, crank)
    _same_scale(fig, panels, boxes)
    fig.suptitle(f"{title}: the crank as modelled" if title else "The crank as modelled")
    return fig


def _same_scale(
    fig: Figure, panels: list[Axes], boxes: list[tuple[float, float, float, float]]
) -> None:
    """One scale for every web panel: limits about each panel's box (X0, X1, Y0, Y1)
    [mm], as large as the largest and of the axes' aspect."""
    w = max(b[1] - b[0] for b in boxes)
    h = max(b[3] - b[2] for b in boxes)
    for ax, (X0, X1, Y0, Y1) in zip(panels, boxes):
        pos = ax.get_position()
        aspect = (pos.height * fig.get_figheight()) / (pos.width * fig.get_figwidth())
        hw, hh = 0.5 * max(w, h / aspect), 0.5 * max(h, w * aspect)
        cx, cy = 0.5 * (X0 + X1), 0.5 * (Y0 + Y1)
        ax.set_xlim(cx - hw, cx + hw)
        ax.set_ylim(cy - hh, cy + hh)
        ax.set_aspect("equal", adjustable="box")


def draw_crank(crank: Crankshaft, base: Path, title: str = "") -> tuple[Path, Path]:
    """Write ``base.png`` and ``base.svg`` of :func:`plot_crank`, each atomically."""
    from crankfe.plots.modes import save

    return save(plot_crank(crank, title), base, dpi=130)


# ---------------------------------------------------------------- geometry helpers


def _samples(region: Region, n: int = 40) -> np.ndarray:
    """Points (s, τ) along every boundary piece of ``region``."""
    u = np.linspace(0.0, 1.0, n)
    return np.vstack([p.at(u) for p in region.pieces])


def _y_extent(layer: Layer, angle: float) -> tuple[float, float]:
    """(min, max) of global y over a layer's region of a web at throw ``angle``."""
    pts = _samples(layer.region)
    y = pts[:, 0] * math.cos(angle) - pts[:, 1] * math.sin(angle)
    return float(y.min()), float(y.max())


def _shaft_radius(crank: Crankshaft) -> float:
    """The largest y any web reaches (the side view's half height) [m]."""
    far = [
        abs(v)
        for wp in web_placements(crank)
        for layer in web_layers(wp.web, crank.crank_radius)
        for v in _y_extent(layer, wp.angle)
    ]
    return max(far)


def _side_limits(crank: Crankshaft) -> tuple[float, float, float, float]:
    """x and y limits [mm] of the side view: the shaft, web numbers above, the lumped
    masses' labels below."""
    from crankfe.core.geometry.geometry import shaft_length

    L, R = MM * shaft_length(crank), MM * _shaft_radius(crank)
    return -0.02 * L, 1.02 * L, -R - 20.0, R + 10.0


def _side_height(crank: Crankshaft, width: float) -> float:
    """Height [in] of the side view at equal scale when it is ``width`` [in] wide."""
    x0, x1, y0, y1 = _side_limits(crank)
    return float(np.clip(width * (y1 - y0) / (x1 - x0), 1.8, 7.0))


# ---------------------------------------------------------------- side view


def _rect(ax: Axes, x0: float, x1: float, y0: float, y1: float, **kw: Any) -> None:
    import matplotlib.patches as mpatches

    style: dict[str, Any] = {"fc": _PART, "ec": "0.25", "lw": 0.7} | kw
    ax.add_patch(mpatches.Rectangle((MM * x0, MM * y0), MM * (x1 - x0), MM * (y1 - y0), **style))


def _side_view(ax: Axes, crank: Crankshaft) -> None:
    """Journals, nose, flange, pins, webs (axial × projected radial extent), masses."""
    from crankfe.core.geometry.geometry import journal_spans, shaft_length

    jsp, length = journal_spans(crank), shaft_length(crank)
    ends = ((crank.nose, 0.0, jsp[0][0], "nose"), (crank.flange, jsp[-1][1], length, "flange"))
    for part, a, b, name in ends:
        if part is not None:
            _rect(ax, a, b, -part.radius, part.radius)
            ax.text(MM * (a + b) / 2, MM * part.radius + 1.5, name, ha="center", va="bottom",
                    fontsize=7, color="0.2")  # fmt: skip
    for k, ((a, b), j) in enumerate(zip(jsp, crank.journals)):
        _rect(ax, a, b, -j.radius, j.radius)
        ax.text(MM * (a + b) / 2, 0.0, f"J{k + 1}", ha="center", va="center", fontsize=7)
    _side_pins(ax, crank)
    _side_webs(ax, crank)
    _side_masses(ax, crank)
    ax.axhline(0.0, color="0.35", lw=0.5, ls="-.", zorder=0)
    x0, x1, y0, y1 = _side_limits(crank)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x along the crank axis [mm] (front: nose)")
    ax.set_ylabel("y [mm]")
    ax.set_title("Side view from +z (y up: throw 1 at top dead centre)", fontsize=9)


def _side_pins(ax: Axes, crank: Crankshaft) -> None:
    """Every pin or half-pin (split pins: P t and P tb) at its angle, and each flying
    web as the bar crankfe models (its x extent × the y extent of the bar's ends)."""
    from crankfe.core.geometry.geometry import flying_web_ends, pin_pieces

    for p in pin_pieces(crank):
        radius = crank.throws[p.throw].pin.radius
        y = crank.crank_radius * math.cos(p.angle)
        _rect(ax, p.x0, p.x1, y - radius, y + radius)
        name = f"P{p.throw + 1}" + ("b" if p.half == "b" else "")
        label = f"{name}\n{round(math.degrees(p.angle), 6) % 360:.4g}°"
        ax.text(MM * p.centre, MM * y, label, ha="center", va="center", fontsize=6.5)
    half = 0.5 * crank.flying_web.width if crank.flying_web is not None else 0.0
    for _, a, b in flying_web_ends(crank):
        lo, hi = min(a[1], b[1]) - half, max(a[1], b[1]) + half
        _rect(ax, float(a[0]), float(b[0]), lo, hi, fc=_WEB, lw=0.6)


def _side_webs(ax: Axes, crank: Crankshaft) -> None:
    """Every web's layers as x-extent × projected y-extent, numbered above."""
    top = _shaft_radius(crank)
    for k, wp in enumerate(web_placements(crank)):
        sense = 1.0 if wp.pin_face_x > wp.journal_face_x else -1.0
        for layer in web_layers(wp.web, crank.crank_radius):
            xa, xb = sorted(
                (wp.journal_face_x + sense * layer.z0, wp.journal_face_x + sense * layer.z1)
            )
            _rect(ax, xa, xb, *_y_extent(layer, wp.angle), fc=_WEB, lw=0.6)
        xm = MM * 0.5 * (wp.x0 + wp.x1)
        ax.text(xm, MM * top + 2.0, f"W{k + 1}", ha="center", va="bottom", fontsize=7, color="0.2")


def _side_masses(ax: Axes, crank: Crankshaft) -> None:
    """Lumped masses on the axis (labels below the shaft, staggered), added
    counterweights at their centroids."""
    low = -MM * _shaft_radius(crank) - 3.0
    for k, lm in enumerate(sorted(crank.lumped_masses, key=lambda m: m.x)):
        x = MM * lm.x
        ax.plot([x], [0.0], marker="D", ms=5, color=_DIM, zorder=5)
        y = low - 8.0 * (k % 2)
        ax.plot([x, x], [0.0, y], color=_DIM, lw=0.5, ls=":", zorder=4)
        ax.text(
            x, y, f"{lm.name} {lm.mass:.3g} kg", ha="center", va="top", fontsize=6.5, color=_DIM
        )
    for wp in web_placements(crank):
        cw = getattr(crank.throws[wp.throw], f"{wp.side}_counterweight")
        if cw is not None:
            x, y = MM * 0.5 * (wp.x0 + wp.x1), -MM * cw.centroid_radius * math.cos(wp.angle)
            ax.plot([x], [y], marker="X", ms=6, color=_DIM, zorder=5)
            ax.text(x, y - 3.0, f"+{cw.mass:.3g} kg", ha="center", va="top", fontsize=6,
                    color=_DIM, zorder=5)  # fmt: skip


# ---------------------------------------------------------------- web panels


def _screen(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(s, τ) [m] → screen (X, Y) = (τ, s) [mm]: the throw up, τ to the right."""
    return MM * pts[..., 1], MM * pts[..., 0]


def _kind(web: AnyWeb) -> str:
    if isinstance(web, FanWeb):
        return "fan" if web.counterweight is not None else "fan, no counterweight"
    return "outline" if isinstance(web, OutlineWeb) else "rectangle"


def _panel_box(d: DistinctWeb, r: float) -> tuple[float, float, float, float]:
    """The box (X0, X1, Y0, Y1) [mm, screen] a web's drawing and dimensions need."""
    layers = web_layers(d.web, r)
    (S0, T0), (S1, T1) = (MM * corner for corner in _bounds(layers))
    lo, hi = layers[0].region.bounds()
    left = min(T0, -MM * max(-lo[1], hi[1])) - 16.0  # the crank radius's dimension
    return (left, T1 + 16.0, S0 - 14.0, S1 + 8.0)


def _web_panel(ax: Axes, d: DistinctWeb, crank: Crankshaft) -> None:
    """One distinct web: outline (partial layers dashed), circles, axes, dimensions."""
    r, web = crank.crank_radius, d.web
    layers = web_layers(web, r)
    full = layers[0].region  # the journal face's: through the whole thickness
    partial = {id(la.region): la for la in layers if la.region is not full}.values()
    for la in partial:
        _outline(ax, la.region, fc=_WEB, alpha=0.45, ls="--")
    _outline(ax, full, fc=_WEB, alpha=1.0, ls="-")
    box = _bounds(layers)
    _centres(ax, d, r, box)
    _dimensions(ax, web, full, box, r)
    mp = web_local_mass_properties(web, r, crank.material.rho)
    cg = [_mm(v, float(np.max(box[1] - box[0]))) for v in mp.cg[1:]]  # round-off: 0
    lines = [  # one line each: what, mass and CG, a partial layer
        f"web{'s' if len(d.numbers) > 1 else ''} {', '.join(map(str, d.numbers))}: "
        f"{_kind(web)}, t {MM * web.thickness:.3g} mm",
        f"mass {mp.mass:.4g} kg, CG s {cg[0]} mm, τ {cg[1]} mm",
    ]
    for la in partial:
        what = "counterweight layer" if isinstance(web, FanWeb) else "layer"
        lines.append(f"dashed: {what}, {MM * (la.z1 - la.z0):.3g} mm thick")
    ax.set_title("\n".join(lines), fontsize=8)
    ax.set_xlabel("τ tangential [mm], seen from the nose", fontsize=7)
    ax.set_ylabel("s radial [mm]", fontsize=7)
    ax.tick_params(labelsize=6.5)


def _bounds(layers: tuple[Layer, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) corners (s, τ) [m] over every layer of a web."""
    boxes = [la.region.bounds() for la in layers]
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def _mm(v: float, scale: float) -> str:
    """``v`` [m] in mm to 3 significant digits, below 1e-9 of ``scale`` [m] shown as 0."""
    return "0" if abs(v) < 1e-9 * scale else f"{MM * v:.3g}".replace("-", "−")


def _outline(ax: Axes, region: Region, fc: str, alpha: float, ls: str) -> None:
    for loop in region_loops(region):
        X, Y = _screen(loop)
        ax.fill(X, Y, fc=fc, alpha=alpha, lw=0)
        ax.plot(X, Y, color="0.1", lw=0.9, ls=ls)


def _centres(ax: Axes, d: DistinctWeb, r: float, box: tuple[np.ndarray, np.ndarray]) -> None:
    """Journal circle at the axis, pin circle at (r, 0), the throw line, centre marks."""
    import matplotlib.patches as mpatches

    lo, hi = box
    ax.plot([0, 0], [MM * lo[0] - 4, MM * hi[0] + 4], color="0.3", lw=0.5, ls="-.")
    for s, rad, name in ((0.0, d.journal_radius, "J"), (r, d.pin_radius, "P")):
        ax.add_patch(mpatches.Circle((0, MM * s), MM * rad, fill=False, ec="0.1", lw=0.8))
        c = MM * rad * 1.15
        ax.plot([-c, c], [MM * s, MM * s], color="0.3", lw=0.5, ls="-.")
        ax.text(
            -0.45 * MM * rad,
            MM * s + (0.35 if name == "P" else -0.35) * MM * rad,  # clear of the leaders
            f"{name} Ø{2 * MM * rad:.3g}",
            fontsize=6.5,
            ha="center",
            va="center",
            color="0.1",
        )
    ax.plot([0, 0], [0, MM * r], "o", ms=2.5, color="0.1")


def _dim(
    ax: Axes,
    p: tuple[float, float],
    q: tuple[float, float],
    text: str,
    at: tuple[float, float],
    **kw: Any,
) -> None:
    """A dimension line p ↔ q [mm, screen] with ``text`` at ``at``."""
    ax.annotate(
        "",
        xy=q,
        xytext=p,
        arrowprops={"arrowstyle": "<->", "lw": 0.6, "color": _DIM, "shrinkA": 0, "shrinkB": 0},
    )
    style: dict[str, Any] = {"fontsize": 6.5, "color": _DIM, "ha": "center", "va": "center"} | kw
    ax.text(*at, text, **style, bbox={"fc": "white", "ec": "none", "pad": 0.6, "alpha": 0.8})


def _radius(ax: Axes, centre: tuple[float, float], rad: float, deg: float, text: str) -> None:
    """A radius leader from ``centre`` [mm] to its circle at screen angle ``deg``."""
    c, u = np.asarray(centre), np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])
    end = c + rad * u
    ax.annotate(
        "",
        xy=tuple(end),
        xytext=tuple(c),
        arrowprops={"arrowstyle": "->", "lw": 0.6, "color": _DIM, "shrinkA": 0, "shrinkB": 0},
    )
    at = end + 3.0 * u
    ha = "left" if u[0] > 0.2 else "right" if u[0] < -0.2 else "center"
    ax.text(float(at[0]), float(at[1]), text, fontsize=6.5, color=_DIM, ha=ha, va="center")


def _dimensions(
    ax: Axes, web: AnyWeb, full: Region, box: tuple[np.ndarray, np.ndarray], r: float
) -> None:
    """Crank radius left of the full-thickness outline ``full``; the shape's own
    dimensions (fan, rectangle, outline); the overall width under the bounding ``box``."""
    lo, hi = full.bounds()
    x = -MM * max(-lo[1], hi[1]) - 7.0
    ax.plot([x - 2, 0], [MM * r, MM * r], color=_DIM, lw=0.4, ls=":")
    ax.plot([x - 2, 0], [0, 0], color=_DIM, lw=0.4, ls=":")
    _dim(ax, (x, 0), (x, MM * r), f"r {MM * r:.3g}", (x, 0.5 * MM * r), rotation=90)
    if isinstance(web, FanWeb):
        _fan_dimensions(ax, web, r)
    elif isinstance(web, Web):
        _rect_dimensions(ax, web, r)
    _bounding_dimensions(ax, *box, height=isinstance(web, OutlineWeb))


def _fan_dimensions(ax: Axes, web: FanWeb, r: float) -> None:
    """Boss radii, arm width, counterweight radius and half-angle."""
    rj, rp, hw = MM * web.journal_boss_radius, MM * web.pin_boss_radius, MM * 0.5 * web.arm_width
    _radius(ax, (0, 0), rj, 20.0, f"R{rj:.3g}")
    _radius(ax, (0, MM * r), rp, 35.0, f"R{rp:.3g}")
    y_lo = math.sqrt(max(rj**2 - hw**2, 0.0))
    y_hi = MM * r - math.sqrt(max(rp**2 - hw**2, 0.0))
    y = 0.5 * (y_lo + y_hi) if y_hi > y_lo else 0.5 * MM * r
    _dim(ax, (-hw, y), (hw, y), f"arm {2 * hw:.3g}", (0, y + 4.0))
    cw = web.counterweight
    if cw is None:
        return
    R, ha = MM * cw.radius, math.degrees(cw.half_angle)
    _radius(ax, (0, 0), R, -90.0 - 0.5 * ha, f"R{R:.3g}")
    _angle(ax, 0.62 * R, -90.0, -90.0 + ha, f"{ha:.3g}°")


def _angle(ax: Axes, rad: float, a0: float, a1: float, text: str) -> None:
    """An angle dimension: arc of radius ``rad`` [mm] from screen angle a0 to a1 [deg]."""
    t = np.radians(np.linspace(a0, a1, 30))
    ax.plot(rad * np.cos(t), rad * np.sin(t), color=_DIM, lw=0.6)
    ax.plot(
        [0, rad * 1.1 * math.cos(t[0])], [0, rad * 1.1 * math.sin(t[0])], color=_DIM, lw=0.4, ls=":"
    )
    m = 0.5 * (t[0] + t[-1])
    ax.text(
        1.12 * rad * math.cos(m),
        1.12 * rad * math.sin(m),
        text,
        fontsize=6.5,
        color=_DIM,
        ha="left",
        va="top",
    )


def _rect_dimensions(ax: Axes, web: Web, r: float) -> None:
    """Pin extent beyond the pin centre and counterweight extent beyond the axis."""
    x = MM * 0.5 * web.width + 7.0
    top, bottom = MM * (r + web.pin_extent), -MM * web.counterweight_extent
    for y in (top, MM * r, 0.0, bottom):
        ax.plot([0, x + 2], [y, y], color=_DIM, lw=0.4, ls=":")
    _dim(
        ax,
        (x, MM * r),
        (x, top),
        f"{MM * web.pin_extent:.3g}",
        (x, 0.5 * (MM * r + top)),
        rotation=90,
    )
    _dim(ax, (x, 0), (x, bottom), f"{-bottom:.3g}", (x, 0.5 * bottom), rotation=90)


def _bounding_dimensions(ax: Axes, lo: np.ndarray, hi: np.ndarray, height: bool) -> None:
    """Overall width (τ) under the shape; with ``height`` its s extent on the right."""
    y = MM * lo[0] - 7.0
    X0, X1 = MM * lo[1], MM * hi[1]
    _dim(ax, (X0, y), (X1, y), f"{X1 - X0:.3g}", (0.5 * (X0 + X1), y))
    if height:
        x = X1 + 7.0
        _dim(
            ax,
            (x, MM * lo[0]),
            (x, MM * hi[0]),
            f"{MM * (hi[0] - lo[0]):.3g}",
            (x, MM * 0.5 * (lo[0] + hi[0])),
            rotation=90,
        )
