"""Firing orders of any inline or V layout (issue 24, item 3).

Reference: a four-stroke cylinder fires at top dead centre, once per 720°.  With the crank
turning from +y towards +z (s = +1) a cylinder on a pin at angle a with its bore axis at
γ is at TDC when a + θ ≡ γ, θ ≡ γ − a (mod 360°); turning the other way, θ ≡ a − γ.  An
order fits when each cylinder, one after the other, fires at one of its own TDCs within
one 720° cycle; an even-firing engine then fires every 720°/n.  The usual orders (I4
1-3-4-2, I6 1-5-3-6-2-4) are the textbook ones for their throws (e.g. Taylor, vol. 2,
ch. 8).  Tests read case files the way a user writes them.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from crankfe.core.dynamics import firing as fo
from crankfe.io.case import CaseError, load_case

ROOT = Path(__file__).resolve().parent.parent
RUNUP = (ROOT / "cases" / "i4_runup.yaml").read_text(encoding="utf-8")
I6_THROWS = "[0, 120, 240, 240, 120, 0]"  # docs/case-format.md's I6


def _rad(*deg: float) -> tuple[float, ...]:
    return tuple(math.radians(a) for a in deg)


def _case(tmp_path: Path, throws: str, firing: str = "", engine: str = "") -> Path:
    """i4_runup with other throws, firing key (replacing its firing_order) and engine."""
    text = RUNUP.replace("[0, 180, 180, 0]", throws)
    text = text.replace("    firing_order: [1, 3, 4, 2]\n", firing)
    path = tmp_path / "engine.yaml"
    (tmp_path / "i4_pressure_trace.csv").write_text(
        (ROOT / "cases" / "i4_pressure_trace.csv").read_text(encoding="utf-8"), encoding="utf-8"
    )
    path.write_text(text + engine, encoding="utf-8")
    return path


def _at_tdc(phases: np.ndarray, tdc: np.ndarray) -> bool:
    miss = (phases - tdc) % 360.0
    return bool(np.all(np.minimum(miss, 360.0 - miss) < 1e-9))


def _even(phases: np.ndarray) -> bool:
    n = phases.size
    return bool(np.allclose(np.sort(phases) - phases.min(), 720.0 / n * np.arange(n)))


def test_docs_i6_works_with_no_firing_order(tmp_path: Path) -> None:
    """The docs' I6 throws with no firing_order load; the derived order fires every
    cylinder at its TDC every 120°.  With the default rotation (+y → +z) it is 1-4-2-6-3-5;
    turning the other way the usual 1-5-3-6-2-4 fits and is the default."""
    case = load_case(_case(tmp_path, I6_THROWS))
    assert case.load_cases is not None and case.load_cases.excitation.firing_order is None
    throws = _rad(0, 120, 240, 240, 120, 0)
    assert fo.default_firing_order(throws) == (1, 4, 2, 6, 3, 5)
    assert fo.default_firing_order(throws, rotation=-1) == (1, 5, 3, 6, 2, 4)
    phases = fo.firing_phases(case.load_cases.excitation, throws)
    assert _at_tdc(phases, np.array([0, 240, 120, 120, 240, 0.0])) and _even(phases)
    ccw = _case(tmp_path, I6_THROWS, "    firing_order: [1, 5, 3, 6, 2, 4]\n",
                "\nengine: {rotation: counterclockwise}\n")  # fmt: skip
    assert load_case(ccw).crankshaft.rotation == -1


def test_wrong_order_names_the_key_written_and_an_order_that_fits(tmp_path: Path) -> None:
    """1-5-3-6-2-4 on those throws turning +y → +z: one line at the key the user wrote,
    naming the rotation assumed, an order that fits, and that this one fits the other
    rotation."""
    path = _case(tmp_path, I6_THROWS, "    firing_order: [1, 5, 3, 6, 2, 4]\n")
    with pytest.raises(CaseError) as err:
        load_case(path)
    msg = str(err.value)
    assert err.value.key == "load_cases.excitation.firing_order" and "\n" not in msg
    assert "rotation: clockwise" in msg and "an order that fits: 1-4-2-6-3-5" in msg
    assert "1-5-3-6-2-4 fits rotation: counterclockwise" in msg


def test_phases_are_validated_against_the_throws(tmp_path: Path) -> None:
    """phases [0, 100, …] (not at TDC) is an error at excitation.phases giving phases
    that fit; the TDC phases of the derived order pass."""
    bad = _case(tmp_path, I6_THROWS, "    phases: [0, 100, 200, 300, 400, 500]\n")
    with pytest.raises(CaseError) as err:
        load_case(bad)
    assert err.value.key == "load_cases.excitation.phases"
    assert "cylinder 2 fires at 100 deg but reaches top dead centre at 240 or 600 deg" in str(
        err.value
    )
    assert "[0, 240, 480, 120, 600, 360]" in str(err.value)
    good = _case(tmp_path, I6_THROWS, "    phases: [0, 240, 480, 120, 600, 360]\n")
    assert load_case(good).load_cases is not None


@pytest.mark.parametrize(
    ("throws", "bank", "split", "expected"),
    [
        ((0, 120, 240), None, 0, (1, 2, 3)),  # I3: cylinder 2 at TDC at 240°
        ((0, 180, 180, 0), None, 0, (1, 3, 4, 2)),
        ((0, 90, 270, 180), 90, 0, None),  # cross-plane V8
        ((0, 120, 240), 60, 60, (1, 4, 2, 6, 5, 3)),  # split-pin 60° V6
        ((0, 120, 240), 90, 30, None),  # even-firing split-pin 90° V6
        ((0, 0), None, 0, (1, 2)),  # 360° twin
    ],
)
def test_derived_orders_fire_evenly_at_tdc(throws, bank, split, expected) -> None:  # type: ignore[no-untyped-def]
    """Every derived default fires each cylinder at one of its TDCs (s (γ − a), the
    half-pin's a on a split pin) at even intervals 720°/n."""
    b = None if bank is None else math.radians(bank)
    order = fo.default_firing_order(_rad(*throws), b, math.radians(split))
    if expected is not None:
        assert order == expected
    phases = fo.order_phases(order, fo.tdc_angles(_rad(*throws), b, math.radians(split)))
    assert phases is not None
    layout = fo.cylinder_layout(_rad(*throws), b)
    pins = fo.pin_angles(_rad(*throws), b, math.radians(split))
    tdc = np.array([math.degrees(g - a) for (_, g), a in zip(layout, pins)])
    assert _at_tdc(phases, tdc) and _even(phases)


def test_common_pin_90_v6_fires_unevenly_and_most_evenly() -> None:
    """A 90° V6 on three common pins 120° apart cannot fire evenly (its TDCs mod 360 come
    in pairs 30° apart: 45/75, 165/195, 285/315); the default fires each cylinder at a TDC
    with no interval above 150° (the least possible: six TDCs 30° apart in pairs)."""
    throws, bank = _rad(0, 120, 240), math.radians(90)
    tdc = fo.tdc_angles(throws, bank)
    np.testing.assert_allclose(np.sort(tdc), [45, 75, 165, 195, 285, 315])
    phases = fo.order_phases(fo.default_firing_order(throws, bank), tdc, even_only=False)
    assert phases is not None and _at_tdc(phases, tdc)
    gaps = np.diff(np.append(np.sort(phases), phases.min() + 720.0))
    assert gaps.max() == pytest.approx(150.0)


def test_rotation_mirrors_the_engine() -> None:
    """Turning −x is the mirror image z → −z of turning +x: the TDCs of throws a turning
    counterclockwise are those of throws −a turning clockwise (and banks −γ)."""
    a, bank = _rad(0, 90, 270, 180), math.radians(90)
    mirrored = tuple(-x for x in a)
    np.testing.assert_allclose(fo.tdc_angles(a, None, 0.0, -1), fo.tdc_angles(mirrored))
    # a V mirrored also swaps its banks: cylinder 2t−1 ↔ 2t
    ccw = fo.tdc_angles(a, bank, 0.0, -1)
    cw = fo.tdc_angles(mirrored, bank)
    np.testing.assert_allclose(ccw, cw.reshape(-1, 2)[:, ::-1].ravel())


def test_counterclockwise_loads_are_the_mirror_image() -> None:
    """An I4 0/90/270/180 turning counterclockwise is the mirror image (z → −z) of the one
    with throws negated turning clockwise: every line along y is the same and every line
    along z changes sign, and so do the moments about x and y (the gas torque of the side
    thrust's line of action): gas force, conrod side thrust F_g tan β, rotating and
    reciprocating inertia, and the reactions on an engine block whose CG is at z = 0."""
    from crankfe.core.dynamics import loads as ld

    th = np.arange(0.0, 720.0, 2.0)
    p = 1e5 + 60e5 * np.exp(-(((th - 370.0) / 30.0) ** 2))
    exc = ld.HarmonicExcitation(3000.0, tuple(th), tuple(p), max_order=6.0,
                                inertia=ld.InertiaForces(0.143, rotating_mass=0.4))  # fmt: skip
    lc = ld.LoadCase("LC3", "both", 1, 0.086, max(p))
    loads = ld.LoadSet((lc,), exc, conrod_length=0.143)
    a = _rad(0, 90, 270, 180)
    x, cg = (0.05, 0.15, 0.25, 0.35), (0.2, 0.1, 0.0)  # a block: its reactions mirror too
    ccw = ld.force_spectrum(lc, loads, ld.CrankInfo(0.043, a, (0.55,) * 4, x, cg, rotation=-1))
    cw = ld.force_spectrum(lc, loads, ld.CrankInfo(0.043, tuple(-t for t in a), (0.55,) * 4, x, cg))
    assert set(ccw.inputs) == set(cw.inputs)
    scale = np.abs(cw.amplitudes).max()
    for k, (pt, d) in enumerate(ccw.inputs):
        sign = -1.0 if d in ("uz", "rx", "ry") else 1.0  # z → −z: u_z, θ_x, θ_y change sign
        mirrored = sign * cw.amplitudes[:, cw.inputs.index((pt, d))]
        np.testing.assert_allclose(ccw.amplitudes[:, k], mirrored, rtol=0, atol=1e-12 * scale)
    for d in ("uz", "rx"):  # the check can fail: these lines are not zero
        assert np.abs(ccw.amplitudes[:, ccw.inputs.index(("P2", d))]).max() > 1e-3 * scale
