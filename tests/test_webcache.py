"""The optional web-superelement store (``--web-cache``): a hit gives the very same
matrices without condensing, a different web gets a different key, a damaged file is
condensed again.  (Checks of bookkeeping; the physics is tested elsewhere.)"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from crankfe.core import web
from crankfe.io.webcache import DirectoryWebStore

SPEC = web.WebSpec(
    0.015, 0.062, -0.040, 0.060, 0.035, 0.0225, 0.020, 0.010, 0.011, 0.015, 210e9, 0.3, 7850.0
)


@pytest.fixture
def store(tmp_path: Path):
    s = DirectoryWebStore(tmp_path / "webs")
    web.use_store(s)
    yield s
    web.use_store(None)


def test_hit_returns_identical_matrices_without_condensing(store: DirectoryWebStore) -> None:
    web.condensed_web.cache_clear()
    K1, M1 = web.web_matrices(SPEC)
    web.condensed_web.cache_clear()
    K2, M2 = web.web_matrices(SPEC)
    assert web.condensed_web.cache_info().misses == 0
    assert np.array_equal(K1, K2) and np.array_equal(M1, M2)


def test_key_depends_on_every_dimension() -> None:
    keys = {web.spec_key(SPEC)}
    for f in ("thickness", "width", "s_min", "element_size", "E"):
        keys.add(web.spec_key(dataclasses.replace(SPEC, **{f: getattr(SPEC, f) * 1.01})))
    keys.add(web.spec_key(dataclasses.replace(SPEC, n_modes=0)))
    assert len(keys) == 7


def test_damaged_file_is_condensed_again(store: DirectoryWebStore) -> None:
    K1, _ = web.web_matrices(SPEC)
    (store.path / f"{web.spec_key(SPEC)}.npz").write_bytes(b"not an npz")
    web.condensed_web.cache_clear()
    K2, _ = web.web_matrices(SPEC)
    assert web.condensed_web.cache_info().misses == 1
    assert np.allclose(K1, K2, rtol=1e-9, atol=1e-9 * np.abs(K1).max())
