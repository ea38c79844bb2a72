"""How far the graded I2 solids still move, and crankfe against their extrapolation.

    python validation/edge_extrapolation.py

Two I2 solids graded at the circular edges to 0.55 h and 0.4 h (h = 5.1 mm) are
extrapolated to zero edge size with f = f∞ + C e^p: p = 1.09, twice the stress
singularity exponent λ = 0.5445 of a 270° re-entrant corner (M. L. Williams, J. Appl.
Mech. 19 (1952) 526–528), since an eigenvalue error goes as e^{2λ} for an eigenfunction
with that singularity (G. Strang, G. Fix, An Analysis of the Finite Element Method,
1973, ch. 6 and 8); and p = 2 for comparison.
The numbers are quoted in the README (Validation) and docs/notes/2026-12-16-session-2.md.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from validation.compare import compare  # noqa: E402

H = 0.0051  # bulk element size of both graded I2 solids [m]


def graded_i2() -> tuple[np.ndarray, np.ndarray]:
    """First 10 frequencies of the I2 solids graded to 0.55 h and 0.4 h."""
    ref = HERE / "reference"
    coarse = json.loads((ref / "i2_twin.edge_refined_0.55.json").read_text())
    fine = json.loads((ref / "i2_twin.edge_refined.json").read_text())
    return np.array(coarse["elastic_freqs_hz"][:10]), np.array(fine["elastic_freqs_hz"][:10])


def errors_against_extrapolation(p: float) -> np.ndarray:
    """crankfe's relative errors on the I2 against f∞ of f = f∞ + C e^p (e: edge size)."""
    e55, e40 = graded_i2()
    a, b = (0.55 * H) ** p, (0.40 * H) ** p
    f_inf = e40 - (e55 - e40) * b / (a - b)
    return np.array([r.f_beam for r in compare("i2_twin")]) / f_inf - 1.0


def main() -> None:
    e55, e40 = graded_i2()
    print("graded solid moves 0.55 h → 0.4 h by %:", np.round(100 * (e40 / e55 - 1), 2))
    for p in (1.09, 2.0):
        err = 100 * errors_against_extrapolation(p)
        print(f"p = {p}: crankfe vs extrapolated solid {err.min():+.2f} … {err.max():+.2f} %")


if __name__ == "__main__":
    main()
