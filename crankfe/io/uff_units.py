"""Units of a universal file: dataset 164 and the unit fields of each dataset 58 record.

Dataset 164 gives the file's unit factors f_L (length) and f_F (force), "to convert
from universal file units to SI divide by the factor" (SDRC/Siemens, *Universal File
Datasets Summary*, dataset 164): x_SI = x / f_L, so a file in mm has f_L = 1000.

A 58 record's ordinate (numerator) and denominator carry exponents of length and force
(time is always s) and unit labels.  Its SI value is found, in this order:

1. from the labels (``ordinate_axis_units_lab`` / ``orddenom_axis_units_lab``, or one
   label ``A/B``): the response unit A (m/s^2, g = 9.80665 m/s², mm/s^2, in/s^2; m/s,
   mm/s, in/s; m, mm, µm, in) over the force unit B (N, kN, lbf);
2. else from the exponents and dataset 164: H_SI = H / (f_L^ΔL f_F^ΔF), ΔL and ΔF the
   exponents of the numerator minus those of the denominator;
3. else (neither labels nor 164): SI.

A label not in these lists is refused with a one-line error (convert the file), never
guessed.
"""

from __future__ import annotations

from pathlib import Path

from .errors import CaseError

__all__ = ["frf_to_si", "length_factor"]

G0 = 9.80665  # standard gravity [m/s²] (ISO 80000-3)
_IN, _FT, _LBF = 0.0254, 0.3048, 4.4482216152605
_RESPONSE = {
    "accelerance": {"m/s^2": 1.0, "m/s2": 1.0, "m/s²": 1.0, "g": G0, "mm/s^2": 1e-3,
                    "mm/s2": 1e-3, "mm/s²": 1e-3, "in/s^2": _IN, "in/s2": _IN, "ft/s^2": _FT},
    "mobility": {"m/s": 1.0, "mm/s": 1e-3, "in/s": _IN},
    "receptance": {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6, "in": _IN},
}  # fmt: skip
_FORCE = {"n": 1.0, "kn": 1e3, "lbf": _LBF, "lb": _LBF}
_NONE = ("", "none", "-", "unknown")


def length_factor(p: Path, sets: list[dict]) -> float:
    """f_L of the file's dataset 164 (1: no 164, i.e. SI).  Several 164 must agree."""
    units = {(float(s.get("length", 1.0)), float(s.get("force", 1.0)))
             for s in sets if s.get("type") == 164}  # fmt: skip
    if len(units) > 1:
        raise CaseError(str(p), 0, "(uff) dataset 164", "several unit systems in one file")
    return units.pop()[0] if units else 1.0


def _force_factor(sets: list[dict]) -> float:
    return next((float(s.get("force", 1.0)) for s in sets if s.get("type") == 164), 1.0)


def _label(s: dict, key: str) -> str:
    v = str(s.get(key, "") or "").strip().strip("()")
    return "" if v.lower() in _NONE else v


def _split(num: str, den: str) -> tuple[str, str]:
    """('g', 'N') from ('g', 'N') or from ('g/N', '') or ('(m/s^2)/N', '')."""
    if den or "/" not in num:
        return num, den
    head, _, tail = num.rpartition("/")
    return head.strip().strip("()"), tail.strip()


def _from_labels(p: Path, k: int, kind: str, num: str, den: str) -> float:
    a, b = _split(num, den)
    table = _RESPONSE[kind]
    key = next((u for u in table if u.lower() == a.lower() or u == a), None)
    if key is None:
        raise CaseError(str(p), 0, f"(uff) record {k + 1}",
                        f"unknown {kind} response unit {a!r}: use {', '.join(table)} "
                        "or convert the file to SI")  # fmt: skip
    force = _FORCE.get(b.lower()) if b else 1.0
    if force is None:
        raise CaseError(str(p), 0, f"(uff) record {k + 1}", f"unknown force unit {b!r}: "
                        f"use {', '.join(_FORCE)} or convert the file to SI")  # fmt: skip
    return table[key] / force


def frf_to_si(p: Path, k: int, s: dict, kind: str, sets: list[dict]) -> float:
    """The factor taking record ``s`` (the k-th FRF, of ``kind``) to SI (see the module)."""
    num, den = _label(s, "ordinate_axis_units_lab"), _label(s, "orddenom_axis_units_lab")
    if num:
        return _from_labels(p, k, kind, num, den)
    d_len = int(s.get("ordinate_len_unit_exp", 0) or 0) - int(
        s.get("orddenom_len_unit_exp", 0) or 0
    )
    d_force = int(s.get("ordinate_force_unit_exp", 0) or 0) - int(
        s.get("orddenom_force_unit_exp", 0) or 0
    )
    return 1.0 / (length_factor(p, sets) ** d_len * _force_factor(sets) ** d_force)
