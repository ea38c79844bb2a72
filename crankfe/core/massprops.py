"""Mass, centre of gravity and inertia tensor: exact from the geometry, and of a model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["MassProperties"]


@dataclass(frozen=True)
class MassProperties:
    """mass [kg], cg (3,) [m], inertia (3, 3) [kg m²] about the CG in global axes."""

    mass: float
    cg: np.ndarray
    inertia: np.ndarray
