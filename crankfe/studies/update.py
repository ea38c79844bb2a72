"""Model updating: bounded least squares of chosen case parameters to test frequencies.

Parameters are dotted case keys (``crankshaft.webs.thickness``, ``material.E``,
``boundary.bearings.ky`` …) whose value is a scalar in the case file.  Unknowns are
x = p/p₀ (relative), residuals r_j = (f_sim − f_test)/f_test over the paired modes
(by MAC if the test has shapes, else by family and frequency), minimised by
scipy.optimize.least_squares (trust-region reflective, 2-point finite differences
with step ``diff_step`` in x).  Conditioning: the singular values of the relative
sensitivity matrix S = ∂r/∂x at the solution, and the parameter correlation
(SᵀS)⁻¹ normalised (Friswell & Mottershead, *Finite Element Model Updating*, §5).
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from crankfe.core.build import build_model
from crankfe.core.modal import ModalSettings, solve_modes
from crankfe.core.progress import Stage, stage
from crankfe.io.case import Case, CaseError, load_case
from crankfe.io.testdata import TestData
from crankfe.io.units import UnitError, parse_quantity

from .correlate import Pair, pair_modes

__all__ = ["Parameter", "UpdateResult", "case_with", "frequencies_of", "parameter", "run_update"]


@dataclass(frozen=True)
class Parameter:
    """A case key with its start value p0 (SI) and bounds (SI)."""

    key: str
    p0: float
    lower: float
    upper: float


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
    text: str
    message: str


def _lookup(case: Case, key: str) -> tuple[tuple[str, ...], object]:
    node: object = case.source.data
    path = tuple(key.split("."))
    for part in path:
        if not isinstance(node, dict) or part not in node:
            raise case.source.error(path, f"--param {key}: no such key in the case file")
        node = node[part]
    if isinstance(node, bool) or not isinstance(node, (int, float, str)):
        raise case.source.error(path, f"--param {key}: not a scalar value")
    return path, node


def parameter(case: Case, spec: str) -> Parameter:
    """``KEY`` (bounds 0.5…2 × p0) or ``KEY=LO:HI`` (SI numbers or factors like ``0.8x:1.2x``)."""
    key, _, bounds = spec.partition("=")
    path, raw = _lookup(case, key)
    try:
        p0 = float(raw) if not isinstance(raw, str) else parse_quantity(raw)[0]
    except UnitError as exc:
        raise case.source.error(path, f"--param {key}: {exc}") from None
    if p0 <= 0:
        raise case.source.error(path, f"--param {key}: only positive parameters can be updated")
    lo, hi = 0.5 * p0, 2.0 * p0
    if bounds:
        try:
            lo, hi = (
                p0 * float(b[:-1]) if b.endswith("x") else float(b) for b in bounds.split(":")
            )
        except ValueError:
            raise case.source.error(
                path, f"--param {spec}: bounds are LO:HI, e.g. 0.8x:1.2x"
            ) from None
        if not lo < p0 < hi:
            raise case.source.error(path, f"--param {spec}: the bounds must enclose {p0:.6g}")
    return Parameter(key, p0, lo, hi)


def case_with(case: Case, params: tuple[Parameter, ...], values: np.ndarray) -> str:
    """The case text with each parameter's value replaced by a plain SI number."""
    lines = case.text.splitlines(keepends=True)
    for p, v in zip(params, values, strict=True):
        path = tuple(p.key.split("."))
        i = case.source.line_of(path) - 1
        pat = re.compile(rf"(\b{re.escape(path[-1])}:\s*)([^,}}\n#]+?)(\s*[,}}\n#]|\s*$)")
        new, n = pat.subn(lambda m, v=v: f"{m.group(1)}{v:.6g}{m.group(3)}", lines[i], count=1)
        if n != 1:
            raise case.source.error(path, f"--param {p.key}: cannot rewrite this line")
        lines[i] = new
    return "".join(lines)


def frequencies_of(case: Case, n_modes: int) -> tuple[np.ndarray, tuple[str, ...]]:
    """The first ``n_modes`` elastic frequencies [Hz] and families of a case."""
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    settings = ModalSettings(n_modes=n_modes, rigid_tol=case.modal.rigid_tol)
    res = solve_modes(model, settings, free=case.free)
    return res.frequencies, res.families


def _evaluator(case: Case, params: tuple[Parameter, ...], test: TestData, tmp: Path, s: Stage):
    count = [0]

    def pairs(x: np.ndarray) -> list[Pair]:
        count[0] += 1
        s.note(f"model evaluation {count[0]}")
        path = tmp / case.path.name
        path.write_text(case_with(case, params, x * np.array([p.p0 for p in params])), "utf-8")
        f, fam = frequencies_of(load_case(path), 2 * test.n_modes)
        return pair_modes(f, fam, test, None)

    return pairs, count


def _conditioning(J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sv = np.linalg.svd(J, compute_uv=False)
    cov = np.linalg.pinv(J.T @ J)
    d = np.sqrt(np.maximum(np.diag(cov), 1e-300))
    return sv, cov / np.outer(d, d)


def run_update(
    case: Case,
    params: tuple[Parameter, ...],
    test: TestData,
    max_nfev: int = 12,
    diff_step: float = 0.03,
    log: Callable[[str], None] | None = None,
) -> UpdateResult:
    """Fit the parameters to the test frequencies (pairing by family + frequency)."""
    if test.shapes is not None and log:
        log("note: update pairs by family and frequency (shapes are used by correlate)")
    x0 = np.ones(len(params))
    lo = np.array([p.lower / p.p0 for p in params])
    hi = np.array([p.upper / p.p0 for p in params])
    with tempfile.TemporaryDirectory() as td, stage("updating") as s:
        pairs, count = _evaluator(case, params, test, Path(td), s)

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
            max_nfev=max_nfev,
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
    text = case_with(case, params, values)
    return UpdateResult(
        params, values, before, after, sv, corr, count[0], at_bound, text, sol.message
    )


def check_params(case: Case, specs: list[str]) -> tuple[Parameter, ...]:
    """Parse ``--param`` values; every bound must give a valid case (CaseError otherwise)."""
    if not specs:
        raise CaseError(str(case.path), 0, "--param", "give at least one --param KEY")
    params = tuple(parameter(case, s) for s in specs)
    with tempfile.TemporaryDirectory() as td:
        path = Path(td) / case.path.name
        for k, p in enumerate(params):
            for bound in (p.lower, p.upper):
                x = np.array([q.p0 for q in params])
                x[k] = bound
                path.write_text(case_with(case, params, x), encoding="utf-8")
                try:
                    load_case(path)
                except CaseError as exc:
                    raise case.source.error(
                        tuple(p.key.split(".")),
                        f"--param {p.key}: the bound {bound:.6g} gives an invalid case "
                        f"({exc.message}); narrow it with {p.key}=LO:HI",
                    ) from None
    return params
