"""Settings of a frequency-response study (the converted ``frf:`` case section).

Plain data, numpy only: the case reader (:mod:`crankfe.io.schema_frf`) fills them, the
FRF study (:mod:`crankfe.studies.frf`) reads them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

__all__ = ["Excitation", "FRFSettings"]


@dataclass(frozen=True)
class Excitation:
    """A force (or moment) input at a named point, direction ux … rz."""

    point: str
    direction: str


@dataclass(frozen=True)
class FRFSettings:
    """Converted ``frf:`` section; ``frequencies()`` gives the grid [Hz].

    Without df or n_points the linear grid steps DEFAULT_DF [Hz]; a log grid without
    n_points has DEFAULT_LOG_POINTS points."""

    DEFAULT_DF: ClassVar[float] = 1.0
    DEFAULT_LOG_POINTS: ClassVar[int] = 200
    f_min: float = 1.0
    f_max: float = 2000.0
    df: float | None = None
    n_points: int | None = None
    spacing: str = "linear"
    excitation: tuple[Excitation, ...] = (Excitation("nose", "uy"), Excitation("nose", "uz"))
    outputs: tuple[str, ...] | None = None
    directions: tuple[str, ...] = ("ux", "uy", "uz")
    method: str = "auto"
    modes_up_to: float = 2.0
    residual: bool = True

    def frequencies(self) -> np.ndarray:
        """Linear grid f_min, f_min + df … ≤ f_max (df default 1 Hz), or n_points (lin/log)."""
        if self.spacing == "log":
            n = self.n_points or self.DEFAULT_LOG_POINTS
            return np.geomspace(self.f_min, self.f_max, n)
        if self.n_points is not None:
            return np.linspace(self.f_min, self.f_max, self.n_points)
        df = self.df or self.DEFAULT_DF
        n = int(np.floor((self.f_max - self.f_min) / df + 1e-9)) + 1
        return self.f_min + df * np.arange(n)
