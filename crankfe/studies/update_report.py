"""Before/after report and files of ``crankfe update``."""

from __future__ import annotations

import numpy as np

from .correlate import Pair
from .update import UpdateResult

__all__ = ["report"]


def _stats(pairs: tuple[Pair, ...]) -> str:
    e = np.array([p.error_pct for p in pairs])
    return f"mean |error| {np.mean(np.abs(e)):.2f} %, worst {e[np.argmax(np.abs(e))]:+.2f} %"


IMPLAUSIBLE_CHANGE = 0.5  # |p/p0 − 1| above which an updated value is flagged


def _plausible(p0: float, v: float, at_bound: bool) -> str:
    """ "yes", or what makes the value physically implausible: it ended at a bound (the
    fit wants it outside the allowed range) or moved by more than 50 % (a model-form
    error absorbed by one parameter, e.g. E +89 %, rather than a parameter error)."""
    why = ["at a bound"] if at_bound else []
    if abs(v / p0 - 1) > IMPLAUSIBLE_CHANGE:
        why.append(f"changed {100 * (v / p0 - 1):+.0f} %")
    return "NO: " + ", ".join(why) if why else "yes"


def report(name: str, res: UpdateResult) -> str:
    """Markdown: the pairs before/after, parameter moves, conditioning, warnings."""
    out = [
        f"# Model update of {name}",
        "",
        "| test mode | family | test Hz | before Hz | error % | after Hz | error % |",
        "|---:|---|---:|---:|---:|---:|---:|",
    ]
    after = {p.test_mode: p for p in res.after}
    for b in res.before:
        a = after.get(b.test_mode)
        a_txt = f"{a.sim_hz:.1f} | {a.error_pct:+.2f}" if a else "– | –"
        out.append(
            f"| {b.test_mode} | {b.family} | {b.exp_hz:.1f} | {b.sim_hz:.1f} | "
            f"{b.error_pct:+.2f} | {a_txt} |"
        )
    out += [
        "",
        f"before: {_stats(res.before)}; after: {_stats(res.after)}",
        "",
        "| parameter | start | updated | change % | bounds | plausible? |",
        "|---|---:|---:|---:|---|---|",
    ]
    for p, v, at_bound in zip(res.params, res.values, res.at_bound, strict=True):
        out.append(
            f"| {p.key} | {p.p0:.6g} | {v:.6g} | {100 * (v / p.p0 - 1):+.1f} | "
            f"{p.lower:.4g} … {p.upper:.4g} | {_plausible(p.p0, v, at_bound)} |"
        )
    sv = res.singular_values
    cond = sv[0] / sv[-1] if sv[-1] > 0 else np.inf
    out += [
        "",
        f"sensitivity singular values (relative): {np.array2string(sv, precision=4)}; "
        f"condition number {cond:.3g}",
        "parameter correlation:",
        "```",
        np.array2string(res.correlation, precision=3),
        "```",
        f"{res.n_evaluations} model evaluations; optimiser: {res.message}",
    ]
    out += _warnings(res, cond)
    return "\n".join(out) + "\n"


def _warnings(res: UpdateResult, cond: float) -> list[str]:
    """Values at a bound, values moved by more than 50 %, an ill-conditioned fit."""
    out = [
        f"WARNING: {p.key} ended at a bound: the fit wants it outside the physically set "
        "range; treat the update as failed for this parameter, not as a result."
        for p, b in zip(res.params, res.at_bound, strict=True)
        if b
    ]
    out += [
        f"WARNING: {p.key} changed by {100 * (v / p.p0 - 1):+.0f} % (more than "
        f"{100 * IMPLAUSIBLE_CHANGE:.0f} %): physically implausible; look for a modelling "
        "error (boundary, mass, geometry) before accepting it."
        for p, v in zip(res.params, res.values, strict=True)
        if abs(v / p.p0 - 1) > IMPLAUSIBLE_CHANGE
    ]
    if cond > 1e3:
        out.append("WARNING: ill-conditioned fit: the test cannot separate these parameters.")
    return out
