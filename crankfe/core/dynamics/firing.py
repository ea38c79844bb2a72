"""Firing order and firing phases of an inline or V engine, from its throws.

Crank angle θ: the crank's rotation from the position the model is built in (throw 1 at
its throw angle, pins at r (cos a, sin a) in (y, z)), positive in the sense of rotation
s: s = +1 turns from +y towards +z (clockwise seen from the front, the pulley end; the
default), s = −1 the other way.  Cylinder c, on a pin at angle a_c with its bank axis at
γ_c from +y, is at top dead centre (TDC) when its pin lies on its axis:
a_c + s θ ≡ γ_c, i.e. θ ≡ s (γ_c − a_c) (mod 360°).  A four-stroke cylinder fires at one
of its two TDCs in the 720° cycle, so its firing phase φ_c (the crank angle θ at which it
fires, mod 720°) must be ≡ s (γ_c − a_c) (mod 360°).  A firing order's phases
(:func:`order_phases`): its first cylinder at its TDC, the others every 720°/n when the
engine can fire evenly, else each at its first TDC after the one before.

Pins: inline, cylinder c on throw c at γ = 0.  V: cylinders 2t − 1 and 2t on throw t at
γ = +bank/2 and −bank/2; with a split angle σ (split-pin V), the odd cylinder's half-pin
at a_t − σ/2 and the even one's at a_t + σ/2, so the pair reaches TDC s (bank + σ) apart.

The default firing order (:func:`default_firing_order`): the usual order of an inline
engine of 1, 2, 3, 4 or 6 cylinders when it fits the throws; else the first cylinder at
its TDC and the others at equal intervals 720°/n, each at one of its TDCs, and among
cylinders that reach TDC together the one in the other half of the engine (front or rear
throws) from the one before first (alternating halves spreads the main-bearing loads),
then the lower number; if no even order fits, the most even one (smallest longest interval).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence

import numpy as np

__all__ = [
    "USUAL_FIRING_ORDERS",
    "LoadError",
    "cylinder_layout",
    "default_firing_order",
    "firing_phases",
    "order_phases",
    "pin_angles",
    "tdc_angles",
]

USUAL_FIRING_ORDERS = {1: (1,), 2: (1, 2), 3: (1, 3, 2), 4: (1, 3, 4, 2), 6: (1, 5, 3, 6, 2, 4)}
_TOL = 1e-6  # degrees
_MAX_SEARCH = 16  # cylinders: the uneven search tries 2^(n−1) schedules


class LoadError(ValueError):
    """An inconsistent load definition; ``key`` names the offending setting."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(f"{key}: {message}")
        self.key = key
        self.message = message


def cylinder_layout(
    throw_angles: Sequence[float], bank_angle: float | None = None
) -> tuple[tuple[int, float], ...]:
    """(pin, bank axis angle γ [rad] from +y towards +z) of every cylinder, 1-based pins.

    Inline: cylinder c on pin c, γ = 0.  V: cylinders 2t − 1 and 2t on pin t, at
    γ = +bank/2 (odd) and −bank/2 (even).
    """
    if bank_angle is None:
        return tuple((t + 1, 0.0) for t in range(len(throw_angles)))
    h = 0.5 * bank_angle
    return tuple((t + 1, g) for t in range(len(throw_angles)) for g in (h, -h))


def pin_angles(
    throw_angles: Sequence[float], bank_angle: float | None = None, split_angle: float = 0.0
) -> tuple[float, ...]:
    """Angle [rad] of every cylinder's pin (or half-pin): a_t, or a_t ∓ σ/2 on a split pin."""
    out = []
    for c, (pin, _) in enumerate(cylinder_layout(throw_angles, bank_angle)):
        half = 0.0 if bank_angle is None else (-0.5 if c % 2 == 0 else 0.5) * split_angle
        out.append(throw_angles[pin - 1] + half)
    return tuple(out)


def tdc_angles(
    throw_angles: Sequence[float],
    bank_angle: float | None = None,
    split_angle: float = 0.0,
    rotation: int = 1,
) -> np.ndarray:
    """Crank angle θ [deg] in [0, 360) at which each cylinder is at TDC: s (γ_c − a_c)."""
    layout = cylinder_layout(throw_angles, bank_angle)
    pins = pin_angles(throw_angles, bank_angle, split_angle)
    raw = [rotation * math.degrees(g - a) for (_, g), a in zip(layout, pins)]
    return np.round(np.asarray(raw) % 360.0, 9) % 360.0


