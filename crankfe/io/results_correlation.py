"""Correlation and update result files (``crankfe correlate``, ``crankfe update``).

``<case>_correlation.h5``::

    /                 attrs kind "correlation", schema_version, case_name, case_title, …
    /pairs            test_mode, sim_mode, family, sim_hz, test_hz, error_pct, mac (one row
                      per paired test mode; mac NaN without test shapes)
    /mac              (n_sim, n_test) MAC matrix (absent without test shapes)
    /frequencies      sim (n_sim,), test (n_test,) [Hz]
                      (every numeric dataset has ``units``: :data:`UNITS`)
                      attrs notes, markdown (the Table-1 view)

``<case>_update.h5``::

    /                 attrs kind "update", …, report (the before/after text), n_evaluations
    /parameters       key, initial, value (one row per updated case key, SI)
    /before, /after   the pairs as in /pairs above, before and after updating
    /singular_values  of the scaled sensitivity matrix
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Protocol, TypeVar

import h5py
import numpy as np

from .results import h5_strings, put, stamp

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar("T", bound="DataclassInstance")

__all__ = ["PairRow", "read_columns", "read_group_attrs", "write_study_file"]


class PairRow(Protocol):
    """One row of the Table-1 view (a correlation's pair)."""

    @property
    def test_mode(self) -> int: ...
    @property
    def sim_mode(self) -> int: ...
    @property
    def family(self) -> str: ...
    @property
    def sim_hz(self) -> float: ...
    @property
    def exp_hz(self) -> float: ...
    @property
    def error_pct(self) -> float: ...
    @property
    def mac(self) -> float: ...


#: ``units`` of the columns and arrays of a correlation or update file (text: none)
UNITS = {"test_mode": "1", "sim_mode": "1", "sim_hz": "Hz", "test_hz": "Hz", "error_pct": "%",
         "mac": "1", "initial": "SI: the unit of each key's value in the case",
         "value": "SI: the unit of each key's value in the case", "frequencies/sim": "Hz",
         "frequencies/test": "Hz", "singular_values": "1"}  # fmt: skip


def _write_columns(g: h5py.Group, table: DataclassInstance) -> None:
    for f in fields(table):
        v = getattr(table, f.name)
        if isinstance(v, tuple):
            put(g, f.name, h5_strings(v), None)
        else:
            put(g, f.name, np.asarray(v), UNITS[f.name])


def read_columns(g: h5py.Group, cls: type[T]) -> T:
    """The columns of group ``g`` as the dataclass ``cls`` (strings back as a tuple)."""
    out = {}
    for f in fields(cls):
        v = g[f.name][()]
        out[f.name] = tuple(x.decode() if isinstance(x, bytes) else str(x) for x in v) \
            if v.dtype.kind in "OS" else v  # fmt: skip
    return cls(**out)


@dataclass(frozen=True)
class StudyFile:
    """What a correlation or update file holds besides its tables."""

    kind: str
    case_name: str
    case_title: str
    analysis: str
    attrs: dict[str, object]
    tables: dict[str, DataclassInstance]
    arrays: dict[str, np.ndarray]


def write_study_file(path: Path, content: StudyFile) -> None:
    """Write a correlation or update result file at ``path`` (a temporary file: the
    caller renames it, :func:`~crankfe.io.results.staged`)."""
    with h5py.File(path, "w") as f:
        stamp(f, content.kind)
        f.attrs.update(units="SI", case_name=content.case_name, case_title=content.case_title,
                       analysis=content.analysis,
                       created_utc=datetime.now(timezone.utc).isoformat(timespec="seconds"),
                       **content.attrs)  # fmt: skip
        for name, table in content.tables.items():
            _write_columns(f.create_group(name), table)
        for name, arr in content.arrays.items():
            put(f, name, arr, UNITS[name])


def read_group_attrs(path: str | Path) -> dict[str, object]:
    """The root attributes of a result file, strings as str and numbers as Python's."""
    with h5py.File(path, "r") as f:
        return {k: _plain(v) for k, v in f.attrs.items()}


def _plain(v: object) -> object:
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return tuple(_plain(x) for x in v)
    return v


@dataclass(frozen=True)
class KeyValues:
    """Updated parameters as columns: case key, initial and final value (SI)."""

    key: tuple[str, ...]
    initial: np.ndarray
    value: np.ndarray


def write_correlation_tables(
    out: Path, name: str, markdown: str, pairs: Sequence[PairRow]
) -> list[Path]:
    """``<name>_correlation.md`` (the Table-1 view) and ``.csv`` (the pairs, one row per
    paired test mode: test_mode, sim_mode, family, sim_Hz, test_Hz, error_pct, mac)."""
    from crankfe.core.runtime.atomic import write_text

    out.mkdir(parents=True, exist_ok=True)
    md, csv = out / f"{name}_correlation.md", out / f"{name}_correlation.csv"
    write_text(md, markdown)
    rows = ["test_mode,sim_mode,family,sim_Hz,test_Hz,error_pct,mac"]
    rows += [
        f"{p.test_mode},{p.sim_mode},{p.family},{p.sim_hz:.6f},{p.exp_hz:.6f},"
        f"{p.error_pct:.6f},{p.mac:.6f}"
        for p in pairs
    ]
    write_text(csv, "\n".join(rows) + "\n")
    return [md, csv]


__all__ += ["KeyValues", "StudyFile", "write_correlation_tables"]
