"""The cache key of a condensed part covers the code that produces its arrays (issue 20):
the import closure of the condensation (``crankfe.core.reduction`` and every core module
it imports, at module level or inside a function), found from the package, not listed
by hand.  Reference: the import statements of the package itself."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import crankfe.core.reduction.store as store
from crankfe.core.reduction.segment import CylinderSpec

CORE = Path(store.__file__).resolve().parents[1]


def test_the_closure_follows_imports_made_inside_functions() -> None:
    """web.py imports webshaped and craig_bampton only inside functions, and geometry's
    webregion only through them; the closure still holds them, and what the condensation
    never imports (the modal solver, the loads) stays out."""
    mods = store.formulation_modules()
    for name in ("reduction.web", "reduction.webshaped", "reduction.craig_bampton",
                 "elements.solid", "geometry.webregion", "geometry.webshape"):  # fmt: skip
        assert f"crankfe.core.{name}" in mods, name
    for name in ("dynamics.modal", "dynamics.loads", "model.assembly"):
        assert f"crankfe.core.{name}" not in mods, name


def _spec() -> CylinderSpec:
    import dataclasses

    fields = {f.name: 0.01 for f in dataclasses.fields(CylinderSpec)}
    return CylinderSpec(**fields)  # any values: the key only hashes them


@pytest.fixture
def core_copy(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A copy of crankfe/core that the key reads instead of the installed one."""
    copy = tmp_path / "crankfe" / "core"
    shutil.copytree(CORE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    files = {name: str(copy / Path(path).relative_to(CORE))
             for name, path in store._core_files().items()}  # fmt: skip
    monkeypatch.setattr(store, "_core_files", lambda: files)
    store._formulation_hash.cache_clear()
    yield copy
    store._formulation_hash.cache_clear()


def test_changing_any_module_of_the_closure_changes_the_key(core_copy: Path) -> None:
    """One line added to any module of the closure (a copy of the package) gives a new
    key; one added to a module outside it (the modal solver) does not."""
    spec = _spec()
    base = store.spec_key(spec)
    for name in store.formulation_modules():
        path = Path(store._core_files()[name])
        old = path.read_bytes()
        path.write_bytes(old + b"\n# changed\n")
        store._formulation_hash.cache_clear()
        assert store.spec_key(spec) != base, name
        path.write_bytes(old)
    store._formulation_hash.cache_clear()
    assert store.spec_key(spec) == base
    outside = core_copy / "dynamics" / "modal.py"
    outside.write_bytes(outside.read_bytes() + b"\n# changed\n")
    store._formulation_hash.cache_clear()
    assert store.spec_key(spec) == base
