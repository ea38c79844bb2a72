"""Print Markdown tables of the solid reference JSON files (for validation/README.md).

Usage: ``python validation/tables.py [n_modes]``
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

REF = Path(__file__).resolve().parent / "reference"


def geometry_table(doc: dict, n_modes: int = 10) -> str:
    """Markdown table of the first elastic modes of one geometry."""
    hs = doc["mesh_sizes"]
    parity = any("symmetric_fraction" in m for m in doc["modes"])
    head = ["mode", "f_ref [Hz]", "family"] + (["symmetric"] if parity else []) + ["z-energy"]
    head += [f"f(h={1000 * h:.1f} mm)" for h in hs] + ["Richardson", "p", "change %"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m in doc["modes"][:n_modes]:
        p = f"{m['p']:.2f}" if m["p"] is not None else "–"
        row = [str(m["mode"]), f"{m['f_reference']:.1f}", m.get("family", "–")]
        row += [f"{m['symmetric_fraction']:.3f}"] if parity else []
        row += [f"{m['z_energy_fraction']:.3f}"]
        row += [f"{f:.1f}" for f in m["f_per_mesh"]]
        row += [f"{m['f_extrapolated']:.1f}", p, f"{100 * m['rel_change_two_finest']:.2f}"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def summary(doc: dict) -> str:
    """One-paragraph mesh / mass summary of one geometry."""
    mesh = doc["meshes"]
    counts = ", ".join(
        f"{m['nodes']} nodes/{m['elements']} el ({m['ccx_time_s']:.0f} s ccx)" for m in mesh
    )
    return (
        f"mass {doc['exact_mass']:.4f} kg exact, mesh error "
        f"{100 * doc['mass_rel_error_finest']:+.4f} %; meshes: {counts}; worst change "
        f"between the two finest meshes (first 10 modes) "
        f"{100 * doc['worst_rel_change_two_finest_first10']:.2f} %"
    )


def main() -> None:
    """Print all tables."""
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    for path in sorted(REF.glob("*.json")):
        if path.stem == "cylinder_check" or "." in path.stem:  # edge-refined: one mesh
            continue
        doc = json.loads(path.read_text())
        angles = ", ".join(f"{a:g}" for a in doc["throw_angles_deg"])
        print(f"### {doc['name']} (throws at {angles}°)\n\n{summary(doc)}\n")
        print(geometry_table(doc, n) + "\n")


if __name__ == "__main__":
    main()