def order_phases(
    order: Sequence[int], tdc: np.ndarray, even_only: bool = True
) -> np.ndarray | None:
    """φ_c of a firing order: its first cylinder at its TDC and the others at equal
    intervals 720°/n, each at one of its own TDCs; with ``even_only`` False (an engine
    that cannot fire evenly) else each at its first TDC after the one before, within one
    720° cycle.  None when the order does not fit."""
    n = len(order)
    phases = np.zeros(n)
    for place, cyl in enumerate(order):
        phases[cyl - 1] = tdc[order[0] - 1] + 720.0 * place / n
    if _misses(phases, tdc).size == 0:
        return phases
    if even_only:
        return None
    t = float(tdc[order[0] - 1])
    phases[order[0] - 1] = t
    for cyl in order[1:]:
        t += (tdc[cyl - 1] - t - _TOL) % 360.0 + _TOL
        phases[cyl - 1] = t
    return phases if t < phases[order[0] - 1] + 720.0 - _TOL else None


def _misses(phases: Sequence[float] | np.ndarray, tdc: np.ndarray) -> np.ndarray:
    """0-based cylinders whose phase is not ≡ their TDC (mod 360°)."""
    miss = (np.asarray(phases) - tdc) % 360.0
    return np.flatnonzero(np.minimum(miss, 360.0 - miss) > _TOL)


def _half(pin: int, n_pins: int) -> int:
    """−1 front half, +1 rear half, 0 the middle throw of an odd count."""
    mid = 0.5 * (n_pins + 1)
    return 0 if pin == mid else (-1 if pin < mid else 1)


def _even_order(tdc: np.ndarray, halves: list[int]) -> tuple[int, ...] | None:
    """The even-firing order (module docstring), by depth-first search, or None."""
    n = tdc.size
    slots = [(tdc[0] + 720.0 * k / n) % 360.0 for k in range(n)]

    def fits(c: int, slot: float) -> bool:
        d = (tdc[c] - slot) % 360.0
        return min(d, 360.0 - d) <= _TOL

    def search(order: list[int]) -> list[int] | None:
        if len(order) == n:
            return order
        prev = halves[order[-1]]
        cands = [c for c in range(n) if c not in order and fits(c, slots[len(order)])]
        cands.sort(key=lambda c: (halves[c] * prev > 0, c))
        for c in cands:
            found = search([*order, c])
            if found is not None:
                return found
        return None

    found = search([0])
    return None if found is None else tuple(c + 1 for c in found)


def _most_even_order(tdc: np.ndarray) -> tuple[int, ...]:
    """Each cylinder at one of its TDCs, cylinder 1 first: the order whose phases
    (:func:`order_phases`) have the smallest longest interval (then the lowest order)."""
    n = tdc.size
    best: tuple[float, tuple[int, ...]] | None = None
    for late in itertools.product((0.0, 360.0), repeat=n - 1):
        t = (np.concatenate([[0.0], tdc[1:] - tdc[0] + np.asarray(late)])) % 720.0
        order = tuple(int(c) + 1 for c in np.argsort(t, kind="stable"))
        phases = order_phases(order, tdc, even_only=False)
        if phases is None:
            continue
        gaps = np.diff(np.append(np.sort(phases), phases[0] + 720.0))
        key = (round(float(gaps.max()), 6), order)
        if best is None or key < best:
            best = key
    if best is None:  # two cylinders would have to fire together
        raise LoadError("firing_order", "no firing order fits the throws (two cylinders "
                        "reach top dead centre together too often): give phases")  # fmt: skip
    return best[1]


def default_firing_order(
    throw_angles: Sequence[float],
    bank_angle: float | None = None,
    split_angle: float = 0.0,
    rotation: int = 1,
) -> tuple[int, ...]:
    """The default firing order of the engine (module docstring)."""
    tdc = tdc_angles(throw_angles, bank_angle, split_angle, rotation)
    n = tdc.size
    usual = USUAL_FIRING_ORDERS.get(n) if bank_angle is None else None
    if usual is not None and order_phases(usual, tdc) is not None:
        return usual
    n_pins = len(throw_angles)
    halves = [_half(pin, n_pins) for pin, _ in cylinder_layout(throw_angles, bank_angle)]
    even = _even_order(tdc, halves)
    if even is not None:
        return even
    if n > _MAX_SEARCH:
        raise LoadError("firing_order", f"no even firing order fits the throws of these {n} "
                        "cylinders: give firing_order or phases")  # fmt: skip
    return _most_even_order(tdc)


