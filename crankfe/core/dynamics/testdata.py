"""Test (measured) modal data and FRFs as plain data: what correlation and updating use.

Read from files by :mod:`crankfe.io.testdata` (YAML, CSV) and :mod:`crankfe.io.testdata_uff`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["MeasuredFRF", "TestData"]


@dataclass(frozen=True)
class MeasuredFRF:
    """Measured FRFs H[f, out] for one input; kind: accelerance, mobility or receptance."""

    frequencies: np.ndarray
    H: np.ndarray
    outputs: tuple[str, ...]
    input: str
    kind: str


@dataclass(frozen=True)
class TestData:
    """Test modes; shapes[dof, mode] at ``dofs`` ("point:dir"), NaN where not measured."""

    __test__ = False  # not a pytest test class

    source: str
    frequencies: np.ndarray
    families: tuple[str | None, ...]
    damping: np.ndarray
    dofs: tuple[str, ...] = ()
    shapes: np.ndarray | None = None
    frf: MeasuredFRF | None = None

    @property
    def n_modes(self) -> int:
        return int(self.frequencies.size)
