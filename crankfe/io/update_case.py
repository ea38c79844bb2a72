"""The case side of ``crankfe update``: ``--param`` keys, the case at given values, files.

A parameter is a dotted case key whose value is a scalar; the case at new values is the
case text with those scalars replaced (:func:`case_with`), read again by
:func:`crankfe.io.case.load_case`, so every check of a case file applies to it.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crankfe.core.dynamics.modal import ModalSettings, solve_modes
from crankfe.core.model.build import build_model

from .case import Case, CaseError, load_case
from .units import UnitError, parse_quantity
from .yamlsrc import KeyPath

__all__ = ["Parameter", "case_with", "check_params", "frequencies", "parameter", "write_update"]


@dataclass(frozen=True)
class Parameter:
    """A case key with its start value p0 (SI) and bounds (SI)."""

    key: str
    p0: float
    lower: float
    upper: float
    path: KeyPath = ()  # the key path in the case file (integers for override numbers)


def _lookup(case: Case, key: str) -> tuple[KeyPath, float | str]:
    """The key path of dotted ``key`` (``overrides.1.length``: 1 is the integer key of
    the YAML mapping) and its value."""
    node: object = case.source.data
    path: KeyPath = ()
    for part in key.split("."):
        step: str | int = part
        if (isinstance(node, list) and part.isdigit() and int(part) < len(node)) or (
            isinstance(node, dict) and part not in node and part.isdigit() and int(part) in node
        ):
            step = int(part)
            node = node[step]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise case.source.error((*path, part), f"--param {key}: no such key in the case file")
        path = (*path, step)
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
    return Parameter(key, p0, lo, hi, path)


def case_with(case: Case, params: tuple[Parameter, ...], values: np.ndarray) -> str:
    """The case text with each parameter's value replaced by a plain SI number, written
    at the value's recorded character span: the rest of the file (comments, layout,
    units of the other keys) is kept byte for byte."""
    text = case.text
    edits = []
    for p, v in zip(params, values, strict=True):
        span = case.source.spans.get(p.path)
        if span is None:
            raise case.source.error(p.path, f"--param {p.key}: cannot rewrite this value")
        edits.append((span, f"{v:.6g}"))
    for (a, b), new in sorted(edits, reverse=True):
        text = text[:a] + new + text[b:]
    return text


def frequencies_of(case: Case, n_modes: int) -> tuple[np.ndarray, tuple[str, ...]]:
    """The first ``n_modes`` elastic frequencies [Hz] and families of a case."""
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points)
    settings = ModalSettings(n_modes=n_modes, rigid_tol=case.modal.rigid_tol)
    res = solve_modes(model, settings, free=case.free)
    return res.frequencies, res.families


def frequencies(
    case: Case, params: tuple[Parameter, ...], n_modes: int
) -> Callable[[np.ndarray], tuple[np.ndarray, tuple[str, ...]]]:
    """values (SI) → the first ``n_modes`` frequencies and families of the case at them."""

    def at(values: np.ndarray) -> tuple[np.ndarray, tuple[str, ...]]:
        with tempfile.TemporaryDirectory() as td:
            path = Path(td) / case.path.name
            path.write_text(case_with(case, params, values), "utf-8")
            return frequencies_of(load_case(path), n_modes)

    return at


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
                        p.path,
                        f"--param {p.key}: the bound {bound:.6g} gives an invalid case "
                        f"({exc.message}); narrow it with {p.key}=LO:HI",
                    ) from None
    return params


def write_update(
    out: str | Path, case: Case, params: tuple[Parameter, ...], values: np.ndarray, text: str
) -> list[Path]:
    """``<case>_updated.yaml`` (a valid case file) and ``<case>_update.md``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    yml, md = out / f"{case.name}_updated.yaml", out / f"{case.name}_update.md"
    header = "# updated by crankfe update (values in SI); see " + md.name + "\n"
    from crankfe.core.runtime.atomic import write_text

    write_text(yml, header + case_with(case, params, values))
    write_text(md, text)
    return [yml, md]
