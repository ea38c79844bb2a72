"""The layers of the package, enforced by import-linter from ``pytest`` (CI runs only
``pip install ".[test]" && pytest -q``): cli → io | studies → core, io and studies
independent, core on numpy/scipy only.  The contracts are in pyproject.toml."""

from __future__ import annotations

from pathlib import Path

import pytest
from importlinter.cli import lint_imports

ROOT = Path(__file__).resolve().parent.parent


def test_import_linter_contracts_are_kept(capsys: pytest.CaptureFixture[str]) -> None:
    """``lint-imports`` on this checkout succeeds (on the code before the cli package and
    the move of the load types to core it reported io → studies and studies → io imports)."""
    code = lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True,
                             no_logo=True)  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0, out[-4000:]
    assert "3 kept, 0 broken" in out
