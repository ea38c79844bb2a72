"""What a run-up computes (:func:`crankfe.studies.runup.run_runup`), as plain arrays: the
journal RMS against speed, the order cuts, the Campbell diagram's modes and the critical
speeds, with the peak and the crossing behind it computed here only (for fresh and
reopened results alike)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfe.core.dynamics.campbell import CriticalSpeed

__all__ = ["RunupStudy"]


@dataclass(frozen=True)
class RunupStudy:
    """Run-up results.

    rpm (n_r,); orders (n_o,); rms (n_q, n_r, n_j, 3) in y, z, radial; order_rms
    (n_q, n_r, n_o, n_j, 3) each order's RMS ½|X|² (its "order cut"); natural
    frequencies [Hz] and families of the installed modes; the critical speeds.
    """

    load_case: str
    excitation: str
    quantity: str
    rpm: np.ndarray
    orders: np.ndarray
    journals: tuple[str, ...]
    quantities: tuple[str, ...]
    rms: np.ndarray
    order_rms: np.ndarray
    natural_frequencies: np.ndarray
    families: tuple[str, ...]
    critical: tuple[CriticalSpeed, ...]

    def table(self, quantity: str | None = None, component: str = "radial") -> np.ndarray:
        """(n_r, n_j) RMS of ``quantity`` (default: the ranking one) against speed."""
        q = self.quantities.index(quantity or self.quantity)
        return self.rms[q, :, :, ("y", "z", "radial").index(component)]

    def peak(self, quantity: str | None = None) -> tuple[str, float, float]:
        """(journal, rpm, RMS) of the largest radial RMS over the run-up."""
        t = self.table(quantity)
        r, j = np.unravel_index(int(np.argmax(t)), t.shape)
        return self.journals[j], float(self.rpm[r]), float(t[r, j])

    def dominant_crossing(self) -> CriticalSpeed | None:
        """The critical speed behind the peak: of the order that dominates there, the
        crossing nearest the peak's speed (None if that order crosses no mode)."""
        j, rpm, _ = self.peak()
        q, ji = self.quantities.index(self.quantity), self.journals.index(j)
        r = int(np.argmin(np.abs(self.rpm - rpm)))
        order = float(self.orders[int(np.argmax(self.order_rms[q, r, :, ji, 2]))])
        mine = [c for c in self.critical if c.order == order]
        return min(mine, key=lambda c: abs(c.rpm - rpm)) if mine else None