def _dash(order: Sequence[int]) -> str:
    return "-".join(map(str, order))


def _sense(rotation: int) -> str:
    return "clockwise" if rotation > 0 else "counterclockwise"


def _check_order(
    order: Sequence[int], tdc: np.ndarray, fit: tuple[int, ...], other: np.ndarray, rotation: int
) -> np.ndarray:
    """The phases of a firing order the user gave (LoadError naming one that fits): at
    even intervals when the engine can fire evenly (its default does), else each
    cylinder at its first TDC after the one before."""
    n = tdc.size
    if sorted(order) != list(range(1, n + 1)):
        raise LoadError(
            "firing_order",
            f"give each of the {n} cylinders once, got {_dash(order)} "
            f"(an order that fits the throws: {_dash(fit)})",
        )
    even = order_phases(fit, tdc) is not None
    phases = order_phases(order, tdc, even_only=even)
    if phases is None:
        also = order_phases(order, other, even_only=even) is not None
        hint = f"; {_dash(order)} fits rotation: {_sense(-rotation)}" if also else ""
        tdcs = ", ".join(f"{c + 1}: {t:g}" for c, t in enumerate(tdc))
        how = f"every {720.0 / n:g} deg" if even else "one after the other within 720 deg"
        raise LoadError(
            "firing_order",
            f"{_dash(order)} does not fit the throws with rotation: {_sense(rotation)} "
            f"(each cylinder fires at its own top dead centre, {how}; TDCs mod 360 deg, "
            f"cylinder: angle {tdcs}); an order that fits: {_dash(fit)}{hint}",
        )
    return phases


def _check_phases(
    phases: Sequence[float], tdc: np.ndarray, fitting_order: Callable[[], tuple[int, ...]]
) -> np.ndarray:
    """Given phases, each ≡ its cylinder's TDC (LoadError with phases that fit)."""
    n = tdc.size
    if len(phases) != n:
        raise LoadError("phases", f"give one phase per cylinder ({n}), got {len(phases)}")
    out = np.asarray(phases, dtype=float)
    bad = _misses(out, tdc)
    if bad.size:
        c = int(bad[0])
        fit = fitting_order()
        fitting = order_phases(fit, tdc, even_only=False)
        assert fitting is not None
        good = ", ".join(f"{p:g}" for p in fitting % 720.0)
        raise LoadError(
            "phases",
            f"cylinder {c + 1} fires at {out[c]:g} deg but reaches top dead centre at "
            f"{tdc[c]:g} or {tdc[c] + 360:g} deg; phases that fit the throws (firing order "
            f"{_dash(fit)}): [{good}]",
        )
    return out


def firing_phases(
    exc: object,
    throw_angles: Sequence[float],
    bank_angle: float | None = None,
    split_angle: float = 0.0,
    rotation: int = 1,
) -> np.ndarray:
    """Firing phase φ_c [deg] of every cylinder: ``exc.phases`` checked, else
    ``exc.firing_order`` (None: :func:`default_firing_order`) from its first cylinder's
    TDC (:func:`order_phases`), checked.  ``exc``: anything with ``phases`` and ``firing_order``
    (a :class:`crankfe.core.dynamics.loads.HarmonicExcitation`)."""
    tdc = tdc_angles(throw_angles, bank_angle, split_angle, rotation)
    given: Sequence[float] | None = getattr(exc, "phases", None)
    order: Sequence[int] | None = getattr(exc, "firing_order", None)
    if given is not None:
        return _check_phases(given, tdc, lambda: default_firing_order(
            throw_angles, bank_angle, split_angle, rotation))  # fmt: skip
    fit = default_firing_order(throw_angles, bank_angle, split_angle, rotation)
    if order is None:
        phases_fit = order_phases(fit, tdc, even_only=False)
        assert phases_fit is not None  # the default order fits by construction
        return phases_fit
    other = tdc_angles(throw_angles, bank_angle, split_angle, -rotation)
    return _check_order(order, tdc, fit, other, rotation)
