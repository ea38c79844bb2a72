"""The golden folder: its tests carry the ``golden`` marker (``pytest -m "not golden"``
leaves them out).  The session's private cache of condensed parts is tests/conftest.py's."""

from __future__ import annotations

import pytest


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "golden: regression against the numbers the README and docs quote"
    )
