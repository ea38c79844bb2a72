"""Modal analysis: K φ = ω² M φ by shift-invert Lanczos, rigid-body modes apart,
mode families (in-plane / out-plane), kinetic-energy fractions, effective masses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .massprops import MassProperties
from .model import FEModel

__all__ = ["ModalSettings", "ModalResult", "AnalysisError", "solve_modes"]

ENERGY_COMPONENTS = ("y-bending", "z-bending", "torsion", "axial")


class AnalysisError(RuntimeError):
    """The analysis ran but its result is not trustworthy (e.g. not 6 rigid modes)."""


@dataclass(frozen=True)
class ModalSettings:
    """n_modes: number of elastic modes; f_max [Hz]: all elastic modes below it.

    With both set, the elastic modes below f_max, at most n_modes.  rigid_tol [Hz]:
    modes below it count as rigid-body modes in a free-free analysis.
    """

    n_modes: int | None = 10
    f_max: float | None = None
    rigid_tol: float = 1.0


@dataclass(frozen=True)
class ModalResult:
    """Elastic modes in ascending frequency, mass-normalised (φᵀ M φ = I).

    energy_fractions: (n_modes, 4) kinetic-energy fractions in y-bending
    (uy, θz), z-bending (uz, θy), torsion (θx) and axial (ux) motion.
    families: "in-plane" (x–y: ux, uy, θz), "out-plane" (x–z: uz, θx, θy) or
    "mixed" (a non-planar crank with no clear family).
    effective_mass: (n_modes, 6) modal effective mass [kg] in x, y, z and
    effective inertia [kg m²] about x, y, z through the model's CG.
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    families: tuple[str, ...]
    energy_fractions: np.ndarray
    effective_mass: np.ndarray
    rigid_frequencies: np.ndarray
    rigid_shapes: np.ndarray
    orthogonality_error: float
    mass_properties: MassProperties
    free: bool

    @property
    def n_modes(self) -> int:
        return int(self.frequencies.size)


def solve_modes(model: FEModel, settings: ModalSettings, free: bool) -> ModalResult:
    """Solve the free (``free=True``, expects 6 rigid modes) or installed eigenproblem."""
    raise NotImplementedError
