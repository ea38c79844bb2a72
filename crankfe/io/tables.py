"""Mode summary tables (CSV and Markdown) of a modal result."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from crankfe.core.modal import ENERGY_COMPONENTS

__all__ = [
    "EFFECTIVE_MASS_LABELS",
    "ENERGY_LABELS",
    "ModeRow",
    "mode_rows",
    "modes_csv",
    "modes_markdown",
]  # fmt: skip

EFFECTIVE_MASS_LABELS = ("x", "y", "z", "rx", "ry", "rz")
ENERGY_LABELS = ENERGY_COMPONENTS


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


def modes_markdown(title: str, rows: tuple[ModeRow, ...], rigid: int, orthogonality: float) -> str:
    """The mode table as a Markdown document."""
    head = ["Mode", "f [Hz]", "Family", *(f"{e} [%]" for e in ENERGY_LABELS)]
    head += [f"m_eff {d} [kg]" for d in EFFECTIVE_MASS_LABELS[:3]]
    head += [f"I_eff {d[1]} [kg m²]" for d in EFFECTIVE_MASS_LABELS[3:]]
    lines = [f"# {title}: elastic modes", ""]
    if rigid:
        lines += [f"{rigid} rigid-body modes reported apart.", ""]
    lines += [f"Orthogonality error (max |ΦᵀMΦ − I|): {orthogonality:.2e}", ""]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [str(r.mode), f"{r.frequency:.1f}", r.family]
        cells += [f"{v:.1f}" for v in r.energy_percent]
        cells += [f"{v:.3g}" for v in r.effective_mass]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
