"""The Python API: load a case, run its studies, save and reopen their results.

``crankfe.load_case``, :class:`~crankfe.api.study.Study` (``Study.from_file(path)``, then
``modal()``, ``frf()``, ``firing()``, ``run()``, ``runup()``, ``correlate(test)``,
``update(test, params)``), ``crankfe.sweep``, ``crankfe.open`` and the result types of
:mod:`crankfe.api.results`.  Every command of the command line is a thin adapter on
these (docs/python-api.md).
"""

from __future__ import annotations

import importlib
from typing import Any

#: where each name lives (imported on first use: ``crankfe check`` needs no HDF5)
_WHERE = {
    "AnalysisError": "crankfe.core.dynamics.errors",
    "CaseError": "crankfe.io.errors",
    "ResultFileError": "crankfe.io.errors",
    "Study": "crankfe.api.study",
    "load_case": "crankfe.api.study",
    "use_cache": "crankfe.api.study",
    "open_result": "crankfe.api.reopen",
    "load_sweep": "crankfe.api.sweep",
    "sweep": "crankfe.api.sweep",
    "load_optimize": "crankfe.api.optimize",
    "optimize": "crankfe.api.optimize",
    **{
        name: "crankfe.api.results"
        for name in (
            "CorrelationResults", "FRFResults", "FiringResults", "ModalResults",
            "OptimizeResults", "Result",
            "ResultInfo", "RunResults", "RunupResults", "SweepResults", "UpdateResults",
        )
    },
}  # fmt: skip


def __getattr__(name: str) -> Any:
    """The API's names, each imported from its module on first use."""
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module 'crankfe.api' has no attribute {name!r}")


__all__ = [
    "AnalysisError",
    "CaseError",
    "CorrelationResults",
    "FRFResults",
    "FiringResults",
    "ModalResults",
    "OptimizeResults",
    "Result",
    "ResultFileError",
    "ResultInfo",
    "RunResults",
    "RunupResults",
    "Study",
    "SweepResults",
    "UpdateResults",
    "load_case",
    "load_optimize",
    "load_sweep",
    "open_result",
    "optimize",
    "sweep",
    "use_cache",
]
