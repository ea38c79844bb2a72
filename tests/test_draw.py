"""``crankfe draw`` and :func:`crankfe.plots.shapes.plot_crank`: the crank as modelled.

No model is built and nothing is solved: each test draws in well under a second or two.
The fan crank is i4_reference's shaft with fan webs (four counterweights on webs 1, 4, 5,
8, plain arms on 2, 3, 6, 7), built here in Python (the bundled fan cases are elsewhere).
"""

from __future__ import annotations

from dataclasses import replace
from math import radians
from pathlib import Path

import pytest
from typer.testing import CliRunner

from crankfe import cli
from crankfe.core.geometry.geometry import Crankshaft
from crankfe.core.geometry.webregion import web_local_mass_properties
from crankfe.core.geometry.webshape import (
    FanCounterweight,
    FanWeb,
    OutlineVertex,
    OutlineWeb,
)
from crankfe.io.case import load_case
from crankfe.plots.shapes import distinct_webs, plot_crank

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "cases" / "i4_reference.yaml"
runner = CliRunner()


def _fan(counterweight: bool) -> FanWeb:
    cw = FanCounterweight(0.085, radians(70), 0.015) if counterweight else None
    return FanWeb(0.019, 0.060, 0.033, 0.040, cw)


def _with_webs(crank: Crankshaft, webs: dict[int, object]) -> Crankshaft:
    """``crank`` with web k (1 … 2n, front to rear) replaced by ``webs[k]`` where given."""
    throws = []
    for i, t in enumerate(crank.throws):
        front, rear = webs.get(2 * i + 1, t.front_web), webs.get(2 * i + 2, t.rear_web)
        throws.append(replace(t, front_web=front, rear_web=rear))
    return replace(crank, throws=tuple(throws))


@pytest.fixture(scope="module")
def reference() -> Crankshaft:
    return load_case(REFERENCE).crankshaft


@pytest.fixture(scope="module")
def fan_crank(reference: Crankshaft) -> Crankshaft:
    return _with_webs(reference, {k: _fan(k in (1, 4, 5, 8)) for k in range(1, 9)})


def _close(fig) -> None:  # type: ignore[no-untyped-def]
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_draw_writes_png_and_svg(tmp_path: Path) -> None:
    """The command writes <case>_crank.png and .svg (whole files, no temporaries left)
    into --out, says where on stdout, and exits 0."""
    out = tmp_path / "figs"
    result = runner.invoke(cli.app, ["draw", str(REFERENCE), "--out", str(out)])
    assert result.exit_code == 0, result.output
    png, svg = out / "i4_reference_crank.png", out / "i4_reference_crank.svg"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert svg.read_text(encoding="utf-8").rstrip().endswith("</svg>")
    assert sorted(p.name for p in out.iterdir()) == [png.name, svg.name]
    assert result.stdout.splitlines() == [f"wrote {png}", f"wrote {svg}"]


def test_draw_bad_out_exit_2(tmp_path: Path) -> None:
    """An --out that is a file is a one-line input error, exit 2, before any drawing."""
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    result = runner.invoke(cli.app, ["draw", str(REFERENCE), "--out", str(blocker)])
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1 and "--out" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_one_panel_per_distinct_fan_web(fan_crank: Crankshaft) -> None:
    """Two distinct fan webs (with and without counterweight): the side view plus two
    panels, titled with their web numbers, then the end view; the thinner
    counterweight's layer is noted."""
    fig = plot_crank(fan_crank, "fan")
    titles = [ax.get_title() for ax in fig.axes]
    _close(fig)
    assert len(titles) == 4 and titles[0].startswith("Side view")
    assert titles[3].startswith("End view from the nose")
    assert titles[1].startswith("webs 1, 4, 5, 8: fan, t 19 mm")
    assert "dashed: counterweight layer, 15 mm thick" in titles[1]
    assert titles[2].startswith("webs 2, 3, 6, 7: fan, no counterweight")


def test_panel_title_carries_exact_mass_and_cg(fan_crank: Crankshaft) -> None:
    """Each panel's title gives the web's exact mass (4 digits) and CG s (3 digits)."""
    fig = plot_crank(fan_crank)
    titles = [ax.get_title() for ax in fig.axes[1:]]
    _close(fig)
    for d, title in zip(distinct_webs(fan_crank), titles):
        mp = web_local_mass_properties(d.web, fan_crank.crank_radius, fan_crank.material.rho)
        cg_s = f"{1e3 * mp.cg[1]:.3g}".replace("-", "−")
        assert f"mass {mp.mass:.4g} kg, CG s {cg_s} mm, τ 0 mm" in title


def test_side_view_shows_projected_web_extents(fan_crank: Crankshaft) -> None:
    """The side view's web rectangles reach the counterweight radius (85 mm, opposite the
    pin at 0°: y = −85 mm) and the pin boss (43 + 33 = 76 mm)."""
    from matplotlib.patches import Rectangle

    fig = plot_crank(fan_crank)
    rects = [p for p in fig.axes[0].patches if isinstance(p, Rectangle)]
    _close(fig)
    lows = [r.get_y() for r in rects]
    highs = [r.get_y() + r.get_height() for r in rects]
    assert min(lows) == pytest.approx(-85.0, abs=0.05)
    assert max(highs) == pytest.approx(85.0, abs=0.05)  # webs 4, 5 on the 180° throws
    assert any(abs(h - 76.0) < 0.05 for h in highs)


def test_rectangular_case_one_panel(reference: Crankshaft) -> None:
    """The bundled rectangular case: all eight webs equal, so one panel (and the end
    view)."""
    fig = plot_crank(reference)
    titles = [ax.get_title() for ax in fig.axes]
    _close(fig)
    assert len(titles) == 3
    assert titles[1].startswith("webs 1, 2, 3, 4, 5, 6, 7, 8: rectangle, t 19 mm")


def test_outline_web_gets_its_own_panel(reference: Crankshaft) -> None:
    """An outline on webs 1 and 8 (straight edges and an arc through a point) is a third
    shape beside the rectangle: two panels, the outline's numbered 1, 8."""
    mm = 1e-3
    pts = [(-45, -45), (-45, 45), (50, 40), (50, -40)]
    vertices = [OutlineVertex((a * mm, b * mm)) for a, b in pts]
    vertices[2] = OutlineVertex((50 * mm, 40 * mm), through=(80 * mm, 0.0))
    outline = OutlineWeb(0.019, tuple(vertices))
    crank = _with_webs(reference, {1: outline, 8: outline})
    fig = plot_crank(crank)
    titles = [ax.get_title() for ax in fig.axes]
    _close(fig)
    assert len(titles) == 4  # side view, two panels, end view
    assert titles[1].startswith("webs 1, 8: outline")
    assert titles[2].startswith("webs 2, 3, 4, 5, 6, 7: rectangle")


def test_side_view_marks_lumped_and_added_masses(reference: Crankshaft) -> None:
    """Every lumped mass is labelled with its name and mass; an added counterweight
    with its mass at its centroid opposite the pin."""
    from crankfe.core.geometry.geometry import AddedCounterweight

    t0 = replace(reference.throws[0], front_counterweight=AddedCounterweight(0.4, 0.05))
    crank = replace(reference, throws=(t0, *reference.throws[1:]))
    fig = plot_crank(crank)
    texts = {t.get_text(): t.get_position() for t in fig.axes[0].texts}
    _close(fig)
    for lm in crank.lumped_masses:
        assert f"{lm.name} {lm.mass:.3g} kg" in texts
    assert texts["+0.4 kg"][1] == pytest.approx(-53.0)  # 3 mm under the marker at −50 mm
