"""The optional web-superelement store (``--web-cache``): a hit gives the very same
matrices without condensing, a different web gets a different key, a damaged file is
condensed again.  (Checks of bookkeeping; the physics is tested elsewhere.)"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from crankfe.core import segment, store, web
from crankfe.io.webcache import DirectoryWebStore

SPEC = web.WebSpec(
    0.015, 0.062, -0.040, 0.060, 0.035, 0.0225, 0.020, 0.010, 0.011, 0.015, 210e9, 0.3, 7850.0
)


@pytest.fixture
def web_store(tmp_path: Path):
    s = DirectoryWebStore(tmp_path / "webs")
    store.use_store(s)
    yield s
    store.use_store(None)


def test_hit_returns_identical_matrices_without_condensing(web_store: DirectoryWebStore) -> None:
    web.condensed_web.cache_clear()
    K1, M1 = store.condensed(SPEC, web.condensed_web)
    web.condensed_web.cache_clear()
    K2, M2 = store.condensed(SPEC, web.condensed_web)
    assert web.condensed_web.cache_info().misses == 0
    assert np.array_equal(K1, K2) and np.array_equal(M1, M2)


def test_key_depends_on_every_dimension() -> None:
    keys = {store.spec_key(SPEC)}
    for f in ("thickness", "width", "s_min", "element_size", "E"):
        keys.add(store.spec_key(dataclasses.replace(SPEC, **{f: getattr(SPEC, f) * 1.01})))
    keys.add(store.spec_key(dataclasses.replace(SPEC, n_modes=0)))
    keys.add(store.spec_key(dataclasses.replace(SPEC, interface_degree=3)))
    assert len(keys) == 8


def test_cylinder_segments_are_stored_too(web_store: DirectoryWebStore) -> None:
    """A stored segment comes back without condensing again."""
    cyl = segment.CylinderSpec(0.0225, 0.01, 0.005, 210e9, 0.3, 7850.0, 3)
    segment.condensed_cylinder.cache_clear()
    K1, _ = store.condensed(cyl, segment.condensed_cylinder)
    segment.condensed_cylinder.cache_clear()
    K2, _ = store.condensed(cyl, segment.condensed_cylinder)
    assert segment.condensed_cylinder.cache_info().misses == 0
    assert np.array_equal(K1, K2)


def test_damaged_file_is_condensed_again(web_store: DirectoryWebStore) -> None:
    K1, _ = store.condensed(SPEC, web.condensed_web)
    (web_store.path / f"{store.spec_key(SPEC)}.npz").write_bytes(b"not an npz")
    web.condensed_web.cache_clear()
    K2, _ = store.condensed(SPEC, web.condensed_web)
    assert web.condensed_web.cache_info().misses == 1
    assert np.allclose(K1, K2, rtol=1e-9, atol=1e-9 * np.abs(K1).max())
