"""Web shapes (issue #9): regions, exact mass properties and cut-cell quadrature.

The closed forms of :mod:`crankfe.core.geometry.region` (chord polygon + circular segments) are
checked against an independent integration written here: the region sliced at each s
into τ-intervals found from the primitives' own equations (a disk's chord, a sector's
rays and arc, a rectangle's sides), ∫ τ^k over the union of the intervals in closed
form, then adaptive Gauss–Kronrod in s (QUADPACK, ``scipy.integrate.quad``) with
breakpoints where the slices change.  Nothing of the Green's-theorem code is used.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning, quad

from crankfe.core.elements.cutcell import cut_cells
from crankfe.core.geometry.geometry import GeometryError
from crankfe.core.geometry.region import disk, rectangle, union
from crankfe.core.geometry.webregion import (
    check_web,
    fan_regions,
    outline_region,
    web_local_mass_properties,
)
from crankfe.core.geometry.webshape import FanCounterweight, FanWeb, OutlineVertex, OutlineWeb

R_CRANK = 0.043
FAN = FanWeb(0.019, 0.060, 0.033, 0.040, FanCounterweight(0.085, math.radians(70), 0.015))


def _disk_iv(c: float, R: float):
    def iv(s: float):
        h = R * R - (s - c) ** 2
        return [(-math.sqrt(h), math.sqrt(h))] if h > 0 else []

    return iv


def _arm_iv(r: float, hw: float):
    return lambda s: [(-hw, hw)] if 0.0 <= s <= r else []


def _sector_iv(R: float, alpha: float):
    """Sector about the origin opposite the pin (direction −s), half-angle ≤ 90°."""

    def iv(s: float):
        if s >= 0.0 or s <= -R:
            return []
        h = min(-s * math.tan(alpha), math.sqrt(R * R - s * s))
        return [(-h, h)]

    return iv


def _union_power(intervals: list[tuple[float, float]], k: int) -> float:
    """∫ τ^k over the union of intervals, exactly."""
    merged: list[list[float]] = []
    for a, b in sorted(intervals):
        if merged and a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return sum((b ** (k + 1) - a ** (k + 1)) / (k + 1) for a, b in merged)


def _sliced(parts, s_lo: float, s_hi: float, breaks: list[float]) -> np.ndarray:
    """[∫1, ∫s, ∫τ, ∫s², ∫τ², ∫sτ] of the union of the parts' slices."""
    out = []
    for j, k in ((0, 0), (1, 0), (0, 1), (2, 0), (0, 2), (1, 1)):

        def f(s: float, j=j, k=k) -> float:
            return s**j * _union_power([iv for p in parts for iv in p(s)], k)

        pts = sorted(b for b in breaks if s_lo < b < s_hi)
        with warnings.catch_warnings():  # QUADPACK warns near round-off; the asserts judge
            warnings.simplefilter("ignore", IntegrationWarning)
            out.append(quad(f, s_lo, s_hi, points=pts, limit=400, epsabs=0.0, epsrel=1e-11)[0])
    return np.array(out)


def _fan_parts(web: FanWeb, with_counterweight: bool):
    parts = [_arm_iv(R_CRANK, 0.5 * web.arm_width), _disk_iv(R_CRANK, web.pin_boss_radius),
             _disk_iv(0.0, web.journal_boss_radius)]  # fmt: skip
    if with_counterweight and web.counterweight is not None:
        parts.append(_sector_iv(web.counterweight.radius, web.counterweight.half_angle))
    return parts


def _fan_breaks(web: FanWeb) -> list[float]:
    cw = web.counterweight
    b = [0.0, R_CRANK, R_CRANK - web.pin_boss_radius, R_CRANK + web.pin_boss_radius,
         -web.journal_boss_radius, web.journal_boss_radius]  # fmt: skip
    if cw is not None:
        b += [-cw.radius, -cw.radius * math.cos(cw.half_angle)]
        b += list(np.linspace(-cw.radius, 0.0, 41))  # where the rays meet the circles
    return b + list(np.linspace(-0.09, 0.08, 35))


def _scale(ref: np.ndarray, length: float = 0.1) -> np.ndarray:
    """|ref| plus area × length^k: a scale for moments of order k that may be zero."""
    return np.abs(ref) + ref[0] * length ** np.array([0, 1, 1, 2, 2, 2])


def _as_array(m) -> np.ndarray:
    return np.array([m.area, m.sx, m.sy, m.ixx, m.iyy, m.ixy])


