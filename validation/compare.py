"""crankfe against the CalculiX solid reference: the table in the README.

    python validation/compare.py            # prints the Markdown table
    python validation/compare.py --write    # also writes validation/comparison.md

Pairs modes by family (planar cranks) or in order; reports the error against the
best solid available (the edge-refined mesh where one was run, else the finest
uniform mesh), against the finest uniform mesh and against its Richardson
extrapolation.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from crankfe.core.dynamics.modal import MIRROR_CLASS, ModalSettings, solve_modes  # noqa: E402
from crankfe.core.model.build import build_model  # noqa: E402
from crankfe.core.model.supports import MeshControl, Supports  # noqa: E402
from validation.geometries import GEOMETRIES  # noqa: E402

N_MODES = 10


@dataclass(frozen=True)
class ModeComparison:
    geometry: str
    mode: int
    family_solid: str | None
    family_beam: str
    f_solid: float
    f_extrapolated: float | None
    f_beam: float
    f_edge: float | None = None  # solid with the mesh graded at the sharp edges, if run

    @property
    def f_best(self) -> float:
        """The best solid frequency: edge-refined where run, else the finest uniform."""
        return self.f_solid if self.f_edge is None else self.f_edge

    @property
    def best_is_edge_refined(self) -> bool:
        return self.f_edge is not None

    @property
    def error_best(self) -> float:
        """Relative error of crankfe against the best solid."""
        return self.f_beam / self.f_best - 1.0

    @property
    def error(self) -> float:
        """Relative error of crankfe against the finest uniform solid mesh."""
        return self.f_beam / self.f_solid - 1.0

    @property
    def error_edge(self) -> float | None:
        return None if self.f_edge is None else self.f_beam / self.f_edge - 1.0

    @property
    def error_extrapolated(self) -> float | None:
        if self.f_extrapolated is None:
            return None
        return self.f_beam / self.f_extrapolated - 1.0


def reference_names() -> list[str]:
    return sorted(p.stem for p in (HERE / "reference").glob("*.json") if p.stem in GEOMETRIES)


def edge_refined_frequencies(name: str, ref: dict) -> list[float] | None:
    """The edge-refined solid's frequencies in the order of the uniform reference's
    modes: within each family in order of frequency (near-equal in- and out-plane modes
    swap order under edge refinement, e.g. i4_fan8 modes 4/5), else in order."""
    path = HERE / "reference" / f"{name}.edge_refined.json"
    if not path.exists():
        return None
    doc = json.loads(path.read_text())
    freqs, fams = (
        doc["elastic_freqs_hz"],
        doc.get("families") or [None] * len(doc["elastic_freqs_hz"]),
    )
    out, used = [], set()
    for m in ref["modes"][: len(freqs)]:
        fam = m.get("family")
        j = next(
            (i for i in range(len(freqs)) if i not in used and (fam is None or fams[i] == fam)),
            None,
        )
        if j is None:
            break
        used.add(j)
        out.append(freqs[j])
    return out


@cache  # the tests ask for a geometry more than once
def compare(name: str) -> tuple[ModeComparison, ...]:
    """First 10 solid modes paired with crankfe modes: within each family in order of
    frequency for a planar crank (close in-/out-plane pairs may swap order), else in
    order.  The solid's family is a mirror class: it takes crankfe's torsion (axial)
    modes as out-plane (in-plane), :data:`crankfe.core.dynamics.modal.MIRROR_CLASS`."""
    ref = json.loads((HERE / "reference" / f"{name}.json").read_text())
    model = build_model(GEOMETRIES[name], Supports(), MeshControl(max_element_length=0.01))
    res = solve_modes(model, ModalSettings(n_modes=N_MODES + 4), free=True)
    edge = edge_refined_frequencies(name, ref)
    used: set[int] = set()
    out = []
    for k, m in enumerate(ref["modes"][:N_MODES]):
        fam = m.get("family")
        j = next(
            i
            for i in range(res.n_modes)
            if i not in used and (fam is None or MIRROR_CLASS[res.families[i]] == fam)
        )
        used.add(j)
        out.append(
            ModeComparison(
                name,
                k + 1,
                fam,
                res.families[j],
                m["f_reference"],
                m.get("f_extrapolated"),
                float(res.frequencies[j]),
                None if edge is None else edge[k],
            )
        )
    return tuple(out)


def markdown(rows: list[ModeComparison]) -> str:
    lines = [
        "| geometry | mode | family (solid / crankfe) | best solid Hz | crankfe Hz "
        "| error % | vs finest uniform solid % | vs extrapolated % |",
        "|---|---:|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        ext = "" if r.error_extrapolated is None else f"{100 * r.error_extrapolated:+.1f}"
        fam = f"{r.family_solid or '–'} / {r.family_beam}"
        mark = "ᵉ" if r.best_is_edge_refined else ""
        lines.append(
            f"| {r.geometry} | {r.mode} | {fam} | {r.f_best:.1f}{mark} | {r.f_beam:.1f} "
            f"| {100 * r.error_best:+.2f} | {100 * r.error:+.2f} | {ext} |"
        )
    best = np.array([r.error_best for r in rows])
    lines.append("")
    lines.append(
        f"ᵉ edge-refined solid.  Mean |error| {100 * np.abs(best).mean():.2f} %, "
        f"range {100 * best.min():+.2f} … {100 * best.max():+.2f} % over {len(rows)} modes "
        f"of {len({r.geometry for r in rows})} geometries."
    )
    return "\n".join(lines)


def main() -> None:
    rows = [r for name in reference_names() for r in compare(name)]
    text = markdown(rows)
    print(text)
    if "--write" in sys.argv:
        (HERE / "comparison.md").write_text(text + "\n")


if __name__ == "__main__":
    main()
