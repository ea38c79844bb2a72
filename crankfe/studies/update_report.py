"""Before/after report and files of ``crankfe update``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crankfe.io.case import Case

from .update import UpdateResult

__all__ = ["report", "write_update"]


def _stats(pairs: tuple) -> str:  # type: ignore[type-arg]
    e = np.array([p.error_pct for p in pairs])
    return f"mean |error| {np.mean(np.abs(e)):.2f} %, worst {e[np.argmax(np.abs(e))]:+.2f} %"


def report(case: Case, res: UpdateResult) -> str:
    """Markdown: the pairs before/after, parameter moves, conditioning, warnings."""
    out = [
        f"# Model update of {case.name}",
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
        "| parameter | start | updated | change % | bounds | at bound |",
        "|---|---:|---:|---:|---|---|",
    ]
    for p, v, b in zip(res.params, res.values, res.at_bound, strict=True):
        out.append(
            f"| {p.key} | {p.p0:.6g} | {v:.6g} | {100 * (v / p.p0 - 1):+.1f} | "
            f"{p.lower:.4g} … {p.upper:.4g} | {'YES' if b else 'no'} |"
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
    out += [
        f"WARNING: {p.key} ended at a bound: the fit wants it outside the physically set "
        "range; treat the update as failed for this parameter, not as a result."
        for p, b in zip(res.params, res.at_bound, strict=True)
        if b
    ]
    if cond > 1e3:
        out.append("WARNING: ill-conditioned fit: the test cannot separate these parameters.")
    return "\n".join(out) + "\n"


def write_update(out: str | Path, case: Case, res: UpdateResult, text: str) -> list[Path]:
    """``<case>_updated.yaml`` (a valid case file) and ``<case>_update.md``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    yml, md = out / f"{case.name}_updated.yaml", out / f"{case.name}_update.md"
    header = "# updated by crankfe update (values in SI); see " + md.name + "\n"
    from crankfe.core.atomic import write_text

    write_text(yml, header + res.text)
    write_text(md, text)
    return [yml, md]
