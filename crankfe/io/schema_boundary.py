"""The ``boundary:`` section of a case file: free-free, or installed on main bearings to
ground or to a rigid engine block on mounts (:mod:`crankfe.core.model.supports`)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from crankfe.core.model.supports import Bearing, Mount

from .schema_base import StrictModel, core_default
from .schema_quantities import Damping, InertiaSpec, Point3, PosMass, Stiffness

__all__ = [
    "BearingOverride", "BearingsSpec", "BlockSpec", "FreeBoundary", "InstalledBoundary",
    "MountSpec",
]  # fmt: skip


class _Strict(StrictModel):
    """Unknown keys, booleans for numbers and non-finite floats are errors."""


class BearingOverride(_Strict):
    """Per-bearing values that replace the common ones."""

    ky: Stiffness | None = None
    kz: Stiffness | None = None
    cy: Damping | None = None
    cz: Damping | None = None
    n_sets: int | None = Field(None, ge=1)


class BearingsSpec(_Strict):
    """Main bearings (one per journal): springs and dashpots in y and z."""

    ky: Stiffness
    kz: Stiffness
    cy: Damping = core_default(Bearing, "cy")
    cz: Damping = core_default(Bearing, "cz")
    n_sets: int = Field(
        core_default(Bearing, "n_sets"),
        ge=1,
        description="spring sets spread across the journal width",
    )
    overrides: dict[int, BearingOverride] = Field(default_factory=dict)


class MountSpec(_Strict):
    """Engine mount: a spring + dashpot in x, y and z from the block to ground."""

    position: Point3
    kx: Stiffness
    ky: Stiffness
    kz: Stiffness
    cx: Damping = core_default(Mount, "cx")
    cy: Damping = core_default(Mount, "cy")
    cz: Damping = core_default(Mount, "cz")


class BlockSpec(_Strict):
    """The engine block as a rigid body on mounts."""

    mass: PosMass
    cg: Point3
    inertia: InertiaSpec
    mounts: list[MountSpec] = Field(min_length=1)


class FreeBoundary(_Strict):
    """Free-free (impact test on a sponge): 6 rigid-body modes."""

    type: Literal["free"]


class InstalledBoundary(_Strict):
    """In the engine: bearings to ground, or to a rigid block on mounts."""

    type: Literal["installed"]
    bearings: BearingsSpec
    block: BlockSpec | None = None
