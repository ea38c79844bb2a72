"""The Python API: load a case, run its studies, save and reopen their results.

``crankfe.load_case``, :class:`~crankfe.api.study.Study` (``Study.from_file(path)``, then
``modal()``, ``frf()``, ``firing()``, ``run()``, ``runup()``, ``correlate(test)``,
``update(test, params)``), ``crankfe.sweep``, ``crankfe.open`` and the result types of
:mod:`crankfe.api.results`.  Every command of the command line is a thin adapter on
these (docs/python-api.md).
"""

from crankfe.core.dynamics.errors import AnalysisError
from crankfe.io.errors import CaseError, ResultFileError

from .reopen import open_result
from .results import (
    CorrelationResults,
    FiringResults,
    FRFResults,
    ModalResults,
    Result,
    ResultInfo,
    RunResults,
    RunupResults,
    SweepResults,
    UpdateResults,
)
from .study import Study, load_case, use_cache
from .sweep import load_sweep, sweep

__all__ = [
    "AnalysisError",
    "CaseError",
    "CorrelationResults",
    "FRFResults",
    "FiringResults",
    "ModalResults",
    "Result",
    "ResultFileError",
    "ResultInfo",
    "RunResults",
    "RunupResults",
    "Study",
    "SweepResults",
    "UpdateResults",
    "load_case",
    "load_sweep",
    "open_result",
    "sweep",
    "use_cache",
]
