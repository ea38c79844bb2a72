"""What a counterweight variant changes (the sweep's and the optimiser's vocabulary), as
plain records with no numerics, so that reading a case or a sweep file does not import
the geometry that applies them (:func:`crankfe.core.model.variants.apply_changes`)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

__all__ = ["Change", "SectorChange", "Variant"]


@dataclass(frozen=True)
class SectorChange:
    """A fan web's counterweight changed: each dimension set (radius [m], half_angle
    [rad], thickness [m]; None keeps it) and then changed by its ``*_change``;
    ``remove``: no counterweight.  A web without one gains it: radius and half_angle set."""

    radius: float | None = None
    half_angle: float | None = None
    thickness: float | None = None
    radius_change: float = 0.0
    half_angle_change: float = 0.0
    thickness_change: float = 0.0
    remove: bool = False


@dataclass(frozen=True, repr=False)
class Change:
    """Change on webs (1-based; empty = all): a counterweight piece, web deltas and a fan
    counterweight's change."""

    webs: tuple[int, ...] = ()
    mass: float = 0.0
    centroid_radius: float = 0.0
    counterweight_extent: float = 0.0
    thickness: float = 0.0
    width: float = 0.0
    counterweight: SectorChange | None = None

    @property
    def changes_webs(self) -> bool:
        return any((self.counterweight_extent, self.thickness, self.width,
                    self.counterweight is not None))  # fmt: skip

    @property
    def keeps_web_cores(self) -> bool:
        """Whether the webs it changes keep their cores (the web but its counterweight
        side, :func:`crankfe.core.reduction.web.sweep_cut`): a change of the counterweight's
        extent, or of a fan counterweight's radius or half-angle.  A thickness or width
        changes the whole web."""
        sector = self.counterweight
        cw_thickness = sector is not None and (
            sector.thickness is not None or sector.thickness_change != 0.0 or sector.remove
        )
        return not (self.thickness or self.width or cw_thickness)

    def __repr__(self) -> str:
        """The dataclass repr, without ``counterweight`` when None: the repr is part of a
        variant's key (:attr:`Variant.key`), which so stays that of earlier versions."""
        names = [f.name for f in dataclasses.fields(self)]
        shown = [n for n in names if n != "counterweight" or self.counterweight is not None]
        return f"Change({', '.join(f'{n}={getattr(self, n)!r}' for n in shown)})"


@dataclass(frozen=True)
class Variant:
    """A named variant: the base case with ``changes`` applied in order."""

    name: str
    changes: tuple[Change, ...] = ()
    description: str = ""
    context: str = ""  # fingerprint of the base case and of what is ranked

    @property
    def key(self) -> str:
        """Fingerprint of the definition: the changes and the plan context (base case
        text, target, load case, quantity, component, limits).  A finished result is
        reused only if it matches, so editing any of these recomputes the variant."""
        import hashlib

        return hashlib.sha256(f"{self.context}|{self.changes!r}".encode()).hexdigest()[:24]
