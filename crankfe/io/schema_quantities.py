"""The quantities of a case file's sections: SI floats parsed from a number or a string
with units (``"55 mm"``, ``"210 GPa"``), each bounded where the physics needs it, with the
JSON-schema description a user reads; and the inertia tensor, by components or as a 3×3
matrix."""

from __future__ import annotations

from typing import Annotated

from pydantic import BeforeValidator, Discriminator, Tag, WithJsonSchema

from . import units as u
from .schema_base import SIQuantity, StrictModel

__all__ = [
    "Angle", "Coordinate", "Damping", "Density", "Frequency", "InertiaComponents",
    "InertiaSpec", "InertiaValue", "Mass", "MassPerThrow", "Modulus", "NonNegLength",
    "Point3", "PosInertia", "PosLength", "PosMass", "ProductOfInertia", "Ratio", "Row3",
    "Stiffness", "TorsionalDamping", "TorsionalStiffness", "quantity",
]  # fmt: skip


def quantity(dim: u.Dimension, bound: str = "any") -> SIQuantity:
    """An SI float of dimension ``dim``; ``bound`` is "any", "positive" or "nonneg"."""

    def parse(value: object) -> float:
        si = u.to_si(value, dim)
        if bound == "positive" and si <= 0.0:
            raise ValueError(f"must be positive, got {value!r}")
        if bound == "nonneg" and si < 0.0:
            raise ValueError(f"must not be negative, got {value!r}")
        return si

    unit = f" [{dim.si_unit}]" if dim.si_unit else ""
    limit = {"positive": ", > 0", "nonneg": ", >= 0"}.get(bound, "")
    doc = f"{dim.name}{unit}{limit}: a number or a string with units"
    if dim == u.ANGLE:
        doc += f" ({u.ANGLE_DEFAULT})"
    schema = {"anyOf": [{"type": "number"}, {"type": "string"}], "description": doc}
    return SIQuantity(parse, schema)


PosLength = Annotated[float, quantity(u.LENGTH, "positive")]
NonNegLength = Annotated[float, quantity(u.LENGTH, "nonneg")]
Coordinate = Annotated[float, quantity(u.LENGTH)]
Mass = Annotated[float, quantity(u.MASS, "nonneg")]
PosMass = Annotated[float, quantity(u.MASS, "positive")]
InertiaValue = Annotated[float, quantity(u.INERTIA, "nonneg")]
ProductOfInertia = Annotated[float, quantity(u.INERTIA)]
Stiffness = Annotated[float, quantity(u.STIFFNESS, "nonneg")]
Damping = Annotated[float, quantity(u.DAMPING, "nonneg")]
PosInertia = Annotated[float, quantity(u.INERTIA, "positive")]
TorsionalStiffness = Annotated[float, quantity(u.TORSIONAL_STIFFNESS, "positive")]
TorsionalDamping = Annotated[float, quantity(u.TORSIONAL_DAMPING, "nonneg")]
Modulus = Annotated[float, quantity(u.MODULUS, "positive")]
Density = Annotated[float, quantity(u.DENSITY, "positive")]
Frequency = Annotated[float, quantity(u.FREQUENCY, "positive")]
Angle = Annotated[float, quantity(u.ANGLE)]
Ratio = Annotated[float, quantity(u.DIMENSIONLESS)]
Point3 = tuple[Coordinate, Coordinate, Coordinate]


def _mass_list(value: object) -> list[float]:
    """A mass or a list of masses (one per throw) → list of SI floats."""
    items = value if isinstance(value, list) else [value]
    out = []
    for i, item in enumerate(items):
        si = u.to_si(item, u.MASS)
        if si < 0.0:
            raise ValueError(f"item {i + 1}: must not be negative, got {item!r}")
        out.append(si)
    return out


MassPerThrow = Annotated[
    list[float],
    BeforeValidator(_mass_list),
    WithJsonSchema(
        {
            "anyOf": [{"type": "number"}, {"type": "string"}, {"type": "array"}],
            "description": "mass [kg] at every pin, or a list with one mass per throw",
        }
    ),
]


class InertiaComponents(StrictModel):
    """Inertia tensor about the CG by components; products default to 0."""

    Ixx: InertiaValue = 0.0
    Iyy: InertiaValue = 0.0
    Izz: InertiaValue = 0.0
    Ixy: ProductOfInertia = 0.0
    Ixz: ProductOfInertia = 0.0
    Iyz: ProductOfInertia = 0.0

    def tensor(self) -> tuple[tuple[float, float, float], ...]:
        """The symmetric 3×3 tensor."""
        return (
            (self.Ixx, self.Ixy, self.Ixz),
            (self.Ixy, self.Iyy, self.Iyz),
            (self.Ixz, self.Iyz, self.Izz),
        )


Row3 = tuple[ProductOfInertia, ProductOfInertia, ProductOfInertia]


def _inertia_kind(value: object) -> str:
    return "matrix" if isinstance(value, (list, tuple)) else "components"


InertiaSpec = Annotated[
    Annotated[InertiaComponents, Tag("components")]
    | Annotated[tuple[Row3, Row3, Row3], Tag("matrix")],
    Discriminator(_inertia_kind),
]