@pytest.mark.parametrize("with_cw", [False, True])
def test_fan_region_moments_match_independent_slicing(with_cw: bool) -> None:
    """Area, first and second moments of a fan web's region (union of arm, bosses,
    sector) equal the sliced integration to 1e-9 of the largest (Roark Table A.1
    closed forms against QUADPACK)."""
    without, full = fan_regions(FAN, R_CRANK)
    region = full if with_cw else without
    ref = _sliced(_fan_parts(FAN, with_cw), -0.09, 0.08, _fan_breaks(FAN))
    got = _as_array(region.moments())
    assert np.all(np.abs(got - ref) <= 1e-9 * _scale(ref))


def test_fan_web_mass_properties_exact() -> None:
    """3D mass properties of a fan web with a thinner counterweight (three layers):
    mass and CG from the sliced areas (web without the counterweight over the whole
    thickness, the counterweight's extra over its own), to 1e-9."""
    rho, t, tc = 7850.0, FAN.thickness, FAN.counterweight.thickness
    a_plain = _sliced(_fan_parts(FAN, False), -0.09, 0.08, _fan_breaks(FAN))
    a_full = _sliced(_fan_parts(FAN, True), -0.09, 0.08, _fan_breaks(FAN))
    vol = t * a_plain + tc * (a_full - a_plain)
    mp = web_local_mass_properties(FAN, R_CRANK, rho)
    assert mp.mass == pytest.approx(rho * vol[0], rel=1e-9)
    assert mp.cg[1] == pytest.approx(vol[1] / vol[0], rel=1e-9)
    assert mp.cg[0] == pytest.approx(0.5 * t, rel=1e-12)  # symmetric about the mid-plane
    # polar moment about the crank axis (ξ axis), about the CG
    i_axis = rho * (vol[3] + vol[4]) - mp.mass * mp.cg[1] ** 2
    assert mp.inertia[0, 0] == pytest.approx(i_axis, rel=1e-9)


def test_outline_with_arcs_moments_match_slicing() -> None:
    """An outline: a rectangle whose far end is the arc of radius 40 mm (left-turning)
    and whose near end bulges through a point: the same as the union of a rectangle,
    a circular cap and a segment, sliced independently."""
    vs = (OutlineVertex((-0.05, -0.04)), OutlineVertex((0.073, -0.04), radius=0.04),
          OutlineVertex((0.073, 0.04)),
          OutlineVertex((-0.05, 0.04), through=(-0.07, 0.0)))  # fmt: skip
    region = outline_region(vs)
    # far cap: the arc of radius 0.04 through (0.073, ±0.04) is a half disk about (0.073, 0)
    # near cap: the circle through (-0.05, ±0.04) and (-0.07, 0) has its centre on τ = 0
    # at c with (c + 0.05)² + 0.04² = (c + 0.07)², so c = -0.02, R = 0.05
    near = _disk_iv(-0.02, 0.05)
    parts = [lambda s: [(-0.04, 0.04)] if -0.05 <= s <= 0.073 else [],
             lambda s: _disk_iv(0.073, 0.04)(s) if s >= 0.073 else [],
             lambda s: near(s) if s <= -0.05 else []]  # fmt: skip
    ref = _sliced(parts, -0.08, 0.12, [-0.07, -0.05, 0.073, 0.113, *np.linspace(-0.08, 0.12, 21)])
    assert np.all(np.abs(_as_array(region.moments()) - ref) <= 1e-9 * _scale(ref))


def test_contains_matches_primitive_tests() -> None:
    """Winding-number membership of a union equals the primitives' own tests (points
    closer than 1e-9 to a boundary excluded)."""
    regions = [rectangle(0.0, R_CRANK, -0.03, 0.03), disk((R_CRANK, 0.0), 0.033),
               disk((0.0, 0.0), 0.040)]  # fmt: skip
    u = union(regions)
    pts = np.random.default_rng(1).uniform(-0.09, 0.09, (20000, 2))
    ref = (
        ((np.abs(pts[:, 1]) < 0.03) & (pts[:, 0] > 0) & (pts[:, 0] < R_CRANK))
        | (np.hypot(pts[:, 0] - R_CRANK, pts[:, 1]) < 0.033)
        | (np.hypot(pts[:, 0], pts[:, 1]) < 0.040)
    )
    clear = u.distance(pts) > 1e-9
    assert np.array_equal(u.contains(pts)[clear], ref[clear])


