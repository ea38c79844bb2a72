"""The ``/requirements`` group of a result file: one row per requirement judged.

Columns ``name``, ``kind``, ``value``, ``limit``, ``sense`` (min / max), ``unit``,
``where``, ``margin_pct`` and ``passed``; the attribute ``skipped`` lists the
requirements of the case this result could not judge, ``passed`` the outcome.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from crankfe.core.requirements import RequirementsReport, Verdict

from .results import put

__all__ = ["read_requirements", "write_requirements"]

_TEXT = ("name", "kind", "sense", "unit", "where")


def write_requirements(path: Path, report: RequirementsReport) -> None:
    """Add (or replace) ``/requirements`` in the HDF5 file at ``path``."""
    text = h5py.string_dtype()
    v = report.verdicts
    with h5py.File(path, "a") as f:
        if "requirements" in f:
            del f["requirements"]
        g = f.create_group("requirements")
        for col in _TEXT:
            g.create_dataset(
                col, data=np.array([getattr(r, col) for r in v], dtype=object), dtype=text
            )
        for col in ("value", "limit", "margin_pct"):
            data = np.array([getattr(r, col) for r in v], dtype=float)
            put(g, col, data, "%" if col == "margin_pct" else "of each row: the column unit")
        put(g, "passed", np.array([r.passed for r in v], dtype=bool), "1")
        g.attrs["skipped"] = np.array(report.skipped, dtype=object).astype(text)
        g.attrs["passed"] = report.passed


def _text(values: np.ndarray) -> list[str]:
    return [x.decode() if isinstance(x, bytes) else str(x) for x in values]


def read_requirements(path: Path) -> RequirementsReport | None:
    """The ``/requirements`` of the file at ``path``; None when it has none."""
    with h5py.File(path, "r") as f:
        if "requirements" not in f:
            return None
        g = f["requirements"]
        cols = {c: _text(g[c][()]) for c in _TEXT}
        value, limit = g["value"][()], g["limit"][()]
        skipped = tuple(_text(np.asarray(g.attrs.get("skipped", []))))
    rows = tuple(
        Verdict(
            cols["name"][i],
            cols["kind"][i],
            float(value[i]),
            float(limit[i]),
            cols["sense"][i],
            cols["unit"][i],
            cols["where"][i],
        )
        for i in range(len(cols["name"]))
    )
    return RequirementsReport(rows, skipped)
