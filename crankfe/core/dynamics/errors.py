"""The error of an analysis that ran but whose result cannot be trusted (numpy-free, so
that a command can catch it without importing the solvers)."""

from __future__ import annotations

__all__ = ["AnalysisError"]


class AnalysisError(RuntimeError):
    """The analysis ran but its result is not trustworthy (e.g. not 6 rigid modes)."""
