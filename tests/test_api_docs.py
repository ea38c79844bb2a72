"""Every ```python example of docs/python-api.md (and of the README's "Python API") runs,
in order, in one namespace, from the repository root, on the bundled cases (issue 20:
"the API examples run").

The examples assert what they claim (the README's 206.3 Hz, one assembly and one
eigensolution for ``run``, a reopened result of the same type and ranking)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "python-api.md"


def _examples(doc: Path = DOC) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```$", doc.read_text(encoding="utf-8"), re.M | re.S)


def test_the_page_has_examples() -> None:
    assert len(_examples()) >= 5


def test_every_example_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    """(The session's private cache of condensed parts: tests/conftest.py.)"""
    monkeypatch.chdir(ROOT)
    namespace: dict[str, object] = {"__name__": "docs_example"}
    for i, code in enumerate(_examples()):
        try:
            exec(compile(code, f"{DOC.name} example {i + 1}", "exec"), namespace)
        except Exception as exc:  # pragma: no cover - the failure message is the point
            raise AssertionError(f"example {i + 1} failed: {exc!r}\n{code}") from exc
    for name in ("api_i4_installed.h5", "api_not_a_result.h5"):
        (ROOT / "results" / name).unlink(missing_ok=True)


def test_the_readme_example_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    (code,) = _examples(ROOT / "README.md")
    namespace: dict[str, object] = {"__name__": "readme_example"}
    exec(compile(code, "README.md example", "exec"), namespace)
    assert type(namespace["again"]) is type(namespace["run"])  # (results/ is git-ignored)
