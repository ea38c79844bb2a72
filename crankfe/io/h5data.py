"""Writing HDF5 datasets the crankfe way: text as variable-length strings, every numeric
dataset with its ``units`` attribute (docs/results-format.md, "Units")."""

from __future__ import annotations

from collections.abc import Iterable

import h5py
import numpy as np

__all__ = ["h5_strings", "put"]

_STR = h5py.string_dtype()


def h5_strings(values: Iterable[object]) -> np.ndarray:
    """Strings as an HDF5 variable-length string array."""
    return np.array([str(v) for v in values], dtype=_STR)


def put(g: h5py.Group, name: str, data: object, units: str | None, **kw: object) -> h5py.Dataset:
    """Dataset ``name`` in ``g`` with its ``units`` attribute: an SI unit, ``"1"`` for a
    dimensionless number, count, index or flag; None only for text (docs/results-format.md)."""
    ds = g.create_dataset(name, data=data, **kw)
    if units is not None:
        ds.attrs["units"] = units
    return ds
