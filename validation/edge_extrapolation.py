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


def main() -> None:
    ref = HERE / "reference"
    coarse = json.loads((ref / "i2_twin.edge_refined_0.55.json").read_text())
    fine = json.loads((ref / "i2_twin.edge_refined.json").read_text())
    e55 = np.array(coarse["elastic_freqs_hz"][:10])
    e40 = np.array(fine["elastic_freqs_hz"][:10])
    ours = np.array([r.f_beam for r in compare("i2_twin")])
    h = 0.0051
    print("graded solid moves 0.55 h → 0.4 h by %:", np.round(100 * (e40 / e55 - 1), 2))
    for p in (1.09, 2.0):
        a, b = (0.55 * h) ** p, (0.40 * h) ** p
        f_inf = e40 - (e55 - e40) * b / (a - b)
        err = 100 * (ours / f_inf - 1)
        print(f"p = {p}: crankfe vs extrapolated solid {err.min():+.2f} … {err.max():+.2f} %")


if __name__ == "__main__":
    main()
