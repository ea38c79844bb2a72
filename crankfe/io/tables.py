"""Mode summary tables (CSV and Markdown) of a modal result."""

from __future__ import annotations

import csv
import io
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from crankfe.core.dynamics.modal import ENERGY_COMPONENTS

__all__ = [
    "EFFECTIVE_MASS_LABELS",
    "ENERGY_LABELS",
    "ENERGY_SHORT",
    "FAMILY_SHORT",
    "ModeRow",
    "has_block",
    "mode_rows",
    "modes_csv",
    "modes_markdown",
    "noise_to_zero",
    "number_format",
    "unbalance_text",
]  # fmt: skip

EFFECTIVE_MASS_LABELS = ("x", "y", "z", "rx", "ry", "rz")
ENERGY_LABELS = ENERGY_COMPONENTS
ENERGY_SHORT = ("y-bend", "z-bend", "tors.", "axial", "block")  # terminal headers
FAMILY_SHORT = {"in-plane": "in", "out-plane": "out", "torsion": "tors.", "axial": "axial",
                "mixed": "mixed"}  # fmt: skip
NOISE = 1e-9  # relative to the scale of a quantity: below it a value is round-off


def noise_to_zero(values: np.ndarray, scale: float, rel: float = NOISE) -> np.ndarray:
    """``values`` with entries below ``rel · scale`` in magnitude (round-off, e.g. the
    effective masses of a free-free model's elastic modes, 1e-23 kg) set to exactly 0."""
    a = np.asarray(values, dtype=float)
    return np.where(np.abs(a) < rel * scale, 0.0, a)


UNBALANCE_NOISE = 1e-9  # [kg m], [kg m²]: 4 orders below ISO 21940-11 grade G 0.4 on 10 kg


def number_format(values: object, digits: int = 4) -> Callable[[float], str]:
    """One format for every number of a table (its printed and Markdown forms alike):
    fixed point with ``digits`` significant digits in the smallest magnitude when all lie
    in [1e-3, 1e6), else scientific with ``digits`` significant digits."""
    a = np.abs(np.asarray(values, dtype=float).ravel())
    a = a[np.isfinite(a) & (a > 0.0)]
    if a.size and a.min() >= 1e-3 and a.max() < 1e6:
        decimals = max(0, digits - 1 - int(np.floor(np.log10(a.min()))))
        spec = f".{decimals}f"
    elif a.size:
        spec = f".{digits - 1}e"
    else:
        spec = "g"
    return lambda v: format(v, spec)


def unbalance_text(u: float) -> str:
    """An unbalance for a table: round-off (below 1e-9 kg m or kg m²) as 0, NaN as -."""
    if u != u:  # NaN: the variant failed
        return "-"
    return "0" if abs(u) < UNBALANCE_NOISE else f"{u:.3g}"


def has_block(energy_fractions: np.ndarray) -> bool:
    """Whether the model has an engine block (its energy share is exactly 0 otherwise)."""
    e = np.asarray(energy_fractions, dtype=float).reshape(-1, len(ENERGY_LABELS))
    return bool(np.any(e[:, -1] != 0.0))


@dataclass(frozen=True)
class ModeRow:
    """One elastic mode: number (1-based), frequency [Hz], family, energy [%], m_eff."""

    mode: int
    frequency: float
    family: str
    energy_percent: tuple[float, ...]
    effective_mass: tuple[float, ...]


def mode_rows(
    frequencies: np.ndarray,
    families: tuple[str, ...],
    energy_fractions: np.ndarray,
    effective_mass: np.ndarray,
) -> tuple[ModeRow, ...]:
    """Rows of the mode table from the arrays of a modal result."""
    return tuple(
        ModeRow(
            mode=i + 1,
            frequency=float(frequencies[i]),
            family=str(families[i]),
            energy_percent=tuple(float(v) for v in 100.0 * np.asarray(energy_fractions[i])),
            effective_mass=tuple(float(v) for v in np.asarray(effective_mass[i])),
        )
        for i in range(len(frequencies))
    )


def _header() -> list[str]:
    energy = [f"{label}_percent" for label in ENERGY_LABELS]
    meff = [f"meff_{d}_kg" for d in EFFECTIVE_MASS_LABELS[:3]]
    meff += [f"meff_{d}_kgm2" for d in EFFECTIVE_MASS_LABELS[3:]]
    return ["mode", "frequency_Hz", "family", *energy, *meff]


def modes_csv(rows: tuple[ModeRow, ...]) -> str:
    """The mode table as CSV (full precision, one header line)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(_header())
    for r in rows:
        writer.writerow(
            [r.mode, f"{r.frequency:.6f}", r.family]
            + [f"{v:.3f}" for v in r.energy_percent]
            + [f"{v:.6e}" for v in r.effective_mass]
        )
    return buf.getvalue()


def modes_markdown(
    title: str,
    rows: tuple[ModeRow, ...],
    rigid: int,
    orthogonality: float,
    scale: tuple[float, float] | None = None,
) -> str:
    """The mode table as a Markdown document.  ``scale``: (mass [kg], inertia [kg m²]) of
    the model; effective masses below 1e-9 of them print as 0.  No block column without
    a block."""
    block = any(r.energy_percent[-1] != 0.0 for r in rows)
    labels = ENERGY_LABELS if block else ENERGY_LABELS[:-1]
    head = ["Mode", "f [Hz]", "Family", *(f"{e} [%]" for e in labels)]
    head += [f"m_eff {d} [kg]" for d in EFFECTIVE_MASS_LABELS[:3]]
    head += [f"I_eff {d[1]} [kg m²]" for d in EFFECTIVE_MASS_LABELS[3:]]
    lines = [f"# {title}: elastic modes", ""]
    if rigid:
        lines += [f"{rigid} rigid-body modes reported apart.", ""]
    lines += [f"Orthogonality error (max |ΦᵀMΦ − I|): {orthogonality:.2e}", ""]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [str(r.mode), f"{r.frequency:.1f}", r.family]
        cells += [f"{max(v, 0.0):.1f}" for v in r.energy_percent[: len(labels)]]
        meff = np.asarray(r.effective_mass)
        if scale is not None:
            meff = np.concatenate([noise_to_zero(meff[:3], scale[0]),
                                   noise_to_zero(meff[3:], scale[1])])  # fmt: skip
        cells += ["0" if v == 0.0 else f"{v:.3g}" for v in meff]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
