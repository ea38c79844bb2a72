"""A directory of condensed web superelements kept between runs (``--web-cache DIR``).

Each web is one ``<key>.npz`` file (K and M), written atomically (temporary file, then
rename); the key hashes the web's exact specification and the source of the web
formulation (:func:`crankfe.core.store.spec_key`), so a changed geometry, mesh or model
never picks up stale matrices.  Delete the directory to clear it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

__all__ = ["DirectoryWebStore"]


class DirectoryWebStore:
    """:class:`crankfe.core.store.WebStore` on a directory of .npz files."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)

    def get(self, key: str) -> tuple[np.ndarray, np.ndarray] | None:
        file = self.path / f"{key}.npz"
        if not file.exists():
            return None
        try:
            with np.load(file) as data:
                return data["K"], data["M"]
        except (OSError, ValueError, KeyError):
            return None  # unreadable: condense again (and overwrite)

    def put(self, key: str, K: np.ndarray, M: np.ndarray) -> None:
        tmp = self.path / f".{key}.{os.getpid()}.tmp.npz"
        np.savez(tmp, K=K, M=M)
        os.replace(tmp, self.path / f"{key}.npz")
