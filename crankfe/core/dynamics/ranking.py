"""The RMS table of a firing study and its ranking (paper §5.3, Figs. 7–8), in one place.

Fresh studies and reopened result files both carry an :class:`RmsTable`, so the highest
load case and journal are computed by this code only: the load case of largest RMS of the
reported quantity at the comparison journal (Fig. 7), then the journal of largest RMS
under it (Fig. 8).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["COMPONENTS", "RmsTable"]

COMPONENTS = ("y", "z", "radial")


@dataclass(frozen=True)
class RmsTable:
    """RMS of every quantity at every main journal under every load case.

    rms: quantity → (n_load_cases, n_journals, 3) in y, z and radial (√(y² + z²));
    quantity: the reported one (``load_cases.quantity``); compare_point: the journal at
    which load cases are compared; frames: quantity → its reference frame;
    excitation: what the input means; method: "modal" or "direct".
    """

    quantity: str
    compare_point: str
    journals: tuple[str, ...]
    load_cases: tuple[str, ...]
    rms: dict[str, np.ndarray]
    frames: dict[str, str] = field(default_factory=dict)
    excitation: str = ""
    method: str = "modal"

    @property
    def quantities(self) -> tuple[str, ...]:
        return tuple(self.rms)

    def values(self, quantity: str | None = None, component: str = "radial") -> np.ndarray:
        """(n_load_cases, n_journals) RMS of ``quantity`` (default: the reported one)."""
        return self.rms[quantity or self.quantity][:, :, COMPONENTS.index(component)]

    def value(self, load_case: str, journal: str, quantity: str | None = None,
              component: str = "radial") -> float:  # fmt: skip
        """One RMS: of ``quantity`` at ``journal`` under ``load_case``."""
        row = self.load_cases.index(load_case)
        return float(self.values(quantity, component)[row, self.journals.index(journal)])

    def frame(self, quantity: str | None = None) -> str:
        """The reference frame of ``quantity`` (default: the reported one)."""
        return self.frames.get(quantity or self.quantity, "")

    def highest_load_case(self, quantity: str | None = None) -> str:
        """The load case of largest RMS at the comparison journal (Fig. 7)."""
        col = self.journals.index(self.compare_point)
        return self.load_cases[int(np.argmax(self.values(quantity)[:, col]))]

    def highest_journal(self, load_case: str | None = None, quantity: str | None = None) -> str:
        """The journal of largest RMS under ``load_case`` (default: the highest; Fig. 8)."""
        lc = load_case or self.highest_load_case(quantity)
        row = self.values(quantity)[self.load_cases.index(lc)]
        return self.journals[int(np.argmax(row))]

    def is_finite(self) -> bool:
        """Whether every RMS is a finite number (never a ranking of nan or inf)."""
        return all(bool(np.all(np.isfinite(v))) for v in self.rms.values())
