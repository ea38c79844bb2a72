"""Campbell diagram: natural frequencies against engine speed, engine-order lines and
their crossings (critical speeds).

An engine order k excites f = k · rpm / 60 Hz; it meets a natural frequency f_n at the
critical speed rpm_c = 60 f_n / k (J. P. Den Hartog, *Mechanical Vibrations*, 4th ed.,
1956, §5.9; W. Ker Wilson, *Practical Solution of Torsional Vibration Problems*, vol. 1).
Without gyroscopic terms the installed frequencies do not change with speed: the mode
lines are horizontal.  Numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CriticalSpeed", "critical_speeds", "order_lines"]


@dataclass(frozen=True)
class CriticalSpeed:
    """Engine order ``order`` meets mode ``mode`` (1-based, f_n [Hz], family) at ``rpm``."""

    mode: int
    frequency: float
    family: str
    order: float
    rpm: float


def order_lines(orders: np.ndarray, rpm: np.ndarray) -> np.ndarray:
    """(n_orders, n_rpm) frequencies k · rpm / 60 [Hz] of the engine-order lines."""
    return np.outer(np.asarray(orders, dtype=float), np.asarray(rpm, dtype=float)) / 60.0


def critical_speeds(
    frequencies: np.ndarray,
    families: tuple[str, ...],
    orders: np.ndarray,
    rpm_range: tuple[float, float],
) -> tuple[CriticalSpeed, ...]:
    """Every crossing rpm_c = 60 f_n / k inside ``rpm_range`` (inclusive), by speed."""
    lo, hi = rpm_range
    out = []
    for m, (f, fam) in enumerate(zip(np.asarray(frequencies, dtype=float), families)):
        for k in np.asarray(orders, dtype=float):
            rpm = 60.0 * f / k
            if lo <= rpm <= hi:
                out.append(CriticalSpeed(m + 1, float(f), fam, float(k), float(rpm)))
    return tuple(sorted(out, key=lambda c: (c.rpm, c.order)))