def test_cut_cells_integrate_moments_exactly() -> None:
    """Whole cells plus the moment-fitted quadrature of the cut ones reproduce the
    region's area, first and second moments to 1e-10 (the fit is exact for degree ≤ 4
    per coordinate), with positive weights only."""
    _, region = fan_regions(FAN, R_CRANK)
    s_e, t_e = np.linspace(-0.0851, 0.0765, 25), np.linspace(-0.081, 0.081, 25)
    q = cut_cells(region, s_e, t_e)
    assert q.cut.size > 20 and np.all(q.weights >= 0.0)
    tot = np.zeros(6)
    for i, j in zip(*np.nonzero(q.state == 1)):
        a, b, c, d = s_e[i], s_e[i + 1], t_e[j], t_e[j + 1]
        A = (b - a) * (d - c)
        tot += A * np.array([1, (a + b) / 2, (c + d) / 2, (a * a + a * b + b * b) / 3,
                             (c * c + c * d + d * d) / 3, (a + b) * (c + d) / 4])  # fmt: skip
    n_t = t_e.size - 1
    for n, k in enumerate(q.cut):
        i, j = divmod(int(k), n_t)
        a, b, c, d = s_e[i], s_e[i + 1], t_e[j], t_e[j + 1]
        w = q.weights[n] * (b - a) * (d - c) / 4.0
        s = 0.5 * (a + b) + 0.5 * (b - a) * q.points[n, :, 0]
        t = 0.5 * (c + d) + 0.5 * (d - c) * q.points[n, :, 1]
        tot += [w.sum(), w @ s, w @ t, w @ s**2, w @ t**2, w @ (s * t)]
    ref = _as_array(region.moments())
    assert np.all(np.abs(tot - ref) <= 1e-10 * _scale(ref))


def test_cut_cells_met_again_are_the_clipped_ones(monkeypatch) -> None:
    """A counterweight variant's cells away from its counterweight's edge come from the
    memo of clipped cells (crankfe.core.elements.cutcell._CELLS, keyed by the box, the
    boundary pieces near it and whether its centre is inside); the variant's cells are
    bit-identical to those clipped afresh with the memo empty, and cells were served."""
    import dataclasses

    from crankfe.core.elements import cutcell

    s_e, t_e = np.linspace(-0.0851, 0.0765, 25), np.linspace(-0.081, 0.081, 25)
    variant = dataclasses.replace(
        FAN, counterweight=FanCounterweight(0.080, math.radians(60), 0.015)
    )
    monkeypatch.setattr(cutcell, "_CELLS", {})
    cut_cells(fan_regions(FAN, R_CRANK)[1], s_e, t_e)
    clipped = []
    fresh = cutcell._clipped_cell

    def spy(*args):
        clipped.append(args[1])
        return fresh(*args)

    monkeypatch.setattr(cutcell, "_clipped_cell", spy)
    warm = cut_cells(fan_regions(variant, R_CRANK)[1], s_e, t_e)
    n_warm = len(clipped)
    monkeypatch.setattr(cutcell, "_CELLS", {})
    cold = cut_cells(fan_regions(variant, R_CRANK)[1], s_e, t_e)
    n_cold = len(clipped) - n_warm  # every near cell (measured: 204, 102 of them served warm)
    assert 0 < n_warm <= 0.75 * n_cold  # the edge's cells clipped anew, the rest served
    for a, b in zip((warm.state, warm.cut, warm.points, warm.weights),
                    (cold.state, cold.cut, cold.points, cold.weights)):  # fmt: skip
        assert np.array_equal(a, b)


@pytest.mark.parametrize(
    ("change", "key"),
    [({"pin_boss_radius": 0.020}, "pin_boss_radius"),
     ({"journal_boss_radius": 0.02}, "journal_boss_radius"),
     ({"arm_width": 0.040}, "arm_width"),
     ({"counterweight": FanCounterweight(0.035, 1.0)}, "counterweight"),
     ({"counterweight": FanCounterweight(0.08, 1.0, 0.03)}, "counterweight")],
)  # fmt: skip
def test_bad_fan_shapes_are_errors(change: dict, key: str) -> None:
    """A boss smaller than its pin or journal, an arm narrower than the pin, a sector
    not reaching past the journal boss, a counterweight thicker than its web: errors
    naming the key (issue #9, item 1)."""
    import dataclasses

    web = dataclasses.replace(FAN, **change)
    with pytest.raises(GeometryError) as err:
        check_web(web, R_CRANK, 0.0275, 0.024)
    assert err.value.path[0] == key


def test_bad_outlines_are_errors() -> None:
    """A self-crossing outline and one that misses the pin section are errors."""
    bow = tuple(
        OutlineVertex(p) for p in [(-0.05, -0.04), (0.08, 0.04), (0.08, -0.04), (-0.05, 0.04)]
    )
    with pytest.raises(GeometryError, match="crosses itself"):
        check_web(OutlineWeb(0.02, bow), R_CRANK, 0.0275, 0.024)
    short = tuple(
        OutlineVertex(p) for p in [(-0.05, -0.04), (0.05, -0.04), (0.05, 0.04), (-0.05, 0.04)]
    )
    with pytest.raises(GeometryError, match="pin section"):
        check_web(OutlineWeb(0.02, short), R_CRANK, 0.0275, 0.024)
