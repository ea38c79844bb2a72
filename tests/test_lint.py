"""ruff, the house's linter and formatter, passes on the package, the tests, the benchmarks
and the validation scripts (so ``pytest`` enforces it, as CI runs only the README's test
command); the rules are pyproject.toml's ``[tool.ruff]``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TREES = ["crankfe", "tests", "benchmarks", "validation"]


def _ruff(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruff", *args, *TREES], cwd=ROOT,
                          capture_output=True, text=True)  # fmt: skip


def test_ruff_check_is_clean() -> None:
    res = _ruff("check", "--no-cache")
    assert res.returncode == 0, res.stdout[-4000:]


def test_ruff_format_leaves_every_file_as_it_is() -> None:
    res = _ruff("format", "--check", "--no-cache")
    assert res.returncode == 0, res.stdout[-4000:]
