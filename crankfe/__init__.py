"""crankfe: crankshaft vibration in a running engine, by 3D beam finite elements.

Method: "Analysis of the Crankshaft Behavior on In-plane and Out-plane Mode at the
Firing Stage" (see README).  The Python API (docs/python-api.md)::

    import crankfe

    study = crankfe.Study.from_file("cases/i4_installed.yaml")
    run = study.run()                  # modal + FRF + firing, one eigensolution
    run.save("results/i4.h5")
    again = crankfe.open("results/i4.h5")   # a RunResults again

Its names (:mod:`crankfe.api`) are imported on first use, so ``import crankfe`` and the
command line's ``--help`` stay fast.  The numerical core lives in :mod:`crankfe.core`.
"""

from __future__ import annotations

from types import ModuleType
from typing import TYPE_CHECKING, Any

from crankfe.version import __version__

if TYPE_CHECKING:
    from crankfe.api import *  # noqa: F403
    from crankfe.api import open_result as open

_API = (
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
    "optimize",
    "sweep",
    "use_cache",
)

__all__ = ["__version__", "open", *_API]


def __getattr__(name: str) -> Any:
    """``crankfe.Study`` etc. from :mod:`crankfe.api`, imported on first use;
    ``crankfe.open`` is :func:`crankfe.api.results.open_result`."""
    if name == "open" or name in _API:
        import crankfe.api as api

        if name == "open":
            return api.open_result
        value = getattr(api, name)
        if isinstance(value, ModuleType):  # crankfe.api.sweep, once imported, hides sweep()
            value = getattr(value, name)
        return value
    raise AttributeError(f"module 'crankfe' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
