"""The package's types, checked by mypy from ``pytest`` (CI runs only
``pip install ".[test]" && pytest -q``), as tests/test_layers.py checks the layers.

The configuration is ``[tool.mypy]`` in pyproject.toml (files, Python 3.10, the pydantic
plugin, untyped definitions refused, unneeded ``type: ignore`` and casts refused).
mypy's incremental cache (``.mypy_cache`` in the checkout, as for ``mypy`` on the command
line) makes a run after a small change take seconds; a cold run takes ~20 s.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from mypy import api

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "crankfe"

# A `# type: ignore` is for what a type checker cannot express; each names its error code
# and says why on the same line.  More than a handful means types are being given up on.
MAX_IGNORES = 5
_IGNORE = re.compile(r"#\s*type:\s*ignore(?P<code>\[[a-z0-9, -]+\])?(?P<rest>.*)$")


def test_mypy_is_clean_on_the_package(monkeypatch: pytest.MonkeyPatch) -> None:
    """``mypy`` with the pyproject configuration finds no error in ``crankfe/`` (before
    this test it reported 276, most of them the case-file schema's quantity types)."""
    monkeypatch.chdir(ROOT)  # the configuration's `files` is relative to the checkout
    out, err, status = api.run(
        ["--config-file", str(ROOT / "pyproject.toml"), "--cache-dir", str(ROOT / ".mypy_cache")]
    )
    assert status == 0, (out + err)[-6000:]
    assert "Success: no issues found" in out, out


def _ignores() -> list[tuple[str, int, str]]:
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            if _IGNORE.search(line):
                found.append((str(path.relative_to(ROOT)), i, line.strip()))
    return found


def test_type_ignores_are_few_and_each_has_a_code_and_a_reason() -> None:
    """At most :data:`MAX_IGNORES` ``# type: ignore`` in the package, each as
    ``# type: ignore[code]  # why`` (mypy itself refuses ones that are not needed)."""
    found = _ignores()
    listing = "\n".join(f"{p}:{i}: {text}" for p, i, text in found)
    assert len(found) <= MAX_IGNORES, (
        f"{len(found)} type: ignore (at most {MAX_IGNORES}):\n{listing}"
    )
    for p, i, text in found:
        m = _IGNORE.search(text)
        assert m is not None and m.group("code"), f"{p}:{i}: no error code: {text}"
        assert re.match(r"\s*#\s*\S", m.group("rest")), f"{p}:{i}: no reason given: {text}"


def test_the_ignore_finder_finds_ignores() -> None:
    """The pattern itself: a bare ignore, one with a code, one with a code and a reason."""
    lines = ["x = f()  # type: ignore", "y = g()  # type: ignore[arg-type]",
             "z = h()  # type: ignore[misc]  # h is untyped", "w = 1  # a typed line"]  # fmt: skip
    found = [_IGNORE.search(line) for line in lines]
    assert [m is not None for m in found] == [True, True, True, False]
    assert [m.group("code") for m in found[:3] if m] == [None, "[arg-type]", "[misc]"]
    assert [m.group("rest").strip() for m in found[:3] if m] == ["", "", "# h is untyped"]
