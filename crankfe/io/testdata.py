"""Measured (test) data: natural frequencies, families, mode shapes, FRFs.

Formats (see docs/frf-and-correlation.md):

* YAML: ``modes: [{mode, frequency, family?, damping?, shape?: {uy: {M01: 1.0, …}}}]``;
* CSV: columns ``mode, frequency_Hz[, family][, damping][, <point>:<dir> …]``;
* UFF (.uff/.unv): dataset 55 mode shapes, dataset 58 FRFs, with node coordinates
  from dataset 15 or 2411 mapped onto crankfe's named points (nearest point within
  ``tol``; coordinates in metres).  :func:`crankfe.io.testdata_uff.write_uff`
  exports crankfe's modes and FRFs (2411 nodes = the named points, 55 shapes, 58 FRFs).

Every input problem is a one-line :class:`~crankfe.io.errors.CaseError`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.core.dynamics.testdata import MeasuredFRF, TestData
from crankfe.core.model.model import DOF_NAMES

from .errors import CaseError
from .units import FREQUENCY as _FREQ
from .units import UnitError, to_si

if TYPE_CHECKING:
    from .yamlsrc import KeyPath, Source

__all__ = ["MeasuredFRF", "TestData", "read_test"]

FAMILIES = ("in-plane", "out-plane", "torsion", "axial", "mixed")  # modal.FAMILIES
DIRECTIONS = DOF_NAMES  # a measured direction is a DOF of a node


def _err(path: Path, line: int, key: str, msg: str) -> CaseError:
    return CaseError(str(path), line, key, msg)


def read_test(
    path: str | Path, points: dict[str, np.ndarray] | None = None, tol: float = 0.005
) -> TestData:
    """Read a test file by extension (.yaml/.yml, .csv, .uff/.unv).

    points: name → xyz [m] of the model's named points (needed for UFF node mapping).
    """
    p = Path(path)
    if not p.is_file():
        raise _err(p, 0, "(file)", "no such file")
    ext = p.suffix.lower()
    if ext in (".yaml", ".yml"):
        return _read_yaml(p)
    if ext == ".csv":
        return _read_csv(p)
    if ext in (".uff", ".unv"):
        from .testdata_uff import read_uff

        return read_uff(p, points or {}, tol)
    raise _err(p, 0, "(file)", f"unknown test file type {ext!r}: use .yaml, .csv, .uff or .unv")


def _frequency(p: Path, line: int, key: str, value: object) -> float:
    try:
        f = to_si(value, _FREQ)
    except (UnitError, ValueError, TypeError) as exc:
        raise _err(p, line, key, str(exc)) from None
    if not f > 0:
        raise _err(p, line, key, f"must be positive, got {value!r}")
    return f


def _family(p: Path, line: int, key: str, value: object) -> str | None:
    if value in (None, ""):
        return None
    if value not in FAMILIES:
        raise _err(p, line, key, f"must be one of {', '.join(FAMILIES)}, got {value!r}")
    return str(value)


def _damping(p: Path, line: int, key: str, value: object) -> float:
    if value in (None, ""):
        return float("nan")
    try:
        if not isinstance(value, (int, float, str)):
            raise TypeError(value)
        z = float(value)
    except (TypeError, ValueError):
        raise _err(p, line, key, f"expected a damping ratio, got {value!r}") from None
    if not 0 <= z < 1:
        raise _err(p, line, key, f"damping ratio must be in [0, 1), got {value!r}")
    return z


def _check_order(p: Path, freqs: list[float], lines: list[int], key: str) -> None:
    for k in range(1, len(freqs)):
        if freqs[k] <= freqs[k - 1]:
            raise _err(p, lines[k], key, "test frequencies must increase from mode to mode")


def _read_yaml(p: Path) -> TestData:
    from .yamlsrc import load_source

    src = load_source(p)
    data = src.data
    if not isinstance(data, dict) or not isinstance(data.get("modes"), list) or not data["modes"]:
        raise src.error(("modes",), "a test file needs a non-empty list 'modes'")
    unknown = set(data) - {"source", "description", "modes"}
    if unknown:
        raise src.error((sorted(unknown)[0],), f"unknown key {sorted(unknown)[0]!r}")
    freqs, fams, damp, lines, shape_maps = [], [], [], [], []
    for i, m in enumerate(data["modes"]):
        base = ("modes", i)
        if not isinstance(m, dict) or "frequency" not in m:
            raise src.error(base, "each mode needs at least 'frequency'")
        bad = set(m) - {"mode", "frequency", "family", "damping", "shape"}
        if bad:
            k = sorted(bad)[0]
            raise src.error((*base, k), f"unknown key {k!r}")
        line = src.line_of((*base, "frequency"))
        freqs.append(_frequency(p, line, src.display((*base, "frequency")), m["frequency"]))
        fams.append(
            _family(
                p, src.line_of((*base, "family")), src.display((*base, "family")), m.get("family")
            )
        )
        damp.append(_damping(p, line, src.display((*base, "damping")), m.get("damping")))
        lines.append(line)
        shape_maps.append(_shape_map(src, (*base, "shape"), m.get("shape")))
    _check_order(p, freqs, lines, "modes")
    dofs, shapes = _assemble_shapes(shape_maps)
    return TestData(
        str(data.get("source", p.name)), np.array(freqs), tuple(fams), np.array(damp), dofs, shapes
    )


def _shape_map(src: Source, path: KeyPath, value: object) -> dict[str, float]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise src.error(path, "shape must map a direction to {point: value}")
    out: dict[str, float] = {}
    for d, vals in value.items():
        if d not in DIRECTIONS or not isinstance(vals, dict):
            raise src.error((*path, d), f"shape keys are directions {', '.join(DIRECTIONS)}")
        for name, v in vals.items():
            if not isinstance(v, (int, float)):
                raise src.error((*path, d, name), f"expected a number, got {v!r}")
            out[f"{name}:{d}"] = float(v)
    return out


def _assemble_shapes(maps: list[dict[str, float]]) -> tuple[tuple[str, ...], np.ndarray | None]:
    dofs = tuple(dict.fromkeys(k for m in maps for k in m))
    if not dofs:
        return (), None
    shapes = np.full((len(dofs), len(maps)), np.nan)
    for j, m in enumerate(maps):
        for k, v in m.items():
            shapes[dofs.index(k), j] = v
    return dofs, shapes


def _read_csv(p: Path) -> TestData:
    from .sidefile import number, read_rows

    numbered = [(i, r) for i, r in read_rows(p) if not r[0].startswith("#")]
    rows = [r for _, r in numbered]
    if len(rows) < 2:
        raise _err(p, 1, "(file)", "a CSV test file needs a header and at least one mode")
    head_line, head = numbered[0]
    if "frequency_Hz" not in head:
        raise _err(p, head_line, "frequency_Hz", "missing column 'frequency_Hz'")
    known = {"mode", "frequency_Hz", "family", "damping"}
    shape_cols = [h for h in head if h not in known]
    for h in shape_cols:
        if ":" not in h or h.split(":")[1] not in DIRECTIONS:
            raise _err(p, head_line, h, "unknown column: shape columns are named <point>:<ux|uy|…>")
    freqs, fams, damp, lines = [], [], [], []
    shapes = np.full((len(shape_cols), len(rows) - 1), np.nan)
    for j, (line, r) in enumerate(numbered[1:]):
        if len(r) != len(head):
            raise _err(p, line, "(row)", f"{len(r)} values for {len(head)} columns")
        v = dict(zip(head, r, strict=True))
        freqs.append(_frequency(p, line, "frequency_Hz", v["frequency_Hz"]))
        fams.append(_family(p, line, "family", v.get("family")))
        damp.append(_damping(p, line, "damping", v.get("damping")))
        lines.append(line)
        for k, h in enumerate(shape_cols):
            shapes[k, j] = number(p, line, h, v[h]) if v[h] else np.nan
    _check_order(p, freqs, lines, "frequency_Hz")
    return TestData(
        p.name,
        np.array(freqs),
        tuple(fams),
        np.array(damp),
        tuple(shape_cols),
        shapes if shape_cols else None,
    )
