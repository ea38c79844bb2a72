"""Test-wide settings: one BLAS thread, and the suite never touches the user's cache of
condensed parts."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

# as the CLI does (crankfe/cli/_app.py): one BLAS thread, set before numpy is imported
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402

_CACHE_VARIABLES = (
    "CRANKFE_CACHE_DIR",
    "CRANKFE_WEB_CACHE",
    "CRANKFE_NO_CACHE",
    "CRANKFE_CACHE_MAX_MB",
)


@pytest.fixture(autouse=True, scope="session")
def _private_part_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Point CRANKFE_CACHE_DIR at a temporary directory for the whole session (inherited
    by subprocesses), so no test reads or writes the real user cache; the user's other
    cache settings are set aside.  The xdist workers of a session share the directory
    (the cache is safe for concurrent writers: crankfe.io.webcache), so a part one of
    them condensed for a command-line test is read by the other."""
    saved = {k: os.environ.pop(k, None) for k in _CACHE_VARIABLES}
    if os.environ.get("PYTEST_XDIST_WORKER"):  # the session's root, shared by its workers
        folder = tmp_path_factory.getbasetemp().parent / "crankfe-cache"
        folder.mkdir(exist_ok=True)
    else:
        folder = tmp_path_factory.mktemp("crankfe-cache")
    os.environ["CRANKFE_CACHE_DIR"] = str(folder)
    yield
    os.environ.pop("CRANKFE_CACHE_DIR")
    os.environ.update({k: v for k, v in saved.items() if v is not None})


@pytest.fixture(autouse=True)
def _no_leftover_store() -> Iterator[None]:
    """A store installed by a command-line test does not outlive it."""
    yield
    from crankfe.core.reduction.store import use_store

    use_store(None)


@pytest.fixture(scope="session")
def result_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One file of every result kind, each written by its command (tests/_result_files.py),
    once for the whole session: the xdist workers share the folder and a lock."""
    from _result_files import write_all

    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent
    return write_all(root / "result-files")
