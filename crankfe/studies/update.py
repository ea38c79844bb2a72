"""Model updating: bounded least squares of chosen case parameters to test frequencies.

Parameters are dotted case keys (``crankshaft.webs.thickness``, ``material.E``,
``boundary.bearings.ky`` …) whose value is a scalar in the case file; the model at given
values comes from ``frequencies`` (:func:`crankfe.io.update_case.frequencies`).  Unknowns are
x = p/p₀ (relative), residuals r_j = (f_sim − f_test)/f_test over the paired modes
(by MAC if the test has shapes, else by family and frequency), minimised by
scipy.optimize.least_squares (trust-region reflective, 2-point finite differences
with step ``diff_step`` in x).  Conditioning: the singular values of the relative
sensitivity matrix S = ∂r/∂x at the solution, and the parameter correlation
(SᵀS)⁻¹ normalised (Friswell & Mottershead, *Finite Element Model Updating*, §5).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from scipy.optimize import least_squares

from crankfe.core.dynamics.testdata import TestData
from crankfe.core.runtime.progress import stage

from .correlate import Pair, pair_modes

__all__ = ["Frequencies", "Parameter", "UpdateResult", "optimiser_steps", "run_update"]


class Parameter(Protocol):
    """A case key with its start value p0 (SI) and bounds (SI)
    (:class:`crankfe.io.update_case.Parameter`)."""

    @property
    def key(self) -> str: ...
    @property
    def p0(self) -> float: ...
    @property
    def lower(self) -> float: ...
    @property
    def upper(self) -> float: ...


Frequencies = Callable[[np.ndarray], tuple[np.ndarray, tuple[str, ...]]]
"""Parameter values (SI) → the model's first elastic frequencies [Hz] and families."""


@dataclass(frozen=True)
class UpdateResult:
    """Before/after pairs, final values, sensitivity singular values and correlation."""

    params: tuple[Parameter, ...]
    values: np.ndarray
    before: tuple[Pair, ...]
    after: tuple[Pair, ...]
    singular_values: np.ndarray
    correlation: np.ndarray
    n_evaluations: int
    at_bound: tuple[bool, ...]
    message: str


def _conditioning(J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sv = np.linalg.svd(J, compute_uv=False)
    cov = np.linalg.pinv(J.T @ J)
    d = np.sqrt(np.maximum(np.diag(cov), 1e-300))
    return sv, cov / np.outer(d, d)


def optimiser_steps(max_evals: int, n_params: int) -> int:
    """scipy's ``max_nfev`` for at most ``max_evals`` model evaluations in all.

    least_squares (trf, 2-point differences) evaluates the model nfev + njev·n times (its
    Jacobians are not counted in nfev; njev ≤ nfev), and the before/after tables reuse
    evaluated points, so nfev ≤ max_evals // (1 + n) keeps the total within the limit.
    At least one step with its Jacobian: ``max_evals`` ≥ 1 + n."""
    if max_evals < 1 + n_params:
        raise ValueError(f"at least {1 + n_params} model evaluations are needed for "
                         f"{n_params} parameter(s): one step and its Jacobian")  # fmt: skip
    return max_evals // (1 + n_params)


def run_update(
    frequencies: Frequencies,
    params: tuple[Parameter, ...],
    test: TestData,
    max_evals: int = 12,
    diff_step: float = 0.03,
    log: Callable[[str], None] | None = None,
) -> UpdateResult:
    """Fit the parameters to the test frequencies (pairing by family + frequency), with at
    most ``max_evals`` model evaluations in all (:func:`optimiser_steps`)."""
    if test.shapes is not None and log:
        log("note: update pairs by family and frequency (shapes are used by correlate)")
    x0 = np.ones(len(params))
    lo = np.array([p.lower / p.p0 for p in params])
    hi = np.array([p.upper / p.p0 for p in params])
    p0 = np.array([p.p0 for p in params])
    count = [0]
    seen: dict[bytes, list[Pair]] = {}  # x → its pairs: the before/after tables are no extra
    with stage("updating") as s:

        def pairs(x: np.ndarray) -> list[Pair]:
            key = np.asarray(x, dtype=float).tobytes()
            if key not in seen:
                count[0] += 1
                s.note(f"model evaluation {count[0]}")
                f, fam = frequencies(x * p0)
                seen[key] = pair_modes(f, fam, test, None)
            return seen[key]

        def resid(x: np.ndarray) -> np.ndarray:
            r = np.array([p.error_pct / 100.0 for p in pairs(x)])
            if log:
                rms = 100 * np.sqrt(np.mean(r**2))
                log(f"  eval {count[0]}: x = {np.round(x, 4).tolist()}, rms error {rms:.2f} %")
            return r

        before = tuple(pairs(x0))
        sol = least_squares(
            resid,
            x0,
            bounds=(lo, hi),
            diff_step=diff_step,
            max_nfev=optimiser_steps(max_evals, len(params)),
            xtol=1e-3,
            ftol=1e-4,
            gtol=1e-6,
        )
        after = tuple(pairs(sol.x))
    values = sol.x * np.array([p.p0 for p in params])
    sv, corr = _conditioning(sol.jac)
    # "at a bound": within 2 % of the allowed range of either end (the optimiser stops
    # short of an active bound by its tolerances, not exactly on it)
    at_bound = tuple(
        bool(min(v - lo_, hi_ - v) <= 0.02 * (hi_ - lo_)) for v, lo_, hi_ in zip(sol.x, lo, hi)
    )
    return UpdateResult(params, values, before, after, sv, corr, count[0], at_bound, sol.message)
